# t_report.sh - transreg report: the files of the example's report, their
# well-formedness, determinism, and the errors.
. tests/cli/lib.sh
db=$(newdb)
out=$T/report

tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
check "submit the example" [ "$rc" -eq 0 ]
runs0=$(dbsql "$db" 'SELECT count(*) FROM qa_run')

tr --db "$db" report lumen-sandwich-70 --out "$out"
check "report succeeds" [ "$rc" -eq 0 ]
check "report prints 49 files (1 + 15 x 3 + 1 colour bar + 2)" [ "$(wc -l <"$T/out")" -eq 49 ]
cp "$T/out" "$T/list1"
missing=0
while read -r f; do [ -f "$f" ] || missing=$((missing + 1)); done <"$T/list1"
check "every file printed exists" [ "$missing" -eq 0 ]
check "the list starts with transmittance.svg" \
    [ "$(head -n 1 "$T/list1")" = "$out/transmittance.svg" ]
for f in transmittance.svg qa.md index.html; do
	check "$f is written" [ -s "$out/$f" ]
done
nb=$(ls "$out"/btdf-*.svg | grep -vc 'scale\.svg$')
check "15 btdf polar plots ($nb)" [ "$nb" -eq 15 ]
check "15 PNG and 15 EXR maps" [ "$(ls "$out"/btdf-*.png | wc -l)" -eq 15 -a \
    "$(ls "$out"/btdf-*.exr | wc -l)" -eq 15 ]
check "PNG maps are PNG" [ "$(head -c 4 "$out/btdf-30-90.png" | od -An -c |
    sed 's/ //g')" = '211PNG' ]
check "EXR maps are OpenEXR" [ "$(head -c 4 "$out/btdf-30-90.exr" | od -An -tx1 |
    sed 's/ //g')" = '762f3101' ]
check "one per incidence, named by angles" \
    [ -f "$out/btdf-0-0.svg" -a -f "$out/btdf-75-90.svg" -a -f "$out/btdf-15-180.svg" ]
check "no temporary files left" [ -z "$(ls "$out" | grep '\.tmp$')" ]

