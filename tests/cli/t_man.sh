#!/bin/sh
# t_man.sh - the man pages: one per command in the table, each renders
# with man(1) without warnings, its NAME line is the table's summary, and
# 'transreg help COMMAND' prints the same words as 'man -l' of the page.
. tests/cli/lib.sh

# The words of a rendered page: lines broken after a hyphen are joined,
# then every run of white space becomes one blank.
norm() {
	sed -e ':a' -e '/-$/{N;s/-\n[[:space:]]*/-/;ba' -e '}' |
	    command tr -s ' \t\n' '   '
}

# The commands and summaries of the table, as 'transreg --help' lists them.
tr --help
sed -n '/^commands:/,/^$/p' "$T/out" | sed -e 1d -e '/^$/d' >"$T/cmds"
check "the command table lists commands" test -s "$T/cmds"
check "help is a command" grep -q '^  help ' "$T/cmds"

if ! command -v man >/dev/null 2>&1 || ! command -v col >/dev/null 2>&1; then
	skip "the man pages render" "man(1) or col(1) not installed (tools/deps.sh: man-db, bsdextrautils)"
	finish
fi

page_ok() {	# page name: renders, no warnings, help prints its words
	page=$1; name=$2
	w=$(LC_ALL=C MANWIDTH=80 man --warnings -l "$page" 2>&1 >/dev/null)
	if [ -n "$w" ]; then
		notok "$page renders without warnings"
		echo "$w" | sed 's/^/# /'
	else
		ok "$page renders without warnings"
	fi
	LC_ALL=C MANWIDTH=80 man -l "$page" 2>/dev/null | col -bx | norm \
	    >"$T/man.txt"
	"$TRANSREG_BIN" help $name 2>"$T/err" | norm >"$T/help.txt"
	if [ -s "$T/man.txt" ] && cmp -s "$T/man.txt" "$T/help.txt"; then
		ok "transreg help $name prints the words of $page"
	else
		notok "transreg help $name prints the words of $page"
		command tr -s ' ' '\n' <"$T/man.txt" >"$T/a"
		command tr -s ' ' '\n' <"$T/help.txt" >"$T/b"
		diff "$T/a" "$T/b" | head -10 | sed 's/^/# /'
	fi
}

page_ok man/transreg.1 ""
while read -r cmd summary; do
	page=man/transreg-$cmd.1
	if [ ! -f "$page" ]; then
		notok "command '$cmd' has a man page ($page)"
		continue
	fi
	ok "command '$cmd' has a man page"
	name=$(sed -n '/^\.SH NAME/{n;p;}' "$page" | sed 's/^[^ ]* \\- //')
	check "$page: NAME says '$summary'" test "$name" = "$summary"
	check "transreg(1) lists $cmd" grep -q "^\.BR* transreg\\\\-$cmd " \
	    man/transreg.1
	page_ok "$page" "$cmd"
done <"$T/cmds"

# Every page belongs to a command.
for page in man/transreg-*.1; do
	cmd=${page#man/transreg-}; cmd=${cmd%.1}
	check "$page is of a command in the table" \
	    grep -q "^  $cmd " "$T/cmds"
done

# transreg-export(1) names every export format.
tr --db "$T/r.db" init
tr --db "$T/r.db" export --list
cut -d' ' -f1 "$T/out" >"$T/formats"
check "export --list names formats" test -s "$T/formats"
missing=
for f in $(cat "$T/formats"); do
	grep -q "^\.BR* $(printf '%s' "$f" | sed 's/-/\\\\-/g')\( \|\$\)" \
	    man/transreg-export.1 || missing="$missing $f"
done
check "transreg-export(1) names every format${missing:+ (not:$missing)}" \
    test -z "$missing"

tr help transreg-init
check "help takes transreg-COMMAND too" grep -q '^NAME' "$T/out"
tr help frob
check "help of no command: exit 2" test "$rc" -eq 2
check "help of no command: says so" grep -q "no manual page for 'frob'" \
    "$T/err"
tr init --help
check "COMMAND --help is still the short usage" \
    grep -q '^usage: transreg \[--db PATH\] init' "$T/out"
finish
