#!/bin/sh
# run.sh - build and run every libFuzzer target for a bounded time.
# Usage: sh tests/fuzz/run.sh BUILD_DIR SECONDS [NAME...]
# (NAME: only those targets, e.g. "request" for fuzz_request.c)
# Each target tests/fuzz/fuzz_NAME.c runs on a copy of its seed corpus
# tests/fuzz/corpus/NAME/ (new inputs stay in BUILD_DIR, not the tree).
# Prints executions per target; a crash fails the run and leaves the
# crashing input in BUILD_DIR/fuzz/ (once fixed, add it to
# tests/reliability/fuzz-regress/NAME/, which is replayed every run).
set -eu
mkdir -p "$1"
build=$(cd "$1" && pwd)
secs=$2
shift 2
only=" $* "
top=$(cd "$(dirname "$0")/../.." && pwd)
out=$build/fuzz
mkdir -p "$out"
CC=${FUZZ_CC:-clang}
flags="-g -O1 -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -I$top
    -include $top/tools/banned.h
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all"
# The C sources only: no image plugin (common/image.cc) sits next to the
# fuzz targets, so every image decode fails cleanly; fuzz_lumimg drives
# the geometry behind it.
src=$(ls "$top"/common/*.c "$top"/num/*.c "$top"/ingest/*.c)
flags="$flags $(pkg-config --cflags libxml-2.0 libarchive)"
libs="$(pkg-config --libs jansson libsodium nettle libxml-2.0 libarchive) -lm -ldl"
status=0
for f in "$top"/tests/fuzz/fuzz_*.c; do
	name=$(basename "$f" .c)
	short=${name#fuzz_}
	case $# in 0) ;; *) case $only in *" $short "*) ;; *) continue ;; esac ;; esac
	# shellcheck disable=SC2086
	$CC $flags -o "$out/$name" "$f" $src $libs
	work=$out/corpus-$short
	rm -rf "$work"
	mkdir -p "$work"
	cp "$top/tests/fuzz/corpus/$short"/* "$work"/ 2>/dev/null || true
	# Every crash found becomes a regression input, run first like the
	# seeds: tests/reliability/fuzz-regress/NAME/.
	cp "$top/tests/reliability/fuzz-regress/$short"/* "$work"/ \
	    2>/dev/null || true
	log=$out/$name.log
	if (cd "$out" && "./$name" -max_total_time="$secs" -max_len=65536 \
	    -print_final_stats=1 "$work" >"$log" 2>&1); then
		execs=$(grep -E '^stat::number_of_executed_units' "$log" |
		    awk '{print $2}')
		echo "fuzz $short: ${execs:-?} executions in ${secs}s, no crash"
	else
		echo "fuzz $short: FAILED, see $log"
		grep -E 'ERROR|SUMMARY' "$log" | head -5
		status=1
	fi
done
exit $status
