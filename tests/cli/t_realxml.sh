# t_realxml.sh - every real BSDF XML file of ../shared/fixtures/bsdf-xml/
# (beside the repository; the two malformed "Small" ones stay refused) as
# a new user would submit it, with a minimal manifest: submit, bsdf-xml
# export (schema-valid for the Klems files), bundle, report, and the
# catalog page and API of the 145-incidence product (no "more than 256
# files" anywhere).  The numbers are checked in the unit tests
# (test_bsdfdoc.c: every block of every band against the original).
. tests/cli/lib.sh
fx=$TR_TOP/../shared/fixtures/bsdf-xml
XSD=$TR_TOP/../shared/formats/BSDF-v1.7.7.xsd
db=$(newdb)
spid=
trap 'if [ -n "$spid" ]; then kill "$spid" 2>/dev/null; wait "$spid"; fi;
    rm -rf "$T"' EXIT

if [ ! -r "$fx/2011-SA1.XML" ]; then
	notok "fixture $fx/2011-SA1.XML is missing (the shared folder must sit beside the repository)"
	finish
fi

# minimal DIR FILE SLUG: the fixture FILE with the least a manifest can say.
minimal() { bsdf_product "$1" "$fx/$2" "$3"; }

tr --db "$db" init
for spec in 2011-SA1.XML:sa1:klems ec60.xml:ec60:klems \
    blinds30.xml:blinds30:klems testBSDF-TensorTree3.xml:tt3:tree; do
	f=${spec%%:*}
	rest=${spec#*:}
	slug=${rest%%:*}
	kind=${rest#*:}
	minimal "$T/$slug" "$f" "$slug"
	tr --db "$db" submit "$T/$slug/manifest.json"
	check "$f: submits with a minimal manifest" [ "$rc" -eq 0 ]
	[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
	tr --db "$db" export "$slug" --format bsdf-xml --out "$T/x-$slug"
	check "$f: bsdf-xml export" [ "$rc" -eq 0 ]
	[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
	x=$T/x-$slug/$slug-v1.xml
	n_in=$(grep -c '<WavelengthDataDirection>' "$T/$slug/$f")
	n_out=$(grep -c '<WavelengthDataDirection>' "$x")
	check "$f: every direction block ($n_in) in the export ($n_out)" [ "$n_in" = "$n_out" ]
	if [ "$kind" = klems ] && command -v xmllint >/dev/null 2>&1 &&
	    [ -f "$XSD" ]; then
		xmllint --noout --schema "$XSD" "$x" >"$T/lint" 2>&1
		check "$f: the export validates against BSDF-v1.7.7.xsd" grep -q ' validates$' "$T/lint"
	fi
	tr --db "$db" export "$slug" --variant low --format bsdf-xml \
	    --out "$T/v-$slug"
	check "$f: no -1 sigma variant of a measured BSDF XML file" \
	    [ "$rc" -eq 1 -a ! -e "$T/v-$slug/$slug-v1-low.xml" ]
	check "$f: and the reason said" grep -q 'goes out as measured, with no variant' "$T/err"
	tr --db "$db" export "$slug" --format bundle --out "$T/b-$slug"
	check "$f: bundle" [ "$rc" -eq 0 ]
	[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
	tr --db "$db" report "$slug" --out "$T/r-$slug"
	check "$f: report" [ "$rc" -eq 0 ]
	check "$f: report has its QA table" [ -s "$T/r-$slug/qa.md" ]
done

# The 145-incidence product: a handful of polar plots, not 290.
np=$(ls "$T/r-sa1" | grep -c '^btdf-.*\.svg$')
check "2011-SA1: a handful of polar plots per side ($np)" [ "$np" -ge 2 ] && [ "$np" -le 16 ]
check "2011-SA1: the report has T and R per side and band" [ -s "$T/r-sa1/bands.svg" ]
check "2011-SA1: and a heat map of each of its 8 matrices" [ "$(ls "$T/r-sa1" | grep -c '^matrix-.*\.svg$')" = 8 ]
check "2011-SA1: the heat maps are listed in the report" grep -q 'matrix-solar-transmission-front.svg' "$T/r-sa1/index.html"
check "2011-SA1: the bundle holds the export as it came in" sh -c "tar -xzOf '$T'/b-sa1/*.tar.gz --wildcards '*sa1-v1.xml' | grep -q '<Wavelength unit=\"Integral\">Solar</Wavelength>'"
check "2011-SA1: the export keeps the thermal data" grep -q '<ThermalConductivity>0.15</ThermalConductivity>' "$T/x-sa1/sa1-v1.xml"
check "2011-SA1: and the device type" grep -q '<DeviceType>Other</DeviceType>' "$T/x-sa1/sa1-v1.xml"
# The scene's variant of a measured BSDF XML product: the derived
# materials at the variant, no BSDF model (its matrices have no variant).
tr --db "$db" export sa1 --variant low --format scene --out "$T/sv-sa1"
check "2011-SA1: scene --variant low writes the derived models" [ "$rc" -eq 0 -a \
    -s "$T/sv-sa1/sa1-v1-low-scene-transdata.rad" -a ! -e "$T/sv-sa1/sa1-v1-low-scene.xml" ]
check "2011-SA1: and its run.sh says why there is no bsdf model" sh -c \
    "sed -n '/^# model .bsdf. is not in this scene/{N;p;}' '$T/sv-sa1/sa1-v1-low-scene-run.sh' |
    paste -sd ' ' - | grep -q 'bsdf-xml: a product that came as BSDF XML # goes out as measured, with no variant'"
check "blinds30: back-side blocks only, as such" sh -c "! grep -q 'Transmission Front' '$T/x-blinds30/blinds30-v1.xml'"

# QA verdicts one can defend to the lab (docs/qa.md, "The real BSDF XML
# fixtures").
verdict() { jq -r --arg c "$2" '.results[] | select(.check == $c) | .verdict' "$T/qa-$1.json"; }
for slug in sa1 ec60 blinds30 tt3; do
	tr --db "$db" check "$slug" --json
	cp "$T/out" "$T/qa-$slug.json"
done
check "2011-SA1: overall warn" [ "$(jq -r .verdict "$T/qa-sa1.json")" = warn ]
check "2011-SA1: ideal-diffuser n/a, a through peak" sh -c "jq -r '.results[] | select(.check == \"ideal-diffuser\") | .reason' '$T/qa-sa1.json' | grep -q '^through peak, not a diffuser'"
check "2011-SA1: noise-floor n/a (processed data, no limit given)" [ "$(verdict sa1 noise-floor)" = not-applicable ]
check "2011-SA1: provenance warns, no illuminated diameter asked" [ "$(verdict sa1 provenance-complete)" = warn ] && ! grep -q illuminated_diameter "$T/qa-sa1.json"
check "ec60: ideal-diffuser n/a, a through peak" [ "$(verdict ec60 ideal-diffuser)" = not-applicable ]
check "ec60: overall warn" [ "$(jq -r .verdict "$T/qa-ec60.json")" = warn ]
check "blinds30: not rotationally invariant (a blind)" [ "$(verdict blinds30 rotational-invariance)" = fail ]
check "TensorTree3 test file: energy conservation fails (20-30 sr^-1)" [ "$(verdict tt3 energy-conservation)" = fail ]

# Derived models from what was measured: transdata from the gonio T(theta)
# when there is no sphere curve, saying so.
tr --db "$db" export sa1 --format transdata --out "$T/td"
check "2011-SA1: transdata without a sphere curve" [ "$rc" -eq 0 ]
check "transdata: its T(theta) source in the header" grep -q '^#   T(theta): the gonio curve (no sphere curve), 9 angles' "$T/td/sa1-v1-transdata.rad"
# A multi-format export writes what it can, names what it cannot, exit 1.
tr --db "$db" export tt3 --format bsdf-xml --format transdata --format json --out "$T/mf"
check "multi-format: exit 1 when one format cannot be made" [ "$rc" -eq 1 ]
check "multi-format: the others are written" [ -s "$T/mf/tt3-v1.xml" ] && [ -s "$T/mf/tt3-v1.json" ]
check "multi-format: the one not written is named, with why" grep -q '^transreg: transdata not written: transdata needs a transmittance curve' "$T/err"
check "multi-format: and counted" grep -q '^transreg: 1 of 3 formats not written$' "$T/err"

# The summary practitioners compare, in show, the JSON record and the
# search (its numbers are checked against the file in test_bsdfdoc.c).
tr --db "$db" show --full sa1
check "show: the summary" grep -qE '^  summary: +T_vis front 0\.0959 T_vis back 0\.0943 R_vis front 0\.4825' "$T/out"
check "show: the thermal data" grep -qE '^    Material/ThermalConductivity +0\.15$' "$T/out"
tr --db "$db" show sa1 --json
check "show --json: the summary's T_sol front" [ "$(jq -r '.bsdf_xml.summary.t_sol_front * 10000 | round' "$T/out")" = 1179 ]
tr --db "$db" export sa1 --format json --out "$T/j"
check "JSON record: the summary" [ "$(jq -r '.summary.tdd_front * 10000 | round' "$T/j/sa1-v1.json")" = 853 ]
tr --db "$db" list --sort -t_vis_front
check "list --sort -t_vis_front: ec60 first, then 2011-SA1, the rest after" [ "$(awk 'NR > 1 { printf "%s ", $1 }' "$T/out")" = "ec60@1 sa1@1 blinds30@1 tt3@1 " ]
tr --db "$db" list --range t_vis_back=0.3:1
check "list --range t_vis_back=0.3:1: the blind only" [ "$(awk 'NR > 1 { print $1 }' "$T/out")" = "blinds30@1" ]
tr --db "$db" list --sort nonsense
check "list --sort: an unknown column refused" [ "$rc" -ne 0 ]

# A version stored before schema 0006 (no stored document; made here by
# removing it from a copy of the SQLite registry) is exported as it came
# in all the same: its raw file is read again at load.
if [ -z "${TRANSREG_TEST_PG:-}" ] && command -v sqlite3 >/dev/null 2>&1; then
	cp "$db" "$T/legacy.db"
	sqlite3 "$T/legacy.db" "DROP TRIGGER bsdf_block_nodelete;
	    DROP TRIGGER bsdf_field_nodelete; DROP TRIGGER bsdf_doc_nodelete;
	    DROP TRIGGER bsdf_summary_nodelete; DELETE FROM bsdf_summary;
	    DELETE FROM bsdf_block; DELETE FROM bsdf_field;
	    DELETE FROM bsdf_doc;"
	tr --db "$T/legacy.db" export sa1 --format bsdf-xml --out "$T/lx"
	check "a version without a stored document: exported" [ "$rc" -eq 0 ]
	check "as it came in, the same document" cmp -s "$T/lx/sa1-v1.xml" "$T/x-sa1/sa1-v1.xml"
else
	echo "# not run: the pre-0006 version (PostgreSQL, or no sqlite3)"
fi

# The small ones declare Klems Full but hold 2 x 2 matrices: refused.
for f in 2011-SA1-Small-CommaSeparated.XML 2011-SA1-Small-TabSeparated.XML; do
	minimal "$T/small" "$f" small
	tr --db "$db" submit "$T/small/manifest.json"
	check "$f: refused" [ "$rc" -eq 1 ]
	check "$f: naming the count" grep -q "ends after 4 values, expected 21025" "$T/err"
done

# The catalog page and the API of the 145-incidence product, published
# (its QA warns, so no override is needed).
tr --db "$db" review approve sa1@1 --reason "published for the real-file test"
check "2011-SA1 published" [ "$rc" -eq 0 ]
[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
if ! command -v curl >/dev/null 2>&1; then
	notok "curl is installed (the catalog checks need it)"
	finish
fi
"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 2 \
    >"$T/serve.out" 2>"$T/serve.err" &
spid=$!
wait_listen "$T/serve.out" "$spid"
check "serve starts" [ -n "$B" ]
[ -n "$B" ] || finish
code=$(curl -s -o "$T/ppage" -w '%{http_code}' --max-time 120 "$B/products/sa1")
check "product page of 2011-SA1: 200 ($code)" [ "$code" = 200 ]
check "the product page links its version page" grep -q 'href="/products/sa1/versions/1"' "$T/ppage"
code=$(curl -s -o "$T/page" -w '%{http_code}' --max-time 120 "$B/products/sa1/versions/1")
check "catalog page of 2011-SA1: 200 ($code)" [ "$code" = 200 ]
check "catalog page: a polar plot of the report" grep -q 'src="/products/sa1/versions/1/report/btdf-0-0.svg"' "$T/page"
code=$(curl -s -o "$T/api" -w '%{http_code}' --max-time 120 "$B/api/v1/products/sa1/versions/1")
check "API version of 2011-SA1: 200 ($code)" [ "$code" = 200 ]
check "catalog page: T and R per side and band" grep -q 'src="/products/sa1/versions/1/report/bands.svg"' "$T/page"
code=$(curl -s -o "$T/hm" -w '%{http_code}' --max-time 120 "$B/products/sa1/versions/1/report/matrix-visible-transmission-front.svg")
check "catalog: a heat map is served ($code)" [ "$code" = 200 ] && grep -q '<svg' "$T/hm"
check "catalog page: the summary" grep -q '<tr><td>T_vis front</td><td>0.0959</td></tr>' "$T/page"
check "catalog page: the file's thermal data" grep -q '<dt>Material/ThermalConductivity</dt><dd>0.15</dd>' "$T/page"
code=$(curl -s -o "$T/api" -w '%{http_code}' --max-time 120 "$B/api/v1/products?sort=-t_sol_front&t_vis_front_min=0.05")
check "API search by a summary column: 200 ($code)" [ "$code" = 200 ]
check "API search: 2011-SA1 with its summary" [ "$(jq -r '.products[0].product + " " + (.products[0].summary.t_sol_front * 10000 | round | tostring)' "$T/api")" = "sa1 1179" ]
code=$(curl -s -o "$T/api" -w '%{http_code}' --max-time 120 "$B/api/v1/products?sort=bogus")
check "API search: an unknown sort column is a 400 ($code)" [ "$code" = 400 ]
code=$(curl -s -o "$T/dl" -w '%{http_code}' --max-time 120 "$B/api/v1/products/sa1/versions/1/exports/bundle")
check "catalog bundle download of 2011-SA1: 200 ($code)" [ "$code" = 200 ]
# The root-level Thermal element (WINDOW's TARCOG block; issue 14): the
# fabric 2011-SA1 with one added as WINDOW writes it, two layers and
# three gaps (repeated elements, a gas inside a gap), is given back as it
# came in: the element's text, whitespace between tags removed, equal to
# the input's; the export still schema-valid.
mkdir -p "$T/th"
cat >"$T/thermal.txt" <<'THERMAL'
<Thermal>
	<SimulationParameters><Units>SI</Units><Tout>255.15</Tout><Tint>294.15</Tint><Trmin>294.15</Trmin><wso>5.5</wso><iwd>0</iwd><wsi>0</wsi><dir>0</dir><isky>3</isky><tsky>255.15</tsky><esky>1</esky><fclr>1</fclr><ibc1>1</ibc1><hout>26</hout><ibc2>1</ibc2><hin>7.7</hin><mgas>1</mgas><standard>1</standard><ThermalMod>0</ThermalMod><SDScalar>1</SDScalar></SimulationParameters>
	<IGUParameters><height>1</height><width>1</width><tilt>90</tilt><totsol>0</totsol><nlayer>2</nlayer></IGUParameters>
	<IGULayers><Number>1</Number><LayerType>0</LayerType><thick>0.003048</thick><scon>1</scon><asol>0</asol><tir>0</tir><emis1>0.84</emis1><emis2>0.84</emis2></IGULayers>
	<IGULayers><Number>2</Number><LayerType>1</LayerType><thick>0.001</thick><scon>0.15</scon><asol>0</asol><tir>0.10916</tir><emis1>0.79626</emis1><emis2>0.79626 &amp; more</emis2></IGULayers>
	<IGUGaps><Gap>Outdoor</Gap><pressure>101325</pressure><nmix>1</nmix><gas><Number>1</Number><Concentration>1</Concentration><gcon><A>0.002873</A><B>7.76e-05</B><C>0</C></gcon><gvis><A>3.723e-06</A><B>4.94e-08</B><C>0</C></gvis><gcp><A>1002.737</A><B>0.012324</B><C>0</C></gcp><wght>28.97</wght></gas></IGUGaps>
	<IGUGaps><Gap>1</Gap><Width>0.0127</Width><pressure>101325</pressure><nmix>1</nmix><gas><Number>1</Number><Concentration>1</Concentration><gcon><A>0.002873</A><B>7.76e-05</B><C>0</C></gcon><gvis><A>3.723e-06</A><B>4.94e-08</B><C>0</C></gvis><gcp><A>1002.737</A><B>0.012324</B><C>0</C></gcp><wght>28.97</wght></gas></IGUGaps>
	<IGUGaps><Gap>Indoor</Gap><pressure>101325</pressure><nmix>1</nmix><gas><Number>1</Number><Concentration>1</Concentration><gcon><A>0.002873</A><B>7.76e-05</B><C>0</C></gcon><gvis><A>3.723e-06</A><B>4.94e-08</B><C>0</C></gvis><gcp><A>1002.737</A><B>0.012324</B><C>0</C></gcp><wght>28.97</wght></gas></IGUGaps>
</Thermal>
THERMAL
awk -v tf="$T/thermal.txt" '/^<\/WindowElement>/ { while ((getline l < tf) > 0) print l } { print }' \
    "$fx/2011-SA1.XML" >"$T/sa1-thermal.xml"
bsdf_product "$T/th" "$T/sa1-thermal.xml" sa1-thermal
tr --db "$db" submit "$T/th/manifest.json"
check "2011-SA1 with a Thermal block: submits" [ "$rc" -eq 0 ]
[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
tr --db "$db" export sa1-thermal --format bsdf-xml --out "$T/thx"
thermal() { sed -n '/<Thermal>/,/<\/Thermal>/p' "$1" | command tr -d ' \t\n'; }
check "the Thermal block is in the export" grep -q '^	<Thermal>$' "$T/thx/sa1-thermal-v1.xml"
check "and as it came in, element for element" [ -n "$(thermal "$T/thermal.txt")" -a \
    "$(thermal "$T/thx/sa1-thermal-v1.xml")" = "$(thermal "$T/thermal.txt")" ]
check "after Optical" sh -c "sed -n '/<\/Optical>/,\$p' '$T/thx/sa1-thermal-v1.xml' | grep -q '<Thermal>'"
nleaf=$(grep -o '<[A-Za-z0-9]*>[^<]*</' "$T/thermal.txt" | wc -l)
check "the opening comment says so (its $nleaf elements)" grep -q \
    "Thermal: the file.#39;s $nleaf elements as it had them" "$T/thx/sa1-thermal-v1.xml"
xmllint --noout --schema "$XSD" "$T/sa1-thermal.xml" >"$T/lint" 2>&1
check "the input with its Thermal block validates against BSDF-v1.7.7.xsd" grep -q ' validates$' "$T/lint"
xmllint --noout --schema "$XSD" "$T/thx/sa1-thermal-v1.xml" >"$T/lint" 2>&1
check "and so does the export" grep -q ' validates$' "$T/lint"
check "the Material's thermal data stay too" grep -q '<ThermalConductivity>0.15</ThermalConductivity>' "$T/thx/sa1-thermal-v1.xml"

finish
