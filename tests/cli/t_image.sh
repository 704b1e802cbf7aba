# t_image.sh - camera-based goniophotometry end to end: luminance images
# (Radiance HDR, written here byte by byte) with a mask (PGM) submitted,
# shown, checked and reported; the images kept as raw files; bad input
# leaves the registry unchanged.
. tests/cli/lib.sh
db=$(newdb)
d=$T/cam
mkdir -p "$d"

# hdr FILE: a 64 x 64 flat RGBE picture, every pixel R = G = B = 250 x
# 2^(137 - 136) = 500 cd/m2 (Y = 500): at 1000 pi lx a Lambertian BTDF of
# 0.5 / pi, so T = 0.5.
hdr() {
	{
		printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 64 +X 64\n'
		row=
		i=0
		while [ $i -lt 64 ]; do row="$row\372\372\372\211"; i=$((i + 1)); done
		i=0
		while [ $i -lt 64 ]; do printf "$row"; i=$((i + 1)); done
	} >"$1"
}
# pgm FILE: a 64 x 64 mask, everything used.
pgm() {
	{
		printf 'P5\n64 64\n255\n'
		row=
		i=0
		while [ $i -lt 64 ]; do row="$row\377"; i=$((i + 1)); done
		i=0
		while [ $i -lt 64 ]; do printf "$row"; i=$((i + 1)); done
	} >"$1"
}
hdr "$d/img-00-000.hdr"
hdr "$d/img-30-090.hdr"
pgm "$d/mask.pgm"

# manifest TYPE: both images with projection TYPE.
manifest() {
	cat >"$d/manifest.json" <<EOF
{ "format": "transreg-submission/1",
  "manufacturer": {"slug": "cam-lab", "name": "Camera Lab"},
  "product": {"slug": "cam-panel", "name": "Camera panel", "type": "translucent-panel"},
  "measurements": [
    {"kind": "btdf", "side": "front", "format": "luminance-image",
     "sectors": {"altitude_step_deg": 15, "azimuth_step_deg": 20},
     "provenance": {"lab": "Camera Lab", "relative_uncertainty": 0.1},
     "images": [
       {"file": "img-00-000.hdr", "mask": "mask.pgm", "theta_in_deg": 0,
        "phi_in_deg": 0, "illuminance_lux": 3141.592653589793,
        "projection": {"type": "$1", "centre_x_px": 32, "centre_y_px": 32,
                       "radius_px": 32, "phi0_deg": 0}},
       {"file": "img-30-090.hdr", "mask": "mask.pgm", "theta_in_deg": 30,
        "phi_in_deg": 90, "illuminance_lux": 3141.592653589793,
        "projection": {"type": "$1", "centre_x_px": 32, "centre_y_px": 32,
                       "radius_px": 32, "phi0_deg": 90, "mirror": true}}
     ]}
  ] }
EOF
}

tr --db "$db" init
manifest equidistant
tr --db "$db" submit "$d/manifest.json"
check "submit the image product" [ "$rc" -eq 0 ]
check "as version 1" grep -qx 'cam-panel@1' "$T/out"

tr --db "$db" show cam-panel --json
cp "$T/out" "$T/show.json"
check "one luminance-image set" \
    [ "$(jq -r '.measurements[0].format' "$T/show.json")" = luminance-image ]
check "in sectors" [ "$(jq -r '.measurements[0].layout' "$T/show.json")" = sectors ]
check "two incidences of 91 sectors" \
    [ "$(jq '[.measurements[0].incidences[].samples] | @csv' "$T/show.json")" = '"91,91"' ]
tr --db "$db" show cam-panel
check "show (text)" grep -q 'btdf front (luminance-image, sectors), 2 incidences' "$T/out"

# The images and the mask are raw files, byte for byte, the mask once.
check "raw files: manifest, 2 images, 1 mask" \
    [ "$(dbsql "$db" 'SELECT count(*) FROM raw_file')" = 4 ]
check "the image is stored whole" [ "$(dbsql "$db" \
    "SELECT size FROM raw_file WHERE path = 'img-30-090.hdr'")" = \
    "$(wc -c <"$d/img-30-090.hdr" | sed 's/ //g')" ]
check "with its hash" [ "$(dbsql "$db" \
    "SELECT sha256 FROM raw_file WHERE path = 'mask.pgm'")" = \
    "$(sha256sum "$d/mask.pgm" | cut -d' ' -f1)" ]
tr --db "$db" verify
check "verify keeps the raw images" [ "$rc" -eq 0 ]
check "verify counts them" grep -q 'verified 4 raw files' "$T/out"

# T_dh at normal incidence from the sectors: the Lambertian 0.5 (RGBE
# rounds to 0.2%).
tr --db "$db" check cam-panel --json
t0=$(jq '.derived.t_dh_gonio[0][1]' "$T/out")
check "check integrates T_dh(0) = 0.5 from the images ($t0)" \
    awk -v t="$t0" 'BEGIN { exit !(t > 0.495 && t < 0.505) }'

tr --db "$db" report cam-panel --out "$T/report"
check "report succeeds" [ "$rc" -eq 0 ]
check "with a PNG and an EXR map per incidence" \
    [ -s "$T/report/btdf-0-0.png" -a -s "$T/report/btdf-30-90.exr" ]

# Bad input: nothing is stored.
sum0=$(dbsum "$db")
manifest fisheye
tr --db "$db" submit "$d/manifest.json"
check "an unknown projection is refused" [ "$rc" -eq 1 ]
check "naming the field" grep -q \
    "measurements\[0\].images\[0\].projection.type: unknown projection 'fisheye' (equidistant, equisolid)" \
    "$T/err"
manifest equidistant
printf 'P5\n8 8\n255\n' >"$d/mask.pgm"
head -c 64 /dev/zero >>"$d/mask.pgm"
tr --db "$db" submit "$d/mask.pgm" 2>/dev/null
tr --db "$db" submit "$d/manifest.json"
check "a mask of the wrong size is refused" [ "$rc" -eq 1 ]
check "naming the mask" grep -q 'mask.pgm: mask is 8 x 8 pixels' "$T/err"
check "the registry is unchanged" [ "$(dbsum "$db")" = "$sum0" ]

# Without the image plugin (a copy of the program alone): images cannot be
# read, and a report is written without its maps, saying why.
pgm "$d/mask.pgm"
mkdir -p "$T/bare"
cp "$TRANSREG_BIN" "$T/bare/transreg"
"$T/bare/transreg" --db "$db" submit "$d/manifest.json" >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 0 ]; then
	ok "no plugin: submit fails # skip: an installed plugin was found"
else
	check "no plugin: submit fails naming the plugin" grep -q \
	    "no image support: cannot load transreg-image.so" "$T/err"
	check "and stores nothing" [ "$(dbsum "$db")" = "$sum0" ]
	"$T/bare/transreg" --db "$db" report cam-panel --out "$T/bare-report" \
	    >"$T/out" 2>"$T/err"
	check "no plugin: the report is still written" [ $? -eq 0 -a \
	    -s "$T/bare-report/btdf-0-0.svg" ]
	check "without maps" [ ! -e "$T/bare-report/btdf-0-0.png" ]
	check "and says so" grep -q "BTDF maps: not written: this transreg has no image support" \
	    "$T/bare-report/qa.md"
fi
finish
