# t_review.sh - roles and the review workflow: tokens of each role,
# submit with a manufacturer token (QA runs), ownership, approve, reject,
# the QA override, withdraw, retract, revoked tokens, the audit log's labels, and
# the database refusing illegal status changes (docs/review.md).
. tests/cli/lib.sh
db=$(newdb)
P=lumen-sandwich-70
tr --db "$db" init

# Tokens: the local operator is an admin and creates them.
tr --db "$db" token create --role admin --name boss
check "create an admin token" [ "$rc" -eq 0 ]
ADM=$(cat "$T/out")
check "the token is printed once, as trg_..." grep -qE '^trg_[A-Za-z0-9_-]{43}$' "$T/out"
check "and said to be shown once" grep -q 'shown only this once' "$T/err"
tr --db "$db" --token "$ADM" token create --role reviewer --name rev-anna
check "an admin token creates a reviewer token" [ "$rc" -eq 0 ]
REV=$(cat "$T/out")
tr --db "$db" token create --role manufacturer --manufacturer lumen-panels --name lumen-lab
MFR=$(cat "$T/out")
tr --db "$db" token create --role manufacturer --manufacturer other-co --name other-lab
OTH=$(cat "$T/out")
tr --db "$db" token create --role reviewer --name rev-gone
GONE=$(cat "$T/out")
check "four more tokens, all different" [ "$(printf '%s\n' "$ADM" "$REV" "$MFR" "$OTH" "$GONE" | sort -u | grep -c '^trg_')" = 5 ]
tr --db "$db" token create --role manufacturer --name nomaker
check "a manufacturer token needs --manufacturer" [ "$rc" -eq 2 ]
tr --db "$db" token create --role reviewer --name rev-anna
check "labels are unique" [ "$rc" -eq 1 ]
check "and say so" grep -q "a token labelled 'rev-anna' exists" "$T/err"
tr --db "$db" token create --role root --name x
check "an unknown role is a usage error" [ "$rc" -eq 2 ]
tr --db "$db" token create --role reviewer --name 'cli:me'
check "labels cannot look like a local actor" [ "$rc" -eq 2 ]

tr --db "$db" token list
check "token list" [ "$rc" -eq 0 -a "$(wc -l <"$T/out")" -eq 5 ]
check "lists label, role and manufacturer" grep -q '^lumen-lab	manufacturer	lumen-panels	' "$T/out"
check "shows no secret" [ "$(grep -c 'trg_' "$T/out")" = 0 ]
hash=$(dbsql "$db" "SELECT token_hash FROM access_token WHERE label = 'boss'")
check "only a hash is stored" [ -n "$hash" -a "$hash" != "$ADM" -a "$(dbsql "$db" "SELECT count(*) FROM access_token WHERE token_hash LIKE 'trg_%'")" = 0 ]
tr --db "$db" token list --json
check "token list --json" [ "$(jq -r '.[] | select(.label == "rev-anna") | .role' "$T/out")" = reviewer ]
tr --db "$db" --token "$REV" token list
check "a reviewer may not list tokens" [ "$rc" -eq 1 ]
tr --db "$db" --token "$MFR" token create --role admin --name sneaky
check "a manufacturer may not create tokens" [ "$rc" -eq 1 ]
tr --db "$db" --token trg_nonsense list
check "a malformed token is refused" [ "$rc" -eq 1 ]
check "saying so" grep -q 'malformed token' "$T/err"

# Submit with the manufacturer token: audited under its label, QA runs.
tr --db "$db" --token "$MFR" submit "$EX/manifest.json"
check "a manufacturer submits its product" [ "$rc" -eq 0 ]
check "as version 1" grep -qx "$P@1" "$T/out"
check "QA runs on submit" grep -q "$P@1: QA (profile default): warn" "$T/err"
check "and is stored" [ "$(dbsql "$db" 'SELECT count(*) FROM qa_run')" = 1 ]
check "the version is submitted" [ "$(dbsql "$db" 'SELECT status FROM product_version')" = submitted ]

# Another manufacturer's token: refused, registry unchanged.
before=$(dbsum "$db")
tr --db "$db" --token "$OTH" submit "$EX/manifest.json"
check "another manufacturer's token is refused" [ "$rc" -eq 1 ]
check "naming the token's manufacturer" grep -q "may submit only for manufacturer 'other-co'" "$T/err"
cp -R "$EX" "$T/other"
jq '.manufacturer.slug = "other-co"' "$EX/manifest.json" >"$T/other/manifest.json"
tr --db "$db" --token "$OTH" submit "$T/other/manifest.json"
check "claiming another manufacturer's product is refused" [ "$rc" -eq 1 ]
check "by ownership" grep -q "is taken by another manufacturer, not 'other-co'" "$T/err"
check "without naming the owner" sh -c "! grep -q lumen-panels '$T/err'"
tr --db "$db" --token "$REV" submit "$EX/manifest.json"
check "a reviewer may not submit" [ "$rc" -eq 1 ]
check "registry unchanged by the refusals" [ "$(dbsum "$db")" = "$before" ]

