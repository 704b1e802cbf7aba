#!/bin/sh
# run.sh - throughput benchmarks, as ratios to a bare strtod loop.
# Usage: sh bench/run.sh [--core] BUILD
#   --core: the core pipeline's rows only (parse, submit, audit, Klems,
#   luminance images, exports, the Klems path and their table), without
#   the catalog and HTTP benchmarks that follow them.
#   Writes a large synthetic BTDF set (30 PAB-Opto files of about 5000
#   samples) with BUILD/mkexample into a temporary directory, runs
#   BUILD/bench-parse on it (strtod vs tr_ingest_pabopto), then times
#   `BUILD/transreg --db DB submit manifest.json`, best of 3, each into a
#   freshly initialised registry, and reports MB/s over all input bytes
#   (manifest + data files; MB = 10^6 bytes) and the ratio to strtod.
#   Then the audit (what `transreg audit` does: checks and storing, on
#   TRANSREG_THREADS or every online processor, and on one thread)
#   against reading the same BLOBs (bench-audit), the
#   Klems document build in memory (bench-klems), luminance images,
#   every export of the example, cold (cache off), first after
#   publication and warm (kept in the export cache), and what approving
#   adds by making them, against loading the version (bench/exports.sh, with
#   bench-load, a whole process), the Klems path from PAB-Opto files
#   (bench/klems-path.sh, against Radiance's chain when it is on PATH),
#   and a table of the core pipeline's rows (issue 17) with the
#   reference each was measured against in this run.
#   Then bench/catalog.sh: the catalog page of a 145-incidence product,
#   cold and cached.  Last, bench/http.sh: HTTP req/s and latency of
#   transreg serve (wrk),
#   as ratios to lighttpd serving the same download.
# POSIX sh + awk; timing uses `date +%s.%N` (GNU date; whole seconds
# elsewhere).
set -eu

core_only=0
if [ "${1:-}" = --core ]; then
	core_only=1
	shift
fi
if [ $# -ne 1 ]; then
	echo "usage: sh bench/run.sh [--core] BUILD" >&2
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
parse_mbps=$(sed -n 's/^pabopto_mbps=//p' "$tmp/parse.out")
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

submit_mbps=$(awk -v bytes="$bytes" -v t="$best" 'BEGIN {
	printf "%.3f\n", bytes / 1e6 / (t > 0 ? t : 1e-6) }')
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

# Audit throughput: registries of 100 and 1000 copies of the example
# product (distinct slugs), read vs audited in one process (bench-audit:
# tr_app_audit, as 'transreg audit', on the default thread count and on
# one), then the whole 'transreg audit' command on each; the 1000/100
# time ratio should be about 10 (linear), and peak memory the same.
[ -x "$build/bench-audit" ] || fail "'$build/bench-audit' is not built"
top=$(cd "$(dirname "$0")/.." && pwd)
ex=$tmp/example
cp -R "$top/examples/lumen-sandwich-70" "$ex"
mk_manifests() {	# FROM TO: write manifest-N.json for N in FROM..TO
	awk -v from="$1" -v to="$2" -v dir="$ex" '
	{ lines[NR] = $0 }
	END {
		for (i = from; i <= to; i++) {
			f = sprintf("%s/manifest-%04d.json", dir, i)
			for (k = 1; k <= NR; k++) {
				l = lines[k]
				sub(/"lumen-sandwich-70"/,
				    sprintf("\"bench-panel-%04d\"", i), l)
				print l > f
			}
			close(f)
		}
	}' "$ex/manifest.json"
}
mk_manifests 1 1000
adb=$tmp/audit.db
"$tr" --db "$adb" init >/dev/null
for n in 100 1000; do
	first=$(( n == 100 ? 1 : 101 ))
	# shellcheck disable=SC2046
	"$tr" --db "$adb" submit --no-check $(i=$first; while [ "$i" -le "$n" ]; do
	    printf '%s/manifest-%04d.json ' "$ex" "$i"; i=$((i + 1)); done) \
	    >/dev/null 2>"$tmp/sub.err" || { tail -3 "$tmp/sub.err" >&2;
	    fail "submitting $n products failed"; }
	cp "$adb" "$tmp/audit-$n.db"
	"$build/bench-audit" "$tmp/audit-$n.db" >"$tmp/audit-$n.out" ||
	    fail "bench-audit failed"
	grep '^audit ' "$tmp/audit-$n.out"
	t0=$(now)
	"$tr" --db "$tmp/audit-$n.db" audit >/dev/null 2>&1 ||
	    fail "'transreg audit' failed on $n products"
	t1=$(now)
	awk -v a="$t0" -v b="$t1" -v n="$n" 'BEGIN {
		printf "transreg audit %d products (checks + storing runs, " \
		    "whole process): %.2f s, %.1f products/s\n", n, b - a,
		    n / (b - a) }'
	eval "cli_$n=\$(awk -v a=$t0 -v b=$t1 'BEGIN { print b - a }')"
	eval "lib_$n=\$(sed -n 's/^audit_s=//p' \"\$tmp/audit-$n.out\")"
	eval "one_$n=\$(sed -n 's/^audit_1_s=//p' \"\$tmp/audit-$n.out\")"
	athreads=$(sed -n 's/^audit_threads=//p' "$tmp/audit-$n.out")
	eval "rss_$n=\$(sed -n 's/^peak_rss_kib=//p' \"\$tmp/audit-$n.out\")"
	eval "read_$n=\$(sed -n 's/^read_s=//p' \"\$tmp/audit-$n.out\")"
