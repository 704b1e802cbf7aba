# t_guidance.sh - what a manufacturer is told about the typical mistakes
# in a submission (issue 16): a sphere curve in radians is named as such
# by check --files and by submit, which lists each failing check with its
# reason; header names are taken in any case.  The refusals (all header
# problems in one message, no header, percent) are tests/bad/84..86.
. tests/cli/lib.sh
db=$(newdb)
tr --db "$db" init
cp -R "$EX" "$T/rad"
awk -F, '/^#/ || /theta/ { print; next }
    { printf "%.6f,%s,%s\n", $1 * 3.14159265358979 / 180, $2, $3 }' \
    "$EX/sphere.csv" >"$T/rad/sphere.csv"
tr --db "$db" check --files "$T/rad/manifest.json"
check "check --files fails a sphere curve in radians" [ "$rc" -eq 1 ]
check "and says so: 'angles end at 1.309 deg: radians?'" grep -q \
    'coverage .*fail .*sphere transmittance front: angles end at 1.309 deg: radians? (1.309 rad = 75 deg)' \
    "$T/out"
tr --db "$db" submit "$T/rad/manifest.json"
check "submit stores it (QA findings do not refuse)" [ "$rc" -eq 0 ]
check "submit prints the verdict" grep -q \
    '^transreg: lumen-sandwich-70@1: QA (profile default): fail$' "$T/err"
check "and each failing check with its reason" grep -q \
    '^  coverage  *fail  sphere transmittance front: angles end at 1.309 deg: radians?' \
    "$T/err"
check "warnings come after the failures" sh -c "grep -n '  warn  ' '$T/err' |
    head -1 | cut -d: -f1 | { read w; f=\$(grep -n '  fail  ' '$T/err' |
    tail -1 | cut -d: -f1); [ -z \"\$w\" ] || [ \"\$w\" -gt \"\$f\" ]; }"

# The same files in degrees, with the header in another case: accepted.
cp -R "$EX" "$T/case"
sed 's/^theta_deg,value,uncertainty$/Theta_Deg,Value,Uncertainty/' \
    "$EX/sphere.csv" >"$T/case/sphere.csv"
check "the header really is in another case" grep -q '^Theta_Deg,' \
    "$T/case/sphere.csv"
tr --db "$db" check --files "$T/case/manifest.json"
check "a header in another case is accepted" [ "$rc" -eq 0 ]
check "and the curve is read (T(0) 0.2400 from the sphere)" grep -q \
    'T(0) *0.2400 (sphere)' "$T/out"

# A bare data file where a manifest is expected: what it is, what to do.
tr check --files "$TR_TOP/../shared/fixtures/bsdf-xml/ec60.xml"
check "check --files on a BSDF XML file fails" [ "$rc" -eq 1 ]
check "and says it is a BSDF XML file, not a manifest" grep -q \
    'ec60.xml is an LBNL/WINDOW BSDF XML file, not a manifest' "$T/err"
check "and how to start one" grep -q \
    '^  transreg manifest init .*ec60.xml$' "$T/err"
tr --db "$db" submit "$EX/sphere.csv"
check "submit of a CSV file says the same" grep -q \
    'sphere.csv is a sphere-curve CSV file .*, not a manifest' "$T/err"

# manifest init: a skeleton from the example's data files.
mkdir "$T/new"
cp -R "$EX/btdf" "$EX/brdf" "$EX/sphere.csv" "$T/new/"
(cd "$T/new" && "$TRANSREG_BIN" manifest init btdf/*.txt brdf/grid.csv \
    sphere.csv) >"$T/out" 2>"$T/err"
rc=$?
check "manifest init writes a manifest" [ "$rc" -eq 0 -a -s \
    "$T/new/manifest.json" ]
check "one measurement per kind: the 15 PAB-Opto files together" [ \
    "$(jq -r '.measurements | map(.kind + " " + .format + " " +
    ((.files // [.file]) | length | tostring)) | join(",")' \
    "$T/new/manifest.json")" = \
    "btdf pab-opto 15,btdf sector-grid 1,sphere-transmittance csv 1" ]
check "it says which kinds it could only guess" grep -q \
    "brdf/grid.csv: a sector-grid CSV file (BTDF or BRDF: the file does not say): taken as kind 'btdf'" \
    "$T/err"
check "every provenance key is there to fill in" [ "$(jq -r \
    '.measurements[0].provenance | keys | join(" ")' \
    "$T/new/manifest.json")" = "detection_limit detector_solid_angle_sr illuminated_diameter_mm instrument lab measured_on method operator orientation relative_uncertainty sample_id sample_size" ]
tr check --files "$T/new/manifest.json"
check "check --files names the first empty key" grep -q \
    "manifest.json: manufacturer.slug: 'slug' must not be empty" "$T/err"
# Filled in with the example's own values (the grid is a BRDF), the
# skeleton checks as the example does.
jq --slurpfile ex "$EX/manifest.json" '
    .manufacturer = $ex[0].manufacturer | .product = $ex[0].product |
    .note = $ex[0].note | .surface = $ex[0].surface |
    .measurements[0].provenance = $ex[0].measurements[0].provenance |
    .measurements[1].kind = "brdf" |
    .measurements[1].provenance = $ex[0].measurements[1].provenance |
    .measurements[2].provenance = $ex[0].measurements[2].provenance' \
    "$T/new/manifest.json" >"$T/new/filled.json"
tr check --files "$T/new/filled.json"
check "the filled-in skeleton passes check --files" [ "$rc" -eq 0 ]
sed 1d "$T/out" >"$T/filled.body"
tr check --files "$EX/manifest.json"
sed 1d "$T/out" >"$T/ex.body"
check "with the example's verdicts and numbers" cmp -s "$T/filled.body" \
    "$T/ex.body"
(cd "$T/new" && "$TRANSREG_BIN" manifest init sphere.csv) >/dev/null \
    2>"$T/err"
check "it does not overwrite a manifest" grep -q \
    'manifest.json exists (--force to overwrite it)' "$T/err"
printf 'hello\n' >"$T/empty"
tr manifest init --out "$T/m.json" "$T/empty"
check "a file it cannot read as data is refused, nothing written" \
    sh -c "[ $rc -eq 1 ] && [ ! -e '$T/m.json' ]"
exit "$nfail"
