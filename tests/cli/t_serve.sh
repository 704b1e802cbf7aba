# t_serve.sh - the registry server (transreg serve) on a loopback port,
# driven with curl: health, list and search (every filter, pagination,
# bad arguments), product and version detail, export downloads (bytes
# equal to 'transreg export', Content-Type, Content-Disposition, ETag =
# SHA-256, If-None-Match -> 304), the HTML catalog and product page
# (escaping, security headers, plots, the report's PNG and EXR maps
# byte for byte with their scales, download links), an upload with a
# manufacturer token -> a submitted version with its QA run -> approved
# by a reviewer -> visible to anonymous readers, and the refusals, each
# checking the HTTP status, the JSON error code and that the registry is
# unchanged (dbsum): no token, a revoked token, another manufacturer's
# product, a manufacturer approving, a reader fetching an unpublished
# version, oversized uploads, '../' and symlink tarballs, junk, SQL in
# search strings.  Then parallel downloads, a slow client cut off by the
# idle timeout, and a clean stop on SIGTERM.  docs/server.md.
. tests/cli/lib.sh
# The server's temporary upload directories in this test's own, so that
# counting them is not disturbed by other tests running beside it.
mkdir "$T/tmp"
TMPDIR=$T/tmp
export TMPDIR
db=$(newdb)
P=lumen-sandwich-70
spid=
spid2=
trap 'for p in $spid $spid2; do kill "$p" 2>/dev/null; wait "$p"; done;
    rm -rf "$T"' EXIT

# req [CURL-ARGS...] URL: body in $T/body, headers in $T/hdr, $code.
req() {
	rm -f "$T/body"
	code=$(curl -s -o "$T/body" -D "$T/hdr" -w '%{http_code}' \
	    --max-time 120 "$@")
}
# The value of header $1 of the last answer.
hdr() {
	sed -n "s/^$1: *//Ip" "$T/hdr" | command tr -d '\r' | head -n 1
}
ecode() { jq -r '.error.code' "$T/body" 2>/dev/null; }
# refused NAME STATUS CODE: the last answer was STATUS with JSON error
# CODE, and the registry is as it was ($before).
refused() {
	check "$1: HTTP $2" [ "$code" = "$2" ]
	check "$1: error code $3" [ "$(ecode)" = "$3" ]
	check "$1: registry unchanged" [ "$(dbsum "$db")" = "$before" ]
}

tr --db "$db" init
tr --db "$db" token create --role reviewer --name rev-anna
REV=$(cat "$T/out")
tr --db "$db" token create --role manufacturer --manufacturer lumen-panels \
    --name lumen-lab
MFR=$(cat "$T/out")
tr --db "$db" token create --role manufacturer --manufacturer other-co \
    --name other-lab
OTH=$(cat "$T/out")
tr --db "$db" token create --role manufacturer --manufacturer lumen-panels \
    --name lumen-old
GONE=$(cat "$T/out")
tr --db "$db" token revoke lumen-old
check "tokens for the test" [ "$rc" -eq 0 -a -n "$REV" -a -n "$MFR" -a -n "$OTH" ]
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" review approve "$P@1" --reason "published for the server test"
check "the example is published" [ "$rc" -eq 0 ]

# A product whose name is HTML, published too.
H=html-name-panel
mkdir "$T/hx"
cp -R "$EX"/. "$T/hx"
sed -e "s/\"$P\"/\"$H\"/" \
    -e 's|"Lumen Sandwich 70 (synthetic)"|"Panel <b>bold</b> \& <script>alert(1)</script>"|' \
    "$EX/manifest.json" >"$T/hx/manifest.json"
tr --db "$db" submit "$T/hx/manifest.json"
tr --db "$db" review approve "$H@1" --reason "published for the server test"
check "a product named in HTML is published" [ "$rc" -eq 0 ]

# What the answers must say, from the CLI.
tr --db "$db" check "$P" --json
VERDICT=$(jq -r '.verdict' "$T/out")
T0=$(jq -r '.derived.t_normal.value' "$T/out")
TDD=$(jq -r '.derived.t_dd.value' "$T/out")
jq -r '.results[].check' "$T/out" >"$T/checks"
check "QA verdict and T(0) from the CLI" [ -n "$VERDICT" -a "$T0" != null ]
tr --db "$db" export --list
awk '{ print $1 }' "$T/out" >"$T/formats"
NFMT=$(wc -l <"$T/formats")

"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 3 \
    --max-upload 1000000 --timeout 10 >"$T/serve.out" 2>"$T/serve.err" &
spid=$!
wait_listen "$T/serve.out" "$spid"
check "serve announces its ephemeral port" [ -n "$B" ]
if [ -z "$B" ]; then
	sed 's/^/# /' "$T/serve.err"
	finish
fi
A=$B/api/v1