done
# shellcheck disable=SC2154
awk -v l1="$lib_100" -v l2="$lib_1000" -v c1="$cli_100" -v c2="$cli_1000" \
    -v r1="$rss_100" -v r2="$rss_1000" 'BEGIN {
	printf "audit 1000/100 time ratio: %.2f (checks alone), %.2f " \
	    "(transreg audit); peak RSS 1000/100: %.2f\n", l2 / l1, c2 / c1,
	    r2 / r1 }'

# Klems BSDF XML build (the bsdf-xml export) from 15 and from 145
# incidences of 5000 scattered samples each, a flat T = 0.2, made in
# memory by BUILD/bench-klems: seconds (best of 3), peak RSS, and the
# largest Transmission Front column error (the reference tool chain
# takes about 15 s and 40 s and overestimates T = 0.2 by 2.4 %).
[ -x "$build/bench-klems" ] || fail "'$build/bench-klems' is not built"
for n in 15 145; do
	"$build/bench-klems" "$n" 5000 >"$tmp/klems-$n.out" ||
	    fail "bench-klems $n failed"
	grep '^klems ' "$tmp/klems-$n.out"
done

# Luminance-image ingest (camera goniophotometry): a 2048 x 2048 fisheye
# image averaged into a 5 x 15 degree grid, and decoded from EXR first,
# as ratios to a bare pass over the same pixels (BUILD/bench-lumimg).
[ -x "$build/bench-lumimg" ] || fail "'$build/bench-lumimg' is not built"
"$build/bench-lumimg" 2048 3 >"$tmp/lumimg.out" || fail "bench-lumimg failed"
grep '^lumimg ' "$tmp/lumimg.out"

# Every export of the example, cold (cache off), first after
# publication and warm (kept), against loading the version, and the
# time approving adds (bench/exports.sh).
sh "$top/bench/exports.sh" "$build" >"$tmp/exports.out" ||
    fail "bench/exports.sh failed"
grep -v '=' "$tmp/exports.out"
ex() {	# ex KEY: a value exports.sh printed
	sed -n "s/^$1=//p" "$tmp/exports.out"
}
base=$(ex load_s)
export_json=$(ex export_json_s)
export_json_pub=$(ex export_json_pub_s)
export_json_warm=$(ex export_json_warm_s)
export_bundle=$(ex export_bundle_s)
export_bundle_pub=$(ex export_bundle_pub_s)
export_bundle_warm=$(ex export_bundle_warm_s)
approve=$(ex approve_s)
approve_noexp=$(ex approve_noexp_s)

# The Klems path: PAB-Opto files to a Klems BSDF XML document, whole
# processes, against Radiance's pabopto2bsdf + bsdf2klems when they are
# on PATH (bench/klems-path.sh).
sh "$top/bench/klems-path.sh" "$build" >"$tmp/klems-path.out" ||
    fail "bench/klems-path.sh failed"
grep '^klems path' "$tmp/klems-path.out"
kp() {	# kp KEY: a value klems-path.sh printed, or empty
	sed -n "s/^$1=//p" "$tmp/klems-path.out"
}

