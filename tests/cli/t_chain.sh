# t_chain.sh - the tamper-evident audit log (docs/trust.md, "The audit
# chain"): every entry carries the hash of the one before it; 'transreg
# verify --log' walks the chain and names the first entry that does not
# fit.  Rows are edited and deleted behind transreg's back (the
# append-only triggers lifted for the one statement), and the hashes are
# recomputed here with sha256sum over the documented byte layout, not
# through transreg.  Runs on SQLite and, under tests/pg/with-pg.sh, on
# PostgreSQL.
. tests/cli/lib.sh
export LC_ALL=C			# ${#s} is a length in bytes
P=lumen-sandwich-70
spid=
trap 'if [ -n "$spid" ]; then kill "$spid" 2>/dev/null; wait "$spid"; fi;
    rm -rf "$T"' EXIT

# behind DB SQL: run SQL on audit_log (and audit_chain) with their
# append-only triggers lifted, as someone with database access could.
behind() {
	if is_pg "$1"; then
		dbsql "$1" "ALTER TABLE audit_log DISABLE TRIGGER USER;
		    ALTER TABLE audit_chain DISABLE TRIGGER USER; $2;
		    ALTER TABLE audit_log ENABLE TRIGGER USER;
		    ALTER TABLE audit_chain ENABLE TRIGGER USER"
	else
		trig=$(dbsql "$1" "SELECT group_concat(sql, ';' || char(10))
		    FROM sqlite_master WHERE type = 'trigger' AND tbl_name IN
		    ('audit_log', 'audit_chain')")
		drop=$(dbsql "$1" "SELECT group_concat('DROP TRIGGER ' || name,
		    ';') FROM sqlite_master WHERE type = 'trigger' AND tbl_name
		    IN ('audit_log', 'audit_chain')")
		dbsql "$1" "$drop; $2; $trig"
	fi
}

# The documented layout: a field is its length in bytes, ':', the bytes
# and a new line; NULL is "-".
fld() {
	if [ "$1" = '<NULL>' ]; then printf -- '-\n'
	else printf '%s:%s\n' "${#1}" "$1"; fi
}
# rowhash DB ID: the SHA-256 of entry ID as docs/trust.md defines it,
# from the row's fields read with sqlite3/psql.
col() {
	dbsql "$1" "SELECT coalesce($3, '<NULL>') FROM audit_log WHERE id = $2"
}
rowhash() {
	{
		printf 'transreg audit v1\n'
		fld "$2"
		for c in at actor action target detail prev_hash; do
			fld "$(col "$1" "$2" "$c")"
		done
	} | sha256sum | cut -d' ' -f1
}

# ---- a fresh registry -------------------------------------------------
db=$(newdb)
tr --db "$db" init
tr --db "$db" verify --log
check "a fresh registry's chain verifies" [ "$rc" -eq 0 ]
empty=$(printf 'transreg audit prefix v1\n' | sha256sum | cut -d' ' -f1)
check "with no entries yet, the head is the empty prefix's hash" \
    grep -q "no chained entries yet; head $empty" "$T/out"

tr --db "$db" token create --role reviewer --name rev-anna
REV=$(cat "$T/out")
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" --token "$REV" review approve $P@1 --reason "looks right"
check "a version is submitted and published" [ "$rc" -eq 0 ]
tr --db "$db" submit "$EX/manifest.json"
N=$(dbsql "$db" "SELECT count(*) FROM audit_log")
check "the log has entries" [ "$N" -ge 6 ]
check "every entry is chained" [ "$(dbsql "$db" "SELECT count(*) FROM
    audit_log WHERE hash IS NULL OR prev_hash IS NULL")" = 0 ]
check "ids are 1..N" [ "$(dbsql "$db" "SELECT max(id) FROM audit_log")" = "$N" ]
tr --db "$db" verify --log
check "the chain verifies" [ "$rc" -eq 0 ]
head=$(dbsql "$db" "SELECT hash FROM audit_log WHERE id = $N")
check "and names its head" grep -q "$N entries, head entry $N $head" "$T/out"

# Recomputed here: the first entry chains onto the empty prefix, each
# entry's hash is the documented SHA-256, each prev_hash the hash before.
check "entry 1's prev_hash is the empty prefix's hash" \
    [ "$(col "$db" 1 prev_hash)" = "$empty" ]
good=1
i=1
while [ "$i" -le "$N" ]; do
	h=$(rowhash "$db" "$i")
	[ "$h" = "$(col "$db" "$i" hash)" ] || good=0
	[ "$i" -eq 1 ] || [ "$(col "$db" "$i" prev_hash)" = "$prev" ] || good=0
	prev=$h
	i=$((i + 1))
done
check "sha256sum over the documented layout gives every stored hash" [ "$good" = 1 ]

# ---- an edited entry ----------------------------------------------------
detail=$(col "$db" 3 detail)
behind "$db" "UPDATE audit_log SET detail = 'nothing to see' WHERE id = 3"
check "the edit went in behind transreg's back" \
    [ "$(col "$db" 3 detail)" = "nothing to see" ]
tr --db "$db" verify --log
check "verify --log fails on an edited entry" [ "$rc" -eq 1 ]
check "naming it" grep -q '^BAD entry 3: entry 3 does not match its hash' "$T/out"
check "and saying where the chain breaks" grep -q 'breaks at entry 3$' "$T/err"
tr --db "$db" verify
check "verify without --log still checks the raw files only" [ "$rc" -eq 0 ]

# The editor recomputes that entry's hash too: the next one no longer fits.
behind "$db" "UPDATE audit_log SET hash = '$(rowhash "$db" 3)' WHERE id = 3"
tr --db "$db" verify --log
check "a recomputed hash moves the break to the next entry" \
    grep -q '^BAD entry 4: entry 4: prev_hash is not the hash of entry 3' "$T/out"
check "exit 1" [ "$rc" -eq 1 ]

# Put it back as it was: the chain verifies again.
sq=$(printf '%s' "$detail" | sed "s/'/''/g")
behind "$db" "UPDATE audit_log SET detail = '$sq' WHERE id = 3"
behind "$db" "UPDATE audit_log SET hash = '$(rowhash "$db" 3)' WHERE id = 3"
tr --db "$db" verify --log
check "restored, the chain verifies" [ "$rc" -eq 0 ]

# ---- reordered entries -------------------------------------------------
behind "$db" "UPDATE audit_log SET id = -4 WHERE id = 4;
    UPDATE audit_log SET id = 4 WHERE id = 5;
    UPDATE audit_log SET id = 5 WHERE id = -4"
tr --db "$db" verify --log
check "verify --log fails on two entries swapped" [ "$rc" -eq 1 ]
check "naming the first" grep -q '^BAD entry 4: entry 4: prev_hash is not the hash of entry 3' "$T/out"
behind "$db" "UPDATE audit_log SET id = -4 WHERE id = 4;
    UPDATE audit_log SET id = 4 WHERE id = 5;
    UPDATE audit_log SET id = 5 WHERE id = -4"
tr --db "$db" verify --log
check "swapped back, the chain verifies" [ "$rc" -eq 0 ]

# ---- a deleted entry ----------------------------------------------------
behind "$db" "DELETE FROM audit_log WHERE id = 2"
tr --db "$db" verify --log
check "verify --log fails on a deleted entry" [ "$rc" -eq 1 ]
check "naming it" grep -q '^BAD entry 3: entry 2 is missing before entry 3' "$T/out"
behind "$db" "DELETE FROM audit_log WHERE id IN (5, 6)"
tr --db "$db" verify --log
check "and the first of several" grep -q '^BAD entry 3: entry 2 is missing' "$T/out"
behind "$db" "DELETE FROM audit_log WHERE id IN (1, 2, 3, 4)"
tr --db "$db" verify --log
check "a run of deleted entries is named as one" \
    grep -q '^BAD entry 7: entries 1\.\.6 are missing before entry 7' "$T/out"

# transreg refuses to chain onto an entry without a hash.
db=$(newdb chain2)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
behind "$db" "UPDATE audit_log SET hash = NULL WHERE id = (SELECT max(id) FROM audit_log)"
last=$(dbsql "$db" "SELECT max(id) FROM audit_log")
tr --db "$db" verify --log
check "an entry stripped of its hash is named" grep -q "^BAD entry $last: entry $last has no hash" "$T/out"
tr --db "$db" token create --role reviewer --name x
check "and transreg writes nothing onto it" [ "$rc" -ne 0 ]
check "saying so" grep -q "last entry $last has no hash" "$T/err"

# ---- an older registry: the entries before schema 0009 ------------------
# Built as transreg 0008 left it: the 0001..0008 migrations run by the
# database's own client, two audit entries written the old way (one
# with a NULL detail), then 'transreg init' upgrades it.
db=$(newdb old)
if is_pg "$db"; then
	dir=$TR_TOP/schema/pg
	run_sql() { psql -X -q -v ON_ERROR_STOP=1 -d "$db" -f "$1" >/dev/null; }
else
	dir=$TR_TOP/schema
	run_sql() { sqlite3 "$db" <"$1"; }
fi
dbsql "$db" "CREATE TABLE schema_migration (version INTEGER PRIMARY KEY,
    name TEXT NOT NULL, sha256 TEXT NOT NULL, applied_at TEXT NOT NULL)"
