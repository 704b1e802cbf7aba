# t_sign.sh - the registry's signing key and signed exports
# (docs/trust.md), checked with the real minisign program (Debian's):
# key init writes a 0600 secret key file and nothing secret into the
# registry; every export format, written by the CLI and downloaded from
# the server, has a .minisig that 'minisign -Vm FILE -P KEY' accepts,
# whose trusted comment names product, version, format and SHA-256; a
# flipped byte, an edited trusted comment or another key is refused, by
# minisign and by 'export --verify'; rotation keeps the old public key
# listed with its validity, its signatures still verify, and it signs
# nothing more; /api/v1/keys lists the keys.
. tests/cli/lib.sh
db=$(newdb)
P=lumen-sandwich-70
spid=
trap 'if [ -n "$spid" ]; then kill "$spid" 2>/dev/null; wait "$spid"; fi;
    rm -rf "$T"' EXIT

# every 'CMD'...: every shell command succeeds (for check).
every() {
	for c in "$@"; do
		eval "$c" || return 1
	done
}
check "minisign is installed (tools/deps.sh)" every "command -v minisign >/dev/null"
# mverify FILE PUB [SIG]: minisign's verdict, its output in $T/mout.
mverify() {
	if [ $# -gt 2 ]; then
		minisign -Vm "$1" -P "$2" -x "$3" >"$T/mout" 2>&1
	else
		minisign -Vm "$1" -P "$2" >"$T/mout" 2>&1
	fi
}
# flip FILE COPY: COPY is FILE with its middle byte's lowest bit flipped.
flip() {
	size=$(wc -c <"$1")
	off=$((size / 2))
	b=$(od -An -tu1 -j "$off" -N1 "$1" | command tr -d ' ')
	head -c "$off" "$1" >"$2"
	printf "\\$(printf %03o $((b ^ 1)))" >>"$2"
	tail -c +$((off + 2)) "$1" >>"$2"
}

tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" review approve "$P@1" --reason "published for the signature test"
check "the example is published" [ "$rc" -eq 0 ]
tr --db "$db" export --list
awk '{ print $1 }' "$T/out" >"$T/formats"

# ---- key init ----
tr --db "$db" key init
check "key init without --key or TRANSREG_KEY: usage error" [ "$rc" -eq 2 ]
check "and no key is listed" [ "$(dbsql "$db" 'SELECT count(*) FROM signing_key')" = 0 ]
before=$(dbsum "$db")
tr --db "$db" export "$P@1" --format json --out "$T/u0"
check "a registry without a key exports unsigned, as before" [ "$rc" -eq 0 -a ! -e "$T/u0/$P-v1.json.minisig" ]
K1=$T/k1.key
TRANSREG_KEY=$K1 tr --db "$db" key init
check "key init with TRANSREG_KEY" [ "$rc" -eq 0 -a -f "$K1" ]
PUB1=$(cat "$T/out")
check "key init prints the public key" [ "$(printf %s "$PUB1" | wc -c)" = 56 ]
check "the secret key file is mode 0600" [ "$(stat -c %a "$K1")" = 600 ]
tr --db "$db" key show
check "key show prints the public key" [ "$rc" -eq 0 -a "$(cat "$T/out")" = "$PUB1" ]
ID1=$(dbsql "$db" 'SELECT key_id FROM signing_key')
check "the registry lists the key id" [ "$(printf %s "$ID1" | wc -c)" = 16 ]
# minisign's own reading of the secret key file: its public half, its id.
minisign -R -s "$K1" -p "$T/k1.pub" </dev/null >/dev/null 2>&1
check "minisign reads the secret key file: same public key" [ "$(sed -n 2p "$T/k1.pub")" = "$PUB1" ]
# minisign prints the id as a number in hex, without leading zeros.
check "minisign names the same key id" grep -qi \
    "minisign public key $(printf %s "$ID1" | sed 's/^0*//')\$" "$T/k1.pub"
SECRET=$(sed -n 2p "$K1")
if is_pg "$db"; then
	dbsql "$db" 'SELECT * FROM signing_key' >"$T/dump"
else
	sqlite3 "$db" .dump >"$T/dump"
fi
# Characters 88-120 of the key's base64 line encode its secret seed.
SEED=$(printf %s "$SECRET" | cut -c 88-120)
check "the secret key is not in the registry" every '[ "${#SEED}" = 33 ]' \
    'grep -q "$PUB1" "$T/dump"' \
    '! grep -qF "$SEED" "$T/dump"'
before=$(dbsum "$db")
tr --db "$db" key init --key "$T/k1b.key"
check "a second key init is refused" [ "$rc" -eq 1 ]
check "saying key rotate replaces it" grep -q "key rotate" "$T/err"
check "leaving no key file" [ ! -e "$T/k1b.key" ]
check "and the registry unchanged" [ "$(dbsum "$db")" = "$before" ]
chmod 0644 "$K1"
tr --db "$db" export "$P@1" --format json --out "$T/e0" --key "$K1"
check "a key file others may read is refused" [ "$rc" -eq 1 ]
check "naming its mode" grep -q "0644" "$T/err"
chmod 0600 "$K1"

# ---- signed CLI exports: every format, checked by minisign ----
tr --db "$db" export "$P@1" --format json --out "$T/e1"
check "a registry with a key refuses to export unsigned unasked: usage error" [ "$rc" -eq 2 ]
check "and writes nothing" [ ! -e "$T/e1" ]
tr --db "$db" export "$P@1" --format json --out "$T/e1" --unsigned
check "--unsigned exports without signatures" [ "$rc" -eq 0 -a -f "$T/e1/$P-v1.json" -a ! -e "$T/e1/$P-v1.json.minisig" ]
all=1 comments=1 nfiles=0
mkdir "$T/c"
for f in $(cat "$T/formats"); do
	TRANSREG_KEY=$K1 tr --db "$db" export "$P@1" --format "$f" --out "$T/c/$f"
	[ "$rc" -eq 0 ] || { all=0; echo "# export --format $f: exit $rc: $(head -c 2000 "$T/err")"; }
	for file in $(awk -F'\t' '$2 !~ /\.minisig$/ { print $2 }' "$T/out"); do
		nfiles=$((nfiles + 1))
		[ -f "$file.minisig" ] || { all=0; echo "# no $file.minisig"; continue; }
		mverify "$file" "$PUB1" || { all=0; echo "# minisign refused $file: $(cat "$T/mout")"; }
		want="transreg export product=$P version=1 format=$f file=$(basename "$file") sha256=$(sha256sum "$file" | cut -d' ' -f1)"
		grep -qxF "Trusted comment: $want" "$T/mout" || comments=0
	done
done
check "every format's every file ($nfiles) has a .minisig minisign verifies" [ "$all" = 1 -a "$nfiles" -ge 10 ]
check "each trusted comment names product, version, format, file and SHA-256" [ "$comments" = 1 ]
J=$T/c/json/$P-v1.json
flip "$J" "$T/flipped.json"
check "the flipped copy differs in one byte" [ "$(cmp -l "$J" "$T/flipped.json" | wc -l)" = 1 ]
mverify "$T/flipped.json" "$PUB1" "$J.minisig"
check "minisign refuses a flipped byte" [ $? -ne 0 ]
R=$(ls "$T"/c/trans-normal/*.rad)
flip "$R" "$T/flipped.rad"
mverify "$T/flipped.rad" "$PUB1" "$R.minisig"
check "minisign refuses a flipped byte in a Radiance file" [ $? -ne 0 ]
sed 's/version=1/version=2/' "$J.minisig" >"$T/edited.minisig"
mverify "$J" "$PUB1" "$T/edited.minisig"
check "minisign refuses an edited trusted comment" [ $? -ne 0 ]
TRANSREG_KEY=$K1 tr --db "$db" export "$P@1" --format json --out "$T/c2"
check "signatures are reproducible: the same .minisig again" cmp -s "$J.minisig" "$T/c2/$P-v1.json.minisig"

# ---- export --verify: the signature and the key ----
tr --db "$db" export --verify "$J"
check "export --verify: recorded and signed" [ "$rc" -eq 0 ]
check "says which key signed it, current" grep -q "good signature by registry key $ID1 (current" "$T/out"
cp "$T/flipped.json" "$T/v.json"
cp "$J.minisig" "$T/v.json.minisig"
tr --db "$db" export --verify "$T/v.json"
check "export --verify refuses a flipped byte" [ "$rc" -eq 1 ]
check "naming the bad signature" grep -q "BAD signature by key $ID1" "$T/err"
cp "$J" "$T/w.json"
cp "$T/edited.minisig" "$T/w.json.minisig"
tr --db "$db" export --verify "$T/w.json"
check "export --verify refuses an edited trusted comment" every '[ "$rc" -eq 1 ]' \
    'grep -q "trusted comment" "$T/err"'
# A signature by a key of another registry.
db2=$T/other.db
tr --db "$db2" init
tr --db "$db2" key init --key "$T/other.key"
tr --db "$db2" submit "$EX/manifest.json"
tr --db "$db2" export "$P@1" --format json --out "$T/o2" --key "$T/other.key"
cp "$J" "$T/x.json"
cp "$T/o2/$P-v1.json.minisig" "$T/x.json.minisig"
tr --db "$db" export --verify "$T/x.json"
check "a signature by another registry's key is refused" every '[ "$rc" -eq 1 ]' \
    'grep -q "not one of this registry'\''s keys" "$T/err"'
tr --db "$db" export "$P@1" --format json --out "$T/o3" --key "$T/other.key"
check "exporting with another registry's key is refused" every '[ "$rc" -eq 1 ]' \
    'grep -q "not this registry'\''s current signing key" "$T/err"'
check "and writes nothing" [ ! -e "$T/o3/$P-v1.json.minisig" ]
# minisign -S with the registry's key file: the formats are minisign's.
echo "hello" >"$T/h.txt"
minisign -S -s "$K1" -m "$T/h.txt" -t "signed by minisign itself" </dev/null >/dev/null 2>&1
tr --db "$db" export --verify "$T/h.txt"
check "a signature minisign made with the key file verifies here" grep -q "good signature by registry key $ID1" "$T/out"

# ---- the server: /api/v1/keys and FORMAT.minisig ----
nserve=0
start_server() {
	nserve=$((nserve + 1))
	so=$T/serve$nserve.out
	: >"$so"
	"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 2 \
	    --timeout 10 "$@" >"$so" 2>"$T/serve$nserve.err" &
	spid=$!
	wait_listen "$so" "$spid"
	A=$B/api/v1
}
stop_server() {
	kill -TERM "$spid" 2>/dev/null
	wait "$spid"
	spid=
}
req() {
	rm -f "$T/body"
	code=$(curl -s -o "$T/body" -D "$T/hdr" -w '%{http_code}' \
	    --max-time 60 "$@")
}
hdr() {
	sed -n "s/^$1: *//Ip" "$T/hdr" | command tr -d '\r' | head -n 1
}

tr --db "$db" serve --listen 127.0.0.1:0
check "serve without the key of a registry that has one: usage error" [ "$rc" -eq 2 ]
start_server --key "$K1"
check "serve --key starts" [ -n "$B" ]
req "$A/keys"
check "/api/v1/keys lists the key" every '[ "$code" = 200 ]' \
    '[ "$(jq -r '\''.keys[0].public_key'\'' "$T/body")" = "$PUB1" ]'
