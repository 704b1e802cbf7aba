# t_export_cache.sh - the export cache (schema 0013, app/export.c): every
# format's kept bytes are the bytes a fresh build makes with the cache off
# (TRANSREG_EXPORT_CACHE=off, --no-cache), for two versions; a change of
# an input of the key (status, a new QA run, a new signing key, a
# variant) makes the export again and states the change; a corrupt entry
# is not served; kept exports verify and their signatures check; the
# server's downloads go through the same cache.  Exports made at
# publication: 'review approve' keeps every format's export (the bytes
# of a fresh build), --no-exports none, the server's review route the
# same; 'export --warm' fills an emptied cache; a server worker's kept
# download is keyed by the export cache's key (a new QA run or signing
# key is another entry); 'export' on a read-only registry.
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
# Approval makes every format's export for the new status, and keeps it.
pub() { dbsql "$db" "SELECT count(DISTINCT format) FROM export_cache WHERE version_id = (SELECT min(id) FROM product_version) AND variant = 0"; }
n_before=$(rows)
tr -v --db "$db" review approve "$P@1" --reason "published for the export cache test"
check "approve v1" [ "$rc" -eq 0 ]
check "approve: the status on stdout, nothing else" [ "$(cat "$T/out")" = "$P@1	published" ]
check "approve -v: says the 8 exports made and kept"     grep -q "^transreg: $P@1: exports: 8 made and kept, 0 kept already, 0 not kept, 0 failed, in " "$T/err"
check "after approval every format of v1 is kept (8 formats)" [ "$(pub)" = 8 ]
check "each replacing the entry of the old status" [ "$(rows)" = "$n_before" ]
tr -v --db "$db" export "$P@1" --format all --out "$T/appr" --unsigned
check "after approval: the first export reads every format back, makes none" \
    [ "$rc" -eq 0 -a "$(kept)" = 8 -a "$(made)" = 0 ]
