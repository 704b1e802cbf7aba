#!/bin/sh
# valgrind.sh - the main CLI flows under valgrind memcheck: no leak (definite
# or indirect), no invalid access, no use of uninitialised memory.
# Usage: sh tests/reliability/valgrind.sh VALGRIND_BUILD_DIR
#
# init, submit, show, list, log, verify, check, audit, report, export of
# every format, export --verify, diff, error paths, a BSDF XML import, a
# HID capture replay, and the whole bad corpus (tests/bad/) in one
# submit.  Each run is
#   valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect
#       --error-exitcode=99 --suppressions=tests/reliability/valgrind.supp
# and passes when valgrind reports no error and the exit status is the
# expected one.
#
# The binary comes from 'make reliability' built with
# -DCGAL_DISABLE_ROUNDING_MATH_CHECK: valgrind does not emulate the x87/SSE
# rounding modes CGAL's interval arithmetic switches to, so CGAL's start-up
# check aborts every run otherwise, and the spherical triangulation of the
# bsdf-xml export fails ("triangulation failed") under valgrind.  That
# export is still run here (its error path, with no leak or bad access
# allowed); its success path runs under AddressSanitizer in 'make asan'.
set -u
build=${1:-build}
top=$(cd "$(dirname "$0")/../.." && pwd)
case $build in /*) ;; *) build=$top/$build ;; esac
bin=$build/transreg
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
. "$top/tests/reliability/lib.sh"
supp=$top/tests/reliability/valgrind.supp
runs=0
vgin=/dev/null
errors=0
defbytes=0
indbytes=0

# vg WANT NAME ARGS...: transreg ARGS under valgrind; WANT is the exit
# status expected, or 'any' for 0 or 1.
vg() {
	want=$1; name=$2; shift 2
	runs=$((runs + 1))
	valgrind --leak-check=full --show-leak-kinds=definite,indirect \
	    --errors-for-leak-kinds=definite,indirect --error-exitcode=99 \
	    --suppressions="$supp" --num-callers=30 \
	    --log-file="$T/vg.log" "$bin" "$@" <"$vgin" >"$T/out" 2>"$T/err"
	rc=$?
	e=$(sed -n 's/.*ERROR SUMMARY: \([0-9]*\) errors.*/\1/p' "$T/vg.log")
	d=$(sed -n 's/.*definitely lost: \([0-9,]*\) bytes.*/\1/p' "$T/vg.log" |
	    tr -d ,)
	i=$(sed -n 's/.*indirectly lost: \([0-9,]*\) bytes.*/\1/p' "$T/vg.log" |
	    tr -d ,)
	errors=$((errors + ${e:-1}))
	defbytes=$((defbytes + ${d:-0}))
	indbytes=$((indbytes + ${i:-0}))
	case $want in any) [ "$rc" -le 1 ] && want=$rc ;; esac
	if [ "$rc" != 99 ] && [ "${e:-1}" -eq 0 ] && [ "$rc" = "$want" ]; then
		ok "valgrind: $name"
	else
		notok "valgrind: $name (exit $rc, want $want; ${e:-?} errors)"
		grep -E '^==[0-9]+== (  |[A-Z]|[0-9])' "$T/vg.log" |
		    grep -v -E 'Memcheck|Copyright|Using Valgrind|Command:' |
		    head -n 30 | sed 's/^/#   /'
		head -n 3 "$T/err" | sed 's/^/#   err: /'
	fi
}

db=$T/reg.db
vg 0 "init" --db "$db" init
vg 0 "submit the example" --db "$db" submit "$EX/manifest.json"
vg 0 "submit it again (version 2)" --db "$db" submit "$EX/manifest.json"
vg 0 "list" --db "$db" list
vg 0 "list --json" --db "$db" list --json
vg 0 "show" --db "$db" show lumen-sandwich-70
vg 0 "show @1 --json" --db "$db" show lumen-sandwich-70@1 --json
vg 0 "log" --db "$db" log
vg 0 "log --json" --db "$db" log --json
vg 0 "verify" --db "$db" verify
vg any "check" --db "$db" check lumen-sandwich-70
vg any "check --json" --db "$db" check lumen-sandwich-70@1 --json
vg any "check --files" check --files "$EX/manifest.json"
vg any "audit" --db "$db" audit
vg any "audit --stale --json" --db "$db" audit --stale --json
vg 0 "report" --db "$db" report lumen-sandwich-70 --out "$T/report"
vg 0 "export --list" --db "$db" export --list
for f in trans-normal trans-diffuse transdata json bundle; do
	vg 0 "export $f" --db "$db" export lumen-sandwich-70 --format "$f" \
	    --out "$T/x"
