#!/bin/sh
# exports.sh - every export format of the example product through the
# whole 'transreg export' command, against loading the version (issue
# 17), and the time 'review approve' adds by making them at publication.
# Usage: sh bench/exports.sh BUILD
#   The reference is BUILD/bench-load, a whole process that opens the
#   registry and loads the same version as the export does (raw files
#   included) and does nothing else, best of 3, measured in this run.
#   approve: 'review approve' of the submitted example, each of 3 runs
#   into a fresh copy of the registry, best of 3, with the exports made
#   at publication and with --no-exports; the difference is their cost.
#   Per format, best of 3 each, the bytes of every row compared:
#     cold: --no-cache (made, nothing read or kept);
#     first: the first export of a version approved --no-exports (made,
#       and kept in the export cache), each run in a fresh copy;
#     published: the first export of a version approved with its
#       exports (read back from the cache), each run in a fresh copy:
#       the first download after publication;
#     warm: the same export again (read back).
#   Prints one line per format, then load_s=, approve_s=,
#   approve_noexp_s=, and export_FORMAT_s= (cold), export_FORMAT_first_s=,
#   export_FORMAT_pub_s= and export_FORMAT_warm_s= lines (FORMAT with
#   '-' as '_').
set -eu

if [ $# -ne 1 ]; then
	echo "usage: sh bench/exports.sh BUILD" >&2
	exit 2
fi
build=$1
tr=$build/transreg
LC_ALL=C
export LC_ALL
top=$(cd "$(dirname "$0")/.." && pwd)

fail() {
	echo "bench: $*" >&2
	exit 1
}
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
[ -x "$tr" ] || fail "'$tr' is not built (make $tr)"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/transreg-bench-exports.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM

edb=$tmp/export.db
"$tr" --db "$edb" init >/dev/null
"$tr" --db "$edb" submit "$top/examples/lumen-sandwich-70/manifest.json" \
    >/dev/null
P=lumen-sandwich-70
best() {	# T0 T1 BEST: the smaller of T1 - T0 and BEST (empty: none)
	awk -v a="$1" -v c="$2" -v b="$3" 'BEGIN { t = c - a;
	    if (b == "" || t < b + 0) printf "%.6f\n", t; else print b }'
}
best_of3() {	# command...: print the best wall time of three runs
	b=
	for _ in 1 2 3; do
		t0=$(now)
		"$@" >/dev/null 2>&1 || fail "'$*' failed"
		t1=$(now)
		b=$(best "$t0" "$t1" "$b")
	done
	echo "$b"
}
fresh() {	# SRC: a fresh copy of registry SRC at $tmp/run.db
	rm -f "$tmp/run.db" "$tmp/run.db-wal" "$tmp/run.db-shm"
	cp "$1" "$tmp/run.db"
}
approve_of3() {	# DEST OPTION...: best of 3 approvals, each in a fresh
		# copy of the submitted registry; the last one kept as DEST
	d=$1
	shift
	b=
	for _ in 1 2 3; do
		fresh "$edb"
		t0=$(now)
		"$tr" --db "$tmp/run.db" review approve "$P@1" --reason bench \
		    "$@" >/dev/null 2>&1 || fail "'review approve $*' failed"
		t1=$(now)
		b=$(best "$t0" "$t1" "$b")
	done
	mv "$tmp/run.db" "$d"
	echo "$b"
}
first_of3() {	# SRC FORMAT OUT: best of 3 first exports, each in a fresh
		# copy of SRC, into OUT-1..3 (the last copy left at run.db)
	b=
	for k in 1 2 3; do
		fresh "$1"
		rm -rf "$3-$k"
		t0=$(now)
		"$tr" --db "$tmp/run.db" export "$P" --format "$2" \
		    --out "$3-$k" >/dev/null 2>&1 ||
		    fail "'transreg export --format $2' failed"
		t1=$(now)
		b=$(best "$t0" "$t1" "$b")
	done
	echo "$b"
}
[ -x "$build/bench-load" ] || fail "'$build/bench-load' is not built"
base=$(best_of3 "$build/bench-load" "$edb" "$P")
printf 'load lumen-sandwich-70 (bench-load): %.3f s\n' "$base"
ap=$(approve_of3 "$tmp/pub.db")
apn=$(approve_of3 "$tmp/nopub.db" --no-exports)
awk -v a="$ap" -v n="$apn" -v b="$base" 'BEGIN {
	printf "review approve: %.3f s with the exports made at publication, " \
	    "%.3f s with --no-exports: %.3f s added (%.1fx loading the " \
	    "version)\n", a, n, a - n, (a - n) / b }'
echo "approve_s=$ap" >>"$tmp/values"
echo "approve_noexp_s=$apn" >>"$tmp/values"
for f in $("$tr" --db "$edb" export --list | awk '{ print $1 }'); do
	c=$(best_of3 "$tr" --db "$tmp/nopub.db" export "$P" --format "$f" \
	    --no-cache --out "$tmp/cold-$f")
	t=$(first_of3 "$tmp/nopub.db" "$f" "$tmp/first-$f")
	p=$(first_of3 "$tmp/pub.db" "$f" "$tmp/pub-$f")
	# The last published copy holds this format kept: the warm runs.
	w=$(best_of3 "$tr" --db "$tmp/run.db" export "$P" --format "$f" \
	    --out "$tmp/warm-$f")
	for d in first-$f-3 pub-$f-3 warm-$f; do
		diff -r "$tmp/cold-$f" "$tmp/$d" >/dev/null ||
		    fail "export $f: $d differs from the fresh build's"
	done
	awk -v f="$f" -v c="$c" -v t="$t" -v p="$p" -v w="$w" -v b="$base" \
	    'BEGIN { printf "export %-14s cold %.3f s (%.1fx loading the " \
	    "version), first %.3f s (%.1fx), after publication %.3f s " \
	    "(%.1fx), warm %.3f s (%.1fx)\n", f, c, c / b, t, t / b, p,
	    p / b, w, w / b }'
	k=$(echo "$f" | command tr - _)
	echo "export_${k}_s=$c" >>"$tmp/values"
	echo "export_${k}_first_s=$t" >>"$tmp/values"
	echo "export_${k}_pub_s=$p" >>"$tmp/values"
	echo "export_${k}_warm_s=$w" >>"$tmp/values"
done
echo "load_s=$base"
cat "$tmp/values"