check "the JSON says published" [ "$(jq -r .status "$T/appr/$P-v1.json")" = published ]
check "the document's header too" grep -q "published" "$T/appr/$P-v1.xml"
TRANSREG_EXPORT_CACHE=off tr --db "$db" export "$P@1" --format all --out "$T/apprf" --unsigned
check "the exports made at publication = a fresh build, byte for byte" diff -r "$T/appr" "$T/apprf"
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
	# Published, so that anyone may download it, without the exports
	# made at publication: the JSON made and kept by the CLI under the
	# new status.
	n_before=$(rows)
	tr --db "$db" review approve "$P@2" --reason "published for the download" --no-exports
	check "approve --no-exports" [ "$rc" -eq 0 ]
	check "approve --no-exports: no export made" [ "$(rows)" = "$n_before" ]
	tr -v --db "$db" export "$P@2" --format json --out "$T/s3" --unsigned
	check "v2 published with --no-exports: its JSON made at the first export" \
	    [ "$rc" -eq 0 -a "$(kept)" = 0 -a "$(made)" -ge 1 ]
	code=$(curl -s -o "$T/dl.json" -w '%{http_code}' "$B/api/v1/products/$P/versions/2/exports/json")
	check "download of a kept export: 200" [ "$code" = 200 ]
	check "download: the kept bytes" cmp -s "$T/dl.json" "$T/s3/$P-v2.json"
	code=$(curl -s -o "$T/dl.tgz" -w '%{http_code}' "$B/api/v1/products/$P/versions/2/exports/transdata")
	check "download of transdata: 200" [ "$code" = 200 ]
	check "the server keeps what it makes" [ "$(dbsql "$db" "SELECT count(*) FROM export_cache WHERE format = 'transdata'")" -ge 1 ]

	# A worker's kept download is keyed by the export cache's key: a
	# new QA run, then a new signing key, is another entry, so the
	# download after each goes to the registry's cache again (whose
	# entry for v2's JSON is then replaced under the new key) instead
	# of being served from the worker's memory.  No format's bytes read
	# the stored run or the key today (every one re-runs the checks it
	# states), so the bytes and ETag stay those of a fresh build.
	jkey() { dbsql "$db" "SELECT DISTINCT cache_key FROM export_cache WHERE format = 'json' AND variant = 0 AND version_id = (SELECT max(id) FROM product_version)"; }
	dl() {	# dl N: download v2's JSON N times; code, ETag of the last
		i=0
		while [ "$i" -lt "$1" ]; do
			code=$(curl -s -D "$T/dl.h" -o "$T/dl.json" -w '%{http_code}' "$B/api/v1/products/$P/versions/2/exports/json")
			i=$((i + 1))
		done
		etag=$(sed -n 's/^[Ee][Tt][Aa][Gg]: *\("[0-9a-f]*"\).*/\1/p' "$T/dl.h")
	}
	dl 4		# every worker of 2 has it in memory
	k0=$(jkey)
	e0=$etag
	check "v2's JSON: one entry kept" [ -n "$k0" -a "$(echo "$k0" | wc -l)" = 1 ]
	tr --db "$db" check "$P@2"
	check "a new QA run of v2" [ "$rc" -eq 0 -o "$rc" -eq 1 ]
	dl 4
	k1=$(jkey)
	check "after a new QA run: the download is made under the new key" \
	    [ "$code" = 200 -a -n "$k1" -a "$k1" != "$k0" ]
	TRANSREG_EXPORT_CACHE=off tr --db "$db" export "$P@2" --format json --out "$T/qf" --unsigned
	check "and its bytes are a fresh build's" cmp -s "$T/dl.json" "$T/qf/$P-v2.json"
	check "its ETag the SHA-256 of those bytes" \
	    [ "$etag" = "\"$(sha256sum "$T/qf/$P-v2.json" | cut -d' ' -f1)\"" ]
	TRANSREG_KEY=$T/reg2.key tr --db "$db" key rotate
	check "a new signing key" [ "$rc" -eq 0 ]
	dl 4
	k2=$(jkey)
	check "after a new signing key: the download is made under the new key" \
	    [ "$code" = 200 -a -n "$k2" -a "$k2" != "$k1" -a "$k2" != "$k0" ]
	check "the same bytes again" cmp -s "$T/dl.json" "$T/qf/$P-v2.json"
	check "the same ETag" [ -n "$e0" -a "$etag" = "$e0" ]

	# The review route makes the exports at publication too, and says so;
	# "exports": false makes none.
	tr --db "$db" token create --role reviewer --name rev-cache
	REV=$(cat "$T/out")
	mkdir "$T/v3" "$T/v4"
	for v in 3 4; do
		cp -R "$EX"/. "$T/v$v/"
		sed "s/\"note\": *\"[^\"]*\"/\"note\": \"version $v, for the review route\"/" \
		    "$EX/manifest.json" >"$T/v$v/manifest.json"
		tr --db "$db" submit "$T/v$v/manifest.json"
	done
	vrows() { dbsql "$db" "SELECT count(DISTINCT format) FROM export_cache WHERE version_id = (SELECT id FROM product_version WHERE version = $1 AND product_id = (SELECT product_id FROM product_version WHERE id = (SELECT min(id) FROM product_version)))"; }
	code=$(curl -s -o "$T/rv.json" -w '%{http_code}' -H "Authorization: Bearer $REV" \
	    -H 'Content-Type: application/json' \
	    -d '{"action": "approve", "reason": "through the server", "exports": false}' \
	    "$B/api/v1/products/$P/versions/3/review")
	check "server approve with exports false: 200" [ "$code" = 200 ]
	check "and no export made, none said" [ "$(vrows 3)" = 0 -a "$(jq 'has("exports")' "$T/rv.json")" = false ]
	code=$(curl -s -o "$T/rv.json" -w '%{http_code}' -H "Authorization: Bearer $REV" \
	    -H 'Content-Type: application/json' \
	    -d '{"action": "approve", "reason": "through the server"}' \
	    "$B/api/v1/products/$P/versions/4/review")
	check "server approve: 200" [ "$code" = 200 ]
	check "the answer says 8 exports made, none failed" \
	    [ "$(jq -c .exports "$T/rv.json")" = '{"made":8,"kept":0,"failed":[]}' ]
	check "every format of v4 kept" [ "$(vrows 4)" = 8 ]
	code=$(curl -s -o "$T/rv.json" -w '%{http_code}' -H "Authorization: Bearer $REV" \
	    -H 'Content-Type: application/json' \
	    -d '{"action": "approve", "reason": "x", "exports": 1}' \
	    "$B/api/v1/products/$P/versions/3/review")
	check "exports not a boolean: 400" [ "$code" = 400 ]
	kill "$spid" 2>/dev/null
	wait "$spid" 2>/dev/null
	tr -v --db "$db" export "$P@4" --format all --out "$T/v4x" --unsigned
	check "v4's first export after the server's approval: all kept" \
	    [ "$rc" -eq 0 -a "$(kept)" = 8 -a "$(made)" = 0 ]
	TRANSREG_EXPORT_CACHE=off tr --db "$db" export "$P@4" --format all --out "$T/v4f" --unsigned
	check "with a fresh build's bytes" diff -r "$T/v4x" "$T/v4f"
	tr -v --db "$db" export "$P@2" --format transdata --out "$T/td" --unsigned
	check "the CLI then finds the server's entry" [ "$(kept)" = 1 ]
	TRANSREG_EXPORT_CACHE=off tr --db "$db" export "$P@2" --format transdata --out "$T/tdf" --unsigned
	check "with the fresh build's bytes" diff -r "$T/td" "$T/tdf"
else
	skip "the server's downloads" "curl is not installed"
fi

