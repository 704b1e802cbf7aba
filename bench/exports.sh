#!/bin/sh
# exports.sh - every export format of the example product through the
# whole 'transreg export' command, cold and warm, against loading the
# version (issue 17).  Usage: sh bench/exports.sh BUILD
#   The reference is BUILD/bench-load, a whole process that opens the
#   registry and loads the same version as the export does (raw files
#   included) and does nothing else, best of 3, measured in this run.
#   Cold: the first export of the version (made, and kept in the export
#   cache), each of 3 runs into a fresh copy of the registry, best of 3;
#   warm: the same export again in the last copy (read back from the
#   cache), best of 3; the warm bytes are compared with the cold ones.
#   Prints one line per format, then load_s=, export_FORMAT_s= and
#   export_FORMAT_warm_s= lines (FORMAT with '-' as '_').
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
best_of3() {	# command...: print the best wall time of three runs
	b=
	for _ in 1 2 3; do
		t0=$(now)
		"$@" >/dev/null 2>&1 || fail "'$*' failed"
		t1=$(now)
		b=$(awk -v a="$t0" -v c="$t1" -v b="$b" 'BEGIN { t = c - a;
		    if (b == "" || t < b + 0) printf "%.6f\n", t; else print b }')
	done
	echo "$b"
}
cold_of3() {	# FORMAT: the best wall time of 3 first exports
	b=
	for k in 1 2 3; do
		rm -f "$tmp/cold.db" "$tmp/cold.db-wal" "$tmp/cold.db-shm"
		cp "$edb" "$tmp/cold.db"
		t0=$(now)
		"$tr" --db "$tmp/cold.db" export lumen-sandwich-70 --format "$1" \
		    --out "$tmp/cold-$1-$k" >/dev/null 2>&1 ||
		    fail "'transreg export --format $1' failed"
		t1=$(now)
		b=$(awk -v a="$t0" -v c="$t1" -v b="$b" 'BEGIN { t = c - a;
		    if (b == "" || t < b + 0) printf "%.6f\n", t; else print b }')
	done
	echo "$b"
}
[ -x "$build/bench-load" ] || fail "'$build/bench-load' is not built"
base=$(best_of3 "$build/bench-load" "$edb" lumen-sandwich-70)
printf 'load lumen-sandwich-70 (bench-load): %.3f s\n' "$base"
for f in $("$tr" --db "$edb" export --list | awk '{ print $1 }'); do
	t=$(cold_of3 "$f")
	# The last cold copy holds this format kept: the warm runs.
	w=$(best_of3 "$tr" --db "$tmp/cold.db" export lumen-sandwich-70 \
	    --format "$f" --out "$tmp/warm-$f")
	diff -r "$tmp/cold-$f-3" "$tmp/warm-$f" >/dev/null ||
	    fail "export $f: the kept bytes differ from the first export's"
	awk -v f="$f" -v t="$t" -v w="$w" -v b="$base" 'BEGIN {
		printf "export %-14s cold %.3f s (%.1fx loading the version), " \
		    "warm %.3f s (%.1fx)\n", f, t, t / b, w, w / b }'
	k=$(echo "$f" | command tr - _)
	echo "export_${k}_s=$t" >>"$tmp/values"
	echo "export_${k}_warm_s=$w" >>"$tmp/values"
done
echo "load_s=$base"
cat "$tmp/values"

