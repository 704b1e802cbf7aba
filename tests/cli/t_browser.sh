# t_browser.sh - the HTML catalog in a real browser: headless Chromium
# loads the catalog and the example product's page from 'transreg serve'
# (on a loopback port, the example submitted and approved, beside a
# product whose name is HTML), and the DOM it built must hold the key
# elements: the product, the versions table, one QA row per check with
# the verdict 'transreg check' gives, the transmittance and polar BTDF
# plots that 'transreg report' draws, its PNG map per BTDF incidence
# (fetched by chromium), a download link per export format, the HTML
# name as text.  Then screenshots of the version page, its top and its
# plots: PNGs of the window's size, not blank pages, the plots found in
# them with their tick labels drawn (plotshot.py); the same for the
# compare page, whose plot is also in the DOM.
# TR_SCREENSHOT_OUT=FILE and TR_SCREENSHOT_PLOTS_OUT=FILE copy them out
# (docs/catalog-product.png and docs/catalog-product-plots.png).
# Chromium and oiiotool come from tools/deps.sh; a missing one is a
# visible skip (tests/run.sh counts it as skipped).
. tests/cli/lib.sh
db=$(newdb)
P=lumen-sandwich-70
NAME='Lumen Sandwich 70 (synthetic)'
H=html-name-panel
spid=
# stop: SIGTERM, then SIGKILL after 10 s; the server's status in $src.
stop() {
	kill "$spid" 2>/dev/null
	i=0
	while kill -0 "$spid" 2>/dev/null && [ "$i" -lt 100 ]; do
		sleep 0.1
		i=$((i + 1))
	done
	kill -9 "$spid" 2>/dev/null
	wait "$spid"
	src=$?
	spid=
}
trap '[ -n "$spid" ] && stop; rm -rf "$T"' EXIT

chrome=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chrome" ]; then
	skip "the catalog in a browser" "chromium not installed (sh tools/deps.sh browser)"
	finish
fi
# Chromium prints dbus and GPU noise on stderr: kept apart, not judged.
browse() {
	timeout 120 "$chrome" --headless --no-sandbox --disable-gpu \
	    --disable-dev-shm-usage --disable-background-networking \
	    --no-first-run --hide-scrollbars --user-data-dir="$T/chrome" "$@" \
	    2>>"$T/chrome.err"
}

tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
check "submit the example" [ "$rc" -eq 0 ]
tr --db "$db" review approve "$P@1" --reason "published for the browser test"
check "approve it" [ "$rc" -eq 0 ]
mkdir "$T/ex"
cp -R "$EX"/. "$T/ex"
sed -e "s/\"$P\"/\"$H\"/" \
    -e 's|"Lumen Sandwich 70 (synthetic)"|"Panel <b>bold</b> \& <script>alert(1)</script>"|' \
    "$EX/manifest.json" >"$T/ex/manifest.json"
tr --db "$db" submit "$T/ex/manifest.json"
check "submit a product named in HTML" [ "$rc" -eq 0 ]
tr --db "$db" review approve "$H@1" --reason "published for the browser test"

# What the pages must show, from the CLI: each check and its verdict.
tr --db "$db" check "$P" --json
jq -r '.results[] | "\(.check) \(.verdict)"' "$T/out" >"$T/checks"
check "nine QA checks to look for" [ "$(wc -l <"$T/checks")" -eq 9 ]
tr --db "$db" export --list
awk '{ print $1 }' "$T/out" >"$T/formats"
check "export formats to look for" [ "$(wc -l <"$T/formats")" -ge 5 ]

"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 2 \
    >"$T/serve.out" 2>"$T/serve.err" &
spid=$!
wait_listen "$T/serve.out" "$spid"
base=$B
check "the server listens on a loopback port" [ -n "$base" ]
[ -n "$base" ] || { cat "$T/serve.err"; finish; }

# The catalog.
browse --dump-dom "$base/" >"$T/catalog.html"
check "chromium loads the catalog" [ "$?" -eq 0 -a -s "$T/catalog.html" ]
check "the catalog lists the product" grep -qF "$NAME" "$T/catalog.html"
check "and links to its page" grep -qF "href=\"/products/$P\"" "$T/catalog.html"
check "the HTML name is shown as text" grep -qF \
    'Panel &lt;b&gt;bold&lt;/b&gt; &amp; &lt;script&gt;alert(1)&lt;/script&gt;' \
    "$T/catalog.html"
check "and makes no element" [ "$(grep -c -e '<script' -e '<b>bold' \
    "$T/catalog.html")" -eq 0 ]
