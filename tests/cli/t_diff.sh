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
check "T(20) per angle" grep -qE '^  sphere-transmittance front T\(20\) +0\.222 -> 0\.225$' "$T/out"
check "provenance field" grep -qE '^  sphere-transmittance front\.provenance\.relative_uncertainty +0\.05 -> 0\.04$' "$T/out"
sec() { grep -n "^ $1:" "$T/out" | cut -d: -f1; }
check "optical values first, then provenance, then files" [ "$(sec optical)" = 2 -a "$(sec optical)" -lt "$(sec provenance)" -a "$(sec provenance)" -lt "$(sec files)" ]
check "T_dd changes" grep -q 'derived.T_dd' "$T/out"
check "the raw file changed" grep -q 'raw sphere.csv' "$T/out"
check "unchanged BTDF files not listed" [ "$(grep -c 'raw btdf' "$T/out")" = 0 ]
tr --db "$db" diff --json lumen-sandwich-70@1 lumen-sandwich-70@3
check "diff --json" [ "$(jq '.differences' "$T/out")" -ge 5 ]
check "diff --json: each change names its section" [ "$(jq -r '[.changes[].section] | unique | join(",")' "$T/out")" = "files,optical,provenance" ]

# The same files with the measurements listed in another order: sets are
# paired by (kind, side, band), so only the manifest differs.
cp -R "$EX" "$T/v4"
jq '.measurements |= ([.[1]] + [.[0]] + .[2:])' "$EX/manifest.json" >"$T/v4/manifest.json"
tr --db "$db" submit "$T/v4/manifest.json"
check "version 4: brdf listed before btdf" [ "$(jq -r '.measurements[0].kind' "$T/v4/manifest.json")" = brdf ]
tr --db "$db" diff lumen-sandwich-70@1 lumen-sandwich-70@4
check "reordered sets: no optical, QA or set differences" [ "$(sed -n 's/^ \([a-z]*\):$/\1/p' "$T/out" | command tr '\n' ' ')" = "files " ]
check "only the manifest and the content hash" [ "$(grep -c '^  ' "$T/out")" = 2 ]

# No BTDF, and the BRDF 1.2 times brighter: R_dh scales with it (a linear
# functional of the BRDF), the BTDF set and its T_dh per angle are gone,
# QA verdicts change.
cp -R "$EX" "$T/v5"
awk -F, -v OFS=, '/^[0-9]/ { $7 = sprintf("%.10g", $7 * 1.2) } 1' "$EX/brdf/grid.csv" >"$T/v5/brdf/grid.csv"
jq 'del(.measurements[] | select(.kind == "btdf"))' "$EX/manifest.json" >"$T/v5/manifest.json"
tr --db "$db" submit "$T/v5/manifest.json"
tr --db "$db" diff --json lumen-sandwich-70@1 lumen-sandwich-70@5
ra=$(jq '.changes[] | select(.what == "derived.R_dh") | .a' "$T/out")
rb=$(jq '.changes[] | select(.what == "derived.R_dh") | .b' "$T/out")
check "R_dh is compared" [ -n "$ra" -a -n "$rb" ]
check "and is 1.2 times the first (to 1e-9)" awk -v a="$ra" -v b="$rb" 'BEGIN { d = b / a - 1.2; exit !(d < 1e-9 && d > -1e-9) }'
check "the BTDF set is missing in version 5" [ "$(jq -r '.changes[] | select(.what == "btdf front Visible") | "\(.section) \(.a) \(.b)"' "$T/out")" = "measurements present null" ]
check "its T_dh per incidence, in the optical section" [ "$(jq '[.changes[] | select(.section == "optical" and (.what | startswith("gonio T_dh(")))] | length' "$T/out")" = 8 ]
check "a QA verdict change" [ "$(jq -r '.changes[] | select(.what == "qa.gonio-sphere-agreement") | "\(.section) \(.a) \(.b)"' "$T/out")" = "qa warn not-applicable" ]
tr --db "$db" diff lumen-sandwich-70@1 lumen-sandwich-70@5
check "text: optical before qa before measurements before files" [ "$(sed -n 's/^ \([a-z]*\):$/\1/p' "$T/out" | command tr '\n' ' ')" = "optical qa measurements files " ]
tr --db "$db" diff lumen-sandwich-70@1 lumen-sandwich-70@9
check "a missing version is an error" [ "$rc" -eq 1 ]
check "naming it" grep -q 'no version 9' "$T/err"
tr --db "$db" diff lumen-sandwich-70@1
check "one argument is a usage error" [ "$rc" -eq 2 ]
finish
