#!/bin/sh
# t_plugins.sh - the heavy libraries are plugins (common/plugin.h): the
# program links neither libpq, libcurl nor libmicrohttpd, each plugin
# links its own; a program with no plugin beside it (and none installed
# where it was built to look) still does everything else, and a
# PostgreSQL URI, a 'mirror pull' or 'serve' then fails naming the file
# it could not load; a file of the wrong kind under a plugin's name is
# refused as such; with the plugins, the engine and the HTTP client get
# as far as the network (nothing listens on port 1).
. tests/cli/lib.sh

build=${TRANSREG_BUILD:-$TR_TOP/build}
pguri=postgresql://nobody@127.0.0.1:1/none
key=RWQf6LRCGA9i53mlYecO4IzT51TGPpvWucNSCh1CBM0QTaLn73Y7GFO3

needed() {	# needed FILE: its DT_NEEDED libraries, one a line
	LC_ALL=C readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(.*\)\]$/\1/p'
}
if command -v readelf >/dev/null 2>&1; then
	needed "$TRANSREG_BIN" >"$T/needed"
	check "the program does not link libpq" sh -c \
	    '! grep -q "^libpq\." "$1"' sh "$T/needed"
	check "the program does not link libcurl" sh -c \
	    '! grep -q "^libcurl" "$1"' sh "$T/needed"
	check "the program does not link libmicrohttpd" sh -c \
	    '! grep -q "^libmicrohttpd" "$1"' sh "$T/needed"
	check "transreg-serve.so links libmicrohttpd" sh -c \
	    'LC_ALL=C readelf -d "$1" | grep -q "NEEDED.*libmicrohttpd"' sh \
	    "$build/transreg-serve.so"
	check "transreg-curl.so links libcurl" sh -c \
	    'LC_ALL=C readelf -d "$1" | grep -q "NEEDED.*libcurl"' sh \
	    "$build/transreg-curl.so"
	if [ -e "$build/transreg-pg.so" ]; then
		check "transreg-pg.so links libpq" sh -c \
		    'LC_ALL=C readelf -d "$1" | grep -q "NEEDED.*libpq\."' \
		    sh "$build/transreg-pg.so"
	else
		skip "transreg-pg.so links libpq" "built with WITH_PG=0"
	fi
else
	skip "the program's libraries" "no readelf"
fi

# With the plugins (next to the program): the engine and the client run.
tr --db "$pguri" init
check "postgresql:// loads the engine and tries to connect" \
    grep -q "^transreg: $pguri: cannot connect: " "$T/err"
check "... and fails (exit 1)" [ "$rc" -eq 1 ]
tr --db "$T/r.db" init
tr --db "$T/r.db" mirror pull --trust "$key" http://127.0.0.1:1/
check "mirror pull loads libcurl and tries to connect" grep -q \
    "^transreg: http://127.0.0.1:1/api/v1/products?limit=100&offset=0: " \
    "$T/err"
check "... and fails (exit 1)" [ "$rc" -eq 1 ]

# A copy of the program alone.
mkdir -p "$T/bare"
cp "$TRANSREG_BIN" "$T/bare/transreg"
inst=$(strings "$TRANSREG_BIN" | grep '/transreg-pg\.so$' | head -n 1)
if [ -n "$inst" ] && [ -e "$inst" ]; then
	skip "no PostgreSQL plugin: a clear error" "one is installed at $inst"
else
	"$T/bare/transreg" --db "$pguri" init >"$T/out" 2>"$T/err"
	rc=$?
	check "no PostgreSQL plugin: init fails (exit 1)" [ "$rc" -eq 1 ]
	check "naming the plugin it could not load" grep -qx \
	    "transreg: no PostgreSQL support: cannot load transreg-pg.so ($T/bare/transreg-pg.so: cannot open shared object file: No such file or directory)" \
	    "$T/err"
	# Something else under the plugin's name.
	cp "$build/transreg-curl.so" "$T/bare/transreg-pg.so"
	"$T/bare/transreg" --db "$pguri" init >"$T/out" 2>"$T/err"
	check "a file that is not the plugin is refused" grep -qx \
	    "transreg: no PostgreSQL support: transreg-pg.so is not a plugin of this transreg (interface [0-9]* expected)" \
	    "$T/err"
	rm -f "$T/bare/transreg-pg.so"
fi
inst=$(strings "$TRANSREG_BIN" | grep '/transreg-curl\.so$' | head -n 1)
if [ -n "$inst" ] && [ -e "$inst" ]; then
	skip "no libcurl plugin: a clear error" "one is installed at $inst"
else
	sum0=$(dbsum "$T/r.db")
	"$T/bare/transreg" --db "$T/r.db" mirror pull --trust "$key" \
	    http://127.0.0.1:1/ >"$T/out" 2>"$T/err"
	rc=$?
	check "no libcurl plugin: mirror pull fails (exit 1)" [ "$rc" -eq 1 ]
	check "naming the plugin it could not load" grep -qx \
	    "transreg: no HTTP client: cannot load transreg-curl.so ($T/bare/transreg-curl.so: cannot open shared object file: No such file or directory)" \
	    "$T/err"
	check "and the registry is unchanged" [ "$(dbsum "$T/r.db")" = "$sum0" ]
fi
inst=$(strings "$TRANSREG_BIN" | grep '/transreg-serve\.so$' | head -n 1)
if [ -n "$inst" ] && [ -e "$inst" ]; then
	skip "no server plugin: a clear error" "one is installed at $inst"
else
	"$T/bare/transreg" --db "$T/r.db" serve --listen 127.0.0.1:0 \
	    >"$T/out" 2>"$T/err"
	rc=$?
	check "no server plugin: serve fails (exit 1)" [ "$rc" -eq 1 ]
	check "naming the plugin it could not load" grep -qx \
	    "transreg: no HTTP server: cannot load transreg-serve.so ($T/bare/transreg-serve.so: cannot open shared object file: No such file or directory)" \
	    "$T/err"
fi
# Everything else works without them.
"$T/bare/transreg" --db "$T/b.db" init >"$T/out" 2>"$T/err"
check "without plugins: init" [ $? -eq 0 ]
"$T/bare/transreg" --db "$T/b.db" submit "$EX/manifest.json" >"$T/out" \
    2>"$T/err"
check "without plugins: submit" [ $? -eq 0 ]
"$T/bare/transreg" --db "$T/b.db" export lumen-sandwich-70 --format json \
    --out "$T/b.json" >"$T/out" 2>"$T/err"
check "without plugins: export" [ $? -eq 0 -a -s "$T/b.json" ]
"$T/bare/transreg" --db "$T/b.db" mirror list >"$T/out" 2>"$T/err"
check "without plugins: mirror list" [ $? -eq 0 ]
finish
