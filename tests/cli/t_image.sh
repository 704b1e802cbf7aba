# t_image.sh - camera-based goniophotometry end to end: the example
# examples/camera-panel (luminance images as Radiance HDR, written byte by
# byte, with a PGM mask) submitted, shown, checked and reported; the images
# kept as raw files; bad input leaves the registry unchanged.
. tests/cli/lib.sh
db=$(newdb)
d=$T/cam
mkdir -p "$d"

# The example's images (examples/camera-panel/mkimages.sh): 64 x 64
# Radiance pictures of a Lambertian T = 0.5 and an all-in PGM mask.
sh "$TR_TOP/examples/camera-panel/mkimages.sh" "$d"
tr --db "$db" init
tr --db "$db" submit "$d/manifest.json"
check "submit the image product (the example)" [ "$rc" -eq 0 ]
check "as version 1" grep -qx 'cam-panel@1' "$T/out"

tr --db "$db" show cam-panel --json
cp "$T/out" "$T/show.json"
check "one luminance-image set" \
    [ "$(jq -r '.measurements[0].format' "$T/show.json")" = luminance-image ]
check "in sectors" [ "$(jq -r '.measurements[0].layout' "$T/show.json")" = sectors ]
check "two incidences of 91 sectors" \
    [ "$(jq '[.measurements[0].incidences[].samples] | @csv' "$T/show.json")" = '"91,91"' ]
tr --db "$db" show --full cam-panel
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
sed 's/"equidistant"/"fisheye"/' "$TR_TOP/examples/camera-panel/manifest.json" \
    >"$d/manifest.json"
tr --db "$db" submit "$d/manifest.json"
check "an unknown projection is refused" [ "$rc" -eq 1 ]
check "naming the field" grep -q \
    "measurements\[0\].images\[0\].projection.type: unknown projection 'fisheye' (equidistant, equisolid)" \
    "$T/err"
cp "$TR_TOP/examples/camera-panel/manifest.json" "$d/manifest.json"
printf 'P5\n8 8\n255\n' >"$d/mask.pgm"
head -c 64 /dev/zero >>"$d/mask.pgm"
tr --db "$db" submit "$d/manifest.json"
check "a mask of the wrong size is refused" [ "$rc" -eq 1 ]
check "naming the mask" grep -q 'mask.pgm: mask is 8 x 8 pixels' "$T/err"
check "the registry is unchanged" [ "$(dbsum "$db")" = "$sum0" ]

# Without the image plugin (a copy of the program without it): images
# cannot be read, and a report is written without its maps, saying why.
sh "$TR_TOP/examples/camera-panel/mkimages.sh" "$d"
bare_program "$T/bare" "$db"
"$T/bare/transreg" --db "$db" submit "$d/manifest.json" >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 0 ]; then
	skip "no plugin: submit fails" "an installed plugin was found"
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
