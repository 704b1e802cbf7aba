#!/bin/sh
# same-exports.sh - do two builds of transreg write the same bytes?  For
# a refactor that must not change behaviour: each program creates its
# own registry, submits and approves the demo product (examples/demo.sh's
# steps), writes every export format (each program's own --list; the
# two lists must be equal), the QA report, and `show --json` / `check`
# output; then the two trees are compared file by file.
# The catalog's pages, the API's JSON and an export download from
# 'transreg serve' are compared the same way.
# When NEW adds a schema migration, OLD cannot open NEW's registry: then
# both programs export from copies of OLD's registry, each copy upgraded
# by 'transreg init' of the program that exports it (a no-op for OLD),
# and the registries themselves are not compared (their schemas differ);
# the script says so.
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
	# The audit chain hashes its entries' times too: masked with them
	# (two runs a second apart must not differ there).  The export
	# cache's rows are left out: they are exports (compared below as
	# files), kept by a program that makes them at publication and not
	# by one that does not.
	sqlite3 "$2/reg.db" .dump |
	    sed -E 's/[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z/TIME/g' |
	    sed -E '/^INSERT INTO audit_log /s/[0-9a-f]{64}/HASH/g' |
	    sed '/^INSERT INTO export_cache /d' >"$2/reg.sql"
}

export_all() {	# export_all BIN REGDIR OUTDIR
	bin=$1 d=$3
	rm -rf "$d"
	mkdir -p "$d"
	cp "$2/reg.db" "$d/reg.db"
	db=$d/reg.db
	# An older registry upgraded to bin's schema (a no-op when it has it).
	"$bin" --db "$db" init >/dev/null 2>&1 ||
	    echo "same-exports: '$bin init' refused $2's registry" >&2
	"$bin" --db "$db" export --list >"$d/formats.txt"
	formats=$(awk '{ printf " --format %s", $1 }' "$d/formats.txt")
	# shellcheck disable=SC2086
	"$bin" --db "$db" export lumen-sandwich-70 $formats --out "$d/export" |
	    sed "s|$d|DIR|g" >"$d/export.out"
	"$bin" --db "$db" report lumen-sandwich-70 --out "$d/report" |
	    sed "s|$d|DIR|g" >"$d/report.out"
	"$bin" --db "$db" show --json lumen-sandwich-70 >"$d/show.json"
	serve "$bin" "$db" "$d/http" "$(awk '{ print $1 }' "$d/formats.txt")"
	# check stores a run, stamped with the clock: after the server.
	"$bin" --db "$db" check lumen-sandwich-70 >"$d/check.out" 2>&1 || true
	"$bin" --db "$db" verify >"$d/verify.out" 2>&1 || true
	rm -f "$db" "$db-wal" "$db-shm"
}

# serve BIN DB DIR FORMATS: the catalog (one worker, so that the report
# the version page builds is the one its links fetch), the API and each
# format's download, into DIR.
serve() {
	mkdir -p "$3"
	"$1" --db "$2" serve --listen 127.0.0.1:0 --threads 1 \
	    >"$3/serve.out" 2>/dev/null &
	spid=$!
	base= i=0
	while [ -z "$base" ] && [ "$i" -lt 100 ]; do
		sleep 0.1
		base=$(sed -n 's|^listening on \(http://127\.0\.0\.1:[0-9]*\)/$|\1|p' \
		    "$3/serve.out")
		i=$((i + 1))
	done
	rm -f "$3/serve.out"
	k=0
	for u in / /products/lumen-sandwich-70 \
	    /products/lumen-sandwich-70/versions/1 \
	    /products/lumen-sandwich-70/versions/1/report/transmittance.svg \
	    /products/lumen-sandwich-70/versions/1/report/btdf-0-0.svg \
	    /products/lumen-sandwich-70/versions/1/report/btdf-0-0.png \
	    /api/v1/products /api/v1/products/lumen-sandwich-70 \
	    /api/v1/products/lumen-sandwich-70/versions/1; do
		k=$((k + 1))
		curl -s -o "$3/$k.body" "$base$u" || echo "$u failed" >>"$3/errors"
	done
	for f in $4; do
		curl -s -o "$3/export-$f" \
		    "$base/api/v1/products/lumen-sandwich-70/versions/1/exports/$f" ||
		    echo "$f failed" >>"$3/errors"
	done
	kill "$spid"
	wait "$spid" 2>/dev/null || true
}

mkdir -p "$work"
make_reg "$old" "$work/reg-old"
make_reg "$new" "$work/reg-new"
schema() {	# schema REGDIR: the registry's schema version
	sqlite3 "$1/reg.db" 'SELECT max(version) FROM schema_migration'
}
regs="old new"
pairs="reg-old/reg.sql reg-new/reg.sql:reg-old/submit.out reg-new/submit.out"
pairs="$pairs:old-reg/old old-reg/new:new-reg/old new-reg/new"
if [ "$(schema "$work/reg-old")" != "$(schema "$work/reg-new")" ]; then
	echo "same-exports: schema $(schema "$work/reg-old") (old) and" \
	    "$(schema "$work/reg-new") (new): both export from the old" \
	    "program's registry; the registries are not compared"
	regs=old
	pairs="reg-old/submit.out reg-new/submit.out:old-reg/old old-reg/new"
fi
for r in $regs; do
	export_all "$old" "$work/reg-$r" "$work/$r-reg/old"
	export_all "$new" "$work/reg-$r" "$work/$r-reg/new"
done
status=0
: >"$work/diff"
IFS=:
set -f
for pair in $pairs; do
	IFS=' '

	# shellcheck disable=SC2086
	set -- $pair
	diff -r "$work/$1" "$work/$2" >>"$work/diff" || status=1
	IFS=:
done
IFS=' '
set +f
n=$(find "$work/old-reg/new" -type f | wc -l)
if [ "$status" -eq 0 ]; then
	what="the registries (dumped, timestamps masked) and"
	[ "$regs" = old ] && what="with the old program's registry,"
	echo "same-exports: $what $n files each of exports, report and output, all byte-identical ($work)"
	exit 0
fi
echo "same-exports: the two programs differ ($work/diff):"
head -40 "$work/diff"
exit 1
