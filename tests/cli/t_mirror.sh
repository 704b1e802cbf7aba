# t_mirror.sh - verified mirrors (docs/trust.md): 'transreg mirror pull'
# copies the published versions of the demo registry from its running
# server (127.0.0.1) into another registry; the mirror's server then
# answers export for export with the same bytes and the same signatures,
# which the real minisign verifies with the origin's key; pulling again
# stores nothing; an unpublished version is not copied.  Then a fake
# server (tests/cli/fake_registry.py) replays the origin's answers with
# one changed: a flipped byte, another format's genuine file and
# signature, a signature by another key, a format name that is a path;
# each is refused, exit 1, with nothing stored.
. tests/cli/lib.sh
P=lumen-sandwich-70
H=second-panel
U=unpublished-panel
spid=
fpid=
trap 'for p in $spid $fpid; do kill "$p" 2>/dev/null; wait "$p"; done;
    rm -rf "$T"' EXIT

# every 'CMD'...: every shell command succeeds (for check).
every() {
	for c in "$@"; do
		eval "$c" || return 1
	done
}
nserve=0
serve() {		# serve DB [ARGS]: $spid, $B
	nserve=$((nserve + 1))
	so=$T/serve$nserve.out
	: >"$so"
	db_=$1
	shift
	"$TRANSREG_BIN" --db "$db_" serve --listen 127.0.0.1:0 --threads 2 \
	    --timeout 10 "$@" >"$so" 2>"$T/serve$nserve.err" &
	spid=$!
	wait_listen "$so" "$spid"
}
stop() {
	kill -TERM "$spid" 2>/dev/null
	wait "$spid"
	spid=
}
fake() {		# fake DIR: $fpid, $F
	: >"$T/fake.out"
	python3 "$TR_TOP/tests/cli/fake_registry.py" "$1" 120 >"$T/fake.out" \
	    2>"$T/fake.err" &
	fpid=$!
	wait_listen "$T/fake.out" "$fpid"
	F=$B
}
stopfake() {
	kill "$fpid" 2>/dev/null
	wait "$fpid" 2>/dev/null
	fpid=
}

check "minisign is installed (tools/deps.sh)" every "command -v minisign >/dev/null"
check "python3 is installed (tools/deps.sh)" every "command -v python3 >/dev/null"

# ---- the origin: the demo registry, and one more product of each kind ----
origin=$T/origin.db
tr --db "$origin" init
tr --db "$origin" key init --key "$T/origin.key"
PUB=$(cat "$T/out")
tr --db "$origin" submit "$EX/manifest.json"
tr --db "$origin" review approve "$P@1" --reason "demo"
for s in "$H" "$U"; do
	mkdir "$T/$s"
	cp -R "$EX"/. "$T/$s"
	sed -e "s/\"$P\"/\"$s\"/" "$EX/manifest.json" >"$T/$s/manifest.json"
	tr --db "$origin" submit "$T/$s/manifest.json"
done
tr --db "$origin" review approve "$H@1" --reason "demo"
check "the origin: two published products, one submitted" \
    [ "$(dbsql "$origin" "SELECT count(*) FROM product_version WHERE status = 'published'")" = 2 ]
tr --db "$origin" export --list
awk '{ print $1 }' "$T/out" >"$T/formats"
NFMT=$(wc -l <"$T/formats")
serve "$origin" --key "$T/origin.key"
O=$B
check "the origin serves" [ -n "$O" ]

# ---- mirror pull ----
mirror=$(newdb mirror)
tr --db "$mirror" init
before=$(dbsum "$mirror")
tr --db "$mirror" mirror pull "$O"
check "a first pull without --trust: usage error" [ "$rc" -eq 2 ]
check "stores nothing" [ "$(dbsum "$mirror")" = "$before" ]
tr --db "$mirror" mirror pull "$O" --trust "RWQnotakey"
check "a --trust that is not a key: usage error" [ "$rc" -eq 2 ]
tr --db "$mirror" mirror pull "ftp://127.0.0.1/" --trust "$PUB"
check "a URL that is not http: usage error" [ "$rc" -eq 2 ]
tr --db "$mirror" mirror pull "$O" --trust "$PUB"
check "mirror pull" [ "$rc" -eq 0 ]
check "says two versions stored" grep -q "2 versions stored, 0 already mirrored" "$T/err"
check "every format of both published versions is stored" \
    [ "$(dbsql "$mirror" 'SELECT count(*) FROM mirror_export')" = $((2 * NFMT)) ]
check "the unpublished version is not" \
    [ "$(dbsql "$mirror" "SELECT count(*) FROM mirror_export WHERE product = '$U'")" = 0 ]
