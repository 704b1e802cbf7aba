# t_export_rad.sh - the Radiance material exports end to end: trans-normal,
# trans-diffuse and transdata of the example, their headers, reproducible
# bytes, --classic, export --verify.
. tests/cli/lib.sh
db=$(newdb)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
check "submit the example" [ "$rc" -eq 0 ]

tr --db "$db" export --list
check "export --list names the Radiance formats" sh -c "grep -q '^trans-normal ' '$T/out' && grep -q '^trans-diffuse ' '$T/out' && grep -q '^transdata ' '$T/out'"

D=$T/rad
tr --db "$db" export lumen-sandwich-70 --format trans-normal \
    --format trans-diffuse --format transdata --out "$D"
check "export the three formats" [ "$rc" -eq 0 ]
B=$D/lumen-sandwich-70-v1
all=1
for f in trans-normal.rad trans-diffuse.rad transdata.rad transdata.cal \
    transdata.dat; do
	[ -f "$B-$f" ] || all=0
done
check "five files, named SLUG-vN-FORMAT.EXT" [ "$all" = 1 ]
check "stdout lists each file with its hash" [ "$(grep -c "	$D/" "$T/out")" = 5 ]

# The material, comments removed: modifier type id, then the counts.
prim() {
	awk '{ sub(/#.*/, ""); for (i = 1; i <= NF; i++) print $i }' "$1"
}
# nreals FILE: the real count is valid when exactly that many follow.
nreals_ok() {
	prim "$1" >"$T/tok"
	ns=$(sed -n 4p "$T/tok")
	ni=$(sed -n "$((5 + ns))p" "$T/tok")
	nr=$(sed -n "$((6 + ns + ni))p" "$T/tok")
	total=$(wc -l <"$T/tok")
	[ "$ni" = 0 ] && [ "$nr" = "$2" ] && [ "$total" = $((6 + ns + ni + nr)) ]
}
check "trans-normal parses: 'void trans', 7 reals" nreals_ok "$B-trans-normal.rad" 7
check "trans-diffuse parses: 7 reals" nreals_ok "$B-trans-diffuse.rad" 7
check "transdata parses: 6 reals" nreals_ok "$B-transdata.rad" 6
prim "$B-trans-normal.rad" >"$T/tok"
check "the material is 'void trans lumen-sandwich-70'" [ "$(head -3 "$T/tok" | paste -sd ' ' -)" = "void trans lumen-sandwich-70" ]
prim "$B-transdata.rad" >"$T/tok"
check "transdata names its .dat and .cal" [ "$(sed -n 6,8p "$T/tok" | paste -sd ' ' -)" = "lumen-sandwich-70-v1-transdata.dat lumen-sandwich-70-v1-transdata.cal inc_deg" ]
check "the .dat is one-dimensional with 17 points" [ "$(prim "$B-transdata.dat" | sed -n 1,4p | paste -sd ' ' -)" = "1 0 0 17" ]
check "the .dat axis ends at 90" [ "$(prim "$B-transdata.dat" | sed -n 21p)" = 90 ]
check "the .dat holds 17 values after the axis" [ "$(prim "$B-transdata.dat" | wc -l)" = $((4 + 17 + 17)) ]
check "the .cal defines inc_deg and tshape" sh -c "grep -q '^inc_deg(dx, dy, dz, om) = ' '$B-transdata.cal' && grep -q '^tshape(v, dx, dy, dz, om) = ' '$B-transdata.cal'"

hdr=1
for f in "$B"-*; do
	grep -q 'product: lumen-sandwich-70@1 (submitted)' "$f" || hdr=0
	case $f in
	*-transdata.*) grep -q 'export: transdata/2' "$f" || hdr=0 ;;
	*) grep -q 'export: trans-[a-z]*/1' "$f" || hdr=0 ;;
	esac
	grep -q 'transreg: [0-9]' "$f" || hdr=0
	grep -q "content-sha256: $(dbsql "$db" 'SELECT content_sha256 FROM product_version')" "$f" || hdr=0
	grep -q 'version-created: ' "$f" || hdr=0
