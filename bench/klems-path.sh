#!/bin/sh
# klems-path.sh - PAB-Opto files to a Klems BSDF XML document, whole
# processes: transreg (init + submit + export --format bsdf-xml) against
# Radiance's chain (pabopto2bsdf, then bsdf2klems) on the same files.
# Usage: sh bench/klems-path.sh BUILD [NFILES NSAMPLES]...
#   Default sets: 15 x 2000 and 145 x 5000.  Each set is written by
#   'BUILD/mkexample klems' (a flat Lambertian transmitter T = 0.2,
#   every value 0.2/pi, so every Klems column should sum to 0.2).
#   transreg: best of 3 runs of the three commands, each into a fresh
#   registry, each command timed by BUILD/bench-run (wall clock and the
#   child's peak RSS); the peak printed is the largest of the three
#   commands.  The column error is read back from the exported file by
#   'BUILD/bench-klems --check'.
#   Radiance: when pabopto2bsdf and bsdf2klems are both on PATH, one
#   run of the chain (it takes minutes), its time, its column error,
#   and the ratio.  Otherwise the line says that the reference was not
#   measured and why; no ratio is printed (none is assumed).
#   TRANSREG=PATH times another transreg program (an older build) with
#   BUILD's helpers.
# Prints human lines starting "klems path" and key=value lines.
set -eu

if [ $# -lt 1 ]; then
	echo "usage: sh bench/klems-path.sh BUILD [NFILES NSAMPLES]..." >&2
	exit 2
fi
build=$1
shift
[ $# -gt 0 ] || set -- 15 2000 145 5000
LC_ALL=C
export LC_ALL
REPS=3

fail() {
	echo "bench: $*" >&2
	exit 1
}
for b in transreg mkexample bench-run bench-klems; do
	[ -x "$build/$b" ] || fail "'$build/$b' is not built (make $build/$b)"
done
tr=${TRANSREG:-$build/transreg}

tmp=$(mktemp -d "${TMPDIR:-/tmp}/transreg-klems.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM

now() {
	date +%s.%N
}

# run OUT COMMAND...: run it under bench-run; OUT.time gets "wall rss".
run() {
	out=$1
	shift
	"$build/bench-run" "$@" >"$out.out" 2>"$out.err" || {
		cat "$out.err" >&2
		fail "'$*' failed"
	}
	sed -n 's/^bench-run: wall_s=\([0-9.]*\) maxrss_kib=\([0-9]*\) cpu_s=\([0-9.]*\)$/\1 \2 \3/p' \
	    "$out.err" >"$out.time"
	[ -s "$out.time" ] || fail "bench-run printed no times for '$*'"
}

have_radiance=0
if command -v pabopto2bsdf >/dev/null 2>&1 &&
    command -v bsdf2klems >/dev/null 2>&1; then
	have_radiance=1
fi

while [ $# -ge 2 ]; do
	n=$1 s=$2
	shift 2
	set_dir=$tmp/set-$n-$s
	"$build/mkexample" klems "$set_dir" "$n" "$s" ||
	    fail "mkexample klems $n $s failed"
	bytes=$(cat "$set_dir"/btdf/*.txt | wc -c | awk '{ print $1 }')
	best= best_line=
	i=0
	while [ "$i" -lt "$REPS" ]; do
		i=$((i + 1))
		db=$tmp/k.db
		rm -rf "$db" "$db-wal" "$db-shm" "$tmp/out"
		run "$tmp/init" "$tr" --db "$db" init
		run "$tmp/submit" "$tr" --db "$db" submit "$set_dir/manifest.json"
		run "$tmp/export" "$tr" --db "$db" export flat-klems \
		    --format bsdf-xml --out "$tmp/out"
		line=$(cat "$tmp/init.time" "$tmp/submit.time" \
		    "$tmp/export.time" | awk '{ t[NR] = $1; m = $2 > m ? $2 : m
		    c += $3 } END { printf "%.6f %.6f %.6f %.6f %d %.6f\n",
		    t[1] + t[2] + t[3], t[1], t[2], t[3], m, c }')
		total=${line%% *}
		if [ -z "$best" ] || awk -v a="$total" -v b="$best" \
		    'BEGIN { exit !(a < b) }'; then
			best=$total best_line=$line
		fi
	done
	xml=$(ls "$tmp"/out/*.xml)
	"$build/bench-klems" --check "$xml" >"$tmp/check.out" ||
	    fail "the exported Klems document cannot be read back"
	err=$(sed -n 's/^klems_check_max_rel_err=//p' "$tmp/check.out")
	echo "$best_line" | awk -v n="$n" -v s="$s" -v e="$err" \
	    -v bytes="$bytes" -v reps="$REPS" '{
		printf "klems path %d x %d, transreg: %.3f s (init %.3f + " \
		    "submit %.3f + export %.3f, best of %d; CPU %.3f s), " \
		    "peak RSS %.1f MiB, flat T = 0.2: largest column error " \
		    "%.3f %%, %.1f MB in\n", n, s, $1, $2, $3, $4, reps, $6,
		    $5 / 1024, e * 100, bytes / 1e6
		printf "klems_path_%d_s=%.6f\nklems_path_%d_cpu_s=%.6f\n" \
		    "klems_path_%d_peak_rss_kib=%d\n" \
		    "klems_path_%d_max_rel_err=%g\n", n, $1, n, $6, n, $5, n, e
	}'
	if [ "$have_radiance" -eq 0 ]; then
		echo "klems path $n x $s, Radiance: not measured: pabopto2bsdf" \
		    "and bsdf2klems are not on PATH (Radiance is not packaged" \
		    "in Debian; install it from radiance-online.org to" \
		    "measure the reference); no ratio"
		continue
	fi
	t0=$(now)
	pabopto2bsdf "$set_dir"/btdf/*.txt >"$tmp/rad.sir" 2>"$tmp/rad.err" ||
	    { cat "$tmp/rad.err" >&2; fail "pabopto2bsdf failed"; }
	bsdf2klems "$tmp/rad.sir" >"$tmp/rad.xml" 2>"$tmp/rad.err" ||
	    { cat "$tmp/rad.err" >&2; fail "bsdf2klems failed"; }
	t1=$(now)
	rerr=$("$build/bench-klems" --check "$tmp/rad.xml" 2>/dev/null |
	    sed -n 's/^klems_check_max_rel_err=//p')
	awk -v n="$n" -v s="$s" -v a="$t0" -v b="$t1" -v t="$best" \
	    -v e="${rerr:-nan}" 'BEGIN {
		r = b - a
		printf "klems path %d x %d, Radiance pabopto2bsdf + " \
		    "bsdf2klems: %.2f s, largest column error %s; transreg " \
		    "%.1fx faster (goal >= 50x)\n", n, s, r,
		    e == "nan" ? "unreadable" : sprintf("%.3f %%", e * 100),
		    r / t
		printf "klems_path_%d_radiance_s=%.6f\nklems_path_%d_ratio=%.3f\n",
		    n, r, n, r / t
	}'
done