for f in "$dir"/000[1-8]_*.sql; do
	b=$(basename "$f" .sql)
	run_sql "$f"
	dbsql "$db" "INSERT INTO schema_migration VALUES (${b%%_*}, '$b',
	    '$(sha256sum <"$f" | cut -d' ' -f1)', '2026-01-01T00:00:00Z')"
done
dbsql "$db" "INSERT INTO audit_log (at, actor, action, target, detail)
    VALUES ('2026-01-01T00:00:00Z', 'cli:old', 'manufacturer.create',
    'old-co', 'Old Co'), ('2026-01-02T00:00:00Z', 'cli:old', 'token.create',
    'rev-old', NULL)"
tr --db "$db" init
check "transreg init upgrades a schema 8 registry" grep -q 'schema 12 (4 migrations applied)' "$T/out"
tr --db "$db" verify --log
check "its chain verifies" [ "$rc" -eq 0 ]
check "saying which entries predate the chain" \
    grep -q '^entries 1\.\.2 predate the chain (schema 0009): 2 present' "$T/out"
tr --db "$db" submit "$EX/manifest.json"
pre=$({ printf 'transreg audit prefix v1\n'
	fld 1; fld 2026-01-01T00:00:00Z; fld cli:old; fld manufacturer.create
	fld old-co; fld 'Old Co'
	fld 2; fld 2026-01-02T00:00:00Z; fld cli:old; fld token.create
	fld rev-old; fld '<NULL>'; } | sha256sum | cut -d' ' -f1)