done
check "every file carries the identification header" [ "$hdr" = 1 ]
check "the header states the inputs" grep -q '^#   Rd = 0.211' "$B-trans-normal.rad"
check "and the formulas" grep -q '^#   A6 = (Td + Ts) / (Rd + Td + Ts) = ' "$B-trans-normal.rad"
check "and the fidelity table, one row per sphere angle" [ "$(grep -c '^#  *[0-9][0-9.]*  *0\.[0-9]*  *0\.[0-9]*  *0\.[0-9]* ' "$B-trans-normal.rad")" = 16 ]
check "and the uniform sky" grep -q '^#     sky  ' "$B-trans-diffuse.rad"
check "the default renders the target: 0% at 75 degrees" grep -q '^#      75    0.0850    0.2400    0.2400  .*+0.00%$' "$B-trans-normal.rad"
check "transdata renders the sphere curve" grep -q '^#      45    0.1670    0.1670    0.1670     +0.00%     +0.00%  0.2902    +0.00%$' "$B-transdata.rad"
check "and states the reflectance: Rd + Rs direct" grep -q 'against Rd + Rs = 0.2902:$' "$B-transdata.rad"
check "and Rd + Rs for indirect light too (compensated)" grep -q '^#     sky    0.1621    0.1621    0.1621     +0.00%     +0.00%  0.2902    +0.00%$' "$B-transdata.rad"
check "trans-diffuse reflects Rd + Rs under the sky" grep -q '^#     sky    0.1621    0.1621    0.1621     +0.00%     +0.00%  0.2902    +0.00%$' "$B-trans-diffuse.rad"
check "transdata says where Radiance finds its files" grep -q 'RAYPATH' "$B-transdata.rad"

tr --db "$db" export lumen-sandwich-70 --format trans-normal \
    --format trans-diffuse --format transdata --out "$T/again"