# ---- options ----
port=${B##*:}
tr --db "$db" serve --listen "127.0.0.1:$port"
check "a port in use: exit 1" [ "$rc" -eq 1 ]
check "saying so" grep -q "cannot listen on 127.0.0.1:$port" "$T/err"
tr --db "$T/none.db" serve --listen 127.0.0.1:0
check "a missing registry: exit 1, nothing listens" [ "$rc" -eq 1 -a ! -s "$T/out" ]
for bad in "--threads 0" "--threads 65" "--listen 127.0.0.1" "--listen 127.0.0.1:70000" \
    "--listen localhost:0" "--max-upload 10" "--timeout 0" "extra"; do
	# shellcheck disable=SC2086
	tr --db "$db" serve $bad
	check "serve $bad: usage error" [ "$rc" -eq 2 ]
done

# ---- reads ----
req "$A/health"
check "health" [ "$code" = 200 -a "$(jq -r .status "$T/body")" = ok ]
check "JSON is application/json" [ "$(hdr Content-Type)" = application/json ]
check "security headers: CSP" [ "$(hdr Content-Security-Policy)" = "default-src 'none'; img-src 'self'; style-src 'self'" ]
check "security headers: nosniff" [ "$(hdr X-Content-Type-Options)" = nosniff ]

req "$A/products"
check "list: 200" [ "$code" = 200 ]
check "list: both published products" [ "$(jq -r '[.products[].product] | join(" ")' "$T/body")" = "$H $P" ]
check "list: total" [ "$(jq -r .total "$T/body")" = 2 ]
check "list: QA verdict and T(0) as the CLI computes them" [ "$(jq -r ".products[] | select(.product == \"$P\") | \"\(.qa) \(.t0) \(.tdd)\"" "$T/body")" = "$VERDICT $T0 $TDD" ]

count() { req "$A/products?$1"; jq -r .total "$T/body"; }
check "search q (case-insensitive)" [ "$(count 'q=SANDWICH')" = 1 ]
check "search q in the manufacturer's name" [ "$(count 'q=lumen%20panels')" = 2 ]
check "search q, no match" [ "$(count 'q=zebra')" = 0 ]
check "search manufacturer" [ "$(count 'manufacturer=lumen-panels')" = 2 ]
check "search manufacturer, other" [ "$(count 'manufacturer=other-co')" = 0 ]
check "search type" [ "$(count 'type=translucent-panel')" = 2 ]
lo=$(awk "BEGIN { print $T0 - 0.01 }")
hi=$(awk "BEGIN { print $T0 + 0.01 }")
check "search T(0) range around T(0)" [ "$(count "t0_min=$lo&t0_max=$hi")" = 2 ]
check "search T(0) range above it" [ "$(count "t0_min=$hi")" = 0 ]
check "search T(0) range below it" [ "$(count "t0_max=$lo")" = 0 ]
lo=$(awk "BEGIN { print $TDD - 0.01 }")
check "search T_dd range" [ "$(count "tdd_min=$lo&tdd_max=1")" = 2 ]
check "search QA verdict" [ "$(count "qa=$VERDICT")" = 2 ]
check "search QA verdict, other" [ "$(count 'qa=none')" = 0 ]
req "$A/products?limit=1"
check "page 1 of 1 row" [ "$(jq -r '"\(.total) \(.products | length) \(.products[0].product)"' "$T/body")" = "2 1 $H" ]
req "$A/products?limit=1&offset=1"
check "page 2 of 1 row" [ "$(jq -r '"\(.total) \(.products | length) \(.products[0].product)"' "$T/body")" = "2 1 $P" ]
for bad in limit=0 limit=101 offset=-1 t0_min=abc t0_max=nan tdd_min=1.5 \
    t0_min=0.6\&t0_max=0.5 qa=great q=$(printf 'a%.0s' $(seq 201)); do
	req "$A/products?$bad"
	check "search ${bad%%=*}: bad value is 400 bad_request" [ "$code" = 400 -a "$(ecode)" = bad_request ]
done

before=$(dbsum "$db")
for q in "%27%20OR%201%3D1%20--" "x%27%3B%20DROP%20TABLE%20product%3B%20--" \
    "%25" "_" "%5C" "%22%29%20UNION%20SELECT%20token_hash%20FROM%20access_token%20--"; do
	req "$A/products?q=$q"
	check "SQL-looking search '$q' matches nothing" [ "$code" = 200 -a "$(jq -r .total "$T/body")" = 0 ]
done
check "SQL-looking searches leave the registry unchanged" [ "$(dbsum "$db")" = "$before" ]
check "and every product is still listed" [ "$(count '')" = 2 ]

req "$A/products/$P"
check "product: 200" [ "$code" = 200 ]
check "product: versions" [ "$(jq -r '[.versions[].version] | join(",")' "$T/body")" = 1 ]
check "product: manufacturer" [ "$(jq -r .manufacturer.slug "$T/body")" = lumen-panels ]
req "$A/products/$P/versions/1"
check "version: 200" [ "$code" = 200 ]
check "version: status" [ "$(jq -r .status "$T/body")" = published ]
check "version: QA run as the CLI's" [ "$(jq -r .qa.verdict "$T/body")" = "$VERDICT" ]
check "version: derived T(0) as the CLI's" [ "$(jq -r .derived.t_normal.value "$T/body")" = "$T0" ]
check "version: provenance of the measurements" [ "$(jq -r '.measurements[0].provenance.lab' "$T/body")" != null ]
check "version: one export link per format" [ "$(jq -r '.exports | length' "$T/body")" = "$NFMT" ]
check "version: each export says what it is for" [ "$(jq -r '[.exports[] | select(.use | length > 20)] | length' "$T/body")" = "$NFMT" ]
check "version: the review history" [ "$(jq -r '.review_events[0].to' "$T/body")" = published ]
req "$B/products/$P/versions/1"
check "version page: the downloads table has a 'Use it for' column" \
    grep -q '<th>Format</th><th>What</th><th>Use it for</th>' "$T/body"
check "and transdata's row says it is for annual simulations" grep -q \
    'Radiance daylight simulations, annual ones (daylight autonomy)' "$T/body"
req "$A/products/nope"
check "unknown product: 404 not_found" [ "$code" = 404 -a "$(ecode)" = not_found ]
req "$A/products/$P/versions/9"
check "unknown version: 404 not_found" [ "$code" = 404 -a "$(ecode)" = not_found ]
req "$A/products/$P/versions/x1"
check "a version that is not a number: 404" [ "$code" = 404 ]
req "$A/nothing/here"
check "unknown route: 404 not_found" [ "$code" = 404 -a "$(ecode)" = not_found ]
req -X DELETE "$A/products"
check "DELETE: 405 method_not_allowed" [ "$code" = 405 -a "$(ecode)" = method_not_allowed ]
check "405 says what is allowed" [ "$(hdr Allow)" = "GET, HEAD" ]
req -X POST -d x "$A/products/$P"
check "POST to a read route: 405" [ "$code" = 405 ]

# ---- downloads: the bytes of 'transreg export' ----
mkdir "$T/exp"
while read -r f; do
	tr --db "$db" export "$P@1" --format "$f" --out "$T/exp/$f"
	req "$A/products/$P/versions/1/exports/$f"
	check "download $f: 200" [ "$code" = 200 ]
	nf=$(ls "$T/exp/$f" | wc -l)
	if [ "$nf" -eq 1 ]; then
		file=$(ls "$T/exp/$f")
		check "download $f: bytes equal to transreg export" cmp -s "$T/body" "$T/exp/$f/$file"
		check "download $f: file name" [ "$(hdr Content-Disposition)" = "attachment; filename=\"$file\"" ]
	else
		mkdir "$T/x-$f"
		tar xzf "$T/body" -C "$T/x-$f"
		same=1
		for g in "$T/exp/$f"/*; do
			cmp -s "$g" "$T/x-$f/${g##*/}" || same=0
		done
		check "download $f: a .tar.gz of the $nf files of transreg export" [ "$same" = 1 -a "$(ls "$T/x-$f" | wc -l)" -eq "$nf" ]
		check "download $f: file name" [ "$(hdr Content-Disposition)" = "attachment; filename=\"$P-v1-$f.tar.gz\"" ]
	fi
	sum=$(sha256sum "$T/body" | cut -d' ' -f1)
	check "download $f: ETag is the SHA-256" [ "$(hdr ETag)" = "\"$sum\"" ]
	case $f in
	bsdf-xml|bsdf-ttree) want=application/xml ;;
	json) want=application/json ;;
	bundle|transdata|scene) want=application/gzip ;;
	*) want=text/plain ;;
	esac
	check "download $f: Content-Type $want" [ "$(hdr Content-Type)" = "$want" ]
	req -H "If-None-Match: \"$sum\"" "$A/products/$P/versions/1/exports/$f"
	check "download $f: If-None-Match gives 304, no body" [ "$code" = 304 -a ! -s "$T/body" ]
