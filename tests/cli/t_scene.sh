# t_scene.sh - the reference-room export (--format scene): every file
# there and identified, every reference resolved and every modifier
# defined (an awk primitive reader of this file's own), the sun against a
# hand-checked solar position, the sensors inside, run.sh refusing to run
# without Radiance, repeatable bytes, and the scene in the JSON record and
# the bundle.
. tests/cli/lib.sh
db=$(newdb)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"

tr --db "$db" export --list
check "export --list names scene" grep -q '^scene ' "$T/out"
tr --db "$db" export lumen-sandwich-70 --format scene --out "$T/s"
check "export scene" [ "$rc" -eq 0 ]
S=$T/s
B=lumen-sandwich-70-v1-scene
all=1
for f in room.rad sky.rad sensors.pts run.sh trans-normal.rad \
    trans-diffuse.rad transdata.rad transdata.cal transdata.dat \
    product-trans-normal.rad product-trans-diffuse.rad \
    product-transdata.rad product-bsdf.rad; do
	[ -s "$S/$B-$f" ] || { echo "# missing $B-$f"; all=0; }
done
[ -s "$S/$B.xml" ] || all=0
check "all 14 files are there" [ "$all" = 1 -a "$(ls "$S" | wc -l)" -eq 14 ]
check "the CLI lists 14 files" [ "$(wc -l <"$T/out")" -eq 14 ]
ok_all=1
for f in "$S"/*.rad "$S"/*.pts "$S"/*.sh; do
	grep -q '^# product: lumen-sandwich-70@1 (submitted)$' "$f" || ok_all=0
done
check "every file carries the identification header" [ "$ok_all" = 1 ]
check "the scene's own files say scene/1" \
    grep -q '^# export: scene/1$' "$S/$B-room.rad"

# An awk reader: primitives (modifier type id, then counted strings,
# integers, reals) and !xform commands, in oconv's order for one model.
# Prints "ERR ..." for each problem, "PRIM type id nargs" for each
# primitive.
scan() {
	(cd "$S" && awk -v files="$B-sky.rad $B-room.rad $B-product-$1.rad" '
	function tok() {
		while (pos > nt) {
			if ((getline line < cur) <= 0) return ""
			sub(/#.*/, "", line)
			nt = split(line, T, /[ \t]+/); pos = 1
			while (pos <= nt && T[pos] == "") pos++
			if (pos <= nt && T[pos] ~ /^!/) {
				cmd = T[pos]; arg = T[pos + 1]; nt = 0; pos = 1
				if (cmd != "!xform") print "ERR command " cmd
				else push(arg)
			}
		}
		return T[pos++]
	}
	function push(f,   i) {
		if ((getline probe < f) < 0) { print "ERR missing " f; return }
		close(f); stack[++sp] = cur; spos[sp] = pos; snt[sp] = nt
		for (i = 1; i <= nt; i++) sT[sp, i] = T[i]
		cur = f; nt = 0; pos = 1
	}
	function pop(   i) {
		close(cur); cur = stack[sp]; pos = spos[sp]; nt = snt[sp]
		for (i = 1; i <= nt; i++) T[i] = sT[sp, i]
		sp--
	}
	function next_tok(   t) {
		for (;;) {
			t = tok()
			if (t != "") return t
			if (sp == 0) return ""
			pop()
		}
	}
	function need(f) {
		if ((getline probe < f) < 0) print "ERR missing " f
		else close(f)
	}
	BEGIN {
		defined["void"] = 1
		n = split(files, F, " ")
		for (k = 1; k <= n; k++) {
			cur = F[k]; sp = 0; nt = 0; pos = 1; need(cur)
			while ((m = next_tok()) != "") {
				type = next_tok(); id = next_tok()
				ns = next_tok() + 0
				for (i = 1; i <= ns; i++) S[i] = next_tok()
				ni = next_tok() + 0
				nr = next_tok() + 0
				for (i = 1; i <= nr; i++) R[i] = next_tok()
				if (!(m in defined))
					print "ERR undefined " m " for " id
				want = ""
				if (type == "plastic") want = (ns == 0 && nr == 5)
				else if (type == "trans") want = (ns == 0 && nr == 7)
				else if (type == "transdata") want = (ns >= 4 && nr >= 6)
				else if (type == "BSDF") want = (ns >= 6 && nr % 3 == 0)
				else if (type == "light") want = (ns == 0 && nr == 3)
				else if (type == "glow" || type == "source") want = (ns == 0 && nr == 4)
				else if (type == "polygon") want = (ns == 0 && nr >= 9 && nr % 3 == 0)
				if (want != 1 || ni != 0)
					print "ERR arguments " type " " id " " ns " " ni " " nr
				if (type == "transdata") { need(S[2]); need(S[3]) }
				if (type == "BSDF") { need(S[2]); if (S[6] != ".") need(S[6]) }
				if (type != "polygon" && type != "source") defined[id] = 1
				printf "PRIM %s %s %d", type, id, nr
				if (type == "source") printf " %s %s %s %s", R[1], R[2], R[3], R[4]
				printf "\n"
			}
		}
	}')
}
for m in trans-normal trans-diffuse transdata bsdf; do
	scan "$m" >"$T/scan-$m"
	check "$m: no undefined modifier, missing file or bad count" \
	    sh -c "! grep '^ERR' '$T/scan-$m'"
	check "$m: six polygons (room + pane), sun, sky and ground" \
	    [ "$(grep -c '^PRIM polygon' "$T/scan-$m")" -eq 6 -a \
	    "$(grep -c '^PRIM source' "$T/scan-$m")" -eq 3 ]