check "the first chained entry is 3" [ "$(dbsql "$db" "SELECT min(id) FROM
    audit_log WHERE hash IS NOT NULL")" = 3 ]
check "its prev_hash is the SHA-256 of the two older entries" \
    [ "$(col "$db" 3 prev_hash)" = "$pre" ]
check "its hash is the documented one" [ "$(col "$db" 3 hash)" = "$(rowhash "$db" 3)" ]
tr --db "$db" verify --log
check "the upgraded chain verifies" [ "$rc" -eq 0 ]
behind "$db" "UPDATE audit_log SET actor = 'cli:someone' WHERE id = 1"
tr --db "$db" verify --log
check "an edited older entry breaks the first chained one" \
    grep -q '^BAD entry 3: entry 3: prev_hash is not the hash of the 2 entries that predate the chain' "$T/out"
behind "$db" "UPDATE audit_log SET actor = 'cli:old' WHERE id = 1"
behind "$db" "UPDATE audit_log SET prev_hash = '$empty', hash = '$empty' WHERE id = 2"
tr --db "$db" verify --log
check "an older entry given a hash is named" \
    grep -q '^BAD entry 2: entry 2 predates the chain (schema 0009) but carries a hash' "$T/out"
behind "$db" "UPDATE audit_log SET prev_hash = NULL, hash = NULL WHERE id = 2"
behind "$db" "DELETE FROM audit_chain"
tr --db "$db" verify --log
check "a registry whose chain start was removed fails" [ "$rc" -eq 1 ]
check "saying so" grep -q 'audit chain has no start' "$T/err"

