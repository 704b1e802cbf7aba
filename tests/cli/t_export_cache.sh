# t_export_cache.sh - the export cache (schema 0013, app/export.c): every
# format's kept bytes are the bytes a fresh build makes with the cache off
# (TRANSREG_EXPORT_CACHE=off, --no-cache), for two versions; a change of
# an input of the key (status, a new QA run, a new signing key, a
# variant) makes the export again and states the change; a corrupt entry
# is not served; kept exports verify and their signatures check; the
# server's downloads go through the same cache.
. tests/cli/lib.sh

P=lumen-sandwich-70
db=$(newdb)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
check "submit v1" [ "$rc" -eq 0 ]
# A second version: the same data with another note.
mkdir "$T/v2"
cp -R "$EX"/. "$T/v2/"
sed 's/"note": *"[^"]*"/"note": "second version, for the export cache test"/' \
    "$EX/manifest.json" >"$T/v2/manifest.json"
tr --db "$db" submit "$T/v2/manifest.json"
check "submit v2" [ "$rc" -eq 0 ]

# stats: the -v line 'export cache: N kept, N made, N not kept'.
kept() { sed -n 's/^transreg: export cache[ (off)]*: \([0-9]*\) kept.*/\1/p' "$T/err"; }
made() { sed -n 's/^transreg: export cache[ (off)]*: [0-9]* kept, \([0-9]*\) made.*/\1/p' "$T/err"; }
rows() { dbsql "$db" 'SELECT count(*) FROM export_cache'; }

check "the cache starts empty" [ "$(rows)" = 0 ]
for v in 1 2; do
	TRANSREG_EXPORT_CACHE=off tr -v --db "$db" export "$P@$v" --format all \
	    --out "$T/fresh$v" --unsigned
	check "v$v: every format made with the cache off" [ "$rc" -eq 0 -a "$(kept)" = 0 ]
	check "v$v: and nothing kept" [ "$(rows)" = "$([ "$v" = 1 ] && echo 0 || echo "$r1")" ]
	tr -v --db "$db" export "$P@$v" --format all --out "$T/first$v" --unsigned
	check "v$v: first export with the cache: made" [ "$rc" -eq 0 -a "$(kept)" = 0 -a "$(made)" -ge 8 ]
	tr -v --db "$db" export "$P@$v" --format all --out "$T/kept$v" --unsigned
	check "v$v: second export: every format kept, none made" [ "$rc" -eq 0 -a "$(kept)" = 8 -a "$(made)" = 0 ]
	check "v$v: first export = fresh build, byte for byte" diff -r "$T/fresh$v" "$T/first$v"
	check "v$v: kept bytes = fresh build, byte for byte" diff -r "$T/fresh$v" "$T/kept$v"
	check "v$v: the bundle holds the same files as a fresh one" \
	    cmp -s "$T/fresh$v/$P-v$v.tar.gz" "$T/kept$v/$P-v$v.tar.gz"
	r1=$(rows)
done
check "two versions' entries kept" [ "$(rows)" -ge 16 ]
check "the versions differ (the note)" \
    [ "$(grep -c 'second version, for the export cache' "$T/kept2/$P-v2.json")" -ge 1 ]
check "and v1 says nothing of v2's note" \
    [ "$(grep -c 'second version, for the export cache' "$T/kept1/$P-v1.json")" = 0 ]
tr -v --db "$db" export "$P@1" --format json --out "$T/nc" --no-cache --unsigned
check "--no-cache: made, not read" [ "$rc" -eq 0 -a "$(kept)" = 0 -a "$(made)" -ge 1 ]
check "--no-cache: the same bytes" cmp -s "$T/nc/$P-v1.json" "$T/kept1/$P-v1.json"

# Every format alone, kept: the bytes of the fresh build.
same=1
while read -r f _; do
	tr -v --db "$db" export "$P@1" --format "$f" --out "$T/alone-$f" --unsigned
	[ "$rc" -eq 0 -a "$(made)" = 0 ] || same=0
	for p in "$T/alone-$f"/*; do
		cmp -s "$p" "$T/fresh1/${p##*/}" || same=0
	done