check "the catalog has a search form" grep -q '<form[^>]*method="get"' \
    "$T/catalog.html"

# The product page: the latest version's summary and every version; not
# the version page.
browse --dump-dom "$base/products/$P" >"$T/overview.html"
check "chromium loads the product page" [ "$?" -eq 0 -a -s "$T/overview.html" ]
check "it summarises the latest version" grep -q 'Latest version: summary' "$T/overview.html"
check "and links its full page" grep -q "href=\"/products/$P/versions/1\"" "$T/overview.html"

# The version page.
page=$base/products/$P/versions/1
browse --dump-dom "$page" >"$T/product.html"
check "chromium loads the version page" [ "$?" -eq 0 -a -s "$T/product.html" ]
check "the page names the product" grep -q "<h1[^>]*>[^<]*$NAME" "$T/product.html"
# One table row per line, to look at rows.
sed 's|</tr>|&\n|g' "$T/product.html" >"$T/rows"
check "the versions table shows version 1 published" \
    grep -q '<td[^>]*>[^<]*\(<a [^>]*>\)\{0,1\}1\(</a>\)\{0,1\}</td>.*published' "$T/rows"
while read -r c v; do
	check "QA row '$c' says '$v'" grep -q ">$c<.*>$v<" "$T/rows"
done <"$T/checks"
check "the transmittance plot is an SVG image" \
    grep -q -e '<img[^>]*src="[^"]*\.svg"' -e '<svg' "$T/product.html"
svg=$(grep -o '<img[^>]*src="[^"]*\.svg"' "$T/product.html" | head -1 |
    sed 's|.*src="\([^"]*\)"|\1|')
if [ -n "$svg" ]; then
	case $svg in /*) svg=$base$svg ;; http*) ;; *) svg=$page/$svg ;; esac
	curl -s -o "$T/plot.svg" -w '%{http_code} %{content_type}' "$svg" \
	    >"$T/plot.code"
	check "the plot is served as SVG" grep -q '^200 image/svg+xml' "$T/plot.code"
	check "and is one" grep -q '<svg' "$T/plot.svg"
fi
# The same plots as 'transreg report' draws: the transmittance plot
# byte for byte, and a polar BTDF image for each of its polar plots.
tr --db "$db" report "$P" --out "$T/rep"
check "transreg report writes the plots" [ "$rc" -eq 0 -a -s "$T/rep/transmittance.svg" ]
check "the page's plot is the report's transmittance plot" \
    cmp -s "$T/plot.svg" "$T/rep/transmittance.svg"
npolar=0
for f in "$T"/rep/btdf-*.svg; do
	[ -f "$f" ] || continue
	case $f in *scale.svg) continue ;; esac
	npolar=$((npolar + 1))
	grep -q "<img[^>]*src=\"[^\"]*/$(basename "$f")\"" "$T/product.html" ||
	    echo "# no polar plot $(basename "$f") on the page"
