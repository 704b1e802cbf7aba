# t_unseenxml.sh - BSDF XML files of the kinds real tools write that the
# four real fixtures do not cover (issue 14: "other real files of the
# same kinds, which the tests have not seen, must pass the same way"):
# Klems Half and Quarter, Rows, a system (a Material and absorptance per
# layer), two Layer elements, spectral bands in nanometres, NIR/Solar
# only, every separator with comments and CRLF, a namespace prefix with
# a UTF-8 BOM and an IGSDB-like root, ISO-8859-1, UTF-16, no Material,
# an anisotropic TensorTree4 and an isotropic TensorTree3 (Visible and
# Solar, a comment inside its data).  They are made by tests/cli/realxml_gen.py
# from the format notes (not from transreg), and checked by an
# independent reader, tests/cli/realxml_read.py (Python's XML parser):
#  - T(0) from transreg (check --json) equals the file's own column sum
#    sum_o M[o][0] Lambda_o (Lambda from the file's AngleBasis) within
#    0.5 %; for the tensor tree, the exact integral over its cells;
#  - the bsdf-xml export holds every block of every band and layer value
#    for value (double for double; Rows compared as M[o][i]); the Klems
#    exports validate against BSDF-v1.7.7.xsd.  The XSD has no tensor
#    trees: for tt4.xml the independent reader checks the nesting and
#    every leaf instead, and the export is imported again;
#  - bundle, report and the catalog page are written.
# Truly invalid files are refused naming file, line and what is wrong.
. tests/cli/lib.sh
XSD=$TR_TOP/../shared/formats/BSDF-v1.7.7.xsd
db=$(newdb)
spid=
trap 'if [ -n "$spid" ]; then kill "$spid" 2>/dev/null; wait "$spid"; fi;
    rm -rf "$T"' EXIT

if ! command -v python3 >/dev/null 2>&1; then
	skip "unseen BSDF XML files" "python3 is not installed"
	finish
fi
GEN=$TR_TEST_SRCDIR/cli/realxml_gen.py
RD=$TR_TEST_SRCDIR/cli/realxml_read.py
python3 "$GEN" "$T/gen"
check "the test documents are generated" [ -s "$T/gen/cases" ]

# minimal DIR FILE SLUG: the generated FILE with the least a manifest
# can say.
minimal() { bsdf_product "$1" "$T/gen/$2" "$3" "$3" unseen "Unseen Labs"; }