done <<EOF
$("$TRANSREG_BIN" export --list)
EOF
check "each format alone: kept, and the fresh build's bytes" [ "$same" = 1 ]

# A variant is another key.
tr -v --db "$db" export "$P@1" --format trans-normal --variant low --out "$T/low" --unsigned
check "a variant: made, not the nominal entry" [ "$rc" -eq 0 -a "$(kept)" = 0 -a "$(made)" = 1 ]
TRANSREG_EXPORT_CACHE=off tr --db "$db" export "$P@1" --format trans-normal --variant low --out "$T/lowf" --unsigned
tr -v --db "$db" export "$P@1" --format trans-normal --variant low --out "$T/low2" --unsigned
check "the variant then kept" [ "$(kept)" = 1 ]
check "the variant's bytes = fresh" diff -r "$T/low" "$T/lowf"
check "the kept variant's bytes = fresh" diff -r "$T/low2" "$T/lowf"

# ---- a status change: made again, stating the new status ----
tr --db "$db" review approve "$P@1" --reason "published for the export cache test"
check "approve v1" [ "$rc" -eq 0 ]
tr -v --db "$db" export "$P@1" --format json --format bsdf-xml --out "$T/appr" --unsigned
check "after approval: made again" [ "$rc" -eq 0 -a "$(kept)" = 0 -a "$(made)" -ge 2 ]
check "the JSON says published" [ "$(jq -r .status "$T/appr/$P-v1.json")" = published ]
check "the document's header too" grep -q "published" "$T/appr/$P-v1.xml"
TRANSREG_EXPORT_CACHE=off tr --db "$db" export "$P@1" --format json --format bsdf-xml --out "$T/apprf" --unsigned
check "= a fresh build after approval" diff -r "$T/appr" "$T/apprf"
tr --db "$db" review withdraw "$P@1" --reason "withdrawn for the export cache test"
check "withdraw v1" [ "$rc" -eq 0 ]
tr -v --db "$db" export "$P@1" --format json --out "$T/wd" --unsigned
check "after withdrawal: made again" [ "$rc" -eq 0 -a "$(kept)" = 0 ]
check "the JSON says withdrawn" [ "$(jq -r .status "$T/wd/$P-v1.json")" = withdrawn ]
check "one entry per version, format and variant (the stale one replaced)" \
    [ "$(dbsql "$db" "SELECT count(DISTINCT cache_key) FROM export_cache WHERE format = 'json' AND version_id = (SELECT min(id) FROM product_version)")" = 1 ]

# ---- a new QA run: made again ----
tr -v --db "$db" export "$P@2" --format bsdf-xml --out "$T/q0" --unsigned
check "v2 bsdf-xml kept before the QA run" [ "$(kept)" = 1 ]
tr --db "$db" check "$P@2"
check "a new QA run of v2 is stored" [ "$(dbsql "$db" "SELECT count(*) FROM qa_run")" -ge 3 ]
tr -v --db "$db" export "$P@2" --format bsdf-xml --out "$T/q1" --unsigned
check "after a new QA run: made again" [ "$rc" -eq 0 -a "$(kept)" = 0 -a "$(made)" = 1 ]
check "with the same bytes (the same verdicts)" diff -r "$T/q0" "$T/q1"

# ---- a new signing key: made again; kept exports verify and are signed ----
K=$T/reg.key
TRANSREG_KEY=$K tr --db "$db" key init
check "key init" [ "$rc" -eq 0 -a -f "$K" ]
tr -v --db "$db" export "$P@2" --format json --out "$T/s1" --key "$K"
check "after a new signing key: made again" [ "$rc" -eq 0 -a "$(kept)" = 0 ]
tr -v --db "$db" export "$P@2" --format json --out "$T/s2" --key "$K"
check "then kept" [ "$rc" -eq 0 -a "$(kept)" = 1 ]
check "signed" [ -f "$T/s2/$P-v2.json.minisig" ]
tr --db "$db" export --verify "$T/s2/$P-v2.json"
check "a kept export verifies" [ "$rc" -eq 0 ]
check "its signature is good" grep -q "good signature" "$T/out"
check "and says current" grep -q "current" "$T/out"
tr --db "$db" export --verify "$T/kept2/$P-v2.tar.gz"
check "the kept bundle verifies" [ "$rc" -eq 0 ]

