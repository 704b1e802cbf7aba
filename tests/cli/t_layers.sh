# t_layers.sh - rules of the source tree that a compiler does not check
# by itself: tools/banned.h makes atof, atoi, sprintf, strcpy, strcat,
# strtok and sscanf compile errors, and every C file gets it.
. tests/cli/lib.sh
CC=${CC:-cc}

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