# Review: manufacturers may not approve; reviewers approve and reject.
tr --db "$db" --token "$MFR" review approve $P@1 --reason "ours is fine"
check "a manufacturer approving is refused" [ "$rc" -eq 1 ]
check "registry unchanged" [ "$(dbsum "$db")" = "$before" ]
tr --db "$db" --token "$REV" review approve $P@1
check "approve needs --reason" [ "$rc" -eq 2 ]
tr --db "$db" --token "$REV" review queue
check "the queue lists the submitted version with its QA" grep -qx "$P@1	warn" "$T/out"
tr --db "$db" --token "$REV" review approve $P@1 --reason x --override y
check "an override on a passing version is a usage error" [ "$rc" -eq 2 ]
tr --db "$db" --token "$REV" review approve $P@1 --reason "QA warns only at grazing angles"
check "a reviewer approves" [ "$rc" -eq 0 ]
check "the version is published" grep -qx "$P@1	published" "$T/out"
tr --db "$db" --token "$REV" review reject $P@1 --reason "changed my mind"
check "a published version cannot be rejected" [ "$rc" -eq 1 ]
check "saying why" grep -q 'a published version cannot become rejected' "$T/err"

tr --db "$db" --token "$MFR" submit "$EX/manifest.json"
tr --db "$db" --token "$REV" review reject $P@2 --reason "duplicate of version 1"
check "a reviewer rejects" [ "$rc" -eq 0 -a "$(dbsql "$db" 'SELECT status FROM product_version WHERE version = 2')" = rejected ]
tr --db "$db" --token "$REV" review approve $P@2 --reason "after all"
check "a rejected version stays rejected" [ "$rc" -eq 1 ]

# QA override: version 3's latest run fails under a strict profile.
tr --db "$db" --token "$MFR" submit "$EX/manifest.json"
cat >"$T/strict.json" <<'EOF'
{ "profile": "strict", "parameters": { "rel_unc": 0.05 } }
EOF
tr --db "$db" check --profile "$T/strict.json" $P@3
check "version 3 fails QA under the strict profile" [ "$rc" -eq 1 ]
before=$(dbsum "$db")
tr --db "$db" --token "$REV" review approve $P@3 --reason "good enough"
check "publishing a failing version needs --override" [ "$rc" -eq 1 ]
check "saying so, with the failing checks" grep -q "'$P@3' failed QA (.*); publishing it needs --override REASON" "$T/err"
check "registry unchanged" [ "$(dbsum "$db")" = "$before" ]
tr --db "$db" --token "$REV" review approve $P@3 --reason "good enough" --override "5% tolerance is stricter than the lab's stated 15%"
check "with --override it is published" [ "$rc" -eq 0 ]
tr --db "$db" review log $P@3
check "the override is recorded and shown" grep -q "QA fail overridden: 5% tolerance" "$T/out"
tr --db "$db" review log --json $P
check "review log --json" [ "$(jq -r '.[] | select(.version == 3) | .override_reason' "$T/out")" = "5% tolerance is stricter than the lab's stated 15%" ]

# Withdraw with a reason; the superseding version is the later published one.
tr --db "$db" --token "$REV" review withdraw $P@1
check "withdraw needs --reason" [ "$rc" -eq 2 ]
tr --db "$db" --token "$MFR" review withdraw $P@1 --reason "superseded by the remeasurement"
check "the owner withdraws its published version" [ "$rc" -eq 0 ]
tr --db "$db" review log $P@1
check "withdrawn with the reason" grep -q "published -> withdrawn	lumen-lab	superseded by the remeasurement" "$T/out"
check "and the superseding version" grep -q "superseded by $P@3" "$T/out"
tr --db "$db" show $P@1
check "show lists the status history" grep -q 'published -> withdrawn by lumen-lab: superseded by the remeasurement' "$T/out"
check "from the submission on" [ "$(sed -n '/^  history:/{n;p;}' "$T/out" | grep -c ' submitted$')" = 1 ]
tr --db "$db" show --json $P@1
check "show --json has the review events in order" [ "$(jq -r '[.review_events[].to] | join(",")' "$T/out")" = "published,withdrawn" ]
tr --db "$db" --token "$OTH" review withdraw $P@3 --reason "not theirs"
check "another manufacturer may not withdraw" [ "$rc" -eq 1 ]