same=1
for f in "$D"/*; do
	cmp -s "$f" "$T/again/$(basename "$f")" || same=0
done
check "a second export is byte-identical" [ "$same" = 1 ]

tr --db "$db" export lumen-sandwich-70 --classic --format trans-normal \
    --format transdata --out "$T/classic"
check "--classic exports" [ "$rc" -eq 0 ]
check "--classic trans-normal differs" sh -c "! cmp -s '$B-trans-normal.rad' '$T/classic/lumen-sandwich-70-v1-trans-normal.rad'"
check "--classic has roughness 0" sh -c "grep -q '^7 .* 0 [0-9.]* 0\$' '$T/classic/lumen-sandwich-70-v1-trans-normal.rad'"
check "--classic states its Fresnel loss at 75 degrees" grep -q '^#      75 .* -25.9[0-9]%  0.4353   +50.01%$' "$T/classic/lumen-sandwich-70-v1-trans-normal.rad"
check "--classic transdata .cal differs" sh -c "! cmp -s '$B-transdata.cal' '$T/classic/lumen-sandwich-70-v1-transdata.cal'"

tr --db "$db" export --verify "$B-trans-normal.rad"
check "verify: an unmodified export is current" [ "$rc" -eq 0 ]
check "and says so" grep -q "unmodified export 'trans-normal' of lumen-sandwich-70@1 (submitted), current" "$T/out"
tr --db "$db" export --verify "$B-transdata.dat"
check "verify: the .dat is recognised too" grep -q "'transdata' of lumen-sandwich-70@1.*current" "$T/out"
cp "$B-trans-diffuse.rad" "$T/changed.rad"
sed -i 's/^7 0\./7 1./' "$T/changed.rad"
check "the copy differs in one byte" [ "$(cmp -l "$B-trans-diffuse.rad" "$T/changed.rad" | wc -l)" = 1 ]
tr --db "$db" export --verify "$T/changed.rad"
check "verify: a one-byte change is rejected" [ "$rc" -eq 1 ]
check "and said so" grep -q 'not a recorded export' "$T/err"

# Uncertainty: every file states it, nominal.
check "the header states the uncertainty (sphere 5 %, BRDF 10 %, declared)" \
    grep -q '^# uncertainty: 1 sigma, relative .*: transmittance 5 % (sphere transmittance curve (front), declared), reflectance 10 % (gonio set 1, declared)$' \
    "$B-transdata.rad"
check "and that it is the nominal variant" \
    grep -q '^# variant: nominal' "$B-trans-normal.rad"

# The -1/+1 sigma variants, recomputed from the reals alone: trans
# (classic, the textbook inversion) T = C (1 - A4) A6 and R = C (1 - A4)
# (1 - A6) + A4; transdata T(theta) = pi C A5 (1 - A4) dat(theta) and
# R = C (1 - A4) (1 - A5) + A4 (radiance-materials.md); each against the
# nominal file's: T x 0.95 / 1.05 (sphere 5 %), R x 0.90 / 1.10 (BRDF
# 10 %); transdata's T(theta) also against the sphere CSV itself.
for v in low high; do
	tr --db "$db" export lumen-sandwich-70 --variant $v --classic \
	    --format trans-normal --format trans-diffuse --format transdata \
	    --out "$T/var-$v"
	check "--variant $v --classic exports the three" [ "$rc" -eq 0 ]
done
tr --db "$db" export lumen-sandwich-70 --classic --format trans-normal \
    --format trans-diffuse --format transdata --out "$T/var-nominal"
VB=lumen-sandwich-70-v1
check "variant file names end -low / -high" [ -f \
    "$T/var-low/$VB-low-trans-normal.rad" -a -f \
    "$T/var-high/$VB-high-transdata.dat" -a -f \
    "$T/var-low/$VB-low-transdata.cal" ]
check "the low transdata names its own .dat and .cal" grep -q \
    "^4 tshape $VB-low-transdata.dat $VB-low-transdata.cal inc_deg\$" \
    "$T/var-low/$VB-low-transdata.rad"
check "the header says the variant and its factors" grep -q \
    '^# variant: low (-1 sigma): every transmittance below is the measured one x 0.9500, every reflectance x 0.9000' \
    "$T/var-low/$VB-low-trans-diffuse.rad"
reals() { prim "$1" | tail -n "$2" | paste -sd ' ' -; }
trans_tr() { echo "$1" | awk '{ printf "%.7f %.7f\n", $1 * (1 - $4) * $6,
    $1 * (1 - $4) * (1 - $6) + $4 }'; }
ratio_ok() {	# nominal-T nominal-R variant-T variant-R fT fR
	awk -v a="$1" -v b="$2" -v c="$3" -v d="$4" -v ft="$5" -v fr="$6" \
	    'BEGIN { e1 = c / (a * ft) - 1; e2 = d / (b * fr) - 1
	    exit !(e1 < 3e-5 && e1 > -3e-5 && e2 < 3e-5 && e2 > -3e-5) }'
}
for m in trans-normal trans-diffuse; do
	set -- $(trans_tr "$(reals "$T/var-nominal/$VB-$m.rad" 7)")
	tn=$1 rn=$2
	set -- $(trans_tr "$(reals "$T/var-low/$VB-low-$m.rad" 7)")
	tl=$1 rl=$2
	set -- $(trans_tr "$(reals "$T/var-high/$VB-high-$m.rad" 7)")
	th=$1 rh=$2
	check "$m low: T $tl = $tn x 0.95, R $rl = $rn x 0.90" \
	    ratio_ok "$tn" "$rn" "$tl" "$rl" 0.95 0.90
	check "$m high: T $th = $tn x 1.05, R $rh = $rn x 1.10" \
	    ratio_ok "$tn" "$rn" "$th" "$rh" 1.05 1.10
done
for v in low high; do
	f=0.95; [ $v = high ] && f=1.05
	r=$(reals "$T/var-$v/$VB-$v-transdata.rad" 6)
	prim "$T/var-$v/$VB-$v-transdata.dat" | sed -n '22,$p' >"$T/dat-$v"
	awk -v r="$r" -v f="$f" -v csv="$EX/sphere.csv" '
	BEGIN { split(r, a, " "); k = atan2(0, -1) * a[1] * a[5] * (1 - a[4])
		while ((getline l < csv) > 0) {
			if (l ~ /^#/ || l ~ /^theta/) continue
			split(l, c, ","); want[n++] = c[2] * f } }
	{ t = k * $1; if (NR <= n) { e = t / want[NR - 1] - 1
		if (e > 2e-5 || e < -2e-5) bad++ } }
	END { exit !(NR == 17 && bad == 0) }' "$T/dat-$v"
	check "transdata $v: pi C A5 (1 - A4) dat = the sphere CSV x $f" \
	    [ $? -eq 0 ]
done
# --classic transdata is the study's: C = (Rd + T_dd) / (1 - Rs), A5 =
# T_dd / (Rd + T_dd), f = v on both sides; its R = C (1 - A4)(1 - A5) +
# A4 (the diffuse part and Rs at f's mean) scales with the variant.
set -- $(reals "$T/var-nominal/$VB-transdata.rad" 6)
rn=$(echo "$1 $4 $5" | awk '{ printf "%.7f", $1 * (1 - $2) * (1 - $3) + $2 }')
set -- $(reals "$T/var-low/$VB-low-transdata.rad" 6)
rl=$(echo "$1 $4 $5" | awk '{ printf "%.7f", $1 * (1 - $2) * (1 - $3) + $2 }')
check "transdata --classic low: R $rl = $rn x 0.90" awk -v a="$rn" -v b="$rl" \
    'BEGIN { e = b / (a * 0.9) - 1; exit !(e < 3e-5 && e > -3e-5) }'
check "--classic transdata: f = v on both sides" grep -q \
    '^tshape(v, dx, dy, dz, om) = v;$' "$T/var-nominal/$VB-transdata.cal"
check "--classic transdata: C = (Rd + T_dd) / (1 - Rs), A5 = T_dd / (Rd + T_dd)" \
    awk -v r="$(reals "$T/var-nominal/$VB-transdata.rad" 6)" 'BEGIN {
	split(r, a, " "); rd = 0.2114622; rs = 0.0787041; t = 0.1620608
	e1 = a[1] - (rd + t) / (1 - rs); e2 = a[5] - t / (rd + t)
	exit !(e1 < 2e-6 && e1 > -2e-6 && e2 < 2e-6 && e2 > -2e-6 &&
	    a[4] == 0.078704 && a[6] == 1) }'

# The default transdata, compensated (radiance-materials.md 3.1-3.3),
# nominal, low and high, recomputed from the parsed reals and the .cal's
# constant K on the viewer's side (f = K/PI): T(theta) = pi C A5 (1 - A4)
# dat(theta) against the sphere CSV x fT; T_sky = C A5 (1 - A4) against
# the curve's T_dd x fT; R direct = C (1 - A4)(1 - A5) + A4 pi f =
# C (1 - A4)(1 - A5) + A4 K and R indirect = C (1 - A5 (1 - A4)), both
# against (Rd + Rs) x fR, Rd and Rs the QA run's (show --json); K = C.
tr --db "$db" export lumen-sandwich-70 --format json --out "$T/jd"
qa=$(jq -r '.derived | "\(.r_diffuse.value) \(.r_specular.value) \(.t_dd.value)"' \
    "$T/jd/$VB.json")
check "the QA run's Rd, Rs and T_dd" [ "$(echo "$qa" | wc -w)" -eq 3 ]
tr --db "$db" export lumen-sandwich-70 --variant low --format transdata \
    --out "$T/comp-low"
tr --db "$db" export lumen-sandwich-70 --variant high --format transdata \
    --out "$T/comp-high"
for v in nominal low high; do
	case $v in
	nominal) p=$B ft=1 fr=1 ;;
	low) p=$T/comp-low/$VB-low ft=0.95 fr=0.90 ;;
	high) p=$T/comp-high/$VB-high ft=1.05 fr=1.10 ;;
	esac
	K=$(sed -n 's|^tshape(v, dx, dy, dz, om) = if(dx\*NxP + dy\*NyP + dz\*NzP, \([0-9.]*\)/PI, v);$|\1|p' \
	    "$p-transdata.cal")
	check "transdata $v: the .cal returns a constant K/PI on the viewer's side" \
	    [ -n "$K" ]
	prim "$p-transdata.dat" | sed -n '22,$p' >"$T/cdat-$v"
	awk -v r="$(reals "$p-transdata.rad" 6)" -v K="$K" -v qa="$qa" \
	    -v ft="$ft" -v fr="$fr" -v csv="$EX/sphere.csv" '
	function off(a, b) { return a / b - 1 > 2e-5 || a / b - 1 < -2e-5 }
	BEGIN { split(r, a, " "); split(qa, q, " ")
		rd = q[1] * fr; rs = q[2] * fr; tdd = q[3] * ft
		c = a[1]; a4 = a[4]; a5 = a[5]
		teff = c * a5 * (1 - a4)
		while ((getline l < csv) > 0) {
			if (l ~ /^#/ || l ~ /^theta/) continue
			split(l, x, ","); want[n++] = x[2] * ft }
		if (a[2] != c || a[3] != c || a[6] != 1) bad++
		# the reals: C = Rd + Rs + T_dd, A5 = T_dd / (C (1 - Rs))
		if (off(c, rd + rs + tdd) || off(a5, tdd / (c * (1 - rs))) ||
		    off(a4, rs)) bad++
		# the .cal constant is C (written)
		if (K != a[1]) bad++
		# rdiff = 1 - trans - rspec >= 0, C <= 1
		if (1 - a5 * (1 - a4) - a4 < 0 || c > 1) bad++
		if (off(teff, tdd)) bad++			# T sky
		if (off(c * (1 - a5 * (1 - a4)), rd + rs)) bad++	# R sky
		if (off(c * (1 - a4) * (1 - a5) + a4 * K, rd + rs)) bad++	# R direct
		pi = atan2(0, -1) }
	{ if (NR <= n && off(pi * teff * $1, want[NR - 1])) bad++ }	# T(theta)
	END { exit !(NR == 17 && bad == 0) }' "$T/cdat-$v"
	check "transdata $v: T(theta), T_sky = T x $ft; R direct = R indirect = (Rd + Rs) x $fr" \
	    [ $? -eq 0 ]
done
check "the nominal .dat is the --classic one (the transmission is unchanged)" \
    awk 'FNR == 1 { f++ } /^[0-9.]+\t# theta/ { v[f, FNR] = $1; n[f]++ }
    END { if (n[1] != 17 || n[2] != 17) exit 1
	for (k in v) { split(k, i, SUBSEP); if (i[1] == 1) {
		d = v[1, i[2]] - v[2, i[2]]; if (d > 2e-6 || d < -2e-6) exit 1 } } }' \
    "$B-transdata.dat" "$T/var-nominal/$VB-transdata.dat"

# The Klems document's variant: every column sum of the transmission
# blocks x 0.95, of the reflection blocks x 0.90, against the nominal.
tr --db "$db" export lumen-sandwich-70 --variant low --format bsdf-xml \
    --out "$T/var-low"
tr --db "$db" export lumen-sandwich-70 --format bsdf-xml --out "$T/var-nominal"
awk '
BEGIN { pi = atan2(0, -1)
	split("0 5 15 25 35 45 55 65 75 90", tb, " ")
	split("1 8 16 20 24 24 24 16 12", np, " ")
	p = 0
	for (b = 1; b <= 9; b++) for (k = 0; k < np[b]; k++) {
		c1 = cos(tb[b] * pi / 180); c2 = cos(tb[b + 1] * pi / 180)
		lam[p++] = pi * (c1 * c1 - c2 * c2) / np[b] } }
FNR == 1 { file++ }
/<WavelengthDataDirection>/ { d = $0; gsub(/.*<WavelengthDataDirection>|<\/.*/, "", d) }
/<ScatteringData>/ { on = 1; row = 0; next }
/<\/ScatteringData>/ { on = 0; next }
on { for (i = 1; i <= NF; i++) cs[file, d, i - 1] += lam[row] * $i; row++ }
END {
	n = split("Transmission Front,Transmission Back,Reflection Front,Reflection Back", D, ",")
	for (k = 1; k <= n; k++) {
		f = k <= 2 ? 0.95 : 0.90
		for (i = 0; i < 145; i++) {
			e = cs[2, D[k], i] / (cs[1, D[k], i] * f) - 1
			if (!(e < 2e-5 && e > -2e-5)) bad++
		}
	}
	exit bad > 0
}' "$T/var-nominal/$VB.xml" "$T/var-low/$VB-low.xml"
check "bsdf-xml low: TF, TB columns x 0.95, RF, RB x 0.90" [ $? -eq 0 ]

