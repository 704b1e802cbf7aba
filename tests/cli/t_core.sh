# t_core.sh - the registry core end to end: init, submit, show, list,
# log, verify, tamper detection, versions.
. tests/cli/lib.sh
db=$(newdb)

tr --db "$db" init
check "init creates a registry" [ "$rc" -eq 0 -a "$(dbexists "$db" && echo y)" = y ]
# The highest migration number, and how many there are (branches that
# each add one may leave a gap until they meet).
nmig=$(ls "$TR_TOP"/schema/*.sql | wc -l)
latest=$(ls "$TR_TOP"/schema/ | sed -n 's/^0*\([0-9][0-9]*\)_.*\.sql$/\1/p' | sort -n | tail -n 1)
grep -q "schema $latest ($nmig migrations applied)" "$T/out"
check "init reports the migration" [ $? -eq 0 ]
tr --db "$db" init
check "init again is a no-op" grep -q 'up to date' "$T/out"

tr --db "$T/none.db" list
check "commands refuse a missing registry" [ "$rc" -eq 1 ]
check "and say to run init" grep -q "run 'transreg init'" "$T/err"
check "without creating it" [ ! -e "$T/none.db" ]

tr --db "$db" submit "$EX/manifest.json"
check "submit the example" [ "$rc" -eq 0 ]
check "submit prints product@version" grep -qx 'lumen-sandwich-70@1' "$T/out"

tr --db "$db" show --json lumen-sandwich-70
check "show --json" [ "$rc" -eq 0 ]
cp "$T/out" "$T/v1.json"
# 15 BTDF incidences and 7 BRDF incidences, each with its sample count.
nb=$(jq '.measurements[] | select(.kind=="btdf") | .incidences | length' "$T/v1.json")
check "show lists 15 btdf incidences" [ "$nb" = 15 ]
nr=$(jq '.measurements[] | select(.kind=="brdf") | .incidences | length' "$T/v1.json")
check "show lists 7 brdf incidences" [ "$nr" = 7 ]
ns=$(jq '[.measurements[].incidences[] | select(.samples > 0)] | length' "$T/v1.json")
check "every incidence has its sample count" [ "$ns" = 22 ]
tot=$(jq '[.measurements[] | select(.kind=="btdf") | .incidences[].samples] | add' "$T/v1.json")
cnt=$(cat "$EX"/btdf/*.txt | grep -v '^#' | grep -c .)
check "btdf sample total equals data lines ($tot)" [ "$tot" = "$cnt" ]
np=$(jq '.sphere_curves[0].point_count' "$T/v1.json")
check "sphere curve 0..75 in 5 degree steps" [ "$np" = 16 ]
check "provenance is shown" [ "$(jq -r '.measurements[0].provenance.relative_uncertainty' "$T/v1.json")" = 0.15 ]
nraw=$(jq '.raw_files | length' "$T/v1.json")
check "raw files: manifest + 15 + 1 + 1" [ "$nraw" = 18 ]

tr --db "$db" show --full lumen-sandwich-70@1
check "show (text)" grep -q 'btdf front (pab-opto, points), 15 incidences' "$T/out"
tr --db "$db" show lumen-sandwich-70@1
check "show opens with T(0), T_dd and the verdict" sh -c "sed -n 5,6p '$T/out' |
    tr -s ' ' | tr '\n' '|' | grep -qx ' T(0): 0.2400 (sphere, front side)| T_dd: 0.1621 (sphere)|' &&
    grep -q '^  QA: *warn: gonio-sphere-agreement warn' '$T/out'"
check "and keeps the details for --full" sh -c "! grep -q 'in (  0.0' '$T/out'"

tr --db "$db" verify
check "verify passes" [ "$rc" -eq 0 ]
check "verify counts files" grep -q 'verified 18 raw files' "$T/out"

# Same manifest again: version 2, version 1 unchanged.
tr --db "$db" submit "$EX/manifest.json"
check "second submit is version 2" grep -qx 'lumen-sandwich-70@2' "$T/out"
tr --db "$db" show --json lumen-sandwich-70@1
jq 'del(.versions)' "$T/out" >"$T/a.json"
jq 'del(.versions)' "$T/v1.json" >"$T/b.json"
check "version 1 is unchanged" cmp -s "$T/a.json" "$T/b.json"
tr --db "$db" show --json lumen-sandwich-70
check "latest is version 2" [ "$(jq .version "$T/out")" = 2 ]
check "same content hash" [ "$(jq -r .content_sha256 "$T/out")" = "$(jq -r .content_sha256 "$T/v1.json")" ]

tr --db "$db" list
check "list shows the product" grep -qE '^lumen-sandwich-70@2 +submitted +translucent-panel +0\.2400 +0\.1621 +warn +Lumen Sandwich 70' "$T/out"
check "under a header row" grep -qE '^product +status +type +T\(0\) +T_dd +QA +name$' "$T/out"
tr --db "$db" list --json
check "list --json" [ "$(jq '.[0].versions' "$T/out")" = 2 ]

tr --db "$db" log
check "log has both submissions" [ "$(grep -c 'version.submit' "$T/out")" = 2 ]

# Immutability: the database itself refuses changes to stored data.
dbsql "$db" "UPDATE raw_file SET size = 1" 2>"$T/sqlerr"
check "raw files cannot be updated" grep -q 'immutable' "$T/sqlerr"
dbsql "$db" "DELETE FROM audit_log" 2>"$T/sqlerr"
check "audit log is append-only" grep -q 'append-only' "$T/sqlerr"
dbsql "$db" "UPDATE product_version SET note = 'x'" 2>"$T/sqlerr"
check "version data cannot be updated" grep -q 'immutable' "$T/sqlerr"

# Tamper: change one byte of a stored raw file behind the triggers' back.
if is_pg "$db"; then
	dbsql "$db" "DROP TRIGGER raw_file_noupdate ON raw_file;
	    UPDATE raw_file SET content = convert_to(replace(convert_from(
	    content, 'UTF8'), '#intheta 30', '#intheta 31'), 'UTF8')
	    WHERE path = 'btdf/t30-c0.txt' AND version_id = 1;"
else
sqlite3 "$db" "DROP TRIGGER raw_file_noupdate;
    UPDATE raw_file SET content = CAST(replace(CAST(content AS TEXT),
    '#intheta 30', '#intheta 31') AS BLOB)
    WHERE path = 'btdf/t30-c0.txt' AND version_id = 1;"
fi
tr --db "$db" verify
check "verify fails after a byte changed" [ "$rc" -eq 1 ]
check "and names the file" grep -q 'BAD lumen-sandwich-70@1 btdf/t30-c0.txt' "$T/out"
check "only that file" [ "$(grep -c '^BAD' "$T/out")" = 1 ]

tr --db "$db" show nosuch
check "unknown product is an error" grep -q "no product 'nosuch'" "$T/err"
tr --db "$db" show lumen-sandwich-70@9
check "unknown version is an error" grep -q "no version 9" "$T/err"
tr --db "$db" frob
check "unknown command is a usage error" [ "$rc" -eq 2 ]
check "with git's wording" grep -q "'frob' is not a command; see 'transreg --help'" "$T/err"
tr --db "$db" submit
check "submit without manifest is a usage error" [ "$rc" -eq 2 ]
tr submit --help
check "--help on a command" grep -q 'usage: transreg' "$T/out"

finish
