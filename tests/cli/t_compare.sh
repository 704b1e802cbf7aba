# t_compare.sh - transreg compare: several products' T(theta) side by
# side, and their summary (app/compare.c; the catalog's compare page is
# tested by t_serve.sh and t_browser.sh).
. tests/cli/lib.sh
db=$(newdb)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
# The same panel without its sphere curve: its T(theta) is the gonio's.
cp -R "$EX" "$T/g"
jq 'del(.measurements[] | select(.kind == "sphere-transmittance")) | .product.slug = "gonio-only"' \
    "$EX/manifest.json" >"$T/g/manifest.json"
tr --db "$db" submit "$T/g/manifest.json"
check "a gonio-only product" grep -qx 'gonio-only@1' "$T/out"

tr --db "$db" compare lumen-sandwich-70 gonio-only@1
check "compare two products: exit 0" [ "$rc" -eq 0 ]
check "a header naming each" grep -qE '^T\(theta\) +lumen-sandwich-70@1 +gonio-only@1$' "$T/out"
# The sphere column holds the CSV's own values, every angle of it.
awk -F, '/^[0-9]/ { printf "%s deg %.4f\n", $1, $2 }' "$EX/sphere.csv" >"$T/want"
awk '/ deg / { print $1, $2, $3 }' "$T/out" >"$T/got"
check "the sphere product's T(theta): the CSV's values at each of its angles" cmp -s "$T/want" "$T/got"
check "as many angle rows as the CSV has angles" [ "$(grep -c ' deg ' "$T/out")" = "$(grep -c '^[0-9]' "$EX/sphere.csv")" ]
# The gonio product has values only at its incidences (the files'
# names: t00 .. t75), none interpolated between them.
ls "$EX/btdf" | sed -n 's/^t\([0-9][0-9]\)-c0\.txt$/\1/p' | sed 's/^0\([0-9]\)/\1/' >"$T/inc"
awk '/ deg / && $4 != "-" { print $1 }' "$T/out" >"$T/ginc"
check "the gonio product: values exactly at its 8 incidences" [ "$(wc -l <"$T/inc")" = 8 ] && check "the same angles" cmp -s "$T/inc" "$T/ginc"
check "and '-' elsewhere" [ "$(awk '/ deg / && $4 == "-"' "$T/out" | wc -l)" = "$(( $(grep -c '^[0-9]' "$EX/sphere.csv") - 8 ))" ]
check "summary: T(0) of the sphere product is the CSV's first value" grep -qE '^T\(0\) +0\.2400 ' "$T/out"
check "summary rows T_dd, R_dh, the source, QA and status" sh -c "grep -q '^T_dd ' '$T/out' && grep -q '^R_dh ' '$T/out' && grep -qE '^T from +sphere +gonio$' '$T/out' && grep -qE '^QA +warn +warn$' '$T/out' && grep -qE '^status +submitted +submitted$' '$T/out'"

tr --db "$db" compare --json lumen-sandwich-70@1 gonio-only
check "compare --json" [ "$(jq -r '[.[].product] | join(" ")' "$T/out")" = "lumen-sandwich-70@1 gonio-only@1" ]
check "--json: the curves' lengths" [ "$(jq -r '[.[].t_dh | length] | join(" ")' "$T/out")" = "$(grep -c '^[0-9]' "$EX/sphere.csv") 8" ]
tdd=$(jq -r '.[0].t_dd' "$T/out")
"$TRANSREG_BIN" --db "$db" check --json lumen-sandwich-70@1 >"$T/chk" 2>/dev/null
check "--json: T_dd as 'check' derives it" [ "$tdd" = "$(jq -r '.derived.t_dd.value' "$T/chk")" ]

tr --db "$db" compare lumen-sandwich-70
check "one product is a usage error" [ "$rc" -eq 2 ]
tr --db "$db" compare a b c d e f g h i
check "more than 8 is a usage error" [ "$rc" -eq 2 ]
tr --db "$db" compare lumen-sandwich-70 nosuch
check "a missing product is an error" [ "$rc" -eq 1 ]
check "naming it" grep -q "nosuch" "$T/err"
tr --db "$db" token create --role manufacturer --manufacturer other-co --name other
OTH=$(cat "$T/out")
tr --db "$db" --token "$OTH" compare lumen-sandwich-70 gonio-only
check "another manufacturer's token does not see unpublished versions" [ "$rc" -eq 1 ]
finish