check "as current, with its validity" every '[ "$(jq -r '\''.keys[0].current'\'' "$T/body")" = true ]' \
    '[ "$(jq -r '\''.keys[0].valid_until'\'' "$T/body")" = null ]' \
    '[ "$(jq -r '\''.keys[0].key_id'\'' "$T/body")" = "$ID1" ]'
all=1 same=1 tags=1
mkdir "$T/dl"
for f in $(cat "$T/formats"); do
	req "$A/products/$P/versions/1/exports/$f"
	[ "$code" = 200 ] || all=0
	cp "$T/body" "$T/dl/$f"
	etag=$(hdr ETag | command tr -d '"')
	req "$A/products/$P/versions/1/exports/$f.minisig"
	[ "$code" = 200 ] || all=0
	cp "$T/body" "$T/dl/$f.minisig"
	mverify "$T/dl/$f" "$PUB1" || { all=0; echo "# minisign refused download $f: $(cat "$T/mout")"; }
	grep -q "^Trusted comment: transreg export product=$P version=1 format=$f file=.* sha256=$etag\$" "$T/mout" || tags=0
	# A format of one file: the signature the CLI wrote, byte for byte.
	nf=$(ls "$T/c/$f" | grep -vc '\.minisig$')
	if [ "$nf" = 1 ]; then
		cmp -s "$T/dl/$f.minisig" "$T/c/$f/$(ls "$T/c/$f" | grep '\.minisig$')" || same=0
	fi