# ---- signed release statements -----------------------------------------
db=$(newdb rel)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" key init --key "$T/reg.key"
PUB=$(dbsql "$db" "SELECT public_key FROM signing_key")
KID=$(dbsql "$db" "SELECT key_id FROM signing_key")
tr --db "$db" export "$P@1" --format json --out "$T/ex" --key "$T/reg.key"
check "an export of the submitted version is recorded" [ "$rc" -eq 0 -a -f "$T/ex/$P-v1.json" ]
tr --db "$db" review approve "$P@1" --reason "published with a statement" --key "$T/other.key"
check "publishing with a key file that is not there fails" [ "$rc" -ne 0 ]
check "and publishes nothing" [ "$(dbsql "$db" "SELECT status FROM product_version")" = submitted ]
TRANSREG_KEY=$T/reg.key tr --db "$db" review approve "$P@1" --reason "published with a statement"
check "publishing with the registry's key signs a statement" grep -qx "$P@1	release statement signed" "$T/out"
tr --db "$db" verify --release "$P@1"
check "verify --release checks it" [ "$rc" -eq 0 ]
check "naming the key" grep -q "good release statement, signed by registry key $KID" "$T/err"
cp "$T/out" "$T/stmt"
line() { sed -n "s/^$1=//p" "$T/stmt"; }
check "it is a transreg release statement" [ "$(head -n 1 "$T/stmt")" = "transreg release v1" ]
check "of the product and version" [ "$(line product)" = "$P" -a "$(line version)" = 1 ]
check "with the version's content hash" [ "$(line content_sha256)" = \
    "$(dbsql "$db" "SELECT content_sha256 FROM product_version")" ]
check "its QA verdict" [ "$(line qa_verdict)" = \
    "$(dbsql "$db" "SELECT verdict FROM qa_run ORDER BY id DESC LIMIT 1")" -a "$(line qa_override)" = no ]
check "the reviewer" [ "$(line reviewer)" = cli:root ]
hid=$(line audit_head | cut -d' ' -f1)
check "the audit chain's head at publishing: the publish entry" [ \
    "$(dbsql "$db" "SELECT action FROM audit_log WHERE id = $hid")" = version.publish -a \
    "$(line audit_head | cut -d' ' -f2)" = "$(col "$db" "$hid" hash)" ]
check "and the SHA-256 of the export recorded, as sha256sum computes it" \
    grep -qx "export=json $P-v1.json $(sha256sum <"$T/ex/$P-v1.json" | cut -d' ' -f1)" "$T/stmt"
dbsql "$db" "SELECT signature FROM release_statement" >"$T/stmt.minisig"
if command -v minisign >/dev/null; then
	minisign -Vm "$T/stmt" -x "$T/stmt.minisig" -P "$PUB" >"$T/mout" 2>&1
	check "minisign verifies the statement with the registry's public key" [ $? -eq 0 ]
	check "its trusted comment names the statement's hash" grep -q \
	    "transreg release product=$P version=1 sha256=$(sha256sum <"$T/stmt" | cut -d' ' -f1)" "$T/mout"
else
	skip "minisign verifies the statement" "no minisign"
	skip "its trusted comment names the statement's hash" "no minisign"
fi
tr --db "$db" verify --log
check "verify --log checks the statement's anchor" grep -q '^ok  release statement of lumen-sandwich-70@1' "$T/out"