done <"$T/formats"
# The -1/+1 sigma variants: linked from the version page, served at
# exports/FORMAT-low|-high, the bytes of 'transreg export --variant', the
# variant in the file names.
req "$B/products/$P/versions/1"
sed 's|</tr>|&\n|g' "$T/body" | sed -n 's|.*/exports/\([a-z-]*\)-low" title="the -1 sigma materials">low</a> <a href="[^"]*/exports/\([a-z-]*\)-high".*|\1 \2|p' >"$T/vlinks"
check "version page: low and high links for the six formats with variants" \
    [ "$(awk '$1 == $2 { print $1 }' "$T/vlinks" | paste -sd ' ' -)" = \
    "bsdf-xml bsdf-ttree trans-normal trans-diffuse transdata scene" ]
for f in transdata bsdf-ttree; do
	for v in low high; do
		tr --db "$db" export "$P@1" --variant $v --format "$f" \
		    --out "$T/exp/$f-$v"
		req "$A/products/$P/versions/1/exports/$f-$v"
		check "download $f-$v: 200" [ "$code" = 200 ]
		if [ "$f" = transdata ]; then
			check "download $f-$v: file name" [ "$(hdr \
			    Content-Disposition)" = "attachment; filename=\"$P-v1-$v-$f.tar.gz\"" ]
			mkdir "$T/x-$f-$v"
			tar xzf "$T/body" -C "$T/x-$f-$v"
			same=1
			for g in "$T/exp/$f-$v"/*; do
				cmp -s "$g" "$T/x-$f-$v/${g##*/}" || same=0
			done
			check "download $f-$v: the files of transreg export --variant $v ($P-v1-$v-transdata.*)" \
			    [ "$same" = 1 -a "$(ls "$T/x-$f-$v" | wc -l)" -eq 3 -a \
			    -f "$T/x-$f-$v/$P-v1-$v-transdata.dat" ]
		else
			check "download $f-$v: file name" [ "$(hdr \
			    Content-Disposition)" = "attachment; filename=\"$P-v1-$v-ttree.xml\"" ]
			check "download $f-$v: bytes of transreg export --variant $v" \
			    cmp -s "$T/body" "$T/exp/$f-$v/$P-v1-$v-ttree.xml"
		fi
	done
done
check "the low and high transdata differ" sh -c "! cmp -s '$T/exp/transdata-low/$P-v1-low-transdata.rad' '$T/exp/transdata-high/$P-v1-high-transdata.rad'"
tr --db "$db" export --verify "$T/x-transdata-low/$P-v1-low-transdata.rad"
check "a downloaded variant file is a recorded export" [ "$rc" -eq 0 ]
req "$A/products/$P/versions/1"
check "version JSON: each format with variants links them" [ "$(jq -r \
    '[.exports[] | select(.variants) | .format + "=" + (.variants.low | sub(".*/"; "")) + "," + (.variants.high | sub(".*/"; ""))] | join(" ")' "$T/body")" = \
    "bsdf-xml=bsdf-xml-low,bsdf-xml-high bsdf-ttree=bsdf-ttree-low,bsdf-ttree-high trans-normal=trans-normal-low,trans-normal-high trans-diffuse=trans-diffuse-low,trans-diffuse-high transdata=transdata-low,transdata-high scene=scene-low,scene-high" ]
req "$A/products/$P/versions/1/exports/json-low"
check "json-low: 404, json has no variant" [ "$code" = 404 -a "$(ecode)" = not_found ]

jsum=$(sha256sum "$T/exp/json/$P-v1.json" | cut -d' ' -f1)
req -I "$A/products/$P/versions/1/exports/json"
check "HEAD: the download's headers (ETag, length)" [ "$code" = 200 -a "$(hdr ETag)" = "\"$jsum\"" -a "$(hdr Content-Length)" = "$(wc -c <"$T/exp/json/$P-v1.json" | command tr -d ' ')" ]
check "HEAD: nothing after the headers" cmp -s "$T/body" "$T/hdr"
req -H 'If-None-Match: "0000"' "$A/products/$P/versions/1/exports/json"
check "another ETag: 200" [ "$code" = 200 ]
tr --db "$db" export --verify "$T/body"
check "a downloaded file is a recorded export" [ "$rc" -eq 0 ]
# Alternating formats on one connection (one worker, which keeps its
# recent downloads): every answer the bytes of transreg export, the
# same format the same ETag each time.
U=$A/products/$P/versions/1/exports
tn=$(ls "$T/exp/trans-normal")
alt=$(curl -s -o "$T/a1" -D "$T/h1" -w '%{http_code} ' "$U/json" \
    --next -s -o "$T/a2" -D "$T/h2" -w '%{http_code} ' "$U/trans-normal" \
    --next -s -o "$T/a3" -D "$T/h3" -w '%{http_code} ' "$U/json" \
    --next -s -o "$T/a4" -D "$T/h4" -w '%{http_code} ' "$U/bsdf-xml" \
    --next -s -o "$T/a5" -D "$T/h5" -w '%{http_code} ' "$U/json" \
    --next -s -o "$T/a6" -D "$T/h6" -w '%{http_code}' "$U/trans-normal")
check "alternating downloads on one connection: all 200" [ "$alt" = "200 200 200 200 200 200" ]
et() { sed -n 's/^etag: *//Ip' "$1" | command tr -d '\r'; }
same=1
for k in 1 3 5; do cmp -s "$T/a$k" "$T/exp/json/$P-v1.json" || same=0; done
for k in 2 6; do cmp -s "$T/a$k" "$T/exp/trans-normal/$tn" || same=0; done
cmp -s "$T/a4" "$T/exp/bsdf-xml/$(ls "$T/exp/bsdf-xml")" || same=0
check "alternating downloads: the bytes of transreg export each time" [ "$same" = 1 ]
tsum=$(sha256sum "$T/exp/trans-normal/$tn" | cut -d' ' -f1)
check "alternating downloads: the same ETags each time" [ "$(et "$T/h1")" = "\"$jsum\"" -a \
    "$(et "$T/h3")" = "\"$jsum\"" -a "$(et "$T/h5")" = "\"$jsum\"" -a \
    "$(et "$T/h2")" = "\"$tsum\"" -a "$(et "$T/h6")" = "\"$tsum\"" ]
req "$A/products/$P/versions/1/exports/gif"
check "unknown format: 404" [ "$code" = 404 -a "$(ecode)" = not_found ]