done
check "every download's FORMAT.minisig verifies with minisign" [ "$all" = 1 ]
check "its trusted comment's SHA-256 is the ETag" [ "$tags" = 1 ]
check "a one-file format's signature equals the CLI's byte for byte" [ "$same" = 1 ]
flip "$T/dl/scene" "$T/dl/scene.flipped"
mverify "$T/dl/scene.flipped" "$PUB1" "$T/dl/scene.minisig"
check "minisign refuses a flipped byte in a downloaded .tar.gz" [ $? -ne 0 ]
cp "$T/dl/scene" "$T/dl/$P-v1-scene.tar.gz"
cp "$T/dl/scene.minisig" "$T/dl/$P-v1-scene.tar.gz.minisig"
tr --db "$db" export --verify "$T/dl/$P-v1-scene.tar.gz"
check "export --verify recognises a downloaded .tar.gz and its signature" every '[ "$rc" -eq 0 ]' \
    'grep -q "unmodified export '\''scene'\''" "$T/out"' \
    'grep -q "good signature by registry key $ID1" "$T/out"'
req "$B/products/$P/versions/1"
ok_links=1
for f in $(cat "$T/formats"); do
	grep -q "href=\"/api/v1/products/$P/versions/1/exports/$f.minisig\">minisig</a>" "$T/body" || ok_links=0