# A forged statement: the signature no longer fits.
rel_behind() {
	if is_pg "$1"; then
		dbsql "$1" "ALTER TABLE release_statement DISABLE TRIGGER USER; $2;
		    ALTER TABLE release_statement ENABLE TRIGGER USER"
	else
		t=$(dbsql "$1" "SELECT group_concat(sql, ';' || char(10)) FROM
		    sqlite_master WHERE type = 'trigger' AND tbl_name = 'release_statement'")
		dbsql "$1" "DROP TRIGGER release_statement_noupdate;
		    DROP TRIGGER release_statement_nodelete; $2; $t"
	fi
}
rel_behind "$db" "UPDATE release_statement SET statement =
    replace(statement, 'qa_verdict=warn', 'qa_verdict=pass')"
tr --db "$db" verify --release "$P@1"
check "an edited statement fails verify --release" [ "$rc" -eq 1 ]
check "saying the signature does not verify" grep -q 'the signature does not' "$T/err"
rel_behind "$db" "UPDATE release_statement SET statement =
    replace(statement, 'qa_verdict=pass', 'qa_verdict=warn')"
tr --db "$db" verify --release "$P@1"
check "restored, it verifies" [ "$rc" -eq 0 ]

# The whole chain recomputed after an edit: the chain walk cannot tell,
# the signed head can.
tr --db "$db" token create --role reviewer --name later
N=$(dbsql "$db" "SELECT max(id) FROM audit_log")
behind "$db" "UPDATE audit_log SET detail = 'rewritten' WHERE id = 2"
i=2
while [ "$i" -le "$N" ]; do
	[ "$i" -eq 2 ] || behind "$db" "UPDATE audit_log SET prev_hash =
	    '$(col "$db" $((i - 1)) hash)' WHERE id = $i"
	behind "$db" "UPDATE audit_log SET hash = '$(rowhash "$db" "$i")' WHERE id = $i"
	i=$((i + 1))
done
tr --db "$db" verify --log
check "a chain recomputed from entry 2 on passes the walk" grep -q "verified the audit chain: $N entries" "$T/out"
check "but not the signed head: verify --log fails" [ "$rc" -eq 1 ]
check "naming the statement and the entry" grep -q \
    "^BAD release statement of $P@1: audit entry $hid's hash is not the one the statement signed" "$T/out"
tr --db "$db" verify --release "$P@1"
check "verify --release fails too" [ "$rc" -eq 1 ]
behind "$db" "DELETE FROM audit_log WHERE id > 0"
tr --db "$db" verify --log
check "an emptied log is caught by the statement" grep -q \
    "audit entry $hid, which the statement anchors, is missing" "$T/out"

# Withdrawn or rejected: no statement; publishing with no key: said so.
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" review approve "$P@2" --reason "no key at hand"
check "publishing without the key still publishes" [ "$rc" -eq 0 ]
check "saying no statement was signed" grep -q "$P@2: no release statement signed" "$T/err"
tr --db "$db" verify --release "$P@2"
check "verify --release of a version without one fails" [ "$rc" -eq 1 ]
check "saying so" grep -q "has no release statement" "$T/err"
tr --db "$db" review reject "$P@2" --reason x --key "$T/reg.key"
check "--key is for approving" [ "$rc" -eq 2 ]

# The server: publishing through the API signs with the server's key;
# the statement and its signature are served.
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" token create --role reviewer --name rev-api
REV=$(cat "$T/out")
so=$T/serve.out
"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 2 \
    --timeout 10 --key "$T/reg.key" >"$so" 2>"$T/serve.err" &
spid=$!
B=
i=0
while [ "$i" -lt 100 ]; do
	B=$(sed -n 's|^listening on \(http://127\.0\.0\.1:[0-9]*\)/$|\1|p' "$so")
	[ -n "$B" ] && break
	kill -0 "$spid" 2>/dev/null || break
	sleep 0.1
	i=$((i + 1))
done
A=$B/api/v1/products/$P/versions
code=$(curl -s -o "$T/body" -w '%{http_code}' --max-time 60 -X POST \
    -H "Authorization: Bearer $REV" -H 'Content-Type: application/json' \
    --data '{"action": "approve", "reason": "via the API"}' "$A/3/review")
check "a reviewer publishes through the API" [ "$code" = 200 ]
code=$(curl -s -o "$T/api.stmt" -w '%{http_code}' --max-time 60 "$A/3/release")
check "GET .../release: 200" [ "$code" = 200 ]
check "the statement names the API's reviewer" grep -qx 'reviewer=rev-api' "$T/api.stmt"
code=$(curl -s -o "$T/api.sig" -w '%{http_code}' --max-time 60 "$A/3/release.minisig")
check "GET .../release.minisig: 200" [ "$code" = 200 ]
if command -v minisign >/dev/null; then
	minisign -Vm "$T/api.stmt" -x "$T/api.sig" -P "$PUB" >"$T/mout" 2>&1
	check "minisign verifies the served statement" [ $? -eq 0 ]
else
	skip "minisign verifies the served statement" "no minisign"
fi
code=$(curl -s -o "$T/body" -w '%{http_code}' --max-time 60 "$A/2/release")
check "a version without a statement: 404" [ "$code" = 404 ]
code=$(curl -s -o "$T/body" -w '%{http_code}' --max-time 60 "$A/9/release")
check "a version that does not exist: 404" [ "$code" = 404 ]
kill -TERM "$spid" 2>/dev/null
wait "$spid"
spid=
tr --db "$db" verify --release "$P@3"
check "the API's statement verifies on the CLI" [ "$rc" -eq 0 ]

echo "1..$n"
[ "$nfail" -eq 0 ]