done
vg 0 "export trans-normal --classic" --db "$db" export lumen-sandwich-70@1 \
    --format trans-normal --classic --out "$T/xc"
vg any "export bsdf-xml (CGAL fails under valgrind, see above)" \
    --db "$db" export lumen-sandwich-70 --format bsdf-xml --out "$T/x"
vg 0 "export --verify" --db "$db" export --verify \
    "$T/x/lumen-sandwich-70-v2.json"
vg 1 "export --verify, superseded" --db "$db" export --verify \
    "$T/xc/lumen-sandwich-70-v1-trans-normal.rad"
vg 0 "diff" --db "$db" diff lumen-sandwich-70@1 lumen-sandwich-70@2
vg 0 "diff --json" --db "$db" diff lumen-sandwich-70@1 lumen-sandwich-70@2 \
    --json
vg 1 "show an unknown product" --db "$db" show no-such-product
vg 1 "a registry that does not exist" --db "$T/none.db" list
vg 2 "an unknown command" --db "$db" frob
vg 2 "a bad option" --db "$db" export --frob

# The other readers: a WINDOW BSDF XML import (the shared fixture beside
# the repository, when there) and a HID capture from its replay file.
fx=$top/../shared/fixtures/bsdf-xml/2011-SA1.XML
if [ -r "$fx" ]; then
	mkdir -p "$T/xml"
	cp "$fx" "$T/xml/"
	cat >"$T/xml/manifest.json" <<-'EOF2'
	{ "format": "transreg-submission/1",
	  "manufacturer": {"slug": "nysan", "name": "Nysan"},
	  "product": {"slug": "satine-5500-5", "name": "Satine 5500 5%",
	              "type": "fabric", "thickness_mm": 1},
	  "measurements": [
	    {"kind": "bsdf", "format": "bsdf-xml", "file": "2011-SA1.XML",
	     "provenance": {"lab": "LBNL", "method": "WINDOW export",
	                    "relative_uncertainty": 0.1}} ] }
	EOF2
	vg 0 "submit a BSDF XML import" --db "$db" submit "$T/xml/manifest.json"
	vg 0 "show it" --db "$db" show satine-5500-5
else
	echo "# no $fx: BSDF XML import not run"
fi
i=0
: >"$T/in"
while [ "$i" -lt 17 ]; do echo >>"$T/in"; i=$((i + 1)); done
vgin=$T/in
vg 0 "capture sphere --replay" capture sphere --replay \
    "$top/tests/fixtures/hid/als-session.txt" --angles 0:75:5 \
    --out "$T/sphere.csv"
vgin=/dev/null

# The bad corpus: every case copied and set up, all in one submit (each
# manifest is its own transaction; every one must be refused).
mkdir "$T/bad"
set --
for d in "$top"/tests/bad/[0-9]*/; do
	d=${d%/}
	c=$T/bad/$(basename "$d")
	cp -R "$d" "$c"
	rm -f "$c/expect" "$c/setup.sh"
	if [ -f "$d/setup.sh" ] && ! (cd "$c" && sh "$d/setup.sh") \
	    >/dev/null 2>&1; then
		continue
	fi
	set -- "$@" "$c/manifest.json"
done
nbad=$#
vg 1 "the bad corpus ($nbad manifests, one submit)" --db "$db" submit "$@"
check "the bad corpus: all $nbad refused, nothing stored" \
    grep -qx "transreg: 0 stored, $nbad failed" "$T/err"

echo "# valgrind: $runs runs, $errors errors, definitely lost $defbytes" \
    "bytes, indirectly lost $indbytes bytes"
summary valgrind
