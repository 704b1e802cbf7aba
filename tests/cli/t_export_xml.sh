# t_export_xml.sh - the bsdf-xml export of the example: schema-valid
# (xmllint --schema, when installed), Transmission Front columns equal to
# the sphere curve, Transmission Back its exact reciprocal, the same
# bytes twice, recognised by export --verify.
. tests/cli/lib.sh
db=$(newdb)
XSD=$TR_TOP/../shared/formats/BSDF-v1.7.7.xsd
f=$T/x/lumen-sandwich-70-v1.xml

tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" export --list
check "bsdf-xml is listed" grep -q '^bsdf-xml  *2  WINDOW BSDF XML: an imported file as it came in (every band and block), else Klems Full, Visible' "$T/out"

tr --db "$db" export --format bsdf-xml --out "$T/x" lumen-sandwich-70
check "export --format bsdf-xml" [ "$rc" -eq 0 ]
check "one file, its path and hash printed" grep -qE "^bsdf-xml	$f	[0-9a-f]{64}\$" "$T/out"
check "the file is there" [ -s "$f" ]

if ! command -v xmllint >/dev/null 2>&1; then
	skip "valid against BSDF-v1.7.7.xsd (xmllint)" "xmllint not installed (apt libxml2-utils)"
elif [ ! -f "$XSD" ]; then
	skip "valid against BSDF-v1.7.7.xsd (xmllint)" "no $XSD"
else
	xmllint --noout --schema "$XSD" "$f" >"$T/lint" 2>&1
	check "valid against BSDF-v1.7.7.xsd (xmllint)" grep -q ' validates$' "$T/lint"
fi

# The document names itself in its opening comment.
check "comment: product and version" grep -q '^  product: lumen-sandwich-70@1 (submitted)$' "$f"
check "comment: export format and version" grep -q '^  export: bsdf-xml/2$' "$f"
check "comment: content hash" grep -qE '^  content-sha256: [0-9a-f]{64}$' "$f"
check "comment: the scale factors" grep -q 'scaled to the sphere transmittance curve' "$f"
check "header from the product" grep -q '<Name>Lumen Sandwich 70 (synthetic)</Name>' "$f"
check "thickness in millimetres" grep -q '<Thickness unit="Millimeter">70</Thickness>' "$f"
check "four blocks: TF, TB, RF, RB (the room side assumed equal to RF)" [ "$(grep -c '<WavelengthDataDirection>' "$f")" = 4 ]