# ---- export --warm: the cache emptied (as a new build would), filled ----
dbsql "$db" "DELETE FROM export_cache"
tr --db "$db" export --warm "$P@1"
check "--warm P@1 of a withdrawn version: exit 0" [ "$rc" -eq 0 ]
check "--warm P@1: 8 formats made" [ "$(grep -c "^$P@1	[a-z-]*	made$" "$T/out")" = 8 ]
tr --db "$db" export --warm
check "--warm: exit 0" [ "$rc" -eq 0 ]
npub=$(dbsql "$db" "SELECT count(*) FROM product_version WHERE status = 'published'")
check "--warm: every published version, 8 formats each, made" \
    [ "$npub" -ge 1 -a "$(grep -c '	made$' "$T/out")" = $((npub * 8)) ]
check "--warm: nothing of the withdrawn v1" [ "$(grep -c "^$P@1	" "$T/out")" = 0 ]
tr --db "$db" export --warm "$P"
check "--warm P again: every one kept already" \
    [ "$rc" -eq 0 -a "$(grep -c '	kept$' "$T/out")" = $((npub * 8)) -a "$(grep -c '	made$' "$T/out")" = 0 ]
tr -v --db "$db" export "$P@2" --format all --out "$T/w2" --unsigned
check "after --warm: the first export reads every format back" [ "$rc" -eq 0 -a "$(kept)" = 8 -a "$(made)" = 0 ]
TRANSREG_EXPORT_CACHE=off tr --db "$db" export "$P@2" --format all --out "$T/w2f" --unsigned
check "with a fresh build's bytes" diff -r "$T/w2" "$T/w2f"
tr --db "$db" export --warm "$P@2" --variants
check "--warm --variants: 12 variants made (6 formats, low and high)" \
    [ "$rc" -eq 0 -a "$(grep -c -e '-low	made$' "$T/out")" = 6 -a "$(grep -c -e '-high	made$' "$T/out")" = 6 ]
tr -v --db "$db" export "$P@2" --format bsdf-ttree --variant high --out "$T/wh" --unsigned
check "a variant then kept" [ "$rc" -eq 0 -a "$(kept)" = 1 -a "$(made)" = 0 ]
tr --db "$db" export --warm no-such-product
check "--warm of an unknown product: exit 1" [ "$rc" -eq 1 ]
tr --db "$db" export --warm "$P" --format json
check "--warm with --format: usage error" [ "$rc" -eq 2 ]
TRANSREG_EXPORT_CACHE=off tr --db "$db" export --warm
check "--warm with the cache off: refused" [ "$rc" -ne 0 ]
tr --db "$db" review reject "$P@2" --reason "x" --no-exports
check "--no-exports with reject: usage error" [ "$rc" -eq 2 ]

# ---- a read-only registry: exported, nothing recorded or kept ----
# (another user's registry, read-only to us: as root, run as nobody)
if is_pg "$db"; then
	skip "export from a read-only registry" "SQLite file permissions (a PostgreSQL role's rights are the server's)"
elif [ "$(id -u)" = 0 ] && ! command -v setpriv >/dev/null 2>&1; then
	skip "export from a read-only registry" "root without setpriv(1)"
else
	as=
	[ "$(id -u)" = 0 ] && as="setpriv --reuid=65534 --regid=65534 --clear-groups"
	chmod 755 "$T"
	mkdir "$T/ro" "$T/roout"
	cp "$db" "$T/ro/reg.db"
	chmod 444 "$T/ro/reg.db"
	chmod 555 "$T/ro"
	chmod 777 "$T/roout"
	rsum=$(sha256sum <"$T/ro/reg.db")
	# v2 is kept (warmed above); v1 has only what --warm P@1 made
	# under the withdrawn status, so --no-cache makes v1 afresh.
	$as "$TRANSREG_BIN" --db "$T/ro/reg.db" export "$P@2" --format all \
	    --out "$T/roout/a" --unsigned >"$T/out" 2>"$T/err"
	rc=$?
	check "read-only registry: export exits 0" [ "$rc" -eq 0 ]
	check "read-only registry: says so on stderr" grep -q "the registry is read-only" "$T/err"
	check "read-only registry: the kept bytes, = a fresh build" diff -r "$T/roout/a" "$T/w2f"
	$as "$TRANSREG_BIN" --db "$T/ro/reg.db" export "$P@1" --format json \
	    --format bsdf-xml --out "$T/roout/b" --unsigned --no-cache >"$T/out" 2>"$T/err"
	rc=$?
	check "read-only registry: an export made afresh, exit 0" [ "$rc" -eq 0 ]
	TRANSREG_EXPORT_CACHE=off tr --db "$db" export "$P@1" --format json --format bsdf-xml --out "$T/rof" --unsigned
	check "read-only registry: the fresh build's bytes" diff -r "$T/roout/b" "$T/rof"
	check "read-only registry: unchanged, no file beside it" \
	    [ "$(sha256sum <"$T/ro/reg.db")" = "$rsum" -a "$(ls -a "$T/ro" | wc -l)" = 3 ]
	$as "$TRANSREG_BIN" --db "$T/ro/reg.db" submit "$EX/manifest.json" >"$T/out" 2>"$T/err"
	check "read-only registry: submit still refused" [ $? -eq 1 ]
	chmod 755 "$T/ro"
	chmod 644 "$T/ro/reg.db"
fi

finish