# Revoked tokens are refused.
tr --db "$db" --token "$ADM" token revoke rev-gone
check "an admin token revokes" [ "$rc" -eq 0 ]
tr --db "$db" token revoke rev-gone
check "revoking twice is an error" [ "$rc" -eq 1 ]
tr --db "$db" token revoke nobody
check "revoking an unknown label is an error" grep -q "no token labelled 'nobody'" "$T/err"
tr --db "$db" --token "$GONE" review queue
check "a revoked token is refused" [ "$rc" -eq 1 ]
check "saying it was revoked" grep -q "token 'rev-gone' was revoked" "$T/err"
TRANSREG_TOKEN=$GONE "$TRANSREG_BIN" --db "$db" list >"$T/out" 2>"$T/err"
check "also from \$TRANSREG_TOKEN" [ $? -eq 1 ]
tr --db "$db" token list
check "list marks it revoked" grep -qE '^rev-gone	reviewer	-	[0-9TZ:-]+	[0-9]{4}-' "$T/out"

# The audit log names the token labels.
tr --db "$db" log
check "submit audited as the manufacturer's label" grep -q "lumen-lab	version.submit	$P@1" "$T/out"
check "QA on submit too" grep -q "lumen-lab	qa.run	$P@1" "$T/out"
check "approval as the reviewer's label" grep -q "rev-anna	version.publish	$P@1" "$T/out"
check "rejection" grep -q "rev-anna	version.reject	$P@2	duplicate of version 1" "$T/out"
check "override in the audit detail" grep -q "rev-anna	version.publish	$P@3	good enough; QA fail overridden: 5% tolerance" "$T/out"
check "withdrawal" grep -q "lumen-lab	version.withdraw	$P@1" "$T/out"
check "token creation by an admin token" grep -q "boss	token.create	rev-anna	reviewer" "$T/out"
check "revocation" grep -q "boss	token.revoke	rev-gone" "$T/out"
check "no secret in the log" [ "$(grep -c 'trg_' "$T/out")" = 0 ]

# The database itself refuses illegal transitions and edits.
dbsql "$db" "UPDATE product_version SET status = 'published' WHERE version = 2" 2>"$T/sqlerr"
check "trigger: rejected -> published refused" grep -q 'illegal status transition' "$T/sqlerr"
dbsql "$db" "UPDATE product_version SET status = 'submitted' WHERE version = 3" 2>"$T/sqlerr"
check "trigger: published -> submitted refused" grep -q 'illegal status transition' "$T/sqlerr"
tr --db "$db" --token "$MFR" submit "$EX/manifest.json"
tr --db "$db" check --profile "$T/strict.json" $P@4
dbsql "$db" "INSERT INTO review_event (version_id, from_status, to_status, reason, actor, at) SELECT id, 'submitted', 'published', 'x', 'y', 'z' FROM product_version WHERE version = 4" 2>"$T/sqlerr"
check "trigger: no publish event without QA pass or override" grep -q 'override reason' "$T/sqlerr"
check "status unchanged" [ "$(dbsql "$db" 'SELECT status FROM product_version WHERE version = 4')" = submitted ]
dbsql "$db" "DELETE FROM review_event" 2>"$T/sqlerr"
check "review events are append-only" grep -q 'append-only' "$T/sqlerr"
dbsql "$db" "UPDATE access_token SET role = 'admin' WHERE label = 'lumen-lab'" 2>"$T/sqlerr"
check "a token's role cannot change" grep -q 'tokens can only be revoked' "$T/sqlerr"
dbsql "$db" "UPDATE access_token SET revoked_at = NULL WHERE label = 'rev-gone'" 2>"$T/sqlerr"
check "a revocation cannot be undone" grep -q 'tokens can only be revoked' "$T/sqlerr"
dbsql "$db" "DELETE FROM access_token" 2>"$T/sqlerr"
check "tokens cannot be deleted" grep -q 'tokens can only be revoked' "$T/sqlerr"