# Transmission Front: every column's sum_o Lambda_o M[o][i] against the
# sphere curve at the column's theta (linear; beyond the curve's last
# angle falling linearly to 0 at 90 degrees, the T_dd model).  And
# Transmission Back[o][i] == Transmission Front[rho(i)][rho(o)], as text.
awk -v sphere="$EX/sphere.csv" '
BEGIN {
	pi = atan2(0, -1)
	nb = split("0 5 15 25 35 45 55 65 75", lo, " ")
	split("5 15 25 35 45 55 65 75 90", hi, " ")
	split("1 8 16 20 24 24 24 16 12", nphi, " ")
	split("0 10 20 30 40 50 60 70 82.5", th, " ")
	p = 0
	for (b = 1; b <= nb; b++) {
		c1 = cos(lo[b] * pi / 180); c2 = cos(hi[b] * pi / 180)
		for (k = 0; k < nphi[b]; k++) {
			lam[p] = pi * (c1 * c1 - c2 * c2) / nphi[b]
			theta[p] = th[b]
			rho[p] = p - k + (k + int(nphi[b] / 2)) % nphi[b]
			p++
		}
	}
	ns = 0
	while ((getline line < sphere) > 0) {
		if (line ~ /^#/ || line ~ /^theta/)
			continue
		split(line, f, ",")
		st[ns] = f[1] + 0; sv[ns] = f[2] + 0; ns++
	}
}
/<WavelengthDataDirection>/ {
	blk = $0
	sub(/.*<WavelengthDataDirection>/, "", blk)
	sub(/<.*/, "", blk)
}
/<ScatteringData>/ { row = 0; inm = 1; next }
/<\/ScatteringData>/ { inm = 0; nblk[blk] = row; next }
inm {
	for (i = 1; i <= NF; i++)
		m[blk, row, i - 1] = $i
	if (NF != 145)
		bad = "row " row " of " blk " has " NF " values"
	row++
}
function curve(t,    k, w) {
	if (t <= st[0])
		return sv[0]
	for (k = 0; k + 1 < ns; k++)
		if (t <= st[k + 1]) {
			w = (t - st[k]) / (st[k + 1] - st[k])
			return sv[k] + (sv[k + 1] - sv[k]) * w
		}
	return sv[ns - 1] * (90 - t) / (90 - st[ns - 1])
}
END {
	if (bad != "") { print bad; exit 1 }
	tf = "Transmission Front"; tb = "Transmission Back"
	if (nblk[tf] != 145 || nblk[tb] != 145) { print "missing rows"; exit 1 }
	worst = 0
	for (i = 0; i < 145; i++) {
		s = 0
		for (o = 0; o < 145; o++)
			s += lam[o] * m[tf, o, i]
		e = s / curve(theta[i]) - 1
		if (e < 0) e = -e
		if (e > worst) worst = e
	}
	nrec = 0
	for (o = 0; o < 145; o++)
		for (i = 0; i < 145; i++)
			if (m[tb, o, i] != m[tf, rho[i], rho[o]])
				nrec++
	printf "worst=%.3g nonreciprocal=%d\n", worst, nrec
	exit !(worst < 1e-4 && nrec == 0)
}' "$f" >"$T/sums"
arc=$?
check "TF column sums = sphere curve, TB = reciprocal of TF ($(cat "$T/sums"))" [ "$arc" -eq 0 ]

# The fidelity table of the comment, recomputed here: for each angle of
# the sphere CSV, the band Radiance looks up (the last whose lower bound
# is <= theta), the mean over its patches of the written TF and RF column
# sums, the deviation from the CSV, edge rows at a band's lower bound,
# extrapolated where the band's centre is beyond the CSV's last angle;
# the sky row: sum_i Lambda_i T(i) / pi.  Every printed number within
# its last digit.
awk -v sphere="$EX/sphere.csv" '
function abs(x) { return x < 0 ? -x : x }
function near(a, b, tol) { return abs(a - b) <= tol }
BEGIN {
	pi = atan2(0, -1)
	nb = split("0 5 15 25 35 45 55 65 75", lo, " ")
	split("5 15 25 35 45 55 65 75 90", hi, " ")
	split("1 8 16 20 24 24 24 16 12", nphi, " ")
	split("0 10 20 30 40 50 60 70 82.5", th, " ")
	p = 0
	for (b = 1; b <= nb; b++) {
		c1 = cos(lo[b] * pi / 180); c2 = cos(hi[b] * pi / 180)
		first[b] = p
		for (k = 0; k < nphi[b]; k++) {
			lam[p] = pi * (c1 * c1 - c2 * c2) / nphi[b]
			band[p++] = b
		}
	}
	ns = 0
	while ((getline line < sphere) > 0) {
		if (line ~ /^#/ || line ~ /^theta/)
			continue
		split(line, f, ",")
		st[ns] = f[1] + 0; sv[ns] = f[2] + 0; ns++
	}
}
/<WavelengthDataDirection>/ {
	blk = $0
	sub(/.*<WavelengthDataDirection>/, "", blk)
	sub(/<.*/, "", blk)
}
/^  theta  measured  band/ { intab = 1; next }
intab && /^-->/ { intab = 0 }
intab { nr++; R[nr] = $0 }
/<ScatteringData>/ { row = 0; inm = 1; next }
/<\/ScatteringData>/ { inm = 0; next }
inm {
	for (i = 1; i <= NF; i++)
		cs[blk, i - 1] += lam[row] * $i
	row++
}
function bandmean(bl, b,   i, s, n) {
	for (i = 0; i < 145; i++)
		if (band[i] == b) { s += cs[bl, i]; n++ }
	return s / n
}
END {
	tf = "Transmission Front"; rf = "Reflection Front"
	if (nr != ns + 1) { print "rows " nr " for " ns " angles"; exit 1 }
	for (j = 0; j < ns; j++) {
		n = split(R[j + 1], F, " ")
		t = st[j]; b = 1
		while (b < nb && lo[b + 1] <= t) b++
		T = bandmean(tf, b); Rr = bandmean(rf, b)
		dev = (T / sv[j] - 1) * 100
		d = F[6]; sub(/%/, "", d)
		if (F[1] != t || !near(F[2], sv[j], 5e-5) ||
		    F[3] != lo[b] "-" hi[b] || F[4] != th[b] ||
		    !near(F[5], T, 5e-5) || !near(d, dev, 0.006) ||
		    !near(F[7], Rr, 5e-5)) { print "row " t ": " R[j + 1]; bad++ }
		edge = (b > 1 && t == lo[b])
		if (edge != (R[j + 1] ~ /edge \(below: /)) { print "edge " t; bad++ }
		if (edge) {
			e = R[j + 1]; sub(/.*below: /, "", e); sub(/,.*/, "", e)
			if (!near(e, bandmean(tf, b - 1), 5e-5)) { print "below " t; bad++ }
		}
		ex = (th[b] > st[ns - 1])
		if (ex != (R[j + 1] ~ /extrapolated/)) { print "extrap " t; bad++ }
		if (ex) nex++
		if (t == 45) d45 = dev
		if (t == 75) d75 = dev
	}
	split(R[nr], F, " ")
	for (i = 0; i < 145; i++) sky += lam[i] * cs[tf, i] / pi
	if (F[1] != "sky" || !near(F[5], sky, 5e-5)) { print "sky " R[nr]; bad++ }
	printf "bad=%d extrapolated=%d dev45=%.2f%% dev75=%.2f%% sky=%.4f\n",
	    bad, nex, d45, d75, sky
	exit !(bad == 0 && nex == 1)
}' "$f" >"$T/fid"
arc=$?
check "fidelity table = the matrices' band sums vs the CSV ($(tail -1 "$T/fid"))" \
    [ "$arc" -eq 0 ]

# Deterministic: a second export gives the same bytes.
tr --db "$db" export --format bsdf-xml --out "$T/y" lumen-sandwich-70
check "exported again" [ "$rc" -eq 0 ]
check "the same bytes twice" cmp -s "$f" "$T/y/lumen-sandwich-70-v1.xml"
LC_ALL=de_DE.UTF-8 "$TRANSREG_BIN" --db "$db" export --format bsdf-xml \
    --out "$T/z" lumen-sandwich-70 >/dev/null 2>&1
check "and in another locale" cmp -s "$f" "$T/z/lumen-sandwich-70-v1.xml"

tr --db "$db" export --verify "$f"
check "export --verify recognises it" [ "$rc" -eq 0 ]
check "as current" grep -q "unmodified export 'bsdf-xml' of lumen-sandwich-70@1 (submitted), current" "$T/out"
sed 's/0\.0/0.1/' "$f" >"$T/tampered.xml"
tr --db "$db" export --verify "$T/tampered.xml"
check "a changed copy is not recognised" [ "$rc" -eq 1 ]

finish