check "the trusted key is remembered for the origin" \
    [ "$(dbsql "$mirror" 'SELECT public_key FROM mirror_key')" = "$PUB" ]
tr --db "$mirror" mirror list --json
check "mirror list: every mirrored export, with its origin and key" every '[ "$(jq length "$T/out")" = $((2 * NFMT)) ]' \
    "[ \"\$(jq -r '[.[].origin] | unique | .[]' \"\$T/out\")\" = \"$O\" ]" \
    "[ \"\$(jq -r '[.[].key_id] | unique | length' \"\$T/out\")\" = 1 ]"
tr --db "$mirror" mirror list
check "mirror list: one line per export" [ "$(wc -l <"$T/out")" = $((2 * NFMT)) ]
before=$(dbsum "$mirror")
tr --db "$mirror" mirror pull "$O"
check "pulling again needs no --trust and stores nothing" every '[ "$rc" -eq 0 ]' \
    'grep -q "0 versions stored, 2 already mirrored" "$T/err"' '[ "$(dbsum "$mirror")" = "$before" ]'

# ---- the mirror serves the same bytes and signatures ----
stop
serve "$mirror"
M=$B
check "the mirror serves (without a key of its own)" [ -n "$M" ]
serve_m_pid=$spid
serve "$origin" --key "$T/origin.key"
O2=$B
same=1 sigs=1 ok_sig=1 n_cmp=0
mkdir "$T/o" "$T/m"
for s in "$P" "$H"; do
	for f in $(cat "$T/formats"); do
		u=api/v1/products/$s/versions/1/exports/$f
		curl -s --max-time 60 -o "$T/o/$s-$f" "$O2/$u"
		curl -s --max-time 60 -o "$T/o/$s-$f.minisig" "$O2/$u.minisig"
		curl -s --max-time 60 -o "$T/m/$s-$f" "$M/$u"
		curl -s --max-time 60 -o "$T/m/$s-$f.minisig" "$M/$u.minisig"
		cmp -s "$T/o/$s-$f" "$T/m/$s-$f" || same=0
		cmp -s "$T/o/$s-$f.minisig" "$T/m/$s-$f.minisig" || sigs=0
		minisign -Vm "$T/m/$s-$f" -P "$PUB" >"$T/mout" 2>&1 || ok_sig=0
		n_cmp=$((n_cmp + 1))
	done
done
check "the mirror's $n_cmp exports are byte-identical to the origin's" [ "$same" = 1 -a "$n_cmp" = $((2 * NFMT)) ]
check "and so are their signatures" [ "$sigs" = 1 ]
check "minisign verifies every mirrored export with the origin's key" [ "$ok_sig" = 1 ]
curl -s -o /dev/null -w '%{http_code}' "$M/api/v1/products/$U/versions/1/exports/json" >"$T/code"
check "the mirror has nothing of the unpublished version (404)" [ "$(cat "$T/code")" = 404 ]
cp "$T/m/$P-json" "$T/m/$P-v1.json"
cp "$T/m/$P-json.minisig" "$T/m/$P-v1.json.minisig"
tr --db "$mirror" export --verify "$T/m/$P-v1.json"
check "export --verify on the mirror: a mirrored export, signed by the origin's key" \
    every '[ "$rc" -eq 0 ]' "grep -q \"mirrored from $O\" \"\$T/out\"" \
    'grep -q "good signature by key .* of the mirrored registry" "$T/out"'
stop
spid=$serve_m_pid
stop

# ---- a fake server: the origin's answers, replayed, one changed ----
# The URLs a pull asks for, recorded from the origin.
serve "$origin" --key "$T/origin.key"
O3=$B
rec() {		# rec DIR PATH: the origin's answer to PATH, filed for the fake
	curl -s --max-time 60 -o "$1/$(printf %s "$2" | jq -sRr @uri)" "$O3$2"
}
R=$T/replay
mkdir "$R"
rec "$R" "/api/v1/products?limit=100&offset=0"
for s in "$P" "$H"; do
	rec "$R" "/api/v1/products/$s"
	rec "$R" "/api/v1/products/$s/versions/1"
	for f in $(cat "$T/formats"); do
		rec "$R" "/api/v1/products/$s/versions/1/exports/$f"
		rec "$R" "/api/v1/products/$s/versions/1/exports/$f.minisig"
	done