done
check "the product page links each format's signature" [ "$ok_links" = 1 ]
check "and the public keys" grep -q 'href="/api/v1/keys"' "$T/body"
req "$A/products/$P/versions/1/exports/nosuch.minisig"
check "the signature of no format: 404" [ "$code" = 404 ]
req "$A/products/$P/versions/9/exports/json.minisig"
check "the signature of no version: 404" [ "$code" = 404 ]

# ---- rotation ----
K2=$T/k2.key
before=$(dbsum "$db")
tr --db "$db" key rotate --key "$K1"
check "rotating into the existing key file is refused" every '[ "$rc" -eq 1 ]' \
    'grep -q "never overwritten" "$T/err"'
check "leaving the registry unchanged" [ "$(dbsum "$db")" = "$before" ]
tr --db "$db" key rotate --key "$K2"
check "key rotate" [ "$rc" -eq 0 -a -f "$K2" ]
PUB2=$(cat "$T/out")
tr --db "$db" key show
check "key show: the new key" [ "$(cat "$T/out")" = "$PUB2" -a "$PUB2" != "$PUB1" ]
tr --db "$db" key list --json
check "key list: both keys, oldest first" [ "$(jq length "$T/out")" = 2 -a "$(jq -r '.[0].public_key' "$T/out")" = "$PUB1" ]
check "the old key retired when the new one became valid" every '[ "$(jq -r '\''.[0].valid_until'\'' "$T/out")" = "$(jq -r '\''.[1].valid_from'\'' "$T/out")" ]' \
    '[ "$(jq -r '\''.[0].current'\'' "$T/out")" = false ]' \
    '[ "$(jq -r '\''.[1].current'\'' "$T/out")" = true ]'
