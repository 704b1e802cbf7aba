# t_qa.sh - the QA commands: check (stored and --files), profiles, audit,
# audit --stale.
. tests/cli/lib.sh
db=$(newdb)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
check "submit runs the QA checks" grep -q 'lumen-sandwich-70@1: QA (profile default): warn' "$T/err"
check "and stores the run" [ "$(dbsql "$db" 'SELECT count(*) FROM qa_run')" = 1 ]

# Pre-submission check: reads files only, needs no registry.
tr --db "$T/none.db" check --files "$EX/manifest.json"
check "check --files works without a registry" [ "$rc" -eq 0 ]
check "and creates none" [ ! -e "$T/none.db" ]
check "it prints every check" [ "$(grep -cE '^  [a-z-]+ +(pass|warn|fail|not-applicable) ' "$T/out")" = 9 ]
before=$(dbsum "$db")
tr --db "$db" check --files "$EX/manifest.json"
check "check --files writes nothing" [ "$(dbsum "$db")" = "$before" ]

# The example: a near-ideal diffuser, gonio low at >= 60 degrees.
tr --db "$db" check lumen-sandwich-70
check "check the example" [ "$rc" -eq 0 ]
check "rotationally invariant" grep -qE '^  rotational-invariance +pass' "$T/out"
check "an ideal diffuser" grep -qE '^  ideal-diffuser +pass' "$T/out"
check "gonio and sphere disagree at 60 and 75" grep -qE '^  gonio-sphere-agreement +warn .*theta_in 60, 75' "$T/out"
check "energy is conserved" grep -qE '^  energy-conservation +pass' "$T/out"
check "T_dd from the sphere curve" grep -qE '^  T_dd +0\.162[01] \(sphere\)' "$T/out"
check "T(0) from the sphere curve" grep -qE '^  T\(0\) +0\.2400 \(sphere\)' "$T/out"
tr --db "$db" log
check "the run is stored and audited" grep -q 'qa.run	lumen-sandwich-70@1' "$T/out"

tr --db "$db" check --json lumen-sandwich-70@1
check "check --json" [ "$(jq -r '.results | length' "$T/out")" = 9 ]
check "json carries the rule versions" [ "$(jq -r '.results[0].rule_version' "$T/out")" = 1 ]
tdd=$(jq -r '.derived.t_dd.value' "$T/out")
check "json T_dd = 0.1621 (+-0.0005)" awk -v x="$tdd" 'BEGIN { exit !(x > 0.1616 && x < 0.1626) }'

# Profiles: a file overriding a tolerance; errors name the field.
cat >"$T/strict.json" <<'P'
{ "profile": "strict", "parameters": { "rel_unc": 0.05 } }
P
tr --db "$db" check --profile "$T/strict.json" lumen-sandwich-70
check "a 5% tolerance makes the example fail" [ "$rc" -eq 1 ]
check "under the named profile" grep -q 'profile strict: fail' "$T/out"
cat >"$T/bad.json" <<'P'
{ "profile": "x", "parameters": { "rel_uncertainty": 0.05 } }
P
tr --db "$db" check --profile "$T/bad.json" lumen-sandwich-70
check "unknown profile parameter is an error" grep -q "bad.json: parameters.rel_uncertainty: unknown parameter" "$T/err"
tr --db "$db" check lumen-sandwich-70 --files "$EX/manifest.json"
check "product and --files together is a usage error" [ "$rc" -eq 2 ]

# Audit: every version, a new run each, stale detection.
tr --db "$db" submit --no-check "$EX/manifest.json"
check "submit --no-check stores no run" [ "$(dbsql "$db" 'SELECT count(*) FROM qa_run')" = 4 ]
tr --db "$db" audit --stale
check "a never-checked version is stale" grep -q '^lumen-sandwich-70@2	never checked' "$T/out"
check "the checked one is not" [ "$(grep -c '@1' "$T/out")" = 0 ]
tr --db "$db" audit
check "audit exits 0 without failures" [ "$rc" -eq 0 ]
check "one row per version" [ "$(grep -c '^lumen-sandwich-70@' "$T/out")" = 2 ]
check "audit summary" grep -q 'audited 2 versions: 0 pass, 2 warn, 0 fail' "$T/err"
tr --db "$db" audit --stale
check "nothing stale after an audit" [ ! -s "$T/out" ]
runs=$(dbsql "$db" 'SELECT count(*) FROM qa_run')
check "old runs are kept ($runs)" [ "$runs" = 6 ]
tr --db "$db" audit --json --profile "$T/strict.json"
check "audit --json under a failing profile exits 1" [ "$rc" -eq 1 ]
check "audit --json rows" [ "$(jq 'length' "$T/out")" = 2 ]
dbsql "$db" "DELETE FROM qa_run" 2>"$T/sqlerr"
check "QA runs are append-only" grep -q 'append-only' "$T/sqlerr"

finish