done
stop
# file PATH: where the fake keeps the answer to PATH.
file() { printf '%s/%s' "$FD" "$(printf %s "$1" | jq -sRr @uri)"; }
# The first product the origin lists: tampering with it leaves nothing
# verified before the tampered answer.
FIRST=$(jq -r '.products[0].product' "$R/$(printf %s "/api/v1/products?limit=100&offset=0" | jq -sRr @uri)")
E=/api/v1/products/$FIRST/versions/1/exports
# An honest replay first: the fake is a faithful relay.
target=$T/target.db
tr --db "$target" init
FD=$T/honest
cp -R "$R" "$FD"
fake "$FD"
check "the fake server listens" [ -n "$F" ]
tr --db "$T/honest.db" init
tr --db "$T/honest.db" mirror pull "$F" --trust "$PUB"
check "an honest replay is mirrored" every '[ "$rc" -eq 0 ]' \
    "[ \"\$(dbsql \"\$T/honest.db\" 'SELECT count(*) FROM mirror_export')\" = $((2 * NFMT)) ]"
stopfake

tamper() {	# tamper NAME WHAT-THE-ERROR-SAYS: pull from $FD, refused
	fake "$FD"
	before=$(dbsum "$target")
	tr --db "$target" mirror pull "$F" --trust "$PUB"
	check "$1: refused (exit 1)" [ "$rc" -eq 1 ]
	check "$1: saying $2" grep -q "$2" "$T/err"
	check "$1: nothing stored" every '[ "$(dbsum "$target")" = "$before" ]' \
	    "[ \"\$(dbsql \"\$target\" 'SELECT count(*) FROM mirror_export')\" = 0 ]"
	stopfake
}

# A flipped byte in an export, its genuine signature beside it.
FD=$T/flip
cp -R "$R" "$FD"
x=$(file "$E/json")
size=$(wc -c <"$x")
off=$((size / 2))
b=$(od -An -tu1 -j "$off" -N1 "$x" | command tr -d ' ')
{ head -c "$off" "$x"; printf "\\$(printf %03o $((b ^ 1)))"; tail -c +$((off + 2)) "$x"; } >"$T/flipped"
cp "$T/flipped" "$x"
tamper "a flipped byte" "does not match the file"

# Another format's file and genuine signature served as json.
FD=$T/swap
cp -R "$R" "$FD"
cp "$(file "$E/bsdf-xml")" "$(file "$E/json")"
cp "$(file "$E/bsdf-xml.minisig")" "$(file "$E/json.minisig")"
tamper "another format's signed file" "does not name $FIRST@1, format json"

# A signature by a key the mirror does not trust, over the served bytes.
FD=$T/otherkey
cp -R "$R" "$FD"
tr --db "$T/other.db" init
tr --db "$T/other.db" key init --key "$T/other.key"
x=$(file "$E/json")
tc=$(sed -n 's/^trusted comment: //p' "$(file "$E/json.minisig")")
minisign -S -s "$T/other.key" -m "$x" -x "$T/other.sig" -t "$tc" </dev/null >/dev/null 2>&1
cp "$T/other.sig" "$(file "$E/json.minisig")"
tamper "a signature by another key" "which is not trusted"

# A format name that is a path.
FD=$T/path
cp -R "$R" "$FD"
x=$(file "/api/v1/products/$FIRST/versions/1")
jq '.exports[0].format = "../../keys"' "$x" >"$T/v.json"
cp "$T/v.json" "$x"
tamper "a format name that is a path" "not a format name"

# No signature at all.
FD=$T/nosig
cp -R "$R" "$FD"
rm "$(file "$E/json.minisig")"
tamper "an export without a signature" "serves no signature"

# A signature file that is not one.
FD=$T/junk
cp -R "$R" "$FD"
printf 'untrusted comment: x\nnot base64\n' >"$(file "$E/json.minisig")"
tamper "a malformed signature" "not a minisign Ed25519 signature"

# Resumable: a pull stopped by a tampered second product keeps the
# first, verified; the honest replay then completes it.
FD=$T/second
cp -R "$R" "$FD"
SECOND=$(jq -r '.products[1].product' "$R/$(printf %s "/api/v1/products?limit=100&offset=0" | jq -sRr @uri)")
cp "$T/flipped" "$(file "/api/v1/products/$SECOND/versions/1/exports/trans-normal")"
fake "$FD"
tr --db "$target" mirror pull "$F" --trust "$PUB"
check "a tampered second product stops the pull" [ "$rc" -eq 1 ]
check "after storing the verified first" every \
    "[ \"\$(dbsql \"\$target\" \"SELECT count(DISTINCT product) FROM mirror_export\")\" = 1 ]" \
    "[ \"\$(dbsql \"\$target\" \"SELECT count(*) FROM mirror_export WHERE product = '$SECOND'\")\" = 0 ]"
stopfake
FD=$T/honest
fake "$FD"
tr --db "$target" mirror pull "$F" --trust "$PUB"
check "the next pull resumes: one stored, one already mirrored" every '[ "$rc" -eq 0 ]' \
    'grep -q "1 version stored, 1 already mirrored" "$T/err"'
stopfake
finish