done
check "transdata: the material is read through xform" \
    grep -q '^PRIM transdata lumen-sandwich-70 6$' "$T/scan-transdata"
check "bsdf: BSDF material, XML in the scene" \
    grep -q '^PRIM BSDF lumen-sandwich-70 0$' "$T/scan-bsdf"
check "bsdf: up vector +z, thickness 0" \
    grep -q "^6 0 $B.xml 0 0 1 .\$" "$S/$B-product-bsdf.rad"

# The BSDF's room side is not black: both reflection blocks are there,
# and their hemispherical reflectances, computed here from the matrices
# with the Klems Full projected solid angles (pi (sin^2 hi - sin^2 lo) /
# nphi per band), are the example's 0.29 (Rd 0.21 + Rs 0.08 declared;
# its BRDF set measured them) on both sides: the back is the front's
# copy (stated in the comment), so the two agree column by column.
awk '
	BEGIN { split("0 5 15 25 35 45 55 65 75 90", tb, " ")
		split("1 8 16 20 24 24 24 16 12", np, " ")
		d2r = atan2(1, 1) / 45; p = 0
		for (b = 1; b <= 9; b++) for (k = 0; k < np[b]; k++)
			lam[p++] = 4 * atan2(1, 1) * \
			    (sin(tb[b + 1] * d2r) ^ 2 - sin(tb[b] * d2r) ^ 2) / np[b] }
	/<WavelengthDataDirection>/ { dir = $0; gsub(/.*<WavelengthDataDirection>|<\/.*/, "", dir) }
	/<ScatteringData>/ { on = 1; row = 0; next }
	/<\/ScatteringData>/ { on = 0; nb[dir] = row; next }
	on && NF > 0 { for (i = 1; i <= NF; i++) { v = $i; sub(/,$/, "", v)
		cs[dir, i - 1] += lam[row] * v }; row++ }
	END {
		for (i = 0; i < 145; i++) {
			f = cs["Reflection Front", i]; b = cs["Reflection Back", i]
			hf += lam[i] * f / (4 * atan2(1, 1))
			hb += lam[i] * b / (4 * atan2(1, 1))
			if (b - f > 1e-6 || f - b > 1e-6) diff++
		}
		printf "%d %d %.4f %.4f %d\n", nb["Reflection Front"],
		    nb["Reflection Back"], hf, hb, diff
	}' "$S/$B.xml" >"$T/refl"
read -r nf nb hf hb ndiff <"$T/refl"
check "bsdf: Reflection Front and Back, 145 rows each ($nf, $nb)" \
    [ "$nf" -eq 145 -a "$nb" -eq 145 ]
check "bsdf: room side reflects $hb, lit side $hf (0.29 +- 0.01)" awk \
    -v f="$hf" -v b="$hb" -v n="$ndiff" 'BEGIN { exit !(f > 0.28 &&
    f < 0.30 && b > 0.28 && b < 0.30 && n == 0) }'
check "bsdf: the comment says the back block is assumed" grep -q \
    "^Reflection Back: no BRDF set; ASSUMED equal to Reflection Front" \
    "$S/$B.xml"

