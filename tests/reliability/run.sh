#!/bin/sh
# run.sh - what 'make reliability' runs: concurrency on both engines, crash
# consistency, disk full and read-only storage, valgrind over the CLI
# flows, and every fuzz target for a short time.
# Usage: sh tests/reliability/run.sh BUILD_DIR VALGRIND_BUILD_DIR FUZZ_SECONDS
#
# Each part prints "ok N - ..." / "not ok N - ..." lines with its figures;
# a part that exits nonzero without a "not ok" line counts one failure.
# Ends with the figures and "reliability: N passed, N failed"; exits
# nonzero on any failure.  TR_RELIABILITY_SKIP lists parts to leave out
# (concurrency-sqlite concurrency-pg crash storage valgrind fuzz), for a
# quick local run.
set -u
build=${1:-build}
vgbuild=${2:-$build/valgrind}
fsecs=${3:-5}
top=$(cd "$(dirname "$0")/../.." && pwd)
case $build in /*) ;; *) build=$top/$build ;; esac
case $vgbuild in /*) ;; *) vgbuild=$top/$vgbuild ;; esac
R=$top/tests/reliability
unset TRANSREG_DB TRANSREG_ACTOR TRANSREG_TEST_PG

passed=0
failed=0
log=$(mktemp)
all=$(mktemp)
trap 'rm -f "$log" "$all"' EXIT

# part NAME CMD...: run one part, show and count its lines.
part() {
	name=$1; shift
	case " ${TR_RELIABILITY_SKIP:-} " in *" $name "*)
		echo "# $name: skipped (TR_RELIABILITY_SKIP)"; return ;;
	esac
	echo "# --- $name"
	t0=$(date +%s)
	(cd "$top" && "$@") >"$log" 2>&1
	rc=$?
	cat "$log"
	cat "$log" >>"$all"
	p=$(grep -c '^ok ' "$log")
	f=$(grep -c '^not ok ' "$log")
	passed=$((passed + p))
	failed=$((failed + f))
	if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
		echo "not ok - $name exited $rc"
		failed=$((failed + 1))
	fi
	echo "# $name took $(( $(date +%s) - t0 ))s"
}

# fuzz: tests/fuzz/run.sh, its lines turned into ok / not ok.
fuzz() {
	sh "$top/tests/fuzz/run.sh" "$build" "$fsecs" >"$build/fuzz.out" 2>&1
	frc=$?
	k=0
	while IFS= read -r line; do
		case $line in
		"fuzz "*"no crash"*) k=$((k + 1)); echo "ok $k - $line" ;;
		"fuzz "*FAILED*) k=$((k + 1)); echo "not ok $k - $line" ;;
		*) echo "# $line" ;;
		esac
	done <"$build/fuzz.out"
	echo "# the 'upload tarball' reader named in issue 6 does not exist" \
	    "yet: no fuzz target for it"
	return $frc
}

part concurrency-sqlite sh tests/pg/concurrency.sh "$build" sqlite
part concurrency-pg sh tests/pg/with-pg.sh sh tests/pg/concurrency.sh \
    "$build" postgresql
part crash sh "$R/crash.sh" "$build"
part storage sh "$R/storage.sh" "$build"
part valgrind sh "$R/valgrind.sh" "$vgbuild"
part fuzz fuzz

# The figures, gathered from the parts' lines.
echo "# --- figures"
grep -E '^(not )?ok [0-9]+ - (sqlite|postgresql): [0-9]+ processes' "$all" |
    sed 's/^[^-]*- /# concurrency /'
grep -E 'SIGKILLed submits' "$all" | sed 's/^[^-]*- /# crash: /'
grep -E '^# valgrind: [0-9]+ runs' "$all"
grep -E '^(not )?ok [0-9]+ - fuzz ' "$all" | awk '
    { for (i = 1; i <= NF; i++) if ($i == "executions") s += $(i - 1)
      t++ }
    END { if (t) printf "# fuzz: %d targets, %d executions in all\n", t, s }'
echo "reliability: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
