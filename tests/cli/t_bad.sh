# t_bad.sh - the malformed-submission corpus, tests/bad/NN-name/.  Each
# case is a complete submission (manifest.json and the files it names),
# an `expect` line that must appear in stderr, and optionally a setup.sh
# that creates what cannot be committed (a FIFO, a file above the cap).
# Each must be refused with exit 1, leaving the registry as it was.
. tests/cli/lib.sh
db=$(newdb)
BAD=$TR_TOP/tests/bad

# A submit that hangs (a FIFO opened for reading) must fail, not block.
if command -v timeout >/dev/null 2>&1; then TMO="timeout 60"; else TMO=; fi

tr --db "$db" init
check "init a registry" [ "$rc" -eq 0 ]
tr --db "$db" submit "$EX/manifest.json"
check "submit the example" [ "$rc" -eq 0 ]

# run_case DIR: copy the case to a fresh $T/case, set it up, submit it
# from inside (so that the paths in messages are relative and stable).
run_case() {
	rm -rf "$T/case"
	cp -R "$1" "$T/case"
	rm -f "$T/case/expect" "$T/case/setup.sh"
	if [ -f "$1/setup.sh" ] && ! (cd "$T/case" && sh "$1/setup.sh"); then
		echo "# $1/setup.sh failed"
		rc=setup
		return 0
	fi
	(cd "$T/case" && $TMO "$TRANSREG_BIN" --db "$db" submit manifest.json) \
	    >"$T/out" 2>"$T/err"
	rc=$?
}

ncase=0
for d in "$BAD"/[0-9]*/; do
	d=${d%/}
	cn=$(basename "$d")
	ncase=$((ncase + 1))
	before=$(dbsum "$db")
	run_case "$d"
	check "$cn: exit 1" [ "$rc" = 1 ]
	want=$(cat "$d/expect")
	if [ -n "$want" ] && grep -qF -- "$want" "$T/err"; then
		ok "$cn: message"
	else
		notok "$cn: message"
		echo "#   expected: $want"
		sed 's/^/#   got:      /' "$T/err"
	fi
	check "$cn: registry unchanged" [ "$(dbsum "$db")" = "$before" ]
done
rm -rf "$T/case"
check "the corpus has at least 36 cases ($ncase)" [ "$ncase" -ge 36 ]

# Two manifests in one call: each is its own transaction, so the good one
# is stored and the bad one reported.
mkdir "$T/good"
cp -R "$EX"/* "$T/good/"
sed 's/"slug": "lumen-sandwich-70"/"slug": "lumen-sandwich-70-b"/' \
    "$EX/manifest.json" >"$T/good/manifest.json"
cp -R "$BAD"/*-sphere-nan "$T/bad1"
tr --db "$db" show --json lumen-sandwich-70
v0=$(jq .version "$T/out")
(cd "$T" && "$TRANSREG_BIN" --db "$db" submit good/manifest.json \
    bad1/manifest.json) >"$T/out" 2>"$T/err"
rc=$?
check "good + bad in one call: exit 1" [ "$rc" -eq 1 ]
check "the good one is stored" grep -qx 'lumen-sandwich-70-b@1' "$T/out"
check "the bad one is reported" \
    grep -qF "bad1/sphere.csv:5:4: value 'nan' is not finite" "$T/err"
check "and counted" grep -qF '1 stored, 1 failed' "$T/err"
tr --db "$db" show --json lumen-sandwich-70-b
check "the good one can be shown" [ "$rc" -eq 0 ]
tr --db "$db" show --json lumen-sandwich-70
check "the bad one left no version behind" [ "$(jq .version "$T/out")" = "$v0" ]

tr --db "$db" verify
check "verify still passes" [ "$rc" -eq 0 ]

finish