# The sun: at solar noon on the equinox (21 March; Cooper's declination
# -0.4 deg) at 45.32 N, altitude 90 - 45.32 + decl, 44.68 +- 0.5 by hand;
# due south, which is 25.2 deg west (-x) of the facade's normal -y.
grep '^PRIM source sun ' "$T/scan-trans-normal" | awk '{
	d2r = atan2(1, 1) / 45
	alt = atan2($7, sqrt($5 * $5 + $6 * $6)) / d2r
	decl = 23.45 * sin(360 * (284 + 80) / 365 * d2r)
	az = atan2(-$5, -$6) / d2r
	print alt, 90 - 45.32 + decl, az, $8 }' >"$T/sun"
read -r alt want az size <"$T/sun"
check "sun altitude $alt, independently $want" awk -v a="$alt" -v w="$want" \
    'BEGIN { exit !(a - w < 0.5 && w - a < 0.5 && a > 44.18 && a < 45.18) }'
check "sun azimuth $az deg west of the facade normal" awk -v a="$az" \
    'BEGIN { exit !(a > 25.1 && a < 25.3) }'
check "sun 0.533 deg wide" [ "$size" = 0.533 ]
check "sky file gives the gensky command" \
    grep -q '^#   !gensky 3 21 +12 -a 45.32 -o 75.67 -m 75 +s -g 0.22 | xform -rz -25.2$' \
    "$S/$B-sky.rad"

# Sensors: six rays, five inside the room on its centre axis, one outside.
sed '/^#/d' "$S/$B-sensors.pts" >"$T/pts"
check "six sensor rays of six numbers" awk 'NF != 6 { bad = 1 }
    END { exit bad || NR != 6 }' "$T/pts"
check "five inside the room, on the axis x = 1.425" awk '
    $2 > 0 && $2 < 4.5 && $3 > 0 && $3 < 2.96 && $1 == 1.425 { n++ }
    END { exit n != 5 }' "$T/pts"
check "desk sensors face up at 0.85 m, ceiling sensors down" awk '
    $2 > 0 && !(($6 == 1 && $3 == 0.85) || ($6 == -1 && $3 > 2.9)) { bad = 1 }
    END { exit bad }' "$T/pts"

# run.sh: POSIX sh, refuses to run without Radiance.
check "run.sh parses" sh -n "$S/$B-run.sh"
mkdir "$T/emptybin"
PATH=$T/emptybin /bin/sh "$S/$B-run.sh" >"$T/run.out" 2>"$T/run.err"
rc=$?
check "run.sh without oconv exits 1" [ "$rc" -eq 1 ]
check "and says what is missing" grep -q "'oconv' is not installed" \
    "$T/run.err"
check "run.sh runs every model" \
    grep -q "^models='trans-normal trans-diffuse transdata bsdf'$" \
    "$S/$B-run.sh"

