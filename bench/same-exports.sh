#!/bin/sh
# same-exports.sh - do two builds of transreg write the same bytes?  For
# a refactor that must not change behaviour: each program creates its
# own registry, submits and approves the demo product (examples/demo.sh's
# steps), writes every export format (each program's own --list; the
# two lists must be equal), the QA report, and `show --json` / `check`
# output; then the two trees are compared file by file.
# Usage: sh bench/same-exports.sh OLD_TRANSREG NEW_TRANSREG [WORKDIR]
# Exits 0 when every file is byte-identical, 1 (with a diff) otherwise.
set -eu
old=$1 new=$2
top=$(cd "$(dirname "$0")/.." && pwd)
work=${3:-$(mktemp -d)}
ex=$top/examples/lumen-sandwich-70

# The registry's timestamps come from the clock, and exports print them:
# so both programs export from copies of one registry.  Each registry is
# made by one program (submit, approve) and exported by both; the two
# registries themselves are compared as SQL dumps with the timestamps
# masked.
make_reg() {	# make_reg BIN DIR
	rm -rf "$2"
	mkdir -p "$2"
	"$1" --db "$2/reg.db" init >/dev/null
	"$1" --db "$2/reg.db" submit "$ex/manifest.json" >"$2/submit.out" 2>&1
	"$1" --db "$2/reg.db" review approve lumen-sandwich-70@1 \
	    --reason same >/dev/null
	sqlite3 "$2/reg.db" .dump |
	    sed -E 's/[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z/TIME/g' \
	    >"$2/reg.sql"
}

export_all() {	# export_all BIN REGDIR OUTDIR
	bin=$1 d=$3
	rm -rf "$d"
	mkdir -p "$d"
	cp "$2/reg.db" "$d/reg.db"
	db=$d/reg.db
	"$bin" --db "$db" export --list >"$d/formats.txt"
	formats=$(awk '{ printf " --format %s", $1 }' "$d/formats.txt")
	# shellcheck disable=SC2086
	"$bin" --db "$db" export lumen-sandwich-70 $formats --out "$d/export" |
	    sed "s|$d|DIR|g" >"$d/export.out"
	"$bin" --db "$db" report lumen-sandwich-70 --out "$d/report" |
	    sed "s|$d|DIR|g" >"$d/report.out"
	"$bin" --db "$db" show --json lumen-sandwich-70 >"$d/show.json"
	"$bin" --db "$db" check lumen-sandwich-70 >"$d/check.out" 2>&1 || true
	"$bin" --db "$db" verify >"$d/verify.out" 2>&1 || true
	rm -f "$db" "$db-wal" "$db-shm"
}

mkdir -p "$work"
make_reg "$old" "$work/reg-old"
make_reg "$new" "$work/reg-new"
for r in old new; do
	export_all "$old" "$work/reg-$r" "$work/$r-reg/old"
	export_all "$new" "$work/reg-$r" "$work/$r-reg/new"
done
status=0
: >"$work/diff"
for pair in "reg-old/reg.sql reg-new/reg.sql" "reg-old/submit.out reg-new/submit.out" \
    "old-reg/old old-reg/new" "new-reg/old new-reg/new"; do
	set -- $pair
	diff -r "$work/$1" "$work/$2" >>"$work/diff" || status=1
done
n=$(find "$work/old-reg/new" -type f | wc -l)
if [ "$status" -eq 0 ]; then
	echo "same-exports: the registries (dumped, timestamps masked) and $n files each of exports, report and output, all byte-identical ($work)"
	exit 0
fi
echo "same-exports: the two programs differ ($work/diff):"
head -40 "$work/diff"
exit 1
