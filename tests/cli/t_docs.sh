# t_docs.sh - the reference pages cover what the program has: every
# command is in docs/commands.md, every export format (with its version)
# in the export table of docs/formats.md and in a section of
# docs/exports.md; every relative link in README.md and docs/*.md leads to
# a file.
. tests/cli/lib.sh
D=$TR_TOP/docs

tr --help
sed -n '/^commands:/,/^$/p' "$T/out" | awk 'NR > 1 && NF { print $1 }' \
    >"$T/cmds"
check "transreg --help lists commands" [ "$(wc -l <"$T/cmds")" -ge 15 ]
while read -r c; do
	check "docs/commands.md has '$c'" grep -q "^| \`$c[ \`]" "$D/commands.md"
done <"$T/cmds"

db=$(newdb)
tr --db "$db" init
tr --db "$db" export --list
check "export --list lists formats" [ "$(wc -l <"$T/out")" -ge 7 ]
sed -n '/^## Export formats/,/^## /p' "$D/formats.md" >"$T/fmt-table"
while read -r f v rest; do
	check "docs/formats.md: export '$f', version $v" \
	    grep -q "^| \`$f\` | $v | " "$T/fmt-table"
	check "docs/exports.md: a section on '$f'" \
	    grep -q "^##.*$f" "$D/exports.md"
done <"$T/out"

for md in "$TR_TOP/README.md" "$D"/*.md; do
	dir=$(dirname "$md")
	grep -o '](\([^)#]*\)' "$md" | sed 's/^](//' | grep -v '^[a-z]*:' |
	    grep . | sort -u >"$T/links"
	while IFS= read -r l; do
		name="${md#"$TR_TOP"/} links to $l"
		check "$name" test -e "$dir/$l"
	done <"$T/links"
done
finish