# ---- a corrupt entry is not served ----
dbsql "$db" "UPDATE export_cache SET sha256 = '0000000000000000000000000000000000000000000000000000000000000000' WHERE format = 'trans-diffuse'"
tr -v --db "$db" export "$P@2" --format trans-diffuse --out "$T/cor" --unsigned
check "an entry whose hash does not match: made again" [ "$rc" -eq 0 -a "$(kept)" = 0 -a "$(made)" = 1 ]
check "with the right bytes" cmp -s "$T/cor/$P-v2-trans-diffuse.rad" "$T/fresh2/$P-v2-trans-diffuse.rad"
tr -v --db "$db" export "$P@2" --format trans-diffuse --out "$T/cor2" --unsigned
check "and kept again" [ "$(kept)" = 1 ]
dbsql "$db" "DELETE FROM export_cache WHERE format = 'scene' AND seq = 1"
tr -v --db "$db" export "$P@2" --format scene --out "$T/inc" --unsigned
# (the scene is made again from the Radiance models, which are kept)
check "an incomplete entry: made again" [ "$rc" -eq 0 -a "$(made)" = 1 ]
same=1
for p in "$T/inc"/*; do cmp -s "$p" "$T/fresh2/${p##*/}" || same=0; done
check "with the scene's fresh files" [ "$same" = 1 ]

# ---- the server's downloads go through it ----
if command -v curl >/dev/null 2>&1; then
	"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 2 --unsigned \
	    >"$T/serve.out" 2>"$T/serve.err" &
	spid=$!
	B=
	i=0
	while [ "$i" -lt 100 ]; do
		B=$(sed -n 's|^listening on \(http://127\.0\.0\.1:[0-9]*\)/$|\1|p' "$T/serve.out")
		[ -n "$B" ] && break
		kill -0 "$spid" 2>/dev/null || break
		sleep 0.1
		i=$((i + 1))
	done
	dbsql "$db" "DELETE FROM export_cache WHERE format = 'transdata'"
	# Published, so that anyone may download it; the JSON made and
	# kept by the CLI under the new status.
	tr --db "$db" review approve "$P@2" --reason "published for the download"
	tr -v --db "$db" export "$P@2" --format json --out "$T/s3" --unsigned
	check "v2 published, its JSON made" [ "$rc" -eq 0 -a "$(kept)" = 0 ]
	code=$(curl -s -o "$T/dl.json" -w '%{http_code}' "$B/api/v1/products/$P/versions/2/exports/json")
	check "download of a kept export: 200" [ "$code" = 200 ]
	check "download: the kept bytes" cmp -s "$T/dl.json" "$T/s3/$P-v2.json"
	code=$(curl -s -o "$T/dl.tgz" -w '%{http_code}' "$B/api/v1/products/$P/versions/2/exports/transdata")
	check "download of transdata: 200" [ "$code" = 200 ]
	check "the server keeps what it makes" [ "$(dbsql "$db" "SELECT count(*) FROM export_cache WHERE format = 'transdata'")" -ge 1 ]
	kill "$spid" 2>/dev/null
	wait "$spid" 2>/dev/null
	tr -v --db "$db" export "$P@2" --format transdata --out "$T/td" --unsigned
	check "the CLI then finds the server's entry" [ "$(kept)" = 1 ]
	TRANSREG_EXPORT_CACHE=off tr --db "$db" export "$P@2" --format transdata --out "$T/tdf" --unsigned
	check "with the fresh build's bytes" diff -r "$T/td" "$T/tdf"
else
	skip "the server's downloads" "curl is not installed"
fi

finish
