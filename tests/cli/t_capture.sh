# t_capture.sh - transreg capture sphere end to end through the replay
# source (recorded reports in tests/fixtures/hid/ fed through the code
# path a device feeds), the CSV and provenance stub it writes, then a
# sphere-only submission around them: submit and check.  And devices.
. tests/cli/lib.sh
FX=$TR_TOP/tests/fixtures/hid
db=$(newdb)

# cap ARGS...: capture with stdin from $T/in; like tr otherwise.
cap() {
	"$TRANSREG_BIN" capture "$@" <"$T/in" >"$T/out" 2>"$T/err"
	rc=$?
	return 0
}
# enter N: N operator confirmations (empty lines) in $T/in.
enter() {
	i=0
	: >"$T/in"
	while [ "$i" -lt "$1" ]; do echo >>"$T/in"; i=$((i + 1)); done
}

enter 17				# the reference and 16 angles
cap sphere --replay "$FX/als-session.txt" --angles 0:75:5 \
    --out "$T/sphere.csv"
check "capture from the replay" [ "$rc" -eq 0 ]
check "prints the CSV and the stub" [ "$(cat "$T/out")" = "$(printf \
    '%s\n%s' "$T/sphere.csv" "$T/sphere.provenance.json")" ]
check "one prompt per reading, on stderr" \
    [ "$(grep -c 'press Enter when ready' "$T/err")" = 17 ]
check "names the field it found" grep -q 'illuminance: report id 3, bits 32..47, logical 0..50000, unit exponent -2' "$T/err"
check "skips the report outside the logical range" grep -q 'sample at 30 degrees: skipped 1 report outside the logical range' "$T/err"
check "header row" grep -qx 'theta_deg,value,uncertainty' "$T/sphere.csv"
check "16 rows" [ "$(grep -c '^[0-9]' "$T/sphere.csv")" = 16 ]
check "comments: device" grep -q '^# device: Example Photometrics ALS-2 illuminance head (USB 04d8:0b41, serial 0001)$' "$T/sphere.csv"
check "comments: reports per reading" grep -q '^# reports per reading: 20;' "$T/sphere.csv"
check "comments: reference" grep -q '^# reference: 412.428 lx (sd 0.85 lx)' "$T/sphere.csv"
check "comments: date" grep -Eq '^# date: [0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z$' "$T/sphere.csv"

# T = mean(E_s) / mean(E_r), u = sqrt((sd_s/E_r)^2 + (E_s sd_r/E_r^2)^2),
# worked out from the recorded reports apart from transreg.
cat >"$T/expect" <<'EOF'
0,0.239880,0.000810
5,0.237950,0.000701
10,0.234697,0.000828
15,0.229154,0.000755
20,0.222008,0.000763
25,0.213069,0.000631
30,0.203260,0.000693
35,0.192081,0.000676
40,0.180103,0.000528
45,0.167153,0.000741
50,0.154259,0.000602
55,0.140046,0.000614
60,0.127170,0.000560
65,0.113911,0.000643
70,0.100989,0.000630
75,0.085215,0.000679
EOF
grep '^[0-9]' "$T/sphere.csv" >"$T/rows"
check "angles, values and uncertainties" awk -F, '
    NR == FNR { t[NR] = $1; v[NR] = $2; u[NR] = $3; n = NR; next }
    { k++; d1 = $2 - v[k]; d2 = $3 - u[k]
      if ($1 != t[k] || d1 > 2e-6 || d1 < -2e-6 || d2 > 2e-6 || d2 < -2e-6)
          bad = 1 }
    END { exit bad || k != n }' "$T/expect" "$T/rows"
check "values within 0..1" awk -F, '$2 < 0 || $2 > 1 || $3 <= 0 { bad = 1 }
    END { exit bad }' "$T/rows"

P=$T/sphere.provenance.json
check "stub: measured_on is today (UTC)" sh -c "[ \"\$(jq -r .measured_on '$P')\" = \"\$(date -u +%F)\" ] || [ \"\$(jq -r .measured_on '$P')\" = \"\$(date -u -d yesterday +%F)\" ]"
check "stub: instrument names the device" sh -c "jq -r .instrument '$P' | grep -q 'Example Photometrics ALS-2 illuminance head (USB 04d8:0b41, serial 0001)'"
check "stub: method" sh -c "jq -r .method '$P' | grep -q 'mean of 20 reports'"
check "stub: relative_uncertainty, the largest u/T" [ "$(jq .relative_uncertainty "$P")" = 0.008 ]
check "stub: only provenance keys" [ "$(jq -c 'keys' "$P")" = '["instrument","measured_on","method","notes","relative_uncertainty"]' ]

# A sphere-only product around the capture: the stub pasted into the
# manifest, the lab added.
jq -n --slurpfile p "$P" '{format: "transreg-submission/1",
    manufacturer: {slug: "hid-lab", name: "HID Lab"},
    product: {slug: "hid-capture-panel", name: "HID capture panel",
        type: "translucent-panel"},
    measurements: [{kind: "sphere-transmittance", side: "front",
        format: "csv", file: "sphere.csv",
        provenance: ($p[0] + {lab: "Test Sphere Lab"})}]}' >"$T/manifest.json"
