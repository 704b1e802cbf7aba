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
	grep -q 'export: trans[a-z-]*/1' "$f" || hdr=0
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
check "and Rd + C Rs for indirect light" grep -q '^#     sky    0.1621    0.1621    0.1621     +0.00%     +0.00%  0.2434   -16.13%$' "$B-transdata.rad"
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

tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" export --verify "$B-trans-normal.rad"
check "verify: a v1 export after version 2 is superseded" grep -q 'superseded by lumen-sandwich-70@2' "$T/out"
check "superseded exits 1" [ "$rc" -eq 1 ]
finish