# The tensor trees' variant: every value of the transmission trees x
# 1.05, of the reflection trees x 1.10, against the nominal document
# value for value (the same trees; each value within the %.5g rounding),
# and the fidelity table's measured column the sphere CSV x 1.05.
tr --db "$db" export lumen-sandwich-70 --variant high --format bsdf-ttree \
    --out "$T/var-high"
check "bsdf-ttree --variant high" [ "$rc" -eq 0 -a -s "$T/var-high/$VB-high-ttree.xml" ]
tr --db "$db" export lumen-sandwich-70 --format bsdf-ttree --out "$T/var-nominal"
awk '
FNR == 1 { file++; k = 0 }
/<WavelengthDataDirection>/ { d = $0; gsub(/.*<WavelengthDataDirection>|<\/.*/, "", d) }
/<ScatteringData>/ { on = 1; next }
/<\/ScatteringData>/ { on = 0; next }
on { gsub(/[{}]/, " "); for (i = 1; i <= NF; i++) { v[file, d, n[file, d]++] = $i } }
END {
	m = split("Transmission Front,Transmission Back,Reflection Front,Reflection Back", D, ",")
	for (k = 1; k <= m; k++) {
		f = k <= 2 ? 1.05 : 1.10
		if (n[1, D[k]] < 1000 || n[1, D[k]] != n[2, D[k]]) bad++
		for (i = 0; i < n[1, D[k]]; i++) {
			a = v[1, D[k], i]; b = v[2, D[k], i]
			if (a == 0) { if (b != 0) bad++; continue }
			e = b / (a * f) - 1
			if (!(e < 2e-4 && e > -2e-4)) bad++
		}
	}
	exit bad > 0
}' "$T/var-nominal/$VB-ttree.xml" "$T/var-high/$VB-high-ttree.xml"
check "bsdf-ttree high: TF, TB values x 1.05, RF, RB x 1.10" [ $? -eq 0 ]
awk -v csv="$EX/sphere.csv" '
BEGIN { while ((getline l < csv) > 0) {
	if (l ~ /^#/ || l ~ /^theta/) continue
	split(l, c, ","); want[c[1]] = c[2] * 1.05; n++ } }
/^  theta  measured  cell/ { on = 1; next }
on && $1 == "sky" { on = 0; next }
on { if (!($1 in want)) { bad++; next }
	e = $2 - want[$1]; if (e > 5e-5 || e < -5e-5) bad++
	e = $5 / $2 - 1; if (e > 0.01 || e < -0.01) bad++; seen++ }
END { exit !(seen == n && bad == 0) }' "$T/var-high/$VB-high-ttree.xml"
check "bsdf-ttree high: measured = the CSV x 1.05, T within 1 % of it" [ $? -eq 0 ]

# The scene's variant: its materials are the variant's, written by their
# own writers (the same reals and data as --variant low of each format),
# the room and the sensors are the nominal scene's.
tr --db "$db" export lumen-sandwich-70 --variant low --format scene \
    --out "$T/scene-low"
check "scene --variant low" [ "$rc" -eq 0 -a "$(ls "$T/scene-low" | wc -l)" -eq 14 ]
tr --db "$db" export lumen-sandwich-70 --format scene --out "$T/scene-nom"
tr --db "$db" export lumen-sandwich-70 --variant low --format trans-normal \
    --format trans-diffuse --format transdata --out "$T/def-low"
SL=$T/scene-low/$VB-low-scene
check "scene low: every file says the variant" sh -c "for f in '$SL'-*.rad '$SL'-*.pts '$SL'-run.sh; do grep -q '^# variant: low (-1 sigma)' \"\$f\" || exit 1; done"
for m in trans-normal trans-diffuse transdata; do
	check "scene low: the $m material is --variant low's" [ \
	    "$(reals "$SL-$m.rad" 6)" = "$(reals "$T/def-low/$VB-low-$m.rad" 6)" ]
done
check "scene low: the transdata data file is --variant low's" sh -c \
    "grep -v '^#' '$SL-transdata.dat' | cmp -s - '$T/dat-low.full' || { grep -v '^#' '$T/def-low/$VB-low-transdata.dat' >'$T/dat-low.full'; grep -v '^#' '$SL-transdata.dat' | cmp -s - '$T/dat-low.full'; }"
check "scene low: the room is the nominal scene's" sh -c \
    "grep -v '^#' '$SL-room.rad' | cmp -s - '$T/room.nom' || { grep -v '^#' '$T/scene-nom/$VB-scene-room.rad' >'$T/room.nom'; grep -v '^#' '$SL-room.rad' | cmp -s - '$T/room.nom'; }"
check "scene low: run.sh runs the low files" grep -q "^base=$VB-low-scene\$" "$SL-run.sh"
check "scene low: and says the variant in its table" grep -q \
    '^echo "illuminance (lux): lumen-sandwich-70@1 (variant low: the -1/+1 sigma materials), ' "$SL-run.sh"

# What has no variant.
tr --db "$db" export lumen-sandwich-70 --variant low --format json \
    --out "$T/var-bad"
check "--variant with json is a usage error" [ "$rc" -eq 2 ]
check "and says why" grep -q "'json' has no --variant .*: the JSON record is the measured values, each curve with its -1/+1 sigma band" "$T/err"
tr --db "$db" export lumen-sandwich-70 --variant medium --format json \
    --out "$T/var-bad"
check "--variant medium is a usage error" [ "$rc" -eq 2 ]
tr --db "$db" export lumen-sandwich-70 --variant high --format all \
    --out "$T/var-all"
check "--variant high --format all writes the six formats' 21 files" \
    [ "$rc" -eq 0 -a "$(ls "$T/var-all" | wc -l)" -eq 21 ]

# The JSON record: T(theta) with its band, low/high = value (1 -/+ 0.05),
# against the CSV.
tr --db "$db" export lumen-sandwich-70 --format json --out "$T/j"
jq -r '.transmittance_curve | .source + " " + (.relative_uncertainty |
    tostring) + " " + (.points | map("\(.theta_deg),\(.value),\(.low),\(.high)")
    | join(" "))' "$T/j/$VB.json" >"$T/jband"
