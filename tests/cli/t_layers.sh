# t_layers.sh - rules of the source tree that a compiler does not check
# by itself (docs/development.md, "Layout"): the layers' includes point
# one way (common, num <- ingest, qa <- export, db <- app <- server <-
# cli), an internal header (*_int.h) is included only in its own folder
# (and by the unit tests), and tools/banned.h makes atof, atoi, sprintf,
# strcpy, strcat, strtok and sscanf compile errors in every C file.
. tests/cli/lib.sh
CC=${CC:-cc}

# What each folder may include (its own headers too), as
# docs/development.md draws it.
allowed() {
	case $1 in
	common) echo "common" ;;
	num) echo "common num" ;;
	ingest) echo "common num ingest" ;;
	qa) echo "common num qa" ;;
	export) echo "common num ingest qa export" ;;
	db) echo "common num ingest qa db" ;;
	app) echo "common num ingest qa export db app" ;;
	server) echo "common num ingest qa export db app server" ;;
	cli) echo "common num ingest qa export db app server cli" ;;
	esac
}

# layers ROOT: print every include of ROOT's layer folders that breaks
# a rule, as 'file: #include "dir/x.h" (why)'; nothing when all hold.
layers() {
	for d in common num ingest qa export db app server cli; do
		ok_dirs=$(allowed "$d")
		for f in "$1/$d"/*.c "$1/$d"/*.cc "$1/$d"/*.h; do
			[ -f "$f" ] || continue
			sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([a-z_]*\)\/\([^"]*\)".*/\1 \2/p' \
			    "$f" | while read -r inc hdr; do
				case " $ok_dirs " in
				*" $inc "*) ;;
				*) echo "$d/${f##*/}: #include \"$inc/$hdr\" ($d may not include $inc)" ;;
				esac
				case $hdr in
				*_int.h) [ "$inc" = "$d" ] ||
				    echo "$d/${f##*/}: #include \"$inc/$hdr\" (internal to $inc)" ;;
				esac
			done
		done
	done
}

# The tree as it is.
layers "$TR_TOP" >"$T/layers"
if [ -s "$T/layers" ]; then
	notok "every include points down the layers"
	sed 's/^/# /' "$T/layers"
else
	ok "every include points down the layers"
fi
# Each folder is there (a renamed one would make the check vacuous).
for d in common num ingest qa export db app server cli; do
	check "$d/ has C files to check" sh -c 'ls "$1"/*.c >/dev/null 2>&1' - \
	    "$TR_TOP/$d"
done
# And the check fails where it should: a scratch tree with one upward
# include, one of another folder's internal header, one sideways.
mkdir -p "$T/tree/common" "$T/tree/export" "$T/tree/qa"
printf '#include "db/db.h"\n' >"$T/tree/common/up.c"
printf '#include "qa/qa_int.h"\n#include "qa/qa.h"\n' >"$T/tree/export/in.c"
printf '#include "export/export.h"\n' >"$T/tree/qa/side.c"
layers "$T/tree" >"$T/bad"
check "the check finds common including db" \
    grep -q '^common/up.c: #include "db/db.h" (common may not include db)$' "$T/bad"
check "the check finds export including qa's internal header" \
    grep -q '^export/in.c: #include "qa/qa_int.h" (internal to qa)$' "$T/bad"
check "the check finds qa including export" \
    grep -q '^qa/side.c: #include "export/export.h" (qa may not include export)$' "$T/bad"
check "and nothing else there" [ "$(wc -l <"$T/bad")" -eq 3 ]

# The unit tests may include internal headers; bench/ and examples/ use
# the public ones only.
grep -l '#include "[a-z]*/[a-z_]*_int\.h"' "$TR_TOP"/bench/*.c \
    "$TR_TOP"/examples/tools/*.c >"$T/int" 2>/dev/null
check "bench/ and examples/ use public headers only" [ ! -s "$T/int" ]


check "the Makefile force-includes tools/banned.h in every C file" \
    grep -q -- '-include tools/banned.h' "$TR_TOP/Makefile"
check "so do the fuzz targets" \
    grep -q -- '-include $top/tools/banned.h' "$TR_TOP/tests/fuzz/run.sh"

# A control that compiles, then each banned call, which must not.
cc_banned() {
	$CC -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall \
	    -Werror -include "$TR_TOP/tools/banned.h" -c -o "$T/x.o" "$1" \
	    >"$T/cc.err" 2>&1
}
cat >"$T/ok.c" <<'SRC'
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
int f(char *d, size_t n, const char *s);
int f(char *d, size_t n, const char *s)
{
	return snprintf(d, n, "%s", s) + (int)strtol(s, NULL, 10);
}
SRC
cc_banned "$T/ok.c"
check "banned.h: snprintf and strtol still compile" [ $? -eq 0 ]
for call in 'atof(s)' 'atoi(s)' 'sprintf(d, "%s", s)' 'strcpy(d, s)' \
    'strcat(d, s)' 'strtok(d, s)' 'sscanf(s, "%d", &i)'; do
	fn=${call%%(*}
	cat >"$T/bad.c" <<SRC
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
int f(char *d, const char *s);
int f(char *d, const char *s)
{
	int i = 0;
	(void)d; (void)s;
	(void)$call;
	return i;
}
SRC
	cc_banned "$T/bad.c"
	check "banned.h: $fn is a compile error" [ $? -ne 0 ]
	check "naming it (sorry_${fn}_is_banned)" \
	    grep -q "sorry_${fn}_is_banned" "$T/cc.err"
done
finish
