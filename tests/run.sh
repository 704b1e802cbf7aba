#!/bin/sh
# run.sh - run every test: the unit tests, then each tests/cli/t_*.sh.
# Usage: sh tests/run.sh BUILD_DIR   (also tests/security/t_*.sh)
# Prints TAP-like lines and ends with "tests: N passed, N failed"; exits
# nonzero on any failure.  A test program that crashes counts as failed.
set -u
build=${1:-build}
top=$(cd "$(dirname "$0")/.." && pwd)
case $build in /*) ;; *) build=$top/$build ;; esac
export TRANSREG_BIN="$build/transreg"
export TRANSREG_BUILD="$build"
export TR_TEST_SRCDIR="$top/tests"
export TR_TOP="$top"
unset TRANSREG_DB TRANSREG_ACTOR TRANSREG_KEY

passed=0
failed=0
log=$(mktemp)
trap 'rm -f "$log"' EXIT

count() {
	p=$(grep -c '^ok ' "$log")
	f=$(grep -c '^not ok ' "$log")
	passed=$((passed + p))
	failed=$((failed + f))
	if [ "$1" -ne 0 ] && [ "$f" -eq 0 ]; then
		echo "not ok - $2 exited $1"
		failed=$((failed + 1))
	fi
}

echo "# unit tests"
"$build/unit-tests" >"$log" 2>&1
rc=$?
cat "$log"
count $rc unit-tests

for t in "$top"/tests/cli/t_*.sh "$top"/tests/security/t_*.sh; do
	name=$(basename "$t" .sh)
	echo "# $name"
	(cd "$top" && sh "$t") >"$log" 2>&1
	rc=$?
	cat "$log"
	count $rc "$name"
done

echo "tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