# Retract: the manufacturer takes back its own submitted version before
# review (schema 0010); a review event and an audit entry like any other.
tr --db "$db" --token "$MFR" submit "$EX/manifest.json"
check "version 5 submitted" grep -qx "$P@5" "$T/out"
before=$(dbsum "$db")
tr --db "$db" --token "$REV" review retract $P@5 --reason "not mine to take back"
check "a reviewer may not retract" [ "$rc" -eq 1 ]
check "and is told to reject instead" grep -q "may not retract a version: only its manufacturer may; a reviewer rejects it" "$T/err"
tr --db "$db" --token "$OTH" review retract $P@5 --reason "not theirs"
check "another manufacturer may not retract" [ "$rc" -eq 1 ]
tr --db "$db" --token "$MFR" review retract $P@5
check "retract needs --reason" [ "$rc" -eq 2 ]
check "registry unchanged by the refusals" [ "$(dbsum "$db")" = "$before" ]
tr --db "$db" --token "$MFR" review retract $P@5 --reason "sphere curve in radians; resubmitting"
check "the owner retracts its submitted version" [ "$rc" -eq 0 ]
check "saying its new status" grep -qx "$P@5	retracted" "$T/out"
check "the version is retracted" [ "$(dbsql "$db" 'SELECT status FROM product_version WHERE version = 5')" = retracted ]
check "a review event submitted -> retracted" [ "$(dbsql "$db" "SELECT e.from_status || '>' || e.to_status || ' ' || e.actor FROM review_event e JOIN product_version v ON v.id = e.version_id WHERE v.version = 5")" = "submitted>retracted lumen-lab" ]
tr --db "$db" --token "$REV" review queue
check "it leaves the review queue" sh -c "! grep -q '^$P@5	' '$T/out'"
check "while version 4 waits" grep -q "^$P@4	" "$T/out"
tr --db "$db" --token "$REV" review approve $P@5 --reason "too late" --override x
check "a retracted version cannot be published" [ "$rc" -eq 1 ]
check "saying so" grep -q 'a retracted version cannot become published' "$T/err"
tr --db "$db" --token "$MFR" review retract $P@5 --reason "again"
check "nor retracted twice" [ "$rc" -eq 1 ]
tr --db "$db" --token "$MFR" review retract $P@3 --reason "published already"
check "a published version cannot be retracted (withdraw it)" grep -q 'a published version cannot become retracted' "$T/err"
tr --db "$db" review log $P@5
check "review log shows the retraction" grep -q "submitted -> retracted	lumen-lab	sphere curve in radians; resubmitting" "$T/out"
tr --db "$db" log
check "audited as version.retract" grep -q "lumen-lab	version.retract	$P@5	sphere curve in radians; resubmitting" "$T/out"
tr --db "$db" --token "$MFR" show $P@5
check "show states the status" grep -q 'retracted' "$T/out"
tr --db "$db" list
check "list shows readers no retracted version" sh -c "! grep -q '	5	retracted' '$T/out'"
dbsql "$db" "UPDATE product_version SET status = 'submitted' WHERE version = 5" 2>"$T/sqlerr"
check "trigger: retracted -> submitted refused" grep -q 'illegal status transition' "$T/sqlerr"
dbsql "$db" "UPDATE product_version SET status = 'retracted' WHERE version = 3" 2>"$T/sqlerr"
check "trigger: published -> retracted refused" grep -q 'illegal status transition' "$T/sqlerr"
dbsql "$db" "INSERT INTO product_version (product_id, version, status, name, type, submitter, created_at, content_sha256, manifest_json) SELECT product_id, 99, 'gone', 'n', 't', 's', 'c', 'h', '{}' FROM product_version LIMIT 1" 2>"$T/sqlerr"
check "the status CHECK still holds after 0010" grep -qi 'check constraint' "$T/sqlerr"
if is_pg "$db"; then
	check "0010 replaced the status constraint" [ "$(dbsql "$db" "SELECT count(*) FROM pg_constraint WHERE conname = 'product_version_status_check' AND pg_get_constraintdef(oid) LIKE '%retracted%'")" = 1 ]
else
	check "integrity_check after 0010's schema edit" [ "$(dbsql "$db" 'PRAGMA integrity_check')" = ok ]
fi

# Upgrading a schema 9 registry that holds a submitted version: 0010
# widens the status constraint in place (SQLite: writable_schema) and
# keeps every row; the version can then be retracted.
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
for f in "$dir"/000[1-9]_*.sql; do
	b=$(basename "$f" .sql)
	run_sql "$f"
	dbsql "$db" "INSERT INTO schema_migration VALUES (${b%%_*}, '$b',
	    '$(sha256sum <"$f" | cut -d' ' -f1)', '2026-01-01T00:00:00Z')"
done
dbsql "$db" "INSERT INTO manufacturer (id, slug, name, created_at) VALUES
    (1, 'old-co', 'Old Co', 'c'); INSERT INTO product (id, slug,
    manufacturer_id, created_at) VALUES (1, 'old-panel', 1, 'c');
    INSERT INTO product_version (product_id, version, name, type,
    submitter, created_at, content_sha256, manifest_json) VALUES
    (1, 1, 'Old panel', 'translucent-panel', 'cli:old', 'c', 'h', '{}')"
rows=$(dbsql "$db" "SELECT id, product_id, version, status, name, type, submitter, content_sha256 FROM product_version")
tr --db "$db" init
check "transreg init upgrades a schema 9 registry to 12" grep -q 'schema 12 (3 migrations applied)' "$T/out"
check "its version rows unchanged" [ "$(dbsql "$db" "SELECT id, product_id, version, status, name, type, submitter, content_sha256 FROM product_version")" = "$rows" ]
tr --db "$db" review retract old-panel@1 --reason "taken back after the upgrade"
check "and its submitted version can be retracted" [ "$rc" -eq 0 -a "$(dbsql "$db" 'SELECT status FROM product_version')" = retracted ]

finish
