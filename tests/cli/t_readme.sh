# t_readme.sh - the commands README.md shows under "Using it" run as
# written (with build/transreg standing for the binary under test), each
# exiting 0, in a scratch copy of the tree's examples.
. tests/cli/lib.sh
mkdir -p "$T/w/build"
cp -R "$TR_TOP/examples" "$T/w/examples"
ln -s "$TRANSREG_BIN" "$T/w/build/transreg"
awk '/^## Using it/ { on = 1 } on && /^```sh$/ { code = 1; next }
    code && /^```$/ { exit } code { print }' "$TR_TOP/README.md" \
    >"$T/cmds"
check "README shows commands under 'Using it'" [ "$(grep -c '^build/transreg ' "$T/cmds")" -ge 6 ]
while IFS= read -r line; do
	case $line in
	make) continue ;;	# the build itself: done before the tests run
	esac
	(cd "$T/w" && sh -c "$line") >"$T/out" 2>"$T/err"
	check "README: $line" [ $? -eq 0 ]
	case $line in
	*" show "*--json*)
		check "README's show prints the version as JSON" \
		    [ "$(jq -r .version "$T/out")" = 1 ] ;;
	esac
done <"$T/cmds"
finish