# The script's plumbing, with stand-ins for Radiance: oconv checks that
# its files exist, rtrace answers 1 1 1 per ray, rcalc applies its
# formula; the table must have one row per sensor and one column per
# model, each 179 lx.
mkdir "$T/fakebin"
cat >"$T/fakebin/oconv" <<'EOS'
#!/bin/sh
for f in "$@"; do [ -f "$f" ] || { echo "oconv: no $f" >&2; exit 1; }; done
echo octree
EOS
cat >"$T/fakebin/rtrace" <<'EOS'
#!/bin/sh
awk 'NF == 6 { print 1, 1, 1 } NF != 6 { exit 1 }'
EOS
cat >"$T/fakebin/rcalc" <<'EOS'
#!/bin/sh
awk '{ print 179 * (.265 * $1 + .670 * $2 + .065 * $3) }'
EOS
printf '#!/bin/sh\ncat "$@"\n' >"$T/fakebin/xform"
chmod +x "$T/fakebin"/*
cp -r "$S" "$T/run"
PATH=$T/fakebin:$PATH sh "$T/run/$B-run.sh" >"$T/run.out" 2>"$T/run.err"
rc=$?
check "run.sh with stand-ins exits 0" [ "$rc" -eq 0 ]
check "prints a header with the four models" grep -q \
    '^sensor  *x y z (m)  *trans-normal  *trans-diffuse  *transdata  *bsdf$' \
    "$T/run.out"
check "and one row per sensor, 179 lx in every model" [ "$(awk \
    '$1 ~ /^(desk|ceil|facade)/ && NF == 8 && $5 == 179 && $8 == 179' \
    "$T/run.out" | wc -l)" -eq 6 ]
check "writing each model's octree and illuminances" \
    [ -s "$T/run/$B-bsdf.oct" -a -s "$T/run/$B-transdata.lux" ]

tr --db "$db" export lumen-sandwich-70 --format scene --out "$T/s2"
check "scene is byte-identical when exported again" diff -r "$S" "$T/s2"
tr --db "$db" export --verify "$S/$B-room.rad"
check "verify: a scene file is a recorded export" grep -q current "$T/out"

# The JSON record lists the scene; the bundle holds it, each name once.
tr --db "$db" export lumen-sandwich-70 --format json --format bundle \
    --out "$T/j"
J=$T/j/lumen-sandwich-70-v1.json
check "json lists the 14 scene files" \
    [ "$(jq '[.exports[] | select(.format == "scene")] | length' "$J")" -eq 14 ]
check "json names every file once" \
    [ "$(jq -r '.exports[].file' "$J" | sort | uniq -d | wc -l)" -eq 0 ]
ok_all=1
for name in $(jq -r '.exports[] | select(.format == "scene") | .file' "$J"); do
	want=$(jq -r --arg n "$name" '.exports[] | select(.file == $n) | .sha256' "$J")
	got=$(sha256sum "$S/$name" | cut -d' ' -f1)
	[ "$want" = "$got" ] || ok_all=0
done
check "json hashes equal the scene files" [ "$ok_all" = 1 ]

# The scene's transdata is the default (compensated) one: from its parsed
# reals (the last 6 numbers of the .rad), .dat and the .cal's constant K
# (f = K/PI on the viewer's side), radiance-materials.md 3.1-3.3:
# T(theta) = pi C A5 (1 - A4) dat(theta) against the sphere CSV, T_sky =
# C A5 (1 - A4) against the QA run's T_dd, R indirect C (1 - A5 (1 - A4))
# and R direct C (1 - A4)(1 - A5) + A4 K against its Rd + Rs.
qa=$(jq -r '.derived | "\(.r_diffuse.value) \(.r_specular.value) \(.t_dd.value)"' "$J")
K=$(sed -n 's|^tshape(v, dx, dy, dz, om) = if(dx\*NxP + dy\*NyP + dz\*NzP, \([0-9.]*\)/PI, v);$|\1|p' \
    "$S/$B-transdata.cal")
check "scene transdata: the .cal's constant on the viewer's side ($K/PI)" [ -n "$K" ]
r=$(awk '{ sub(/#.*/, ""); for (i = 1; i <= NF; i++) print $i }' \
    "$S/$B-transdata.rad" | tail -n 6 | paste -sd ' ' -)
awk '{ sub(/#.*/, ""); for (i = 1; i <= NF; i++) print $i }' \
    "$S/$B-transdata.dat" | sed -n '22,$p' >"$T/sdat"
awk -v r="$r" -v K="$K" -v qa="$qa" -v csv="$EX/sphere.csv" '
function off(a, b) { return a / b - 1 > 2e-5 || a / b - 1 < -2e-5 }
BEGIN { split(r, a, " "); split(qa, q, " "); rd = q[1]; rs = q[2]; tdd = q[3]
	c = a[1]; a4 = a[4]; a5 = a[5]; teff = c * a5 * (1 - a4)
	while ((getline l < csv) > 0) {
		if (l ~ /^#/ || l ~ /^theta/) continue
		split(l, x, ","); want[n++] = x[2] }
	if (a[6] != 1 || K != c || off(c, rd + rs + tdd)) bad++
	if (off(teff, tdd)) bad++
	if (off(c * (1 - a5 * (1 - a4)), rd + rs)) bad++
	if (off(c * (1 - a4) * (1 - a5) + a4 * K, rd + rs)) bad++
	pi = atan2(0, -1) }
{ if (NR <= n && off(pi * teff * $1, want[NR - 1])) bad++ }
END { exit !(NR == 17 && bad == 0) }' "$T/sdat"
check "scene transdata: T(theta), T_sky = T_dd; R direct = R indirect = Rd + Rs" \
    [ $? -eq 0 ]
mkdir "$T/unpack"
tar xzf "$T/j/lumen-sandwich-70-v1.tar.gz" -C "$T/unpack"
check "bundle holds the scene" cmp -s "$S/$B-run.sh" \
    "$T/unpack/lumen-sandwich-70-v1/$B-run.sh"
check "bundle lists no name twice" [ "$(tar tzf \
    "$T/j/lumen-sandwich-70-v1.tar.gz" | sort | uniq -d | wc -l)" -eq 0 ]
finish
