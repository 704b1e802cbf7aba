#!/bin/sh
# t_install.sh - make install into a temporary DESTDIR: the program, the
# library, its headers and transreg.pc, the plugins, the man pages, the
# schema and the bash completion; the installed program finds its
# plugins; a tiny C program builds against the installed library with
# pkg-config and runs; the completion completes; make uninstall
# leaves no file behind.
. tests/cli/lib.sh

build=${TRANSREG_BUILD:-$TR_TOP/build}
stage=$T/stage
pre=/usr/local
root=$stage$pre
# Not the jobserver of a surrounding make.
unset MAKEFLAGS MFLAGS MAKELEVEL

mk() {
	make --no-print-directory -C "$TR_TOP" BUILD="$build" \
	    DESTDIR="$stage" PREFIX="$pre" "$@" >"$T/make.log" 2>&1
}

if mk install; then ok "make install"; else
	notok "make install"; sed 's/^/# /' "$T/make.log"; finish
fi
check "the program" test -x "$root/bin/transreg"
check "the library" test -f "$root/lib/libtransreg.a"
for p in transreg-image.so transreg-curl.so transreg-pg.so; do
	if [ "$p" = transreg-pg.so ] && [ ! -e "$build/$p" ]; then
		skip "the plugin $p" "built with WITH_PG=0"
		continue
	fi
	check "the plugin $p" test -x "$root/lib/transreg/$p"
done
# The installed program finds them in ../lib/transreg/ beside its own
# directory: it gets as far as the network (nothing listens on port 1).
if [ -e "$build/transreg-pg.so" ]; then
	"$root/bin/transreg" --db postgresql://nobody@127.0.0.1:1/none init \
	    >"$T/out" 2>"$T/err"
	check "the installed program loads the PostgreSQL plugin" \
	    grep -q '^transreg: postgresql://nobody@127.0.0.1:1/none: cannot connect: ' \
	    "$T/err"
fi
check "transreg.pc" test -f "$root/lib/pkgconfig/transreg.pc"
check "db/db.h under include/transreg" test -f "$root/include/transreg/db/db.h"
check "common/err.h under include/transreg" \
    test -f "$root/include/transreg/common/err.h"
check "the bash completion" \
    test -f "$root/share/bash-completion/completions/transreg"
check "transreg(1)" test -f "$root/share/man/man1/transreg.1"
missing=
for cmd in $("$TRANSREG_BIN" --help | sed -n \
    '/^commands:/,/^$/s/^  \([a-z][a-z-]*\) .*/\1/p'); do
	[ -f "$root/share/man/man1/transreg-$cmd.1" ] || missing="$missing $cmd"
done
check "a man page per command${missing:+ (missing:$missing)}" \
    test -z "$missing"
missing=
for f in "$TR_TOP"/schema/*.sql; do
	[ -f "$root/share/transreg/schema/${f##*/}" ] || missing="$missing $f"
done
for f in "$TR_TOP"/schema/pg/*.sql; do
	[ -f "$root/share/transreg/schema/pg/${f##*/}" ] || missing="$missing $f"
done
check "the schema${missing:+ (missing:$missing)}" test -z "$missing"
check "installed man pages render" \
    sh -c 'MANWIDTH=80 man -l "$1" | grep -q "^NAME"' sh \
    "$root/share/man/man1/transreg-init.1"

# Every installed header compiles on its own, with the installed ones.
pc() {
	PKG_CONFIG_PATH=$root/lib/pkgconfig pkg-config \
	    --define-variable=prefix="$root" "$@" transreg
}
check "pkg-config knows transreg" pc --exists
cflags=$(pc --cflags)
bad=
for h in $(cd "$root/include/transreg" && find . -name '*.h' |
    sed 's|^\./||'); do
	printf '#include "%s"\nint tr_test_dummy;\n' "$h" >"$T/h.c"
	${CC:-cc} -std=c11 -Wall -Werror $cflags -c -o "$T/h.o" "$T/h.c" \
	    >>"$T/cc.log" 2>&1 || bad="$bad $h"
done
check "each installed header compiles alone${bad:+ (not:$bad)}" test -z "$bad"

cat >"$T/tiny.c" <<'EOC'
/* tiny.c - open a registry with the installed library, name its engine. */
#include <stdio.h>
#include "db/db.h"

int
main(int argc, char **argv)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = NULL;

	if (argc != 2 || tr_db_open(&db, argv[1], TR_DB_CREATE, &err) < 0) {
		fprintf(stderr, "tiny: %s\n", err.msg);
		return 1;
	}
	printf("%s\n", tr_db_engine_name(db));
	tr_db_close(db);
	return 0;
}
EOC
# A sanitizer build of the library needs the sanitizer runtime too.
san=
if nm "$root/lib/libtransreg.a" 2>/dev/null | grep -q __asan_; then
	san=-fsanitize=address,undefined
fi
if ${CC:-cc} -std=c11 $san $cflags -o "$T/tiny" "$T/tiny.c" \
    $(pc --libs --static) >"$T/cc.log" 2>&1; then
	ok "a C program builds with pkg-config --cflags --libs --static"
else
	notok "a C program builds with pkg-config --cflags --libs --static"
	sed 's/^/# /' "$T/cc.log"
fi
"$T/tiny" "$T/tiny.db" >"$T/out" 2>"$T/err"
check "and runs: opens a registry, names its engine" grep -qx sqlite "$T/out"

# The completion, with the installed program.
"$root/bin/transreg" --db "$T/c.db" init >/dev/null 2>&1
"$root/bin/transreg" --db "$T/c.db" submit "$EX/manifest.json" >/dev/null 2>&1
comp() {	# comp WORD...: the completions of the last word
	bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1))
	    _transreg; [ ${#COMPREPLY[@]} -eq 0 ] ||
	    printf "%s\n" "${COMPREPLY[@]}"' sh \
	    "$root/share/bash-completion/completions/transreg" \
	    "$root/bin/transreg" "$@"
}
check "bash completes commands" sh -c '[ "$(cat)" = show ]' \
    <<-EOF
	$(comp sh)
	EOF
comp e >"$T/comp"
check "bash completes every command" grep -qx export "$T/comp"
comp export --f >"$T/comp"
check "bash completes a command's options" grep -qx -- --format "$T/comp"
comp audit -- >"$T/comp"
check "bash completes audit's options" grep -qx -- --stale "$T/comp"
comp --db "$T/c.db" export --format bs >"$T/comp"
check "bash completes formats" grep -qx bsdf-xml "$T/comp"
comp --db "$T/c.db" show l >"$T/comp"
check "bash completes product slugs" grep -qx lumen-sandwich-70 "$T/comp"
comp --db "$T/c.db" show lumen-sandwich-70@ >"$T/comp"
check "bash completes versions" grep -qx lumen-sandwich-70@1 "$T/comp"
TRANSREG_DB=$T/c.db comp check lu >"$T/comp"
check "bash completes slugs from \$TRANSREG_DB" \
    grep -qx lumen-sandwich-70 "$T/comp"
comp --db "$T/none.db" show l >"$T/comp"
check "no slugs without a readable registry" test ! -s "$T/comp"

if mk uninstall; then ok "make uninstall"; else
	notok "make uninstall"; sed 's/^/# /' "$T/make.log"
fi
find "$stage" -type f >"$T/left"
check "make uninstall leaves no files" test ! -s "$T/left"
sed 's/^/# left: /' "$T/left"
finish
