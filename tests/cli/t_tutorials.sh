#!/bin/sh
# t_tutorials.sh - run the tutorials in docs/ as written.  Every ```console
# block of docs/tutorial-*.md is a shell session: "$ " starts a command,
# "> " continues it (a here-document, a long line), every other line up to
# the next command is its expected output: standard output, then standard
# error.  Two wildcards, documented in docs/tutorials.md: a line that is
# just "..." stands for any number of lines, "<any>" inside a line for any
# text within that line.  A command must exit 0 unless it ends with the
# comment "# exit N", which it must then exit with.  The commands of one
# tutorial run in order in one shell, in a fresh directory holding a copy
# of examples/, with transreg on PATH; one "ok" per step.
. tests/cli/lib.sh
mkdir -p "$T/bin"
ln -s "$TRANSREG_BIN" "$T/bin/transreg"

# steps FILE DIR: split the console blocks of FILE into DIR/N.cmd (the
# command), DIR/N.outp (the expected output) and DIR/N.want (the exit
# status); prints the number of steps.
steps() {
	awk -v dir="$2" '
	function flush() {
		if (n > 0 && n != flushed) {
			flushed = n
			printf "%s", cmd >(dir "/" n ".cmd")
			printf "%s", outp >(dir "/" n ".outp")
			print want >(dir "/" n ".want")
			close(dir "/" n ".cmd"); close(dir "/" n ".outp")
			close(dir "/" n ".want")
		}
		cmd = ""; outp = ""; want = 0; incmd = 0
	}
	/^```console[ \t]*$/ && !inblk { inblk = 1; next }
	/^```/ && inblk { flush(); inblk = 0; incmd = 0; next }
	!inblk { next }
	/^\$ / {
		flush(); n++; incmd = 1
		line = substr($0, 3)
		if (match(line, /[ \t]#[ \t]*exit [0-9]+[ \t]*$/)) {
			w = substr(line, RSTART)
			sub(/^[^0-9]*/, "", w); sub(/[ \t]*$/, "", w)
			want = w + 0
		}
		cmd = line "\n"; next
	}
	incmd && /^> / && outp == "" { cmd = cmd substr($0, 3) "\n"; next }
	incmd && $0 == ">" && outp == "" { cmd = cmd "\n"; next }
	n > 0 { incmd = 0; outp = outp $0 "\n" }
	END { flush(); print n + 0 }
	' "$1"
}

# matches EXP ACT: exit 0 when ACT matches the pattern lines of EXP.
matches() {
	awk -v expf="$1" '
	BEGIN {
		while ((getline l <expf) > 0) e[++ne] = l
		close(expf)
	}
	{ a[++na] = $0 }
	# Does the line s match pattern p ("<any>" = any text)?
	function lm(p, s,    parts, k, np, pos, i) {
		np = split(p, parts, /<any>/)
		if (np <= 1)
			return p == s
		if (substr(s, 1, length(parts[1])) != parts[1])
			return 0
		pos = length(parts[1]) + 1
		for (k = 2; k < np; k++) {
			i = index(substr(s, pos), parts[k])
			if (i == 0)
				return 0
			pos += i - 1 + length(parts[k])
		}
		if (length(s) - pos + 1 < length(parts[np]))
			return 0
		return substr(s, length(s) - length(parts[np]) + 1) == parts[np]
	}
	# Do expected lines i.. match actual lines j..?
	function m(i, j,    k) {
		if (i > ne)
			return j > na
		if (e[i] == "...") {
			for (k = j; k <= na + 1; k++)
				if (m(i + 1, k))
					return 1
			return 0
		}
		if (j > na || !lm(e[i], a[j]))
			return 0
		return m(i + 1, j + 1)
	}
	END { exit m(1, 1) ? 0 : 1 }
	' "$2"
}

# The matcher itself, on known cases.
mcase() {	# WANT EXPECTED ACTUAL (lines separated by |)
	printf '%s\n' "$2" | command tr '|' '\n' >"$T/m.exp"
	printf '%s\n' "$3" | command tr '|' '\n' >"$T/m.act"
	if matches "$T/m.exp" "$T/m.act"; then got=match; else got=differ; fi
	check "matcher: '$2' vs '$3': $1" [ "$got" = "$1" ]
}
mcase match "a|b" "a|b"
mcase differ "a|b" "a|c"
mcase differ "a|b" "a|b|c"
mcase differ "a|b|c" "a|b"
mcase match "a|...|d" "a|b|c|d"
mcase match "a|...|d" "a|d"
mcase differ "a|...|d" "a|b|c"
mcase match "...|x|..." "a|x|b"
mcase match "t <any> z" "t 10:03Z z"
mcase match "<any>	q" "2026-12-12	q"
mcase differ "t <any> z" "t 10:03Z y"
mcase differ "ab<any>ba" "aba"
mcase match "<any>" ""

for doc in "$TR_TOP"/docs/tutorial-*.md; do
	tut=$(basename "$doc" .md)
	D=$T/$tut.steps
	W=$T/$tut
	mkdir -p "$D" "$W"
	cp -R "$TR_TOP/examples" "$W/examples"
	ns=$(steps "$doc" "$D")
	check "$tut: has steps" [ "$ns" -ge 5 ]
	# One script, so that cd, variables and exports carry over.
	{
		echo "cd \"$W\" || exit 1"
		i=1
		while [ "$i" -le "$ns" ]; do
			echo "{"
			cat "$D/$i.cmd"
			echo "} >\"$D/$i.out\" 2>\"$D/$i.err\" </dev/null"
			echo "echo \$? >\"$D/$i.rc\""
			i=$((i + 1))
		done
	} >"$D/script.sh"
	(unset TRANSREG_DB TRANSREG_TOKEN TRANSREG_ACTOR TRANSREG_TEST_PG
	    PATH=$T/bin:$PATH; export PATH; sh "$D/script.sh") \
	    >"$D/script.log" 2>&1
	i=1
	while [ "$i" -le "$ns" ]; do
		c=$(head -n 1 "$D/$i.cmd")
		cat "$D/$i.out" "$D/$i.err" 2>/dev/null >"$D/$i.act"
		rc=$(cat "$D/$i.rc" 2>/dev/null || echo "not run")
		want=$(cat "$D/$i.want")
		if [ "$rc" != "$want" ]; then
			notok "$tut: step $i: \$ $c: exits $want"
			echo "# exit status $rc, expected $want"
			sed 's/^/#   /' "$D/$i.act" | head -20
		elif ! matches "$D/$i.outp" "$D/$i.act"; then
			notok "$tut: step $i: \$ $c"
			diff -u "$D/$i.outp" "$D/$i.act" | sed 's/^/# /' | head -40
		else
			ok "$tut: step $i: \$ $c"
		fi
		i=$((i + 1))
	done
	# TR_TUTORIAL_KEEP=DIR keeps the steps and their actual output.
	if [ -n "${TR_TUTORIAL_KEEP:-}" ]; then
		mkdir -p "$TR_TUTORIAL_KEEP" && cp -R "$D" "$TR_TUTORIAL_KEEP"/
	fi
done
finish