# The core pipeline's rows, each with the reference measured above in
# this run (issue 17's table).
# shellcheck disable=SC2154
awk -v strtod="$strtod" -v parse="$parse_mbps" -v submit="$submit_mbps" \
    -v a100="$lib_100" -v r100="$read_100" -v a1000="$lib_1000" \
    -v r1000="$read_1000" -v o100="$one_100" -v o1000="$one_1000" \
    -v thr="$athreads" -v load="$base" -v json="${export_json:-}" \
    -v bundle="${export_bundle:-}" -v jsonw="${export_json_warm:-}" \
    -v bundlew="${export_bundle_warm:-}" -v jsonp="${export_json_pub:-}" \
    -v bundlep="${export_bundle_pub:-}" -v appr="${approve:-}" \
    -v apprn="${approve_noexp:-}" \
    -v k15="$(kp klems_path_15_s)" -v k145="$(kp klems_path_145_s)" \
    -v c15="$(kp klems_path_15_cpu_s)" -v c145="$(kp klems_path_145_cpu_s)" \
    -v m145="$(kp klems_path_145_peak_rss_kib)" \
    -v e145="$(kp klems_path_145_max_rel_err)" \
    -v rk15="$(kp klems_path_15_radiance_s)" \
    -v rk145="$(kp klems_path_145_radiance_s)" 'BEGIN {
	print ""
	print "| work | transreg | reference in this run | ratio | goal |"
	print "|---|---|---|---|---|"
	printf "| parse PAB-Opto | %.1f MB/s | strtod loop %.1f MB/s | " \
	    "%.2fx | >= 0.5x |\n", parse, strtod, parse / strtod
	printf "| submit | %.1f MB/s | strtod loop %.1f MB/s | %.2fx | " \
	    ">= 0.3x |\n", submit, strtod, submit / strtod
	printf "| audit (checks + storing), 100 products, %d threads " \
	    "(1 thread) | %.3f s (%.3f s) | reading the BLOBs %.3f s | " \
	    "%.1fx (%.1fx) | <= 3x |\n", thr, a100, o100, r100, a100 / r100,
	    o100 / r100
	printf "| audit (checks + storing), 1000 products, %d threads " \
	    "(1 thread) | %.3f s (%.3f s) | reading the BLOBs %.3f s | " \
	    "%.1fx (%.1fx) | <= 3x |\n", thr, a1000, o1000, r1000,
	    a1000 / r1000, o1000 / r1000
	if (json != "")
		printf "| export json of the example, cold (cache off) | " \
		    "%.3f s | loading the version %.3f s | %.1fx | <= 5x |\n",
		    json, load, json / load
	if (jsonp != "")
		printf "| export json of the example, first after " \
		    "publication | %.3f s | loading the version %.3f s | " \
		    "%.1fx | <= 5x |\n", jsonp, load, jsonp / load
	if (jsonw != "")
		printf "| export json of the example, warm (kept) | %.3f s | " \
		    "loading the version %.3f s | %.1fx | <= 5x |\n", jsonw,
		    load, jsonw / load
	if (bundle != "")
		printf "| export bundle of the example, cold (cache off) | " \
		    "%.3f s | loading the version %.3f s | %.1fx | <= 10x |\n",
		    bundle, load, bundle / load
	if (bundlep != "")
		printf "| export bundle of the example, first after " \
		    "publication | %.3f s | loading the version %.3f s | " \
		    "%.1fx | <= 10x |\n", bundlep, load, bundlep / load
	if (bundlew != "")
		printf "| export bundle of the example, warm (kept) | %.3f s " \
		    "| loading the version %.3f s | %.1fx | <= 10x |\n",
		    bundlew, load, bundlew / load
	if (appr != "")
		printf "| review approve of the example: added by its exports " \
		    "| %.3f s (%.3f s, --no-exports %.3f s) | loading the " \
		    "version %.3f s | %.1fx | - |\n", appr - apprn, appr,
		    apprn, load, (appr - apprn) / load
	if (rk15 != "")
		printf "| Klems path 15 x 2000 | %.3f s (CPU %.3f s) | " \
		    "Radiance %.1f s | %.1fx faster | >= 100x |\n", k15, c15,
		    rk15, rk15 / k15
	else
		printf "| Klems path 15 x 2000 | %.3f s (CPU %.3f s) | " \
		    "Radiance not on PATH: not measured | - | >= 100x |\n",
		    k15, c15
	if (rk145 != "")
		printf "| Klems path 145 x 5000 | %.3f s (CPU %.3f s), %.1f " \
		    "MiB, error %.3f %% | Radiance %.1f s | %.1fx faster | " \
		    ">= 50x, < 64 MiB |\n", k145, c145, m145 / 1024,
		    e145 * 100, rk145, rk145 / k145
	else
		printf "| Klems path 145 x 5000 | %.3f s (CPU %.3f s), %.1f " \
		    "MiB, error %.3f %% | Radiance not on PATH: not " \
		    "measured | - | >= 50x, < 64 MiB |\n", k145, c145,
		    m145 / 1024, e145 * 100
	print ""
}'

[ "$core_only" -eq 0 ] || exit 0

# The catalog page of a 145-incidence product, cold and cached
# (bench/catalog.sh).
sh "$top/bench/catalog.sh" "$build" || fail "bench/catalog.sh failed"

# HTTP: 'transreg serve' under wrk, against lighttpd serving the same
# download bytes (bench/http.sh).
sh "$top/bench/http.sh" "$build" || fail "bench/http.sh failed"
