# t_readme.sh - every command README.md shows is run by a test.  README
# shows exactly the two commands of "The two commands" and, under
# "Serving the registry", the serve command that t_serve.sh runs on the
# demo's registry (any other block must be marked text); here tools/deps.sh runs, 'make demo' is checked to
# be examples/demo.sh on the built program and that script runs on a
# scratch copy of the examples, and 'make check' is checked to be
# tests/run.sh, which is running this test.  Every relative link of
# README leads to a file.
. tests/cli/lib.sh
R=$TR_TOP/README.md

# The commands of the block under "## The two commands", comments cut.
awk '/^## The two commands/ { on = 1; next } on && /^## / { exit }
    on && /^```sh$/ { code = 1; next } code && /^```$/ { exit }
    code { sub(/[ \t]*#.*/, ""); print }' "$R" >"$T/cmds"
printf '%s\n' 'sh tools/deps.sh && make demo' \
    'sh tools/deps.sh && make check' >"$T/want"
if cmp -s "$T/cmds" "$T/want"; then
	ok "README shows the two commands"
else
	notok "README shows the two commands"
	diff "$T/want" "$T/cmds" | sed 's/^/# /'
fi
# No other command block: every fenced block but those two says text.
nblk=$(grep -c '^```' "$R")
ntext=$(grep -c '^```text$' "$R")
nserve=$(awk '/^## Serving the registry/ { on = 1; next } on && /^## / { exit }
    on && /^```sh$/ { n++ } END { print n + 0 }' "$R")
check "README: one command block under Serving the registry (t_serve.sh)" \
    [ "$nserve" -eq 1 ]
check "README has no other command blocks" [ "$nblk" -eq $((4 + ntext * 2)) ]

# sh tools/deps.sh: with the packages in place it installs nothing and
# exits 0 (it is what README runs before make check).
(cd "$TR_TOP" && sh tools/deps.sh) >"$T/out" 2>"$T/err"
check "README: sh tools/deps.sh exits 0" [ $? -eq 0 ]
check "sh tools/deps.sh has nothing left to install" [ ! -s "$T/err" ]

# make demo and make check: their recipes, from the Makefile.
recipe() {
	awk -v t="$1" '$0 ~ "^" t ":" { on = 1; print; next }
	    on && /^\t/ { print; next } on { exit }' "$TR_TOP/Makefile"
}
recipe demo >"$T/demo.mk"
check "make demo installs the packages first" grep -q '^demo: deps' "$T/demo.mk"
check "make demo builds the program" grep -q 'MAKE.*\$(BUILD)/transreg$' "$T/demo.mk"
check "make demo builds the image plugin, or says it skipped it and why" \
    sh -c "grep -q 'MAKE.*\$(IMAGE_SO) || echo \"make demo: skipped' '$T/demo.mk' && grep -q 'it needs OpenImageIO' '$T/demo.mk'"
check "make demo runs examples/demo.sh on it" \
    grep -q '	sh examples/demo.sh \$(BUILD)/transreg$' "$T/demo.mk"
recipe check >"$T/check.mk"
check "make check installs nothing (README runs tools/deps.sh first)" \
    sh -c '! grep -q "deps" "$1"' - "$T/check.mk"
check "make check runs tests/run.sh" \
    grep -q '	sh tests/run.sh -j \$(JOBS) \$(BUILD) \$(T)$' "$T/check.mk"

# The demo itself, as make demo runs it, on a scratch copy (it writes
# next to the program, in build/demo/).
mkdir -p "$T/w/build"
cp -R "$TR_TOP/examples" "$T/w/examples"
ln -s "$TRANSREG_BIN" "$T/w/build/transreg"
(cd "$T/w" && sh examples/demo.sh build/transreg) >"$T/demo.out" 2>&1
check "make demo: examples/demo.sh exits 0" [ $? -eq 0 ]
check "the demo submits the example" grep -qx 'lumen-sandwich-70@1' "$T/demo.out"
check "the demo publishes and shows it" grep -q '^  status:       published$' "$T/demo.out"
check "the demo checks it" \
    grep -q '^lumen-sandwich-70@1: transreg-qa/2, profile default: warn$' "$T/demo.out"
check "the demo verifies the 18 raw files" grep -qx 'verified 18 raw files' "$T/demo.out"
check "the demo writes the QA report" test -s "$T/w/build/demo/report/index.html"
nfmt=$("$TRANSREG_BIN" --db "$T/w/build/demo/transreg.db" export --list | wc -l)
nexp=$(awk '$2 ~ /^build\/demo\/export\// { print $1 }' "$T/demo.out" | sort -u | wc -l)
check "the demo exports every format ($nfmt)" [ "$nexp" -eq "$nfmt" ]
tar -tzf "$T/w/build/demo/export/lumen-sandwich-70-v1.tar.gz" >"$T/tar" 2>&1
check "the demo's bundle is a tar.gz" [ $? -eq 0 ]
check "the demo says its report has the maps" grep -q '^The report has 15 PNG and 15 EXR maps (image plugin found)\.$' "$T/demo.out"
check "and its bundle holds them" grep -q 'lumen-sandwich-70-v1.tar.gz: holds [0-9]* exports, the QA report with its 15 PNG and EXR maps and 18 raw files$' "$T/demo.out"
# A program with no plugin beside it (and none installed where it was
# built to look): the demo says what it lacks.
inst=$(strings "$TRANSREG_BIN" | grep '/transreg-image\.so$' | head -n 1)
if [ -n "$inst" ] && [ -e "$inst" ]; then
	skip "the demo without the image plugin" "one is installed at $inst"
else
mkdir -p "$T/w2/build"
cp -R "$TR_TOP/examples" "$T/w2/examples"
cp "$TRANSREG_BIN" "$T/w2/build/transreg"
(cd "$T/w2" && sh examples/demo.sh build/transreg) >"$T/demo2.out" 2>&1
check "without the image plugin the demo runs too" [ $? -eq 0 ]
check "and says the report has no maps, and why" grep -q '^The report has NO PNG or EXR maps: this transreg found no image plugin$' "$T/demo2.out"
check "and that its bundle lacks them" grep -q 'holds [0-9]* exports, the QA report WITHOUT its PNG and EXR maps (made without image support' "$T/demo2.out"
fi
# The command the demo suggests at its end.
try=$(sed -n 's/^Try: //p' "$T/demo.out")
(cd "$T/w" && sh -c "$try") >"$T/out" 2>"$T/err"
check "the demo's suggestion runs: $try" [ $? -eq 0 ]
check "... and prints the version as JSON" [ "$(jq -r .version "$T/out")" = 1 ]

# Links.
grep -o '](\([^)#]*\)' "$R" | sed 's/^](//' | grep -v '^[a-z]*:' |
    sort -u >"$T/links"
check "README has links" [ "$(wc -l <"$T/links")" -ge 10 ]
while IFS= read -r l; do
	check "README links to $l, which exists" test -e "$TR_TOP/$l"
done <"$T/links"
finish