tr --db "$db" init
slugs=
while read -r f band ndir structure; do
	slug=$(echo "${f%.xml}" | sed 's/[^a-z0-9]/-/g')
	slugs="$slugs $slug"
	minimal "$T/$slug" "$f" "$slug"
	tr --db "$db" submit "$T/$slug/manifest.json"
	check "$f: submits with a minimal manifest" [ "$rc" -eq 0 ]
	[ "$rc" -eq 0 ] || { sed 's/^/# /' "$T/err"; continue; }
	# T(0): transreg's against the file's own column sum.
	tr --db "$db" check --json "$slug"
	got=$(jq -r '.derived.t_normal.value' "$T/out")
	src=$(jq -r '.derived.t_normal.source' "$T/out")
	dir="Transmission Front"
	want=$(python3 "$RD" t0 "$T/$slug/$f" "$band" "$dir")
	check "$f: T(0) $got ($src) = the file's $band column sum $want within 0.5 %" \
	    awk -v a="$got" -v b="$want" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d <= 0.005 * b) }'
	tr --db "$db" export "$slug" --format bsdf-xml --out "$T/x-$slug"
	check "$f: bsdf-xml export" [ "$rc" -eq 0 ]
	[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
	x=$T/x-$slug/$slug-v1.xml
	python3 "$RD" same "$T/$slug/$f" "$x" >"$T/same" 2>&1
	r=$?
	check "$f: every block of every band in the export, value for value ($(cat "$T/same"))" [ "$r" -eq 0 ]
	if [ "${structure#TensorTree}" != "$structure" ]; then
		:	# no trees in the XSD: the reader above checked it
	elif ! command -v xmllint >/dev/null 2>&1 || [ ! -f "$XSD" ]; then
		skip "$f: the export validates against BSDF-v1.7.7.xsd" "no xmllint or XSD"
	elif [ "$f" = two-layers.xml ]; then
		# Optical holds one Layer in the schema: the file is not valid,
		# and its export, which keeps both Layers, cannot be either.
		xmllint --noout --schema "$XSD" "$T/$slug/$f" >"$T/lint" 2>&1
		check "$f: the original is not schema-valid (a second Layer)" grep -q "Element '{http://windows.lbl.gov}Layer': This element is not expected" "$T/lint"
		xmllint --noout --schema "$XSD" "$x" >"$T/lint" 2>&1
		check "$f: the export fails the schema only there" sh -c "[ \$(grep -c 'Schemas validity error' '$T/lint') = 1 ] && grep -q \"Element '{http://windows.lbl.gov}Layer': This element is not expected\" '$T/lint'"
	else
		xmllint --noout --schema "$XSD" "$x" >"$T/lint" 2>&1
		check "$f: the export validates against BSDF-v1.7.7.xsd" grep -q ' validates$' "$T/lint"
		grep -q ' validates$' "$T/lint" || sed 's/^/# /' "$T/lint" | head -5
	fi
	tr --db "$db" export "$slug" --format bundle --out "$T/b-$slug"
	check "$f: bundle" [ "$rc" -eq 0 ]
	[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
	tr --db "$db" report "$slug" --out "$T/r-$slug"
	check "$f: report with its QA table" [ "$rc" -eq 0 ] && [ -s "$T/r-$slug/qa.md" ]
	[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
	tr --db "$db" review approve "$slug@1" --reason "unseen-file test" \
	    --override "test documents: QA findings are expected"
	check "$f: published" [ "$rc" -eq 0 ]
	[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
done <"$T/gen/cases"

# What the files say beyond the numbers.
tr --db "$db" show --full nir-solar
check "no Visible band: the Solar matrices are used, and said" grep -q "orientation: bsdf-xml: 'Transmission Front' Solar matrix, LBNL/Klems Quarter .*, the file has no Visible matrix" "$T/out"
tr --db "$db" show --full w7-system
check "w7-system: show names each absorptance's layer" grep -q 'Solar Absorbed Front (LayerNumber 2)' "$T/out"
tr --db "$db" show --full two-layers
check "two-layers: show names the second Layer's blocks" grep -q 'Visible Transmission Front (Layer 2) (LayerNumber 2)' "$T/out"
check "two Layers: the sets are the first's, and said" grep -q "orientation: bsdf-xml: 'Transmission Front' Visible matrix, .*material 'Outer pane', the first of its Layers" "$T/out"
check "spectral: the wavelength type is kept" grep -q '<Wavelength unit="Nanometer" type="Wavelength">550</Wavelength>' "$T/x-spectral/spectral-v1.xml"
check "w7-system: the layer numbers are kept" grep -q '<LayerNumber>2</LayerNumber>' "$T/x-w7-system/w7-system-v1.xml"
check "w7-system: both Materials with their LayerNumber" sh -c "grep -q '<Material LayerNumber=\"2\">' '$T/x-w7-system/w7-system-v1.xml' && grep -q '<Name>Screen 3 %</Name>' '$T/x-w7-system/w7-system-v1.xml'"
check "w7-system: Absorbed Front stays Absorbed Front" [ "$(grep -c '<WavelengthDataDirection>Absorbed Front</WavelengthDataDirection>' "$T/x-w7-system/w7-system-v1.xml")" = 2 ]
check "two-layers: two Layer elements in the export" [ "$(grep -c '<Layer>' "$T/x-two-layers/two-layers-v1.xml")" = 2 ]
check "two-layers: the second layer's material" grep -q '<Name>Inner shade</Name>' "$T/x-two-layers/two-layers-v1.xml"
check "latin1: the name read as ISO-8859-1, written as UTF-8" grep -q "Store v$(printf '\303\251')nitien" "$T/x-latin1/latin1-v1.xml"
check "utf16: written as UTF-8" grep -q '^<?xml version="1.0" encoding="UTF-8"?>' "$T/x-utf16/utf16-v1.xml"
check "prefix-bom: the name with its accents" grep -q "Rollo Blickdicht $(printf '\303\251')cru" "$T/x-prefix-bom/prefix-bom-v1.xml"
check "rows-half: written as Columns, and said" grep -q "Rows written as Columns" "$T/x-rows-half/rows-half-v1.xml"

# The tensor tree's export read back by transreg too: the same T(0).
mkdir -p "$T/tt4rt"
cp "$T/x-tt4/tt4-v1.xml" "$T/tt4rt/rt.xml"
sed -e 's/"tt4"/"tt4-rt"/g' -e 's/"tt4.xml"/"rt.xml"/' "$T/tt4/manifest.json" >"$T/tt4rt/manifest.json"
tr --db "$db" submit "$T/tt4rt/manifest.json"
check "tt4: its export submits again" [ "$rc" -eq 0 ]
tr --db "$db" check --json tt4
a=$(jq -r '.derived.t_normal.value' "$T/out")
tr --db "$db" check --json tt4-rt
b=$(jq -r '.derived.t_normal.value' "$T/out")
check "tt4: the same T(0) from the export ($a, $b)" [ "$a" = "$b" ]

# The same summary for a product of gonio sets and a sphere curve (the
# example): T_vis front is the sphere curve's value at 0 deg (read from
# the CSV here), and every column it cannot give says why.
tr --db "$db" submit "$EX/manifest.json"
check "the gonio/sphere example submits" [ "$rc" -eq 0 ]
tr --db "$db" review approve lumen-sandwich-70@1 --reason "summary test"
check "the example published" [ "$rc" -eq 0 ]
tr --db "$db" show --json lumen-sandwich-70
cp "$T/out" "$T/ex.json"
want=$(awk -F, '$1 == "0" { print $2; exit }' "$EX/sphere.csv")
got=$(jq -r '.summary.t_vis_front' "$T/ex.json")
check "gonio/sphere summary: T_vis front $got = the sphere curve at 0 deg ($want)" \
    awk -v a="$got" -v b="$want" 'BEGIN { exit !(a == b + 0 && b != "") }'
check "gonio/sphere summary: said to be from the sphere curve" \
    [ "$(jq -r '.summary.sources.t_vis_front' "$T/ex.json")" = "sphere curve" ]
check "gonio/sphere summary: T_dd front as QA's T_dd" \
    [ "$(jq -r '.summary.tdd_front * 10000 | round' "$T/ex.json")" = 1621 ]
check "gonio/sphere summary: R at normal incidence from the BRDF sectors" \
    [ "$(jq -r '.summary.sources.r_vis_front' "$T/ex.json")" = gonio ]
check "gonio/sphere summary: no silent blanks (each null says why)" \
    [ "$(jq '[.summary | to_entries[] | select(.value == null) | .key] - (.summary.not_derived | keys) | length' "$T/ex.json")" = 0 ]
check "gonio/sphere summary: the direct part is said not to be told" \
    sh -c "jq -r '.summary.not_derived.tdir_front' '$T/ex.json' | grep -q '^the direct part cannot be told'"
tr --db "$db" show --full lumen-sandwich-70
check "show --full: the IGSDB summary with its sources and reasons" \
    sh -c "grep -q '^  IGSDB summary (from the gonio and sphere data):' '$T/out' && grep -qE '^    T_sol front +- +no Solar band' '$T/out'"
slugs="$slugs lumen-sandwich-70"

# Truly invalid files: refused, naming file, line and what is wrong.
before=$(dbsum "$db")
bad() {
	tr --db "$db" submit "$T/$1/manifest.json"
	check "$1: refused" [ "$rc" -eq 1 ]
	if grep -qF -- "$2" "$T/err"; then
		ok "$1: $2"
	else
		notok "$1: $2"
		sed 's/^/# /' "$T/err"
	fi
	check "$1: registry unchanged" [ "$(dbsum "$db")" = "$before" ]
}
# A Half matrix one value short (CRLF line ends: the line still right).
minimal "$T/short" separators-crlf.xml short
python3 - "$T/gen/klems-half.xml" "$T/short/short.xml" <<'EOF'
import sys
t = open(sys.argv[1], encoding="utf-8").read()
k = t.index("</ScatteringData>")
j = t.rindex(",", 0, t.rindex(",", 0, k))
t = t[:j] + "," + t[k:]
open(sys.argv[2], "w", encoding="utf-8", newline="\r\n").write(t)
EOF
sed -i 's/separators-crlf.xml/short.xml/' "$T/short/manifest.json"
line=$(awk '/<\/ScatteringData>/ { print NR; exit }' "$T/short/short.xml")
bad short "short.xml:$line:"
check "short: says what is wrong" grep -qF "'ScatteringData' ends after 5928 values, expected 5929 (77 x 77 for LBNL/Klems Half)" "$T/err"
# A Quarter basis whose band 3 has the old (pre-2022) bounds.
minimal "$T/oldq" klems-quarter.xml oldq
sed -i 's|<LowerTheta>45</LowerTheta>|<LowerTheta>46</LowerTheta>|' "$T/oldq/klems-quarter.xml"
line=$(grep -n '<LowerTheta>46</LowerTheta>' "$T/oldq/klems-quarter.xml" | head -1 | cut -d: -f1)
bad oldq "klems-quarter.xml:$line: angle basis 'LBNL/Klems Quarter', band 3: 'LowerTheta' is 46, the standard basis has 45"
# A tree with 15 children.
minimal "$T/tt15" tt4.xml tt15
python3 - "$T/tt15/tt4.xml" <<'EOF'
import sys, re
p = sys.argv[1]
t = open(p).read()
k = t.index("  {\n", t.index("<ScatteringData>"))
e = t.index("  }\n", k) + 4
open(p, "w").write(t[:k] + t[e:])
EOF
bad tt15 "tt4.xml:"
check "tt15: names the tree's rule" grep -q "is not a TensorTree4" "$T/err"

# The catalog pages of the published products.
if ! command -v curl >/dev/null 2>&1; then
	skip "catalog pages" "curl is not installed"
	finish
fi
: >"$T/serve.out"
"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 2 \
    >"$T/serve.out" 2>"$T/serve.err" &
spid=$!
wait_listen "$T/serve.out" "$spid"
check "serve starts" [ -n "$B" ]
[ -n "$B" ] || finish
for slug in $slugs; do
	code=$(curl -s -o "$T/page" -w '%{http_code}' --max-time 120 "$B/products/$slug")
	check "catalog page of $slug: 200 ($code), with the summary" [ "$code" = 200 ] && grep -q '<tr><td>T_vis front</td><td>\|<tr><td>T_sol front</td><td>' "$T/page"
done
code=$(curl -s -o "$T/page" -w '%{http_code}' --max-time 120 "$B/products/lumen-sandwich-70/versions/1")
check "catalog page of the gonio/sphere example: its summary's sources" grep -q '<tr><td>T_vis front</td><td>0.2400</td><td>sphere curve</td></tr>' "$T/page"
check "and what it cannot derive, with why" grep -q '<li>T_direct front: the direct part cannot be told' "$T/page"
finish
