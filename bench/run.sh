#!/bin/sh
# run.sh - throughput benchmarks, as ratios to a bare strtod loop.
# Usage: sh bench/run.sh BUILD
#   Writes a large synthetic BTDF set (30 PAB-Opto files of about 5000
#   samples) with BUILD/mkexample into a temporary directory, runs
#   BUILD/bench-parse on it (strtod vs tr_ingest_pabopto), then times
#   `BUILD/transreg --db DB submit manifest.json`, best of 3, each into a
#   freshly initialised registry, and reports MB/s over all input bytes
#   (manifest + data files; MB = 10^6 bytes) and the ratio to strtod.
# POSIX sh + awk; timing uses `date +%s.%N` (GNU date; whole seconds
# elsewhere).
set -eu

if [ $# -ne 1 ]; then
	echo "usage: sh bench/run.sh BUILD" >&2
	exit 2
fi
build=$1
LC_ALL=C
export LC_ALL

NFILES=30
NSAMPLES=5000
REPS=3

fail() {
	echo "bench: $*" >&2
	exit 1
}

for b in mkexample bench-parse; do
	[ -x "$build/$b" ] || fail "'$build/$b' is not built (make $build/$b)"
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/transreg-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
set_dir=$tmp/large

"$build/mkexample" large "$set_dir" "$NFILES" "$NSAMPLES" ||
    fail "mkexample failed"

# Parse throughput.
"$build/bench-parse" "$set_dir" >"$tmp/parse.out" || fail "bench-parse failed"
grep '^parse ' "$tmp/parse.out"
strtod=$(sed -n 's/^strtod_mbps=//p' "$tmp/parse.out")
[ -n "$strtod" ] || fail "bench-parse printed no strtod_mbps line"

# Submit throughput.
tr=$build/transreg
[ -x "$tr" ] || fail "'$tr' is not built (make $tr)"

now() {
	date +%s.%N
}
case $(now) in
*[!0-9.]*|*.)
	echo "bench: date has no %N; timing in whole seconds" >&2
	now() {
		date +%s
	}
	;;
esac

bytes=$(find "$set_dir" -type f -exec cat {} + | wc -c | awk '{ print $1 }')
db=$tmp/reg.db
best=
i=0
while [ "$i" -lt "$REPS" ]; do
	i=$((i + 1))
	rm -f "$db" "$db-wal" "$db-shm" "$db-journal"
	"$tr" --db "$db" init >"$tmp/init.out" 2>"$tmp/init.err" || {
		cat "$tmp/init.err" >&2
		fail "'transreg init' failed"
	}
	t0=$(now)
	"$tr" --db "$db" submit "$set_dir/manifest.json" \
	    >"$tmp/submit.out" 2>"$tmp/submit.err" || {
		cat "$tmp/submit.err" >&2
		fail "'transreg submit' failed"
	}
	t1=$(now)
	best=$(awk -v a="$t0" -v b="$t1" -v best="$best" 'BEGIN {
		t = b - a
		if (best == "" || t < best + 0)
			printf "%.6f\n", t
		else
			print best
	}')
done

awk -v bytes="$bytes" -v t="$best" -v strtod="$strtod" -v reps="$REPS" \
    -v nfiles="$NFILES" 'BEGIN {
	if (t <= 0)
		t = 1e-6
	mb = bytes / 1e6
	mbps = mb / t
	printf "submit: %.1f MB/s (%.2fx strtod at %.1f MB/s), %d files, " \
	    "%.1f MB, best of %d: %.3f s\n", mbps, mbps / strtod, strtod,
	    nfiles, mb, reps, t
	printf "submit_mbps=%.3f\n", mbps
	printf "submit_ratio=%.4f\n", mbps / strtod
}'