tr --db "$db" init
tr --db "$db" submit "$T/manifest.json"
check "submit accepts the capture" [ "$rc" -eq 0 ]
check "as version 1" grep -qx 'hid-capture-panel@1' "$T/out"
tr --db "$db" show --json hid-capture-panel
check "16 points stored" [ "$(jq '.sphere_curves[0].point_count' "$T/out")" = 16 ]
tr --db "$db" check hid-capture-panel
check "check runs (0 or 1, no crash)" [ "$rc" -eq 0 -o "$rc" -eq 1 ]
check "coverage passes" grep -Eq '^  coverage +pass' "$T/out"
check "T(0) from the sphere" grep -Eq 'T\(0\) +0\.2399 \(sphere\)' "$T/out"
tr check --files "$T/manifest.json"
check "check --files too" [ "$rc" -eq 0 -o "$rc" -eq 1 ]

# Fewer reports per reading: the first N usable ones.
enter 17
cap sphere --replay "$FX/als-session.txt" --angles 0:75:5 --reports 5 \
    --out "$T/five"
check "--reports 5" [ "$rc" -eq 0 ]
check "says so" grep -q '^# reports per reading: 5;' "$T/five"
check "and differs" [ "$(grep '^0,' "$T/five")" != "$(grep '^0,' "$T/sphere.csv")" ]
check "the stub of an --out without .csv" [ -s "$T/five.provenance.json" ]

# Operator: end of input, q.
enter 4
cap sphere --replay "$FX/als-session.txt" --angles 0:75:5 --out "$T/eof.csv"
check "end of input is a failure" [ "$rc" -eq 1 ]
check "naming the reading" grep -q 'no confirmation for sample at 15 degrees (end of standard input); nothing written' "$T/err"
check "and nothing is written" [ ! -e "$T/eof.csv" -a ! -e "$T/eof.provenance.json" ]
printf '\n\nq\n' >"$T/in"
cap sphere --replay "$FX/als-session.txt" --angles 0:75:5 --out "$T/q.csv"
check "q stops" [ "$rc" -eq 1 ]
check "with a message" grep -q 'stopped by the operator; nothing written' "$T/err"
check "and nothing is written" [ ! -e "$T/q.csv" ]

# The recording and the angles disagree.
enter 17
cap sphere --replay "$FX/als-session.txt" --angles 0:75:10 --out "$T/m.csv"
check "angles not in the recording" [ "$rc" -eq 1 ]
check "names both" grep -q "als-session.txt:[0-9]*: the recording's next reading is for 5 degrees, not for 10 degrees" "$T/err"
enter 17
cap sphere --replay "$FX/als-session.txt" --angles 0:75:5 --reports 30 \
    --out "$T/m.csv"
check "more reports than recorded" [ "$rc" -eq 1 ]
check "says how many" grep -q 'the recorded reading for the reference ends after [0-9]* reports (22 of 30 usable reports, 0 outside the logical range, [0-9]* of other reports)' "$T/err"

# A sample reading above the reference.
enter 2
cap sphere --replay "$FX/als-bright.txt" --angles 0 --reports 3 \
    --out "$T/b.csv"
check "sample above the reference is refused" [ "$rc" -eq 1 ]
check "naming the angle" grep -q 'sample reading 120 lx at 0 degrees is above the reference 100.01 lx' "$T/err"
check "nothing written" [ ! -e "$T/b.csv" ]

# Usage.
enter 0
cap sphere --angles 0:75:5 --out "$T/u.csv"
check "no source is a usage error" [ "$rc" -eq 2 ]
cap sphere --replay "$FX/als-session.txt" --device 04d8:0b41 --angles 0 \
    --out "$T/u.csv"
check "two sources are a usage error" [ "$rc" -eq 2 ]
cap frob --replay "$FX/als-session.txt" --angles 0 --out "$T/u.csv"
check "only sphere" [ "$rc" -eq 2 ]
check "says so" grep -q "'sphere' is the only kind" "$T/err"
cap sphere --replay "$FX/als-session.txt" --angles 0:95:5 --out "$T/u.csv"
check "angles above 90 are a usage error" [ "$rc" -eq 2 ]
cap sphere --replay "$FX/als-session.txt" --angles 10,5 --out "$T/u.csv"
check "decreasing angles are a usage error" [ "$rc" -eq 2 ]
cap sphere --replay "$FX/als-session.txt" --angles 0 --reports 0 \
    --out "$T/u.csv"
check "--reports 0 is a usage error" [ "$rc" -eq 2 ]
cap sphere --device 04d8 --angles 0 --out "$T/u.csv"
check "--device needs VID:PID" [ "$rc" -eq 2 ]
cap sphere --replay "$T/none.txt" --angles 0 --out "$T/u.csv"
check "a missing replay file fails" [ "$rc" -eq 1 ]
printf 'transreg-hid-replay/1\ndevice 1:2\ndescriptor 05 20 09 41 a1 01\nreading reference\n' >"$T/open.txt"
cap sphere --replay "$T/open.txt" --angles 0 --out "$T/u.csv"
check "a malformed descriptor fails" [ "$rc" -eq 1 ]
check "naming the byte" grep -q 'open.txt: byte 4: collection is not closed' "$T/err"

# devices: whatever this machine has, no crash.
tr devices
check "devices runs" [ "$rc" -eq 0 ]
tr devices --sensors
check "devices --sensors runs" [ "$rc" -eq 0 ]
tr devices extra
check "devices takes no operand" [ "$rc" -eq 2 ]
enter 1
cap sphere --device 0000:0000 --angles 0 --out "$T/d.csv"
check "no such device" [ "$rc" -eq 1 ]
check "says so" grep -q 'no HID device 0000:0000' "$T/err"

finish
