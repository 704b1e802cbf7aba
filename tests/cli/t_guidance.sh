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
exit "$nfail"
