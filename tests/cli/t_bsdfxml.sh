# t_bsdfxml.sh - importing a WINDOW BSDF XML file (format bsdf-xml, kind
# bsdf): submit, show, check, exports; bad files leave the registry
# unchanged.  Uses the real files in ../shared/fixtures/bsdf-xml/ (beside
# the repository), copied into the test directory.
. tests/cli/lib.sh
fx=$TR_TOP/../shared/fixtures/bsdf-xml
db=$(newdb)

if [ ! -r "$fx/2011-SA1.XML" ]; then
	notok "fixture $fx/2011-SA1.XML is missing (the shared folder must sit beside the repository)"
	finish
fi

# manifest DIR KEYS [SLUG]: a submission of Nysan's roller shade (product
# SLUG, satine-5500-5 by default) in DIR whose one measurement has KEYS
# (and a provenance).
manifest() {
	mkdir -p "$1"
	cat >"$1/manifest.json" <<EOF
{ "format": "transreg-submission/1",
  "manufacturer": {"slug": "nysan", "name": "Nysan"},
  "product": {"slug": "${3:-satine-5500-5}", "name": "Satine 5500 5%, White Pearl",
              "type": "fabric", "thickness_mm": 1},
  "measurements": [
    {$2, "provenance": {"lab": "LBNL", "method": "WINDOW export",
                         "relative_uncertainty": 0.1}} ] }
EOF
}

