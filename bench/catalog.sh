#!/bin/sh
# catalog.sh - the catalog page of a 145-incidence product (the real
# Klems file ../shared/fixtures/bsdf-xml/2011-SA1.XML beside the
# repository: 4 Visible and 4 Solar blocks of 145 x 145), cold (the
# first request builds its report) and cached (the report kept by the
# worker), as times and as ratios to the version's JSON from the API on
# the same server (a load of the version, no report).
# Usage: sh bench/catalog.sh BUILD
#   Best of REPS for the cached page and the JSON; the cold page is the
#   first request after a fresh start of 'transreg serve', best of
#   COLD_REPS restarts.  Needs curl.
set -eu

if [ $# -ne 1 ]; then
	echo "usage: sh bench/catalog.sh BUILD" >&2
	exit 2
fi
build=$1
tr=$build/transreg
top=$(cd "$(dirname "$0")/.." && pwd)
fx=$top/../shared/fixtures/bsdf-xml/2011-SA1.XML
LC_ALL=C
export LC_ALL
REPS=20
COLD_REPS=3

fail() {
	echo "bench catalog: $*" >&2
	exit 1
}
[ -x "$tr" ] || fail "'$tr' is not built (make $tr)"
[ -r "$fx" ] || fail "no $fx (the shared folder sits beside the repository)"
command -v curl >/dev/null 2>&1 || fail "curl is not installed"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/transreg-bench-cat.XXXXXX")
spid=
trap 'if [ -n "$spid" ]; then kill -KILL "$spid" 2>/dev/null; fi; rm -rf "$tmp"' EXIT INT TERM

mkdir -p "$tmp/sa1"
cp "$fx" "$tmp/sa1/"
cat >"$tmp/sa1/manifest.json" <<'EOM'
{ "format": "transreg-submission/1",
  "manufacturer": {"slug": "nysan", "name": "Nysan"},
  "product": {"slug": "satine-5500", "name": "Satine 5500 5%, White Pearl",
              "type": "fabric", "thickness_mm": 1},
  "measurements": [ {"kind": "bsdf", "format": "bsdf-xml",
                     "file": "2011-SA1.XML", "provenance": {"lab": "LBNL"}} ] }
EOM
db=$tmp/reg.db
"$tr" --db "$db" init >/dev/null
"$tr" --db "$db" submit "$tmp/sa1/manifest.json" >/dev/null 2>&1 ||
    fail "submitting 2011-SA1.XML failed"
"$tr" --db "$db" review approve satine-5500@1 --reason "bench" >/dev/null ||
    fail "approving failed"

nstart=0
start() {
	nstart=$((nstart + 1))
	so=$tmp/serve-$nstart.out
	"$tr" --db "$db" serve --listen 127.0.0.1:0 --threads 1 \
	    >"$so" 2>"$tmp/serve.err" &
	spid=$!
	B=
	i=0
	while [ "$i" -lt 100 ]; do
		# (the file may not be there yet)
		B=$(sed -n 's|^listening on \(http://127\.0\.0\.1:[0-9]*\)/$|\1|p' \
		    "$so" 2>/dev/null || true)
		[ -n "$B" ] && return 0
		kill -0 "$spid" 2>/dev/null || break
		sleep 0.1
		i=$((i + 1))
	done
	cat "$tmp/serve.err" >&2
	fail "serve did not start"
}
stop() {		# TERM, then KILL after 10 s; never an unbounded wait
	kill "$spid" 2>/dev/null || true
	i=0
	while kill -0 "$spid" 2>/dev/null && [ "$i" -lt 100 ]; do
		sleep 0.1
		i=$((i + 1))
	done
	kill -KILL "$spid" 2>/dev/null || true
	spid=
}
get() {		# URL: print the request's total time in seconds, or "fail"
	out=$(curl -s -o "$tmp/body" -w '%{http_code} %{time_total}' \
	    --max-time 120 "$1")
	if [ "${out%% *}" = 200 ]; then
		echo "${out#* }"
	else
		echo "bench catalog: $1: HTTP ${out%% *}" >&2
		echo fail
	fi
}
best() {	# N URL: best of N requests
	b=
	for _ in $(seq "$1"); do
		t=$(get "$2")
		[ "$t" != fail ] || return 1
		b=$(awk -v t="$t" -v b="$b" 'BEGIN { if (b == "" || t < b + 0)
		    print t; else print b }')
	done
	echo "$b"
}

page=/products/satine-5500
cold=
for _ in $(seq "$COLD_REPS"); do
	start
	t=$(get "$B$page")
	[ "$t" != fail ] || fail "the cold page failed"
	cold=$(awk -v t="$t" -v b="$cold" 'BEGIN { if (b == "" || t < b + 0)
	    print t; else print b }')
	stop
done
start
get "$B$page" >/dev/null
cached=$(best "$REPS" "$B$page") || fail "the cached page failed"
json=$(best "$REPS" "$B/api/v1/products/satine-5500/versions/1") ||
    fail "the version JSON failed"
bytes=$(wc -c <"$tmp/body")
get "$B$page" >/dev/null
pbytes=$(wc -c <"$tmp/body")
stop
awk -v c="$cold" -v k="$cached" -v j="$json" -v pb="$pbytes" 'BEGIN {
	printf "catalog page, 145-incidence product (2011-SA1, 8 blocks): " \
	    "cold %.1f ms, cached %.1f ms (best of %d), %d bytes\n",
	    1000 * c, 1000 * k, '"$REPS"', pb
	printf "catalog page cached / version JSON (%.1f ms): %.2fx; cold / " \
	    "cached: %.1fx\n", 1000 * j, k / j, c / k
	printf "catalog_cold_ms=%.3f\ncatalog_cached_ms=%.3f\n", 1000 * c,
	    1000 * k
}'