done
check "the page shows all $npolar polar BTDF plots" [ "$npolar" -gt 0 -a \
    "$(grep -o '<img[^>]*src="[^"]*/btdf-[0-9]*-[0-9]*\.svg"' \
    "$T/product.html" | sort -u | wc -l)" -eq "$npolar" ]
# The maps beside them: one PNG image per incidence, the report's, and
# chromium fetched each (the server's access log says 200 for it).
nmap=0
for f in "$T"/rep/btdf-*.png; do
	[ -f "$f" ] || continue
	nmap=$((nmap + 1))
	grep -q "<img[^>]*class=\"map\"[^>]*src=\"[^\"]*/report/$(basename "$f")\"[^>]*alt=\"BTDF map, [^\"]" \
	    "$T/product.html" || echo "# no map $(basename "$f") on the page"
done
check "the page shows all $nmap BTDF maps, one per polar plot" [ "$nmap" -gt 0 -a \
    "$nmap" -eq "$npolar" -a "$(grep -o '<img[^>]*class="map"[^>]*src="[^"]*/btdf-[0-9]*-[0-9]*\.png"' \
    "$T/product.html" | sort -u | wc -l)" -eq "$nmap" ]
check "each with a link to its float map (EXR)" [ "$(grep -o 'href="[^"]*/report/btdf-[0-9]*-[0-9]*\.exr"' \
    "$T/product.html" | sort -u | wc -l)" -eq "$nmap" ]
check "chromium fetched every map" [ "$(grep -o "\"GET /products/$P/versions/1/report/btdf-[0-9]*-[0-9]*\.png\" 200 " \
    "$T/serve.err" | sort -u | wc -l)" -eq "$nmap" ]
while read -r f; do
	check "a download link for '$f'" \
	    grep -q "href=\"[^\"]*/versions/1/exports/$f\"" "$T/product.html"
done <"$T/formats"

# The screenshot: PNG signature, the window's size in the IHDR chunk,
# and well above a blank page of the same size rendered here too.
browse --screenshot="$T/product.png" --window-size=1280,2000 "$page" \
    >/dev/null
check "chromium saves a screenshot" [ "$?" -eq 0 -a -s "$T/product.png" ]
check "it is a PNG" [ "$(od -An -tx1 -N8 "$T/product.png" | command tr -d ' \n')" = \
    89504e470d0a1a0a ]
wh=$(od -An -tu1 -j16 -N8 "$T/product.png" | awk '{
	printf "%d %d", (($1 * 256 + $2) * 256 + $3) * 256 + $4,
	    (($5 * 256 + $6) * 256 + $7) * 256 + $8 }')
check "of 1280 x 2000 pixels" [ "$wh" = "1280 2000" ]
browse --screenshot="$T/blank.png" --window-size=1280,2000 about:blank \
    >/dev/null
size=$(wc -c <"$T/product.png")
blank=$(wc -c <"$T/blank.png")
check "not a blank page ($size bytes, blank $blank)" \
    [ "$blank" -gt 0 -a "$size" -gt $((4 * blank)) -a "$size" -gt 30000 ]
[ -n "${TR_SCREENSHOT_OUT:-}" ] && cp "$T/product.png" "$TR_SCREENSHOT_OUT"
# The plots and maps.  Headless chromium paints nothing when it scrolls
# to an anchor (a #plots screenshot is blank), so the whole page is taken
# in a tall window, in a fresh profile (no cached images), and its plots
# section cut out with oiiotool: for the example it starts some 2010 px
# down.  TR_SCREENSHOT_PLOTS_OUT=FILE copies the cut-out out
# (docs/catalog-product-plots.png is one).
if command -v oiiotool >/dev/null; then
	timeout 120 "$chrome" --headless --no-sandbox --disable-gpu \
	    --disable-dev-shm-usage --disable-background-networking \
	    --no-first-run --hide-scrollbars --user-data-dir="$T/chrome2" \
	    --screenshot="$T/full.png" --window-size=1280,8000 "$page" \
	    >/dev/null 2>>"$T/chrome.err"
	check "chromium saves a screenshot of the whole page" [ "$?" -eq 0 -a -s "$T/full.png" ]
	oiiotool "$T/full.png" --cut 1280x1400+0+2010 -o "$T/plots.png"
	browse --screenshot="$T/blank2.png" --window-size=1280,1400 about:blank \
	    >/dev/null
	size=$(wc -c <"$T/plots.png")
	blank=$(wc -c <"$T/blank2.png")
	check "its plots and maps are not blank ($size bytes, blank $blank)" \
	    [ "$blank" -gt 0 -a "$size" -gt $((10 * blank)) -a "$size" -gt 150000 ]
	[ -n "${TR_SCREENSHOT_PLOTS_OUT:-}" ] && cp "$T/plots.png" "$TR_SCREENSHOT_PLOTS_OUT"
else
	skip "its plots and maps are not blank" "oiiotool not installed (sh tools/deps.sh browser)"
fi

# Readable plots.  The tick labels are text: in the plots' SVG (the page
# shows them as images) and, on the compare page, in the DOM itself.  In
# the screenshots (decoded by OpenImageIO's oiiotool, read by
# plotshot.py) each plot's area is not uniform, and its tick labels are
# there as separate marks of text, each at least 7 px tall at 100 % zoom.
grep -q '>45°</text>' "$T/plot.svg" && grep -q '>0.10</text>' "$T/plot.svg"
check "the transmittance plot's SVG has its tick labels (45°, 0.10)" [ "$?" -eq 0 ]
curl -s -o "$T/polar.svg" "$base/products/$P/versions/1/report/btdf-0-0.svg"
check "a polar plot's SVG has its colour bar's ticks and unit" \
    sh -c "grep -q 'BTDF (sr⁻¹)' '$T/polar.svg' && [ \$(sed -n '/<linearGradient/,/<\/g>/p' '$T/polar.svg' | grep -c '>[0-9.]*</text>') -ge 4 ]"
bar=$(grep -o '<img[^>]*class="bar"[^>]*src="[^"]*"' "$T/product.html" | head -1 | sed 's|.*src="\([^"]*\)"|\1|')
curl -s -o "$T/bar.svg" "$base$bar"
check "the maps' colour bar is labelled: unit and ticks ($bar)" \
    sh -c "grep -q 'BTDF (sr⁻¹)' '$T/bar.svg' && [ \$(grep -c '>[0-9.]*</text>' '$T/bar.svg') -ge 4 ]"
if command -v oiiotool >/dev/null && command -v python3 >/dev/null; then
	oiiotool "$T/full.png" -o "$T/full.ppm"
	# The transmittance plot: an 860 px SVG in a figure of 876 white
	# pixels; y labels left of its frame, x labels below it.
	python3 "$TR_TEST_SRCDIR/cli/plotshot.py" "$T/full.ppm" 870 882 1 \
	    38,72,63,453 60,648,444,462 >"$T/shot1"
	check "the version page's transmittance plot is found in the screenshot" [ "$?" -eq 0 ]
	read -r _ _ _ _ _ _ std _ ny _ hy _ nx <"$T/shot1"
	check "its area is not uniform (std $std)" awk -v s="${std:-0}" 'BEGIN { exit !(s > 0.05) }'
	check "its y-axis tick labels are drawn: 7 of them ($ny), ${hy:-0} px tall" [ "${ny:-0}" -eq 7 -a "${hy:-0}" -ge 7 ]
	check "its x-axis tick labels are drawn: 7 of them ($nx)" [ "${nx:-0}" -eq 7 ]
	# The first polar plot: 600 px in a figure of 616; its colour bar's
	# tick labels right of the bar.
	python3 "$TR_TEST_SRCDIR/cli/plotshot.py" "$T/full.ppm" 610 622 1 \
	    514,572,112,428 0,1,0,1 >"$T/shot2"
	check "the first polar plot is found in the screenshot" [ "$?" -eq 0 ]
	read -r _ _ _ _ _ _ std _ ny _ hy _ <"$T/shot2"
	check "its area is not uniform (std $std)" awk -v s="${std:-0}" 'BEGIN { exit !(s > 0.05) }'
	check "its colour bar's tick labels are drawn: 5 ($ny), ${hy:-0} px tall" [ "${ny:-0}" -eq 5 -a "${hy:-0}" -ge 7 ]
else
	skip "the version page's plots in the screenshot" "oiiotool or python3 not installed (sh tools/deps.sh browser)"
fi

# The compare page, reached from the catalog's checkboxes.
check "the catalog offers each product for comparison" \
    grep -q "<input type=\"checkbox\" name=\"p\" value=\"$P@1\"" "$T/catalog.html"
cmp_url="$base/compare?p=$P@1&p=$H@1"
browse --dump-dom "$cmp_url" >"$T/compare.html"
check "chromium loads the compare page" [ "$?" -eq 0 -a -s "$T/compare.html" ]
check "its plot is in the DOM, with its tick labels" \
    sh -c "grep -q '<svg' '$T/compare.html' && grep -q '>45°</text>' '$T/compare.html' && grep -q '>0.10</text>' '$T/compare.html'"
check "and a legend entry per product" \
    sh -c "grep -q '>$P@1</text>' '$T/compare.html' && grep -q '>$H@1</text>' '$T/compare.html'"
browse --screenshot="$T/compare.png" --window-size=1200,1400 "$cmp_url" >/dev/null
check "chromium saves a screenshot of the compare page" [ "$?" -eq 0 -a -s "$T/compare.png" ]
[ -n "${TR_SCREENSHOT_COMPARE_OUT:-}" ] && cp "$T/compare.png" "$TR_SCREENSHOT_COMPARE_OUT"
if command -v oiiotool >/dev/null && command -v python3 >/dev/null; then
	oiiotool "$T/compare.png" -o "$T/compare.ppm"
	python3 "$TR_TEST_SRCDIR/cli/plotshot.py" "$T/compare.ppm" 850 870 1 \
	    30,64,55,445 52,640,436,454 >"$T/shot3"
	check "the compare plot is found in the screenshot" [ "$?" -eq 0 ]
	read -r _ _ _ _ _ _ std _ ny _ hy _ nx <"$T/shot3"
	check "its area is not uniform (std $std)" awk -v s="${std:-0}" 'BEGIN { exit !(s > 0.05) }'
	check "its y-axis tick labels are drawn: 6 or more ($ny), ${hy:-0} px tall" [ "${ny:-0}" -ge 6 -a "${hy:-0}" -ge 7 ]
	check "its x-axis tick labels are drawn: 7 of them ($nx)" [ "${nx:-0}" -eq 7 ]
else
	skip "the compare page's plot in the screenshot" "oiiotool or python3 not installed (sh tools/deps.sh browser)"
fi

stop
check "the server stops cleanly on SIGTERM" [ "$src" -eq 0 ]
finish