# ---- HTML ----
req "$B/"
check "catalog: 200 text/html" [ "$code" = 200 -a "$(hdr Content-Type)" = "text/html; charset=utf-8" ]
check "catalog: CSP" [ "$(hdr Content-Security-Policy)" = "default-src 'none'; img-src 'self'; style-src 'self'" ]
check "catalog: links the product" grep -q "href=\"/products/$P\"" "$T/body"
check "catalog: a search form (GET)" grep -q '<form class="search" method="get" action="/">' "$T/body"
check "catalog: HTML in a name is escaped" grep -q 'Panel &lt;b&gt;bold&lt;/b&gt; &amp; &lt;script&gt;alert(1)&lt;/script&gt;' "$T/body"
check "catalog: no markup from a name" [ "$(grep -c '<script>\|<b>bold' "$T/body")" = 0 ]
check "catalog: no JavaScript at all" [ "$(grep -ci '<script' "$T/body")" = 0 ]
check "catalog: a compare form around the results" grep -q '<form method="get" action="/compare">' "$T/body"
check "catalog: a checkbox per product, naming its version" grep -q "<input type=\"checkbox\" name=\"p\" value=\"$P@1\"" "$T/body"
req "$B/compare?p=$P@1&p=$H"
check "compare page: 200 text/html" [ "$code" = 200 -a "$(hdr Content-Type)" = "text/html; charset=utf-8" ]
check "compare page: one inline SVG plot" [ "$(grep -c '<svg ' "$T/body")" = 1 ]
check "compare page: its tick labels" sh -c "grep -q '>45°</text>' '$T/body' && grep -q '>0.10</text>' '$T/body'"
check "compare page: a legend entry per product" sh -c "grep -q '>$P@1</text>' '$T/body' && grep -q '>$H@1</text>' '$T/body'"
check "compare page: a line per product" [ "$(grep -c '<path fill="none" stroke="#[0-9a-f]*" stroke-width="2" stroke-linejoin' "$T/body")" = 2 ]
check "compare page: the HTML name escaped" grep -q 'Panel &lt;b&gt;bold&lt;/b&gt;' "$T/body"
check "compare page: no markup from it" [ "$(grep -c '<script\|<b>bold' "$T/body")" = 0 ]
check "compare page: T_dd of the example as the CLI" grep -q "<td class=\"num\">$(printf '%.4f' "$TDD")</td>" "$T/body"
req "$B/compare"
check "compare page without products: 400" [ "$code" = 400 ]
req "$B/compare?p=$P&p=$P&p=$P&p=$P&p=$P&p=$P&p=$P&p=$P&p=$P"
check "compare page with 9 products: 400" [ "$code" = 400 ]
req "$B/compare?p=$P@1&p=nosuch"
check "compare page with a missing product: 404" [ "$code" = 404 ]
req "$B/compare?p=$P@x"
check "compare page with a bad version: 400" [ "$code" = 400 ]
req "$B/?q=%3Cscript%3E%22x"
check "catalog: the query text is escaped in the form" grep -q 'value="&lt;script&gt;&quot;x"' "$T/body"
check "catalog: and filters" grep -q '0 products' "$T/body"
req "$B/?t0_min=bogus"
check "catalog: a bad filter is 400" [ "$code" = 400 ]
req "$B/products/$H"
check "product page of the HTML name: escaped" grep -q '<h1>Panel &lt;b&gt;bold&lt;/b&gt; &amp; &lt;script&gt;alert(1)&lt;/script&gt;</h1>' "$T/body"
# The product page (all versions, the latest one's summary) is not the
# version page (the full record of one version).
req "$B/products/$P"
cp "$T/body" "$T/prodpage"
check "product page: 200" [ "$code" = 200 ]
check "product page: the latest version's summary" grep -q '<h2 id="latest">Latest version: summary</h2>' "$T/prodpage"
check "product page: its T(0) and T_dd as the CLI derives them" sh -c "grep -q '<dt>T(0)</dt><dd>$(printf '%.4f' "$T0")</dd>' '$T/prodpage' && grep -q '<dt>T<sub>dd</sub></dt><dd>$(printf '%.4f' "$TDD")</dd>' '$T/prodpage'"
check "product page: its QA verdict" grep -q "<dt>QA</dt><dd><span class=\"verdict v-$VERDICT\">$VERDICT</span>" "$T/prodpage"
check "product page: the versions table" grep -q '<h2 id="versions">Versions</h2>' "$T/prodpage"
check "product page: a link to the latest version's page" grep -q "<a class=\"latest\" href=\"/products/$P/versions/1\">" "$T/prodpage"
check "product page: no plots or downloads (they are the version's)" [ "$(grep -c 'id="plots"\|id="downloads"' "$T/prodpage")" = 0 ]
req "$B/products/$P/versions/1"
check "version page: 200" [ "$code" = 200 ]
check "the product page and the latest version's page differ" sh -c "! cmp -s '$T/prodpage' '$T/body'"
check "product page: versions table" grep -q '<h2 id="versions">Versions</h2>' "$T/body"
check "product page: provenance" grep -q '<h2 id="provenance">Provenance</h2>' "$T/body"
ok_checks=1
while read -r c; do grep -q "<tr><td>$c</td>" "$T/body" || ok_checks=0; done <"$T/checks"
check "product page: a QA row per check" [ "$ok_checks" = 1 ]
check "product page: the transmittance plot" grep -q "src=\"/products/$P/versions/1/report/transmittance.svg\"" "$T/body"
check "product page: polar BTDF plots" grep -q "src=\"/products/$P/versions/1/report/btdf-0-0.svg\"" "$T/body"
ok_links=1
while read -r f; do grep -q "href=\"/api/v1/products/$P/versions/1/exports/$f\"" "$T/body" || ok_links=0; done <"$T/formats"
check "product page: a download link per export format" [ "$ok_links" = 1 ]
# The downloads table gives each download's size: the bytes a GET of it
# returns, and the same number in KiB/MiB as people read it.
sed 's|</tr>|&\n|g' "$T/body" | sed -n 's|.*/exports/\([a-z-]*\)">.*data-bytes="\([0-9]*\)" title="[0-9]* bytes">\([^<]*\)<.*|\1 \2 \3|p' >"$T/sizes"
check "downloads: a size per format" [ "$(wc -l <"$T/sizes")" = "$NFMT" ]
ok_sizes=1
while read -r f n human; do
	got=$(curl -s -o /dev/null -w '%{size_download}' --max-time 120 "$A/products/$P/versions/1/exports/$f")
	[ "$got" = "$n" ] || { ok_sizes=0; echo "# $f: table $n, download $got"; }
	want=$(awk -v n="$n" 'BEGIN { if (n < 1024) printf "%d bytes", n; else if (n < 1048576) printf "%.1f KiB", n / 1024; else printf "%.1f MiB", n / 1048576 }')
	[ "$human" = "$want" ] || { ok_sizes=0; echo "# $f: '$human', want '$want'"; }
done <"$T/sizes"
check "downloads: each size is the download's byte count, and readable" [ "$ok_sizes" = 1 ]
req "$B/products/$P/versions/1/report/transmittance.svg"
check "plot: image/svg+xml" [ "$code" = 200 -a "$(hdr Content-Type)" = image/svg+xml ]
check "plot: an SVG document" grep -q '<svg' "$T/body"
req "$B/products/$P/versions/1/report/qa.md"
check "report files other than plots and maps: 404" [ "$code" = 404 ]
req "$B/products/$P/versions/1/report/index.html"
check "the report's index.html: 404" [ "$code" = 404 ]
req "$B/products/$P/versions/1/report/btdf-99-0.png"
check "a map the report does not have: 404" [ "$code" = 404 ]

# The maps: the PNG and EXR of 'transreg report', byte for byte, each
# on the page beside its polar plot with the scale qa.md states.
tr --db "$db" report "$P@1" --out "$T/rep"
check "transreg report writes the maps" [ "$rc" -eq 0 -a -s "$T/rep/btdf-0-0.png" -a -s "$T/rep/btdf-0-0.exr" ]
req "$B/products/$P/versions/1/report/btdf-0-0.png"
check "map: 200 image/png" [ "$code" = 200 -a "$(hdr Content-Type)" = image/png ]
check "map: the PNG signature" [ "$(od -An -tx1 -N8 "$T/body" | command tr -d ' \n')" = 89504e470d0a1a0a ]
check "map: the bytes of transreg report" cmp -s "$T/body" "$T/rep/btdf-0-0.png"
sum=$(sha256sum "$T/body" | cut -d' ' -f1)
check "map: ETag is the SHA-256" [ "$(hdr ETag)" = "\"$sum\"" ]
req -H "If-None-Match: \"$sum\"" "$B/products/$P/versions/1/report/btdf-0-0.png"
check "map: If-None-Match gives 304, no body" [ "$code" = 304 -a ! -s "$T/body" ]
req "$B/products/$P/versions/1/report/btdf-0-0.exr"
check "float map: 200 image/x-exr" [ "$code" = 200 -a "$(hdr Content-Type)" = image/x-exr ]
check "float map: the OpenEXR magic number" [ "$(od -An -tx1 -N4 "$T/body" | command tr -d ' \n')" = 762f3101 ]
check "float map: the bytes of transreg report" cmp -s "$T/body" "$T/rep/btdf-0-0.exr"
same=1
for f in "$T"/rep/btdf-*.png "$T"/rep/btdf-*.exr; do
	curl -s -o "$T/m" "$B/products/$P/versions/1/report/${f##*/}"
	cmp -s "$T/m" "$f" || { same=0; echo "# ${f##*/} differs"; }
done
check "every map served equals the report's" [ "$same" = 1 ]
req "$B/products/$P/versions/1"
sed -n 's/^- set \([0-9]*\), \(.*\): \[\(btdf-[^]]*\.png\)\].*(colour bar \(.*\)), \[\(btdf-[^]]*\.exr\)\].*/\1|\2|\3|\4|\5/p' \
    "$T/rep/qa.md" >"$T/maps"
nmaps=0
onpage=0
while IFS='|' read -r set cap png scale exr; do
	nmaps=$((nmaps + 1))
	grep "<img class=\"map\"[^>]* src=\"/products/$P/versions/1/report/$png\" alt=\"BTDF map, $cap\">" "$T/body" |
	    grep -F "set $set, $cap<br><span class=\"scale\">scale: $scale</span>" |
	    grep -qF "href=\"/products/$P/versions/1/report/$exr\">float map (EXR)</a>" &&
	    onpage=$((onpage + 1))
done <"$T/maps"
check "qa.md lists the maps ($nmaps)" [ "$nmaps" -gt 0 -a "$nmaps" = "$(ls "$T"/rep/btdf-*.png | wc -l)" ]
check "the page shows each map with qa.md's scale and its EXR link" [ "$onpage" = "$nmaps" ]
check "the page has one map image per polar plot" [ "$(grep -o '<img class="map"' "$T/body" | wc -l)" = "$(grep -o '<img class="polar"' "$T/body" | wc -l)" ]
req "$B/static/style.css"
check "style sheet" [ "$code" = 200 -a "$(hdr Content-Type)" = "text/css; charset=utf-8" ]
req "$B/products/nope"
check "unknown product page: 404" [ "$code" = 404 ]

# ---- uploads ----
mkdir "$T/up"
cp -R "$EX"/. "$T/up"
(cd "$T/up" && tar czf "$T/up.tgz" .)
post() {	# post TOKEN FILE [CURL-ARGS...]
	tok=$1; file=$2; shift 2
	if [ -n "$tok" ]; then
		req -H "Authorization: Bearer $tok" -H 'Content-Type: application/gzip' \
		    --data-binary "@$file" "$@" "$A/submissions"
	else
		req -H 'Content-Type: application/gzip' --data-binary "@$file" \
		    "$@" "$A/submissions"
	fi
}
before=$(dbsum "$db")
post "" "$T/up.tgz"
refused "upload without a token" 401 unauthorized
check "401 carries WWW-Authenticate: Bearer" [ "$(hdr WWW-Authenticate | cut -c1-6)" = Bearer ]
post "$GONE" "$T/up.tgz"
refused "upload with a revoked token" 401 unauthorized
post "trg_not-a-token" "$T/up.tgz"
refused "upload with a malformed token" 401 unauthorized
post "$REV" "$T/up.tgz"
refused "upload with a reviewer token" 403 forbidden
post "$OTH" "$T/up.tgz"
refused "upload of another manufacturer's product" 403 forbidden
mkdir "$T/om"
cp -R "$EX"/. "$T/om"
sed 's/"slug": "lumen-panels"/"slug": "other-co"/' "$EX/manifest.json" >"$T/om/manifest.json"
(cd "$T/om" && tar czf "$T/othermfr.tgz" .)
post "$OTH" "$T/othermfr.tgz"
refused "a new version of another manufacturer's product, claimed as one's own" 403 forbidden
head -c 1500000 /dev/urandom >"$T/big"
post "$MFR" "$T/big"
refused "oversized upload (Content-Length)" 413 payload_too_large
post "$MFR" "$T/big" -H 'Transfer-Encoding: chunked'
refused "oversized upload (chunked)" 413 payload_too_large
mkdir -p "$T/dd/in"
cp -R "$EX"/. "$T/dd/in"
echo evil >"$T/dd/evil.txt"
(cd "$T/dd/in" && tar czPf "$T/dotdot.tgz" 2>/dev/null manifest.json btdf brdf sphere.csv ../evil.txt)
check "the ../ tarball holds ../evil.txt" sh -c "tar tzf '$T/dotdot.tgz' 2>/dev/null | grep -qx '../evil.txt'"
post "$MFR" "$T/dotdot.tgz"
refused "a tarball with ../ paths" 422 invalid_submission
check "the refusal names the entry" grep -q 'evil.txt' "$T/body"
mkdir "$T/sl"
cp -R "$EX"/. "$T/sl"
ln -s /etc/passwd "$T/sl/sphere-link.csv"
(cd "$T/sl" && tar czf "$T/symlink.tgz" .)
post "$MFR" "$T/symlink.tgz"
refused "a tarball with a symlink" 422 invalid_submission
head -c 5000 /dev/urandom >"$T/junk"
post "$MFR" "$T/junk"
refused "a body that is no tarball" 422 invalid_submission
mkdir "$T/nm"
cp -R "$EX"/btdf "$T/nm"
(cd "$T/nm" && tar czf "$T/nomanifest.tgz" .)
post "$MFR" "$T/nomanifest.tgz"
refused "a tarball without manifest.json" 422 invalid_submission
mkdir "$T/bm"
cp -R "$EX"/. "$T/bm"
sed 's/"slug": "lumen-sandwich-70"/"slug": "lumen-sandwich-70",,/' "$EX/manifest.json" >"$T/bm/manifest.json"
(cd "$T/bm" && tar czf "$T/badmanifest.tgz" .)
post "$MFR" "$T/badmanifest.tgz"
refused "a manifest with an error" 422 invalid_submission
check "the error names manifest.json:line:col" sh -c "jq -r .error.message '$T/body' | grep -q '^manifest.json:[0-9]*:[0-9]*: '"
post "$MFR" /dev/null
refused "an empty body" 400 bad_request
req -H "Authorization: Bearer $MFR" -H 'Content-Type: text/plain' --data-binary "@$T/up.tgz" "$A/submissions"
refused "a body that is not gzip" 415 unsupported_media_type

qa_runs=$(dbsql "$db" 'SELECT count(*) FROM qa_run')
post "$MFR" "$T/up.tgz"
check "upload with the manufacturer's token: 201" [ "$code" = 201 ]
check "answers the new version" [ "$(jq -r '"\(.product)@\(.version) \(.status)"' "$T/body")" = "$P@2 submitted" ]
check "Location names it" [ "$(hdr Location)" = "/api/v1/products/$P/versions/2" ]
check "QA ran as after transreg submit" [ "$(jq -r .qa.verdict "$T/body")" = "$VERDICT" ]
check "the QA run is stored" [ "$(dbsql "$db" 'SELECT count(*) FROM qa_run')" = $((qa_runs + 1)) ]
check "the version is submitted" [ "$(dbsql "$db" "SELECT v.status FROM product_version v JOIN product p ON p.id = v.product_id WHERE p.slug = '$P' AND v.version = 2")" = submitted ]
check "audited under the token's label" [ "$(dbsql "$db" "SELECT count(*) FROM audit_log WHERE actor = 'lumen-lab' AND target = '$P@2'")" -ge 2 ]
check "no upload directory is left behind" [ "$(ls "$TMPDIR" | grep -c '^transreg-upload-')" = 0 ]

before=$(dbsum "$db")
req "$A/products/$P/versions/2"
refused "a reader fetching the unpublished version" 404 not_found
req "$A/products/$P/versions/2/exports/json"
refused "a reader downloading the unpublished version" 404 not_found
req "$A/products/$P"
check "a reader sees only the published version" [ "$(jq -r '[.versions[].version] | join(",")' "$T/body")" = 1 ]
req "$A/products?q=sandwich"
check "the list shows readers version 1" [ "$(jq -r '.products[0].version' "$T/body")" = 1 ]
req "$B/products/$P/versions/2"
check "the unpublished page is 404" [ "$code" = 404 ]
req -H "Authorization: Bearer $OTH" "$A/products/$P/versions/2"
refused "another manufacturer fetching it" 404 not_found
req -H "Authorization: Bearer $MFR" "$A/products/$P/versions/2"
check "its manufacturer sees it" [ "$code" = 200 -a "$(jq -r .status "$T/body")" = submitted ]
# The plots of a version are kept per worker thread; on one connection
# (one worker), the owner's fetch must not let a reader see them.
U2=$B/products/$P/versions/2/report/transmittance.svg
both=$(curl -s -o /dev/null -w '%{http_code} ' -H "Authorization: Bearer $MFR" \
    "$U2" --next -s -o /dev/null -w '%{http_code}' "$U2")
check "unpublished plots: the owner 200, then a reader 404 on the same connection" [ "$both" = "200 404" ]
U2=$B/products/$P/versions/2/report/btdf-0-0.png
both=$(curl -s -o /dev/null -w '%{http_code} ' -H "Authorization: Bearer $MFR" \
    "$U2" --next -s -o "$T/body" -w '%{http_code}' "$U2")
check "unpublished map: the owner 200, then a reader 404 on the same connection" [ "$both" = "200 404" ]
check "and the reader gets no PNG" [ "$(od -An -tx1 -N4 "$T/body" | command tr -d ' \n')" != 89504e47 ]
req "$B/products/$P/versions/2/report/btdf-0-0.exr"
check "unpublished float map: a reader 404" [ "$code" = 404 ]
req -H "Authorization: Bearer $REV" "$A/products?q=sandwich"
check "a reviewer's list shows version 2" [ "$(jq -r '.products[0].version' "$T/body")" = 2 ]

# ---- review ----
review() {	# review TOKEN VERSION JSON
	if [ -n "$1" ]; then
		req -H "Authorization: Bearer $1" -H 'Content-Type: application/json' \
		    -d "$3" "$A/products/$P/versions/$2/review"
	else
		req -H 'Content-Type: application/json' -d "$3" \
		    "$A/products/$P/versions/$2/review"
	fi
}
before=$(dbsum "$db")
review "" 2 '{"action": "approve", "reason": "fine"}'
refused "approving without a token" 401 unauthorized
review "$MFR" 2 '{"action": "approve", "reason": "mine is fine"}'
refused "a manufacturer approving" 403 forbidden
review "$GONE" 2 '{"action": "approve", "reason": "fine"}'
refused "approving with a revoked token" 401 unauthorized
review "$REV" 2 '{"action": "approve", "reason": '
refused "a review body that is not JSON" 400 bad_request
review "$REV" 2 '{"action": "bless", "reason": "fine"}'
refused "an unknown action" 400 bad_request
review "$REV" 2 '{"action": "approve"}'
refused "a review without a reason" 400 bad_request
review "$REV" 2 '{"action": "approve", "reason": "fine", "extra": 1}'
refused "an unknown key" 400 bad_request
review "$REV" 9 '{"action": "approve", "reason": "fine"}'
refused "reviewing a missing version" 404 not_found
review "$REV" 1 '{"action": "approve", "reason": "again"}'
refused "approving a published version" 409 conflict

review "$REV" 2 '{"action": "approve", "reason": "checked by anna <b>& co"}'
check "the reviewer approves: 200" [ "$code" = 200 -a "$(jq -r .status "$T/body")" = published ]
check "it is published" [ "$(dbsql "$db" "SELECT v.status FROM product_version v JOIN product p ON p.id = v.product_id WHERE p.slug = '$P' AND v.version = 2")" = published ]
req "$A/products/$P/versions/2"
check "now visible to anonymous readers" [ "$code" = 200 -a "$(jq -r .status "$T/body")" = published ]
req "$A/products?q=sandwich"
check "the list shows readers version 2" [ "$(jq -r '.products[0].version' "$T/body")" = 2 ]
tr --db "$db" export "$P@2" --format json --out "$T/exp2"
req "$A/products/$P/versions/2/exports/json"
check "and its download equals transreg export" cmp -s "$T/body" "$T/exp2/$P-v2.json"
# The review history on the page, as the API gives it, escaped.
req "$A/products/$P/versions/2"
at2=$(jq -r '.review_events[-1].at' "$T/body")
by2=$(jq -r '.review_events[-1].actor' "$T/body")
check "the API has the approval's time and actor" [ -n "$at2" -a "$at2" != null -a "$by2" = rev-anna ]
req "$B/products/$P/versions/2"
sed 's|</tr>|&\n|g' "$T/body" | grep 'versions/2">2</a>' >"$T/row2"
check "the versions table: version 2's approval, its time, actor and reason (escaped)" \
    grep -qF "<li><span class=\"status st-published\">published</span> <span class=\"time\">$at2</span> by rev-anna (QA <span class=\"verdict v-$VERDICT\">$VERDICT</span>): <span class=\"reason\">checked by anna &lt;b&gt;&amp; co</span></li>" "$T/row2"
check "no markup from the reason" [ "$(grep -c 'anna <b>' "$T/body")" = 0 ]
check "version 1's approval reason in its row" sh -c "sed 's|</tr>|&\n|g' '$T/body' | grep 'versions/1\">1</a>' | grep -q 'published for the server test'"
req "$B/static/style.css"
check "time cells do not wrap (style sheet)" grep -q '\.time{white-space:nowrap' "$T/body"
check "polar plots shown at their own 600 px width (style sheet), so their text keeps its size" grep -q '\.btdf img\.polar{width:600px' "$T/body"
req "$B/products/$P/versions/1/report/btdf-0-0.svg"
check "and that width is the plot's" grep -q '<svg [^>]*width="600" [^>]*viewBox="0 0 600 ' "$T/body"
# One colour scale for the product on the version page, each incidence
# its own on request (?scale=incidence, as 'report --scale incidence').
req "$B/products/$P/versions/1"
check "version page: the maps share the product's colour bar" [ "$(grep -o 'class="bar" [^>]*src="[^"]*"' "$T/body" | sort -u | sed 's/.*src="//')" = "/products/$P/versions/1/report/btdf-scale.svg\"" ]
check "and it links the per-incidence scale" grep -q 'href="?scale=incidence#maps"' "$T/body"
req "$B/products/$P/versions/1?scale=incidence"
check "?scale=incidence: 200" [ "$code" = 200 ]
check "?scale=incidence: a colour bar per map" [ "$(grep -o "class=\"bar\" [^>]*src=\"/products/$P/versions/1/report/btdf-[0-9-]*-scale.svg?scale=incidence\"" "$T/body" | sort -u | wc -l)" = 15 ]
check "?scale=incidence: its polar plots from that report" grep -q "src=\"/products/$P/versions/1/report/btdf-75-180.svg?scale=incidence\"" "$T/body"
tr --db "$db" report "$P@1" --out "$T/perinc" --scale incidence
req "$B/products/$P/versions/1/report/btdf-75-180-scale.svg?scale=incidence"
check "a per-incidence bar is served, the same as report --scale incidence" sh -c "[ '$code' = 200 ] && cmp -s '$T/body' '$T/perinc/btdf-75-180-scale.svg'"
req "$B/products/$P/versions/1/report/btdf-75-180.svg?scale=incidence"
check "and its polar plot" cmp -s "$T/body" "$T/perinc/btdf-75-180.svg"
req "$B/products/$P/versions/1/report/btdf-75-180-scale.svg"
check "not in the product-scale report: 404" [ "$code" = 404 ]
req "$B/products/$P/versions/1?scale=sometimes"
check "an unknown scale: 400" [ "$code" = 400 ]

before=$(dbsum "$db")
review "$OTH" 1 '{"action": "withdraw", "reason": "not theirs"}'
refused "another manufacturer withdrawing" 403 forbidden
# On one connection (one worker, which keeps its last download):
# download, withdraw, download again; the second states the new status.
J1=$A/products/$P/versions/1/exports/json
wd=$(curl -s -o "$T/j-before" -w '%{http_code} ' "$J1" \
    --next -s -o "$T/body" -w '%{http_code} ' -H "Authorization: Bearer $MFR" \
    -H 'Content-Type: application/json' \
    -d '{"action": "withdraw", "reason": "superseded by the remeasurement", "superseded_by": 2}' \
    "$A/products/$P/versions/1/review" \
    --next -s -o "$T/j-after" -w '%{http_code}' "$J1")
check "the owner withdraws version 1" [ "$wd" = "200 200 200" -a "$(jq -r .status "$T/body")" = withdrawn ]
tr --db "$db" export "$P@1" --format json --out "$T/exp-wd"
check "a download after the withdrawal states it, as transreg export does" cmp -s "$T/j-after" "$T/exp-wd/$P-v1.json"
check "and differs from the one before" [ "$(jq -r .status "$T/j-before")" = published -a "$(jq -r .status "$T/j-after")" = withdrawn ]
req "$A/products/$P/versions/1"
check "the withdrawn version says why and what replaces it" [ "$(jq -r '"\(.status) \(.withdrawn_reason) \(.superseded_by)"' "$T/body")" = "withdrawn superseded by the remeasurement 2" ]
req "$B/products/$P/versions/1"
check "its page marks it withdrawn" grep -q 'This version was withdrawn: superseded by the remeasurement' "$T/body"
check "and links version 2" grep -q "href=\"/products/$P/versions/2\">version 2</a>" "$T/body"
sed 's|</tr>|&\n|g' "$T/body" | grep 'versions/1">1</a>' >"$T/row1"
check "the versions table marks version 1 withdrawn, with reason and successor" \
    grep -qF "<p class=\"withdrawn\"><strong>Withdrawn:</strong> superseded by the remeasurement; superseded by <a href=\"/products/$P/versions/2\">version 2</a></p>" "$T/row1"
check "and lists the withdrawal by its manufacturer" grep -q '<li><span class="status st-withdrawn">withdrawn</span> <span class="time">[^<]*</span> by lumen-lab: <span class="reason">superseded by the remeasurement</span>' "$T/row1"

# A version published past failing QA: the override, prominently.
tr --db "$db" submit "$EX/manifest.json"
printf '{ "profile": "strict", "parameters": { "rel_unc": 0.05 } }\n' >"$T/strict.json"
tr --db "$db" check --profile "$T/strict.json" "$P@3"
check "version 3 fails QA under a strict profile" [ "$rc" -eq 1 ]
tr --db "$db" review approve "$P@3" --reason "looked at" --override 'lab tolerance <i>15%</i> & more'
check "and is published with an override" [ "$rc" -eq 0 ]
req "$B/products/$P/versions/3"
check "its page says so at the top, escaped" grep -qF '<p class="notice">Published although its QA did not pass: lab tolerance &lt;i&gt;15%&lt;/i&gt; &amp; more</p>' "$T/body"
sed 's|</tr>|&\n|g' "$T/body" | grep 'versions/3">3</a>' >"$T/row3"
check "its versions row: the override reason" grep -qF '<p class="override"><strong>Published past failing QA:</strong> lab tolerance &lt;i&gt;15%&lt;/i&gt; &amp; more</p>' "$T/row3"
check "and the event with its failing verdict" grep -qF '<span class="verdict v-fail">fail</span>): <span class="reason">looked at</span><br><strong class="override">QA override: lab tolerance &lt;i&gt;15%&lt;/i&gt; &amp; more</strong>' "$T/row3"
check "no markup from the override" [ "$(grep -c '<i>15' "$T/body")" = 0 ]

# Retract: the owner takes back its submitted version 4 with its token.
tr --db "$db" --token "$MFR" submit "$EX/manifest.json"
check "version 4 submitted by the manufacturer" grep -qx "$P@4" "$T/out"
before=$(dbsum "$db")
review "$REV" 4 '{"action": "retract", "reason": "not the reviewer'"'"'s"}'
refused "a reviewer retracting" 403 forbidden
review "$OTH" 4 '{"action": "retract", "reason": "not theirs"}'
refused "another manufacturer retracting" 404 not_found
review "$MFR" 4 '{"action": "retract", "reason": "wrong sample; resubmitting"}'
check "the owner retracts version 4: 200" [ "$code" = 200 -a "$(jq -r '"\(.status) \(.by)"' "$T/body")" = "retracted lumen-lab" ]
req -H "Authorization: Bearer $MFR" "$A/products/$P/versions/4"
check "its review events end submitted -> retracted" [ "$(jq -r '.review_events[-1] | "\(.from)>\(.to) \(.reason)"' "$T/body")" = "submitted>retracted wrong sample; resubmitting" ]
before=$(dbsum "$db")
review "$REV" 4 '{"action": "approve", "reason": "too late", "override": "x"}'
refused "approving a retracted version" 409 conflict
req "$A/products/$P/versions/4"
check "readers do not see it" [ "$code" = 404 ]

# ---- concurrency: parallel readers on the worker threads ----
: >"$T/par"
for i in 1 2 3 4 5 6 7 8; do
	curl -s -o /dev/null -w '%{http_code}\n' --max-time 120 \
	    "$A/products/$P/versions/2/exports/bsdf-xml" >>"$T/par" &
done
wait_n=0
while [ "$(wc -l <"$T/par")" -lt 8 ] && [ "$wait_n" -lt 600 ]; do
	sleep 0.1
	wait_n=$((wait_n + 1))
done
check "8 parallel downloads all succeed" [ "$(grep -c '^200$' "$T/par")" = 8 ]

check "the access log has a line per request" grep -q '"GET /api/v1/health" 200 ' "$T/serve.err"

# ---- slow clients: a second server with a 1 s idle timeout ----
# A client that sends half a request head and waits is cut off by the
# server (perl, from Debian's essential perl-base, holds the socket; its
# own 20 s alarm would say "still open").
"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 1 \
    --timeout 1 >"$T/slow.out" 2>"$T/slow.err" &
spid2=$!
B1=$B
wait_listen "$T/slow.out" "$spid2"
B2=${B##*:}
B=$B1
slow=$(perl -MIO::Socket::INET -e '
	my $s = IO::Socket::INET->new(PeerAddr => "127.0.0.1",
	    PeerPort => $ARGV[0]) or die "connect: $!";
	print $s "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n";
	$s->flush;
	local $SIG{ALRM} = sub { print "still open\n"; exit 0 };
	alarm 20;
	my $n = sysread($s, my $buf, 100);
	print defined $n && $n == 0 ? "closed\n" : "answered\n";' "$B2" 2>&1)
check "a client idle mid-request is disconnected (--timeout)" [ "$slow" = closed ]
req "http://127.0.0.1:$B2/api/v1/health"
check "and the server goes on serving" [ "$code" = 200 ]
kill -TERM "$spid2"
wait "$spid2"
spid2=

# ---- README: "Serving the registry" runs as written ----
# On the registry examples/demo.sh leaves behind, in a scratch copy (with
# build/transreg standing for the binary under test, port 0 for 8080).
mkdir -p "$T/w/build"
cp -R "$TR_TOP/examples" "$T/w/examples"
ln -s "$TRANSREG_BIN" "$T/w/build/transreg"
awk '/^## Serving the registry/ { on = 1 } on && /^```sh$/ { code = 1; next }
    code && /^```$/ { exit } code { print }' "$TR_TOP/README.md" >"$T/rcmds"
check "README shows make demo, then serve" [ "$(sed -n 1p "$T/rcmds")" = "make demo" -a "$(grep -c '^build/transreg .* serve --listen 127.0.0.1:8080$' "$T/rcmds")" = 1 ]
(cd "$T/w" && sh examples/demo.sh build/transreg) >"$T/demo.out" 2>&1
check "the demo runs" [ $? -eq 0 ]
line=$(grep ' serve ' "$T/rcmds" | sed 's/127\.0\.0\.1:8080/127.0.0.1:0/')
(cd "$T/w" && exec sh -c "exec $line") >"$T/r.out" 2>"$T/r.err" &
spid2=$!
B1=$B
wait_listen "$T/r.out" "$spid2"
B3=$B
B=$B1
req "$B3/api/v1/products?q=sandwich"
check "README's serve command serves the demo's published example" [ "$code" = 200 -a "$(jq -r '.products[0].status' "$T/body")" = published ]
kill -TERM "$spid2"
wait "$spid2"
spid2=

# ---- stopping ----
kill -TERM "$spid"
wait "$spid"
src=$?
spid=
check "SIGTERM stops the server cleanly" [ "$src" -eq 0 ]
check "saying so" grep -q 'stopping (SIGTERM)' "$T/serve.err"
tr --db "$db" verify -q
check "the registry verifies after the run" [ "$rc" -eq 0 ]

# PostgreSQL: a worker whose connection was cut (server restart) fails
# one request, then opens a new connection.
if is_pg "$db"; then
	"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 1 \
	    >"$T/pg.out" 2>"$T/pg.err" &
	spid2=$!
	wait_listen "$T/pg.out" "$spid2"
	B4=$B
	req "$B4/api/v1/products"
	check "pg: the worker's connection serves" [ "$code" = 200 ]
	dbsql "$db" "SELECT count(pg_terminate_backend(pid)) FROM pg_stat_activity WHERE datname = current_database() AND pid <> pg_backend_pid()" >/dev/null
	req "$B4/api/v1/products"
	check "pg: a cut connection is a 500 internal" [ "$code" = 500 -a "$(ecode)" = internal ]
	req "$B4/api/v1/products"
	check "pg: the next request has a new connection" [ "$code" = 200 -a "$(jq -r .total "$T/body")" = 2 ]
	kill -TERM "$spid2"
	wait "$spid2"
	spid2=
fi
finish