if command -v xmllint >/dev/null 2>&1; then
	bad=0
	for f in "$out"/*.svg; do
		xmllint --noout "$f" 2>>"$T/xmlerr" || bad=$((bad + 1))
	done
	check "xmllint accepts every SVG" [ "$bad" -eq 0 ]
else
	skip "xmllint accepts every SVG" "xmllint not installed (libxml2-utils)"
fi
check "SVGs are SVG" grep -q '<svg xmlns="http://www.w3.org/2000/svg"' \
    "$out/btdf-30-90.svg"

rows=$(grep -cE '^\| [a-z-]+ \| [0-9]+ \| (pass|warn|fail|not-applicable) \| ' "$out/qa.md")
check "qa.md has the 9 checks ($rows)" [ "$rows" -eq 9 ]
check "qa.md names each check" [ "$(grep -cE '^\| (rotational-invariance|ideal-diffuser|gonio-sphere-agreement|energy-conservation|reciprocity|noise-floor|coverage|provenance-complete|reflectance-split) \| [0-9]+ \| ' "$out/qa.md")" -eq 9 ]
check "qa.md gives noise-floor's rule version 2" grep -qE '^\| noise-floor \| 2 \| ' "$out/qa.md"
check "qa.md shows the gonio-sphere verdict" \
    grep -q '^| gonio-sphere-agreement | 1 | warn | no overlap' "$out/qa.md"
check "qa.md has the derived quantities" \
    grep -q '^| T(0), normal-hemispherical transmittance | 0.2400 | sphere |' "$out/qa.md"
gs=$(grep -cE '^\| 0 \| [0-9]+ \| [0-9]+ \| 0\.[0-9]{4} \| ' "$out/qa.md")
check "qa.md has 15 gonio-sphere rows ($gs)" [ "$gs" -eq 15 ]
check "qa.md marks 60 and 75 degrees without overlap" \
    [ "$(grep -c '| \*\*no\*\* |' "$out/qa.md")" -eq 4 ]
check "qa.md links the plots" grep -q '](btdf-75-180.svg)' "$out/qa.md"
check "index.html embeds the plots" \
    [ "$(grep -c '<img src="btdf-[0-9-]*\.svg' "$out/index.html")" -eq 15 ]
check "and beside each map its colour bar, one for the product" \
    [ "$(grep -c '<img src="btdf-scale\.svg' "$out/index.html")" -eq 15 ]
# One colour scale for the product: its bar reaches the largest BTDF of
# any incidence (read from the lab's files), and every polar plot's bar
# has the same ticks; --scale incidence gives each map its own.
max=$(cat "$EX"/btdf/*.txt | awk '!/^#/ && NF == 3 && $3 + 0 > m { m = $3 + 0 } END { print m }')
top=$(sed -n 's|.*<text x="[0-9.]*" y="[0-9.]*">\([0-9.]*\)</text>|\1|p' "$out/btdf-scale.svg" | sort -g | tail -n 1)
log=$(grep -c 'log scale' "$out/btdf-scale.svg")
check "the product's bar covers its largest BTDF, $max sr^-1 (top tick $top)" \
    awk -v m="$max" -v t="$top" 'BEGIN { exit !(t >= m && m > 0) }'
ticks() { sed -n '/<linearGradient/,/<\/g>/p' "$1" | grep -o '>[0-9.]*</text>' | command tr '\n' ' '; }
t0=$(ticks "$out/btdf-0-0.svg")
same=1
for f in "$out"/btdf-[0-9]*.svg; do [ "$(ticks "$f")" = "$t0" ] || same=0; done
check "every polar plot has the product's ticks" [ "$same" = 1 -a -n "$t0" -a "$(ticks "$out/btdf-scale.svg")" = "$t0" ]
tr --db "$db" report lumen-sandwich-70 --out "$T/perinc" --scale incidence
check "--scale incidence" [ "$rc" -eq 0 -a "$(ls "$T/perinc"/btdf-*-scale.svg | wc -l)" -eq 15 -a ! -e "$T/perinc/btdf-scale.svg" ]
check "there the 75-degree plot has its own ticks, not the 0-degree ones" \
    [ "$(ticks "$T/perinc/btdf-75-180.svg")" != "$(ticks "$T/perinc/btdf-0-0.svg")" ]
tr --db "$db" report lumen-sandwich-70 --out "$T/bad" --scale sometimes
check "--scale takes product or incidence" [ "$rc" -eq 2 ]
check "index.html embeds the PNG maps" \
    [ "$(grep -c '<img src="btdf-[^"]*\.png' "$out/index.html")" -eq 15 ]
check "qa.md links the EXR maps" grep -q '](btdf-75-180.exr)' "$out/qa.md"
check "index.html embeds transmittance.svg" \
    grep -q '<img src="transmittance.svg"' "$out/index.html"
check "the version's created_at is shown" grep -q '(created 20' "$out/qa.md"

runs1=$(dbsql "$db" 'SELECT count(*) FROM qa_run')
check "the QA run is not stored" [ "$runs0" = "$runs1" ]

# Determinism: again into a new directory (created with its parents),
# and over the first report.
tr --db "$db" report lumen-sandwich-70@1 --out "$T/again/deep/report"
check "report into a new nested directory" [ "$rc" -eq 0 ]
check "a second report has identical bytes" diff -r "$out" "$T/again/deep/report"
cp -R "$out" "$T/first"
tr --db "$db" report lumen-sandwich-70 --out "$out"
check "report over an existing report" [ "$rc" -eq 0 ]
check "writing over a report gives identical bytes" diff -r "$out" "$T/first"

# Errors.
: >"$T/plain"
tr --db "$db" report lumen-sandwich-70 --out "$T/plain"
check "--out on a regular file fails with 1" [ "$rc" -eq 1 ]
check "and names the path" grep -q "$T/plain: not a directory" "$T/err"
tr --db "$db" report lumen-sandwich-70 --out "$T/plain/sub"
check "--out below a regular file fails with 1" [ "$rc" -eq 1 ]
tr --db "$db" report nosuch --out "$T/x"
check "unknown product fails with 1" [ "$rc" -eq 1 ]
check "and writes nothing" [ ! -e "$T/x" ]
tr --db "$db" report lumen-sandwich-70 --out "$T/y" --profile "$T/nosuch.json"
check "a missing profile file fails with 1" [ "$rc" -eq 1 ]
tr --db "$db" report lumen-sandwich-70
check "report without --out is a usage error" [ "$rc" -eq 2 ]
tr --db "$db" report --out "$T/z"
check "report without a product is a usage error" [ "$rc" -eq 2 ]
tr --db "$db" report 'bad@x' --out "$T/z"
check "a bad PRODUCT@VERSION is a usage error" [ "$rc" -eq 2 ]
tr report --help
check "--help says the run is not stored" grep -q 'not stored' "$T/out"

# Legible at 100 % zoom: every text of every plot is at least 11 px in
# the plot's own units, and the catalog shows the plots at their own
# width (t_serve.sh checks its style sheet), so at least 11 CSS px.
small=$(cat "$out"/*.svg | grep -o 'font-size="[0-9.]*"' | sed 's/[^0-9.]//g' | sort -g | head -n 1)
check "the smallest text in the plots is 11 px or more ($small)" awk -v s="$small" 'BEGIN { exit !(s >= 11) }'

finish
