#!/bin/sh
# run.sh - run every test: the unit tests, each tests/cli/t_*.sh and each
# tests/security/t_*.sh (issue 12's findings), up to JOBS at a time.
# Usage: sh tests/run.sh [-j JOBS] BUILD_DIR [FILTER...]
#   FILTER: run only the scripts whose name contains it (t_serve, unit).
# Each script's TAP lines are shown as it finishes, under "# NAME (Ns)".
# The longest scripts of the last run (BUILD_DIR/test-times) start first.
# "ok N - ... # SKIP reason" counts as skipped, never as passed.  Ends
# with "tests: N passed, N failed, N skipped"; exits nonzero on any
# failure.  A test program that exits nonzero without a "not ok" line
# (a crash) counts as one failure more.
set -u
jobs=1
while [ $# -gt 0 ]; do
	case $1 in
	-j) jobs=$2; shift 2 ;;
	-j*) jobs=${1#-j}; shift ;;
	*) break ;;
	esac
done
case $jobs in '' | *[!0-9]* | 0) jobs=1 ;; esac
# On PostgreSQL the scripts share one database, one at a time.
[ -n "${TRANSREG_TEST_PG:-}" ] && jobs=1
build=${1:-build}
[ $# -gt 0 ] && shift
top=$(cd "$(dirname "$0")/.." && pwd)
case $build in /*) ;; *) build=$top/$build ;; esac
export TRANSREG_BIN="$build/transreg"
export TRANSREG_BUILD="$build"
export TR_TEST_SRCDIR="$top/tests"
export TR_TOP="$top"
unset TRANSREG_DB TRANSREG_ACTOR TRANSREG_KEY

dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# The scripts to run, the unit tests first (one of the longest).
: >"$dir/list"
for t in unit-tests "$top"/tests/cli/t_*.sh "$top"/tests/security/t_*.sh; do
	name=$(basename "$t" .sh)
	if [ $# -gt 0 ]; then
		hit=
		for f in "$@"; do
			case $name in *"$f"*) hit=1 ;; esac
		done
		[ -n "$hit" ] || continue
	fi
	echo "$name" >>"$dir/list"
done
if [ ! -s "$dir/list" ]; then
	echo "run.sh: no test matches: $*" >&2
	echo "tests: 0 passed, 0 failed, 0 skipped"
	exit 1
fi
# Longest first, by the last run's times (new scripts first of all).
times=$build/test-times
if [ -s "$times" ]; then
	awk 'NR == FNR { t[$2] = $1; next }
	    { print ($1 in t ? t[$1] : 1e9), $1 }' "$times" "$dir/list" |
	    sort -k1,1nr -k2,2 | cut -d' ' -f2 >"$dir/order"
	mv "$dir/order" "$dir/list"
fi
nlist=$(wc -l <"$dir/list")

# one.sh DIR TOP BUILD NAME: run one script into DIR/NAME.log, its exit
# status and seconds into DIR/NAME.rc, then say its name on stdout (one
# short line, written at once: lines from parallel jobs do not mix).
cat >"$dir/one.sh" <<'EOF'
dir=$1; top=$2; build=$3; name=$4
t0=$(date +%s)
if [ "$name" = unit-tests ]; then
	"$build/unit-tests" >"$dir/$name.log" 2>&1
elif [ -f "$top/tests/cli/$name.sh" ]; then
	(cd "$top" && sh "tests/cli/$name.sh") >"$dir/$name.log" 2>&1
else
	(cd "$top" && sh "tests/security/$name.sh") >"$dir/$name.log" 2>&1
fi
rc=$?
echo "$rc $(($(date +%s) - t0))" >"$dir/$name.rc"
echo "$name"
EOF

t0=$(date +%s)
xargs -P "$jobs" -n 1 sh "$dir/one.sh" "$dir" "$top" "$build" <"$dir/list" |
{
	passed=0 failed=0 skipped=0 got=0
	while read -r name; do
		read -r rc secs <"$dir/$name.rc"
		got=$((got + 1))
		echo "$secs $name" >>"$dir/times"
		echo "# $name (${secs}s)"
		log=$dir/$name.log
		cat "$log"
		s=$(grep -c '^ok .*# SKIP' "$log")
		p=$(($(grep -c '^ok ' "$log") - s))
		f=$(grep -c '^not ok ' "$log")
		passed=$((passed + p))
		failed=$((failed + f))
		skipped=$((skipped + s))
		if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
			echo "not ok - $name exited $rc"
			failed=$((failed + 1))
		fi
	done
	if [ "$got" -ne "$nlist" ]; then
		echo "not ok - $((nlist - got)) of $nlist scripts gave no result"
		failed=$((failed + 1))
	fi
	# Keep the times of the scripts that ran, with the others' old ones.
	if [ -s "$dir/times" ]; then
		{ cat "$dir/times"; [ -s "$times" ] && cat "$times"; } |
		    awk '!seen[$2]++' >"$dir/times.new" &&
		    cp "$dir/times.new" "$times" 2>/dev/null
	fi
	echo "# $nlist scripts, $jobs at a time, $(($(date +%s) - t0))s"
	echo "tests: $passed passed, $failed failed, $skipped skipped"
	[ "$failed" -eq 0 ]
}
