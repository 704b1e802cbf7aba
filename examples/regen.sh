#!/bin/sh
# regen.sh - check that the committed example is what mkexample writes.
# Usage: sh examples/regen.sh BUILD [update]
#   Regenerates examples/lumen-sandwich-70 with BUILD/mkexample into a
#   temporary directory and fails, showing the diff, if the committed copy
#   differs.  With "update" it replaces the committed copy instead.
set -eu

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
	echo "usage: sh examples/regen.sh BUILD [update]" >&2
	exit 2
fi
build=$1
mode=${2:-check}
case $mode in
check|update) ;;
*) echo "regen.sh: unknown mode '$mode'" >&2; exit 2 ;;
esac

LC_ALL=C
export LC_ALL
here=$(dirname "$0")
name=lumen-sandwich-70
tool=$build/mkexample
if [ ! -x "$tool" ]; then
	echo "regen.sh: '$tool' is not built (make $tool)" >&2
	exit 1
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/transreg-regen.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM

"$tool" example "$tmp/$name"

if [ "$mode" = update ]; then
	rm -rf "${here:?}/${name:?}"
	cp -R "$tmp/$name" "$here/$name"
	echo "regen.sh: wrote $here/$name"
	exit 0
fi

if ! diff -r -u "$here/$name" "$tmp/$name"; then
	echo "regen.sh: $here/$name differs from what $tool writes;" \
	    "run 'sh examples/regen.sh $build update' if that is intended" >&2
	exit 1
fi
echo "regen.sh: $here/$name is up to date"