awk -v csv="$EX/sphere.csv" '
BEGIN { while ((getline l < csv) > 0) {
	if (l ~ /^#/ || l ~ /^theta/) continue
	split(l, c, ","); th[n] = c[1]; v[n++] = c[2] } }
{ if ($1 != "sphere" || $2 != 0.05 || NF != n + 2) exit 1
  for (i = 0; i < n; i++) { split($(i + 3), p, ",")
	if (p[1] != th[i] || p[2] - v[i] > 1e-12 || v[i] - p[2] > 1e-12 ||
	    p[3] - v[i] * 0.95 > 1e-9 || v[i] * 0.95 - p[3] > 1e-9 ||
	    p[4] - v[i] * 1.05 > 1e-9 || v[i] * 1.05 - p[4] > 1e-9) exit 1 } }
' "$T/jband"
check "json: transmittance_curve = the CSV with its 5 % band" [ $? -eq 0 ]
check "json: the uncertainty of T and R" [ "$(jq -r '[.uncertainty.transmittance.relative, .uncertainty.reflectance.relative] | map(tostring) | join(" ")' "$T/j/$VB.json")" = "0.05 0.1" ]

tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" export --verify "$B-trans-normal.rad"
check "verify: a v1 export after version 2 is superseded" grep -q 'superseded by lumen-sandwich-70@2' "$T/out"
check "superseded exits 1" [ "$rc" -eq 1 ]
finish