tr --db "$db" init
mkdir -p "$T/vis"
cp "$fx/2011-SA1.XML" "$T/vis/"
manifest "$T/vis" '"kind": "bsdf", "format": "bsdf-xml", "file": "2011-SA1.XML"'
tr --db "$db" submit "$T/vis/manifest.json"
check "submit a bsdf-xml file" [ "$rc" -eq 0 ]
check "as version 1" grep -qx 'satine-5500-5@1' "$T/out"
[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"

tr --db "$db" show --json satine-5500-5
cp "$T/out" "$T/show.json"
check "four measurement sets" [ "$(jq '.measurements | length' "$T/show.json")" = 4 ]
sets=$(jq -r '[.measurements[] | "\(.kind) \(.side)"] | join(",")' "$T/show.json")
check "btdf front, btdf back, brdf front, brdf back ($sets)" [ "$sets" = "btdf front,btdf back,brdf front,brdf back" ]
check "all from format bsdf-xml" [ "$(jq -r '[.measurements[].format] | unique | join(",")' "$T/show.json")" = bsdf-xml ]
check "each with 145 incidences" [ "$(jq -c '[.measurements[].incidences | length] | unique' "$T/show.json")" = '[145]' ]
check "of 145 samples each" [ "$(jq -c '[.measurements[].incidences[].samples] | unique' "$T/show.json")" = '[145]' ]
check "the raw file is kept" [ "$(jq -r '[.raw_files[] | .path] | join(",")' "$T/show.json")" = "manifest.json,2011-SA1.XML" ]
tr --db "$db" show --full satine-5500-5
check "show names the file's direction" grep -q "orientation: bsdf-xml: 'Transmission Front' Visible matrix, LBNL/Klems Full" "$T/out"
check "show: 145 sectors of the incidence at (10, 0)" grep -q 'in ( 10.0,   0.0):    145 samples' "$T/out"
tr --db "$db" verify
check "verify passes" [ "$rc" -eq 0 ]

# QA on the imported matrices.
tr --db "$db" check satine-5500-5
sed 's/^/# /' "$T/out"
check "check runs (exit 0 or 1, findings)" [ "$rc" -le 1 ]
check "every check gives a verdict" [ "$(grep -cE '^  [a-z-]+ +(pass|warn|fail|not-applicable) ' "$T/out")" = 9 ]
check "energy conservation over both sides" grep -qE '^  energy-conservation +pass .*all 290 incidences' "$T/out"
check "the hemisphere is covered" grep -qE '^  coverage +pass' "$T/out"
check "T(0) = 0.0959, from the gonio data" grep -qE '^  T\(0\) +0\.0959 \(gonio\)' "$T/out"
tr --db "$db" check --json satine-5500-5
tdd=$(jq -r '.derived.t_dd.value' "$T/out")
check "T_dd near the matrix's 0.0853 ($tdd)" awk -v x="$tdd" 'BEGIN { exit !(x > 0.083 && x < 0.088) }'
rdh=$(jq -r '.derived.r_dh.value' "$T/out")
check "R near the matrix's 0.535 ($rdh)" awk -v x="$rdh" 'BEGIN { exit !(x > 0.52 && x < 0.55) }'

# Exports read the same sets.
tr --db "$db" export satine-5500-5 --format trans-normal --out "$T/exp"
check "export trans-normal" [ "$rc" -eq 0 ]
check "with T(0) of the matrix" grep -rq 'T  = 0.09587' "$T/exp"

# Round trips through the bsdf-xml export (export/bsdfxml.c), which copies
# a Klems Full grid unchanged: import -> export -> import gives the same
# matrix, and the exported (exactly reciprocal) reflection matrices pass
# the QA reciprocity check over the wrapped sectors (phi_hi > 360).
"$TRANSREG_BIN" --db "$db" export --list >"$T/list" 2>&1
if grep -q '^bsdf-xml ' "$T/list"; then
	mkdir -p "$T/tf" "$T/rt" "$T/rt2"
	awk '{ print } /<\/WavelengthData>/ { print "</Layer></Optical></WindowElement>"; exit }' \
	    "$fx/2011-SA1.XML" >"$T/tf/tf.xml"
	manifest "$T/tf" '"kind": "bsdf", "format": "bsdf-xml", "file": "tf.xml"' satine-tf
	tr --db "$db" submit "$T/tf/manifest.json"
	check "submit Transmission Front alone" [ "$rc" -eq 0 ]
	tr --db "$db" export satine-tf --format bsdf-xml --out "$T/tfx"
	cp "$T"/tfx/*.xml "$T/rt/rt.xml"
	manifest "$T/rt" '"kind": "bsdf", "format": "bsdf-xml", "file": "rt.xml"' satine-rt
	tr --db "$db" submit "$T/rt/manifest.json"
	check "re-import the export" [ "$rc" -eq 0 ]
	tr --db "$db" check --json satine-tf
	jq -c '.derived.t_dh_gonio' "$T/out" >"$T/a"
	tr --db "$db" check --json satine-rt
	jq -c '.derived.t_dh_gonio' "$T/out" >"$T/b"
	d=$(jq -n --slurpfile a "$T/a" --slurpfile b "$T/b" \
	    '[range(0; $a[0] | length) | ($a[0][.][1] - $b[0][.][1]) | fabs] | max')
	check "import -> export -> import keeps T_dh(theta) ($d)" awk -v x="$d" 'BEGIN { exit !(x < 1e-5) }'
	tr --db "$db" export satine-5500-5@1 --format bsdf-xml --out "$T/allx"
	cp "$T"/allx/*.xml "$T/rt2/rt.xml"
	manifest "$T/rt2" '"kind": "bsdf", "format": "bsdf-xml", "file": "rt.xml"' satine-rt2
	tr --db "$db" submit "$T/rt2/manifest.json"
	tr --db "$db" check satine-rt2
	check "reciprocal matrices pass the reciprocity check" grep -qE '^  reciprocity +pass +reciprocal: relative error mean 0\.0%, max 0\.0%' "$T/out"
else
	skip "round trips" "no bsdf-xml export"
fi

# Solar, as a second version.
mkdir -p "$T/sol"
cp "$fx/2011-SA1.XML" "$T/sol/"
manifest "$T/sol" '"kind": "bsdf", "format": "bsdf-xml", "file": "2011-SA1.XML", "wavelength": "Solar"'
tr --db "$db" submit "$T/sol/manifest.json"
check "submit the Solar matrices" [ "$rc" -eq 0 ]
tr --db "$db" check --json satine-5500-5@2
t0=$(jq -r '.derived.t_normal.value' "$T/out")
check "Solar T(0) = 0.1179 ($t0)" awk -v x="$t0" 'BEGIN { exit !(x > 0.11785 && x < 0.11795) }'

# Bad inputs: refused, naming the place; the registry is unchanged.
before=$(dbsum "$db")
bad() {
	case_=$1
	want_=$2
	tr --db "$db" submit "$T/$case_/manifest.json"
	check "$case_: refused" [ "$rc" -eq 1 ]
	if grep -qF -- "$want_" "$T/err"; then
		ok "$case_: $want_"
	else
		notok "$case_: $want_"
		sed 's/^/# /' "$T/err"
	fi
	check "$case_: registry unchanged" [ "$(dbsum "$db")" = "$before" ]
}

mkdir -p "$T/small"
cp "$fx/2011-SA1-Small-CommaSeparated.XML" "$T/small/s.xml"
manifest "$T/small" '"kind": "bsdf", "format": "bsdf-xml", "file": "s.xml"'
bad small "s.xml:110:6: 'ScatteringData' ends after 4 values, expected 21025 (145 x 145 for LBNL/Klems Full)"

mkdir -p "$T/trunc"
head -c 1000000 "$fx/2011-SA1.XML" >"$T/trunc/t.xml"
manifest "$T/trunc" '"kind": "bsdf", "format": "bsdf-xml", "file": "t.xml"'
lines=$(wc -l <"$T/trunc/t.xml")
bad trunc "t.xml:$((lines + 1)):"

mkdir -p "$T/nan"
sed '700s/0\.[0-9]*,/nan,/5' "$fx/2011-SA1.XML" >"$T/nan/n.xml"
manifest "$T/nan" '"kind": "bsdf", "format": "bsdf-xml", "file": "n.xml"'
bad nan "value 'nan' is not finite"
check "nan: at line 700, column 51" grep -q '/n.xml:700:51: value' "$T/err"

mkdir -p "$T/xxe"
printf '<?xml version="1.0"?>\n<!DOCTYPE WindowElement [\n<!ENTITY x SYSTEM "file:///etc/passwd">\n]>\n<WindowElement>&x;</WindowElement>\n' >"$T/xxe/x.xml"
manifest "$T/xxe" '"kind": "bsdf", "format": "bsdf-xml", "file": "x.xml"'
bad xxe "x.xml:2: DOCTYPE declarations are not accepted"
check "xxe: nothing of the entity shows" sh -c "! grep -q 'root:' '$T/err'"

mkdir -p "$T/kind"
cp "$fx/2011-SA1.XML" "$T/kind/"
manifest "$T/kind" '"kind": "btdf", "side": "front", "format": "bsdf-xml", "file": "2011-SA1.XML"'
bad kind "measurements[0].kind: format 'bsdf-xml' takes kind 'bsdf'"

mkdir -p "$T/wl"
cp "$fx/2011-SA1.XML" "$T/wl/"
manifest "$T/wl" '"kind": "bsdf", "format": "bsdf-xml", "file": "2011-SA1.XML", "wavelength": "NIR"'
bad wl "measurements[0].wavelength: unknown wavelength 'NIR' (Visible, Solar)"

finish
