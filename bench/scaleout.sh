#!/bin/sh
# scaleout.sh - throughput of one and of two 'transreg serve' processes
# on one registry, sharing nothing but the database (issue 17, item 4).
# Usage: sh bench/scaleout.sh BUILD [URI]
#   URI: the registry, a PostgreSQL database the bench may wipe
#   (postgresql://...; tests/pg/with-pg.sh makes one), or by default a
#   SQLite file in a temporary directory.  Makes NPROD copies of the
#   example product (approved), starts two servers (--threads 4 each) on
#   two loopback ports, and for each route (a product's JSON, which
#   reads the database on every request, and the trans-normal download,
#   whose bytes each worker keeps) runs two wrk clients at once, 32
#   connections each, for SCALEOUT_SECONDS (default 5): both against
#   process A ("1 process"), then one against A and one against B
#   ("2 processes").  Prints the summed req/s and the ratio 2/1.
# Needs wrk and curl; psql for a PostgreSQL URI.
set -eu

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
	echo "usage: sh bench/scaleout.sh BUILD [URI]" >&2
	exit 2
fi
build=$1
tr=$build/transreg
top=$(cd "$(dirname "$0")/.." && pwd)
LC_ALL=C
export LC_ALL

NPROD=4
SECS=${SCALEOUT_SECONDS:-5}
THREADS=4
P=scaleout-01

fail() {
	echo "bench scaleout: $*" >&2
	exit 1
}

[ -x "$tr" ] || fail "'$tr' is not built (make $tr)"
for p in wrk curl; do
	command -v "$p" >/dev/null 2>&1 ||
	    fail "'$p' is missing (sh tools/deps.sh bench)"
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/transreg-scaleout.XXXXXX")
pa=
pb=
cleanup() {
	for p in $pa $pb; do
		kill "$p" 2>/dev/null && wait "$p" 2>/dev/null
	done
	rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

db=${2:-$tmp/reg.db}
case $db in
postgresql://* | postgres://*)
	engine=postgresql
	psql -X -q -v ON_ERROR_STOP=1 -d "$db" -c \
	    'DROP SCHEMA public CASCADE; CREATE SCHEMA public' \
	    >/dev/null 2>&1 || fail "cannot empty $db"
	;;
*)	engine=sqlite ;;
esac
"$tr" --db "$db" init >/dev/null 2>&1 || fail "'transreg init' failed"
ex=$tmp/example
cp -R "$top/examples/lumen-sandwich-70" "$ex"
i=1
while [ "$i" -le "$NPROD" ]; do
	slug=$(printf 'scaleout-%02d' "$i")
	sed "s/\"lumen-sandwich-70\"/\"$slug\"/" "$ex/manifest.json" \
	    >"$ex/manifest-$i.json"
	"$tr" --db "$db" submit "$ex/manifest-$i.json" >/dev/null \
	    2>"$tmp/err" || { cat "$tmp/err" >&2; fail "submit $slug failed"; }
	"$tr" --db "$db" review approve "$slug@1" --reason "bench" \
	    >/dev/null 2>"$tmp/err" ||
	    { cat "$tmp/err" >&2; fail "approving $slug failed"; }
	i=$((i + 1))
done

start() {	# start NAME: a server; its base URL in $url, pid in $spid
	"$tr" --db "$db" serve --listen 127.0.0.1:0 --threads "$THREADS" \
	    --per-address 256 >"$tmp/$1.out" 2>"$tmp/$1.log" &
	spid=$!
	url=
	i=0
	while [ "$i" -lt 100 ]; do
		# (the file may not be there yet)
		url=$(sed -n 's|^listening on \(http://[^ ]*\)/$|\1|p' \
		    "$tmp/$1.out" 2>/dev/null || true)
		[ -n "$url" ] && break
		kill -0 "$spid" 2>/dev/null || break
		sleep 0.1
		i=$((i + 1))
	done
	[ -n "$url" ] || { tail -5 "$tmp/$1.log" >&2; fail "server $1 did not start"; }
}
start a
pa=$spid
A=$url
start b
pb=$spid
B=$url

# The two serve the same bytes under the same ETag (the test is
# tests/cli/t_scaleout.sh; here only a guard that the rows compare
# like with like).
D=api/v1/products/$P/versions/1/exports/trans-normal
curl -sS -f -D "$tmp/ha" -o "$tmp/ba" "$A/$D" || fail "GET $A/$D failed"
curl -sS -f -D "$tmp/hb" -o "$tmp/bb" "$B/$D" || fail "GET $B/$D failed"
cmp -s "$tmp/ba" "$tmp/bb" || fail "the two servers serve other bytes"
[ "$(grep -i '^etag:' "$tmp/ha")" = "$(grep -i '^etag:' "$tmp/hb")" ] ||
    fail "the two servers give other ETags"

# pair NAME PATH URL1 URL2: two wrk clients at once; summed req/s.
pair() {
	wrk -t1 -c32 -d"${SECS}s" --timeout 30s "$3/$2" >"$tmp/w1" 2>&1 &
	w1=$!
	wrk -t1 -c32 -d"${SECS}s" --timeout 30s "$4/$2" >"$tmp/w2" 2>&1 &
	w2=$!
	wait "$w1" || { cat "$tmp/w1" >&2; fail "wrk failed on $3/$2"; }
	wait "$w2" || { cat "$tmp/w2" >&2; fail "wrk failed on $4/$2"; }
	for w in w1 w2; do
		if grep -q 'Non-2xx\|Socket errors' "$tmp/$w"; then
			cat "$tmp/$w" >&2
			fail "$1: errors (above)"
		fi
	done
	awk '/^Requests\/sec:/ { s += $2; n++ }
	    END { if (n != 2) exit 1; printf "%.1f\n", s }' \
	    "$tmp/w1" "$tmp/w2" || fail "$1: unreadable wrk output"
}

echo "scaleout: $engine, $NPROD products, serve --threads $THREADS per" \
    "process; 2 wrk clients x 32 connections, ${SECS}s per row"
for route in product:api/v1/products/$P download:$D; do
	name=${route%%:*}
	path=${route#*:}
	# Warm both (each worker builds and keeps the download once).
	wrk -t2 -c16 -d1s "$A/$path" >/dev/null 2>&1 || true
	wrk -t2 -c16 -d1s "$B/$path" >/dev/null 2>&1 || true
	one=$(pair "$name" "$path" "$A" "$A")
	two=$(pair "$name" "$path" "$A" "$B")
	awk -v n="$name" -v a="$one" -v b="$two" -v e="$engine" 'BEGIN {
		printf "scaleout %-8s %s: 1 process %.1f req/s, 2 processes " \
		    "%.1f req/s: %.2fx\n", n, e, a, b, b / a
		printf "scaleout_ratio_%s_%s=%.3f\n", e, n, b / a }'
done
for p in $pa $pb; do
	kill -0 "$p" 2>/dev/null || fail "a server died during the bench"
done