ID2=$(jq -r '.[1].key_id' "$T/out")
req "$A/products/$P/versions/1/exports/json.minisig"
check "a server holding the retired key stops signing: 503" [ "$code" = 503 -a "$(jq -r .error.code "$T/body")" = key_retired ]
req "$A/keys"
check "/api/v1/keys: the retired key stays listed with its validity" every '[ "$(jq '\''.keys | length'\'' "$T/body")" = 2 ]' \
    '[ "$(jq -r '\''.keys[0].valid_until'\'' "$T/body")" != null ]'
stop_server
tr --db "$db" export --verify "$J"
check "an export signed by the retired key still verifies" every '[ "$rc" -eq 0 ]' \
    'grep -q "good signature by registry key $ID1 (retired" "$T/out"'
tr --db "$db" export "$P@1" --format json --out "$T/r1" --key "$K1"
check "the retired key signs nothing more" every '[ "$rc" -eq 1 ]' \
    'grep -q "not this registry'\''s current signing key" "$T/err"'
tr --db "$db" export "$P@1" --format json --out "$T/r2" --key "$K2"
check "the new key signs" [ "$rc" -eq 0 ]
mverify "$T/r2/$P-v1.json" "$PUB2"
check "minisign verifies it with the new public key" [ $? -eq 0 ]
mverify "$T/r2/$P-v1.json" "$PUB1"
check "and not with the retired one" [ $? -ne 0 ]
tr --db "$db" export --verify "$T/r2/$P-v1.json"
check "export --verify names the new key" grep -q "good signature by registry key $ID2 (current" "$T/out"
start_server --key "$K2"
req "$A/products/$P/versions/1/exports/json.minisig"
cp "$T/body" "$T/r2.sig"
check "a server with the new key signs again" every '[ "$code" = 200 ]' \
    'cmp -s "$T/r2.sig" "$T/r2/$P-v1.json.minisig"'
stop_server
start_server --unsigned
req "$A/products/$P/versions/1/exports/json.minisig"
check "serve --unsigned: no signatures (404)" [ "$code" = 404 ]
req "$B/products/$P/versions/1"
check "and the product page links none" every '[ "$code" = 200 ]' '! grep -q "minisig" "$T/body"'

stop_server

# ---- the registry keeps the history ----
dbsql "$db" "UPDATE signing_key SET public_key = '$PUB2' WHERE key_id = '$ID1'" 2>"$T/sqlerr"
check "a listed public key cannot be changed" grep -q "signing keys can only be retired" "$T/sqlerr"
dbsql "$db" "DELETE FROM signing_key" 2>"$T/sqlerr"
check "nor deleted" grep -q "signing keys can only be retired" "$T/sqlerr"
dbsql "$db" "UPDATE signing_key SET valid_until = NULL" 2>"$T/sqlerr"
check "nor brought back" grep -q "signing keys can only be retired" "$T/sqlerr"
dbsql "$db" "INSERT INTO signing_key (key_id, public_key, valid_from, created_by) VALUES ('0000000000000000', '$(printf '%056d' 0)', '2026-01-01T00:00:00Z', 'x')" 2>"$T/sqlerr"
check "nor a second current key added" [ "$(dbsql "$db" 'SELECT count(*) FROM signing_key WHERE valid_until IS NULL')" = 1 ]
tr --db "$db" log
check "init and rotation are in the audit log" [ "$(grep -c "	key	" "$T/out")" -ge 2 ]
finish
