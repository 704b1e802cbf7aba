# t_list.sh - transreg list: the API search's filters and sort keys from
# the command line, as an aligned table or JSON (issue 16, item 1).  Three
# products: the example (T(0) 0.24), a darker copy (its sphere curve
# halved, T(0) 0.12) by another manufacturer, and a fabric copy.
. tests/cli/lib.sh
db=$(newdb)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
dark_product "$T/dark"
tr --db "$db" submit "$T/dark/manifest.json"
jq '.product.slug = "weave-1" | .product.name = "Weave One" |
    .product.type = "fabric"' "$EX/manifest.json" >"$T/fab.json"
cp -R "$EX" "$T/fab" && cp "$T/fab.json" "$T/fab/manifest.json"
tr --db "$db" submit "$T/fab/manifest.json"
check "three products" [ "$rc" -eq 0 ]

firsts() { awk 'NR > 1 { printf "%s ", $1 }' "$T/out"; }

tr --db "$db" list
check "list: a header and three rows" [ "$(wc -l <"$T/out")" -eq 4 ]
check "by slug by default" [ "$(firsts)" = \
    "dark-panel@1 lumen-sandwich-70@1 weave-1@1 " ]
check "with T(0) and T_dd of the latest QA run" grep -qE \
    '^dark-panel@1 +submitted +translucent-panel +0\.1200 +0\.0810 ' \
    "$T/out"
tr --db "$db" list --t0 ..0.2
check "--t0 ..0.2: the dark one only" [ "$(firsts)" = "dark-panel@1 " ]
tr --db "$db" list --t0 0.2..0.3 --type fabric
check "--t0 0.2..0.3 --type fabric" [ "$(firsts)" = "weave-1@1 " ]
tr --db "$db" list --manufacturer umbra
check "--manufacturer umbra" [ "$(firsts)" = "dark-panel@1 " ]
tr --db "$db" list --q SANDWICH
check "--q: in slug, name or maker, any case" [ "$(firsts)" = \
    "lumen-sandwich-70@1 " ]
tr --db "$db" list --sort -t0
check "--sort -t0: brightest first, ties by slug" [ "$(firsts)" = \
    "lumen-sandwich-70@1 weave-1@1 dark-panel@1 " ]
tr --db "$db" list --sort t0
check "--sort t0" [ "$(firsts)" = \
    "dark-panel@1 lumen-sandwich-70@1 weave-1@1 " ]
tr --db "$db" list --qa fail
check "--qa fail: the dark one (its gonio data still say 0.24)" [ \
    "$(firsts)" = "dark-panel@1 " ]
tr --db "$db" list --q nothing-like-it
check "no match: nothing on stdout, and it says so" sh -c \
    "[ ! -s '$T/out' ] && grep -q 'no product matches' '$T/err'"
tr --db "$db" list --tdd 0.1..0.2 --json
check "--json: the API's product objects" [ "$(jq -r \
    'map(.product + " " + .manufacturer.slug + " " + (.versions|tostring))
    | join(",")' "$T/out")" = \
    "lumen-sandwich-70 lumen-panels 1,weave-1 lumen-panels 1" ]
check "--json carries T(0) as a number" [ "$(jq '.[0].t0 * 100 | round' \
    "$T/out")" = 24 ]
tr --db "$db" list --t0 0.5
check "a bad range is a usage error" [ "$rc" -eq 2 ]
check "naming the option and the form" grep -q \
    "list: --t0 '0.5': want MIN..MAX\|--t0 '0.5': want MIN..MAX" "$T/err"
tr --db "$db" list --sort brightness
check "an unknown sort key is refused, naming the keys" sh -c \
    "[ $rc -eq 1 ] && grep -q 'sort: must be slug, name' '$T/err'"
exit "$nfail"
