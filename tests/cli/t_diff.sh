# t_diff.sh - transreg diff between versions.
. tests/cli/lib.sh
db=$(newdb)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" diff lumen-sandwich-70@1 lumen-sandwich-70@2
check "identical versions: exit 0" [ "$rc" -eq 0 ]
check "and say so" grep -q 'no differences' "$T/out"

# A corrected sphere curve and uncertainty as version 3.
cp -R "$EX" "$T/v3"
sed -i 's/^20,0.222,/20,0.225,/' "$T/v3/sphere.csv"
sed -i 's/"relative_uncertainty": 0.05/"relative_uncertainty": 0.04/' "$T/v3/manifest.json"
tr --db "$db" submit "$T/v3/manifest.json"
check "version 3 stored" grep -qx 'lumen-sandwich-70@3' "$T/out"
tr --db "$db" diff lumen-sandwich-70@1 lumen-sandwich-70@3
check "differences: exit 1" [ "$rc" -eq 1 ]
check "T(20) per angle" grep -qE 'sphere\[0\] T\(20\) +0\.222 -> 0\.225' "$T/out"
check "provenance field" grep -qE 'sphere\[0\]\.provenance\.relative_uncertainty +0\.05 -> 0\.04' "$T/out"
check "T_dd changes" grep -q 'derived.T_dd' "$T/out"
check "the raw file changed" grep -q 'raw sphere.csv' "$T/out"
check "unchanged BTDF files not listed" [ "$(grep -c 'raw btdf' "$T/out")" = 0 ]
tr --db "$db" diff --json lumen-sandwich-70@1 lumen-sandwich-70@3
check "diff --json" [ "$(jq '.differences' "$T/out")" -ge 5 ]
tr --db "$db" diff lumen-sandwich-70@1 lumen-sandwich-70@9
check "a missing version is an error" [ "$rc" -eq 1 ]
check "naming it" grep -q 'no version 9' "$T/err"
tr --db "$db" diff lumen-sandwich-70@1
check "one argument is a usage error" [ "$rc" -eq 2 ]
finish
