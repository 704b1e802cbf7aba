#!/bin/sh
# http.sh - HTTP throughput of 'transreg serve', with wrk.
# Usage: sh bench/http.sh BUILD
#   Makes a registry of NPROD copies of the example product (distinct
#   slugs, each approved so that anonymous reads work), starts
#   'BUILD/transreg serve' on a loopback port, and lighttpd on another,
#   serving the very bytes of one export download as a static file (the
#   baseline).  Then, for the product list, a product's detail, each
#   export download and its static file, at 1, 16 and 64 connections
#   (wrk, 2 threads, except 1 for a single connection, a 30 s request
#   timeout): requests/s and latency percentiles.  Any non-2xx/3xx
#   response, socket error or timeout, or a row without a completed
#   request, fails the bench.  Ends with export download req/s / static
#   req/s per format and concurrency, both measured in this run.
#   DOWNLOADS lists FORMAT@CONNS,...: trans-normal is a small file;
#   json hashes every other export, so building it builds them all
#   (the Klems BSDF XML among them), about half a second.  Each worker
#   keeps its recent downloads (server/download.c); each download row
#   follows an unmeasured second of the same load, so that the rows
#   measure serving the kept bytes, not building them: the build itself
#   is 'export json' in bench/run.sh.  ALTERNATE (a comma-separated
#   list of formats, at every concurrency) adds a row whose requests
#   cycle through those downloads of one version (a wrk Lua script),
#   against lighttpd cycling through the same files: a worker that
#   kept only its last download would build json on every other
#   request.  Last, bench/scaleout.sh: throughput of one and of two
#   server processes on one registry, SQLite and (when its server is
#   installed) PostgreSQL; HTTP_BENCH_SCALEOUT=no leaves it out (to
#   compare two builds' download rows, run alternately).
# Needs wrk and lighttpd (sh tools/deps.sh bench), and curl.
set -eu

if [ $# -ne 1 ]; then
	echo "usage: sh bench/http.sh BUILD" >&2
	exit 2
fi
build=$1
tr=$build/transreg
top=$(cd "$(dirname "$0")/.." && pwd)
LC_ALL=C
export LC_ALL

NPROD=8
SECS=${HTTP_BENCH_SECONDS:-5}
CONNS="1 16 64"
THREADS=4			# transreg serve --threads
DOWNLOADS=${HTTP_BENCH_DOWNLOADS:-trans-normal@1,16,64 json@1,16,64}
ALTERNATE=${HTTP_BENCH_ALTERNATE:-trans-normal,json}
FORMATS=$(for d in $DOWNLOADS; do printf '%s ' "${d%@*}"; done)
for f in $(echo "$ALTERNATE" | sed 's/,/ /g'); do
	case " $FORMATS " in *" $f "*) ;; *) FORMATS="$FORMATS$f " ;; esac
done
P=bench-http-01			# the product behind detail and download

fail() {
	echo "bench http: $*" >&2
	exit 1
}

[ -x "$tr" ] || fail "'$tr' is not built (make $tr)"
lighttpd=$(command -v lighttpd || echo /usr/sbin/lighttpd)
for p in wrk curl "$lighttpd"; do
	command -v "$p" >/dev/null 2>&1 ||
	    fail "'$p' is missing (sh tools/deps.sh bench)"
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/transreg-http.XXXXXX")
spid=
lpid=
cleanup() {
	[ -n "$spid" ] && kill "$spid" 2>/dev/null && wait "$spid" 2>/dev/null
	[ -n "$lpid" ] && kill "$lpid" 2>/dev/null && wait "$lpid" 2>/dev/null
	rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# The registry: NPROD products, each approved.
ex=$tmp/example
cp -R "$top/examples/lumen-sandwich-70" "$ex"
db=$tmp/reg.db
"$tr" --db "$db" init >/dev/null 2>&1 || fail "'transreg init' failed"
i=1
while [ "$i" -le "$NPROD" ]; do
	slug=$(printf 'bench-http-%02d' "$i")
	sed "s/\"lumen-sandwich-70\"/\"$slug\"/" "$ex/manifest.json" \
	    >"$ex/manifest-$i.json"
	"$tr" --db "$db" submit "$ex/manifest-$i.json" >/dev/null \
	    2>"$tmp/err" || { cat "$tmp/err" >&2; fail "submit $slug failed"; }
	"$tr" --db "$db" review approve "$slug@1" --reason "bench" \
	    >/dev/null 2>"$tmp/err" ||
	    { cat "$tmp/err" >&2; fail "approving $slug failed"; }
	i=$((i + 1))
done

# transreg serve on an ephemeral port; it prints the URL once listening.
# Every wrk connection comes from 127.0.0.1: --per-address must allow
# the largest of $CONNS (the default is 32).
"$tr" --db "$db" serve --listen 127.0.0.1:0 --threads "$THREADS" \
    --per-address 256 >"$tmp/serve.out" 2>"$tmp/serve.log" &
spid=$!
base=
i=0
while [ "$i" -lt 100 ]; do
	# (the file may not be there yet)
	base=$(sed -n 's|^listening on \(http://[^ ]*\)/$|\1|p' \
	    "$tmp/serve.out" 2>/dev/null || true)
	[ -n "$base" ] && break
	kill -0 "$spid" 2>/dev/null || break
	sleep 0.1
	i=$((i + 1))
done
[ -n "$base" ] || { tail -5 "$tmp/serve.log" >&2; fail "the server did not start"; }

list=$base/api/v1/products
detail=$base/api/v1/products/$P
dl=$base/api/v1/products/$P/versions/1/exports

# The baseline serves each download's own bytes, under the format's name.
mkdir -p "$tmp/www"
sizes=
for f in $FORMATS; do
	curl -sS -f -o "$tmp/www/$f" "$dl/$f" || fail "GET $dl/$f failed"
	sizes="$sizes $f $(wc -c <"$tmp/www/$f" | awk '{ print $1 }') bytes,"
done
for u in "$list" "$detail"; do
	curl -sS -f -o /dev/null "$u" || fail "GET $u failed"
done

# lighttpd on a free port: try a few random ones.
lport=
n=0
while [ "$n" -lt 20 ]; do
	n=$((n + 1))
	port=$(( $(od -An -N2 -tu2 /dev/urandom | tr -d ' ') % 20000 + 30000 ))
	cat >"$tmp/lighttpd.conf" <<-EOF
	server.document-root = "$tmp/www"
	server.bind = "127.0.0.1"
	server.port = $port
	server.errorlog = "$tmp/lighttpd.log"
	mimetype.assign = ( "" => "application/octet-stream" )
	EOF
	"$lighttpd" -D -f "$tmp/lighttpd.conf" 2>>"$tmp/lighttpd.log" &
	lpid=$!
	i=0
	while [ "$i" -lt 50 ]; do
		if curl -s -f -o /dev/null "http://127.0.0.1:$port/${FORMATS%% *}" \
		    2>/dev/null; then
			lport=$port
			break
		fi
		kill -0 "$lpid" 2>/dev/null || break
		sleep 0.1
		i=$((i + 1))
	done
	[ -n "$lport" ] && break
	kill "$lpid" 2>/dev/null || true
	wait "$lpid" 2>/dev/null || true
	lpid=
done
[ -n "$lport" ] || { tail -5 "$tmp/lighttpd.log" >&2; fail "lighttpd did not start"; }
static=http://127.0.0.1:$lport
for f in $FORMATS; do
	curl -sS -f -o "$tmp/static.check" "$static/$f" ||
	    fail "lighttpd: GET $static/$f failed"
	cmp -s "$tmp/static.check" "$tmp/www/$f" ||
	    fail "lighttpd serves other bytes than the '$f' download"
done

# The wrk scripts of the alternating rows: each request the next path.
alt_script() {	# alt_script FILE PREFIX
	{
		printf 'local paths = {'
		for f in $(echo "$ALTERNATE" | sed 's/,/ /g'); do
			printf ' "%s/%s",' "$2" "$f"
		done
		printf ' }\nlocal i = 0\n'
		printf 'request = function()\n'
		printf '\ti = i %% #paths + 1\n'
		printf '\treturn wrk.format("GET", paths[i])\n'
		printf 'end\n'
	} >"$1"
}
if [ -n "$ALTERNATE" ]; then
	alt_script "$tmp/alt-serve.lua" "/api/v1/products/$P/versions/1/exports"
	alt_script "$tmp/alt-static.lua" ""
fi

echo "http: $NPROD products, serve --threads $THREADS, lighttpd" \
    "$("$lighttpd" -v 2>&1 | sed -n '1s/ .*//p'); downloads:${sizes%,};" \
    "wrk ${SECS}s per row; latency in ms"
printf 'http %-22s %5s %9s %9s %9s %9s %9s\n' route conns req/s p50 p75 \
    p90 p99

# wrk NAME URL CONNS [SCRIPT]: one row; its req/s in $tmp/rps-NAME-CONNS.
run() {
	t=2
	[ "$3" -lt 2 ] && t=1
	wrk -t"$t" -c"$3" -d"${SECS}s" --timeout 30s --latency \
	    ${4:+-s "$4"} "$2" \
	    >"$tmp/wrk.out" 2>&1 ||
	    { cat "$tmp/wrk.out" >&2; fail "wrk failed on $2"; }
	awk -v name="$1" -v c="$3" -v out="$tmp/rps-$1-$3" '
	function ms(v) {
		if (v ~ /us$/) return v / 1000
		if (v ~ /ms$/) return v + 0
		if (v ~ /s$/) return v * 1000
		return v + 0
	}
	$1 == "50%" { p50 = ms($2) }
	$1 == "75%" { p75 = ms($2) }
	$1 == "90%" { p90 = ms($2) }
	$1 == "99%" { p99 = ms($2) }
	/^ *Socket errors:/ { bad = bad " " $0 }
	/^ *Non-2xx or 3xx responses:/ { bad = bad " " $0 }
	/ requests in / { nreq = $1 }
	/^Requests\/sec:/ { rps = $2 }
	END {
		if (rps == "" || p99 == "") {
			print "unreadable wrk output" > "/dev/stderr"
			exit 1
		}
		printf "http %-22s %5d %9.1f %9.3f %9.3f %9.3f %9.3f\n",
		    name, c, rps, p50, p75, p90, p99
		print rps > out
		if (nreq + 0 == 0)
			bad = " no request completed"
		if (bad != "") {
			print "errors:" bad > "/dev/stderr"
			exit 1
		}
	}' "$tmp/wrk.out" || fail "$1 at $3 connections: errors (above)"
}

for c in $CONNS; do
	run list "$list" "$c"
	run detail "$detail" "$c"
	for d in $DOWNLOADS; do
		case ,${d#*@}, in *,$c,*) ;; *) continue ;; esac
		# Not measured: a second on 4 connections per worker, for
		# every worker to build and keep this download once.
		wrk -t2 -c$((4 * THREADS)) -d1s --timeout 30s "$dl/${d%@*}" \
		    >/dev/null 2>&1 ||
		    fail "wrk failed on $dl/${d%@*}"
		run "download:${d%@*}" "$dl/${d%@*}" "$c"
		run "static:${d%@*}" "$static/${d%@*}" "$c"
	done
	if [ -n "$ALTERNATE" ]; then
		wrk -t2 -c$((4 * THREADS)) -d1s --timeout 30s \
		    -s "$tmp/alt-serve.lua" "$base" >/dev/null 2>&1 ||
		    fail "wrk failed on the alternating downloads"
		run "download:alternate" "$base" "$c" "$tmp/alt-serve.lua"
		run "static:alternate" "$static" "$c" "$tmp/alt-static.lua"
	fi
done
for d in $DOWNLOADS; do
	f=${d%@*}
	for c in $(echo "${d#*@}" | sed 's/,/ /g'); do
		awk -v f="$f" -v c="$c" -v d="$(cat "$tmp/rps-download:$f-$c")" \
		    -v s="$(cat "$tmp/rps-static:$f-$c")" 'BEGIN {
			printf "http download/static %s at %d connections: " \
			    "%.4f (%.1f vs %.1f req/s)\n", f, c, d / s, d, s
			printf "http_ratio_%s_c%d=%.5f\n", f, c, d / s }'
	done
done
for c in $([ -n "$ALTERNATE" ] && echo "$CONNS"); do
	awk -v f="$ALTERNATE" -v c="$c" \
	    -v d="$(cat "$tmp/rps-download:alternate-$c")" \
	    -v s="$(cat "$tmp/rps-static:alternate-$c")" 'BEGIN {
		printf "http download/static alternating %s at %d " \
		    "connections: %.4f (%.1f vs %.1f req/s)\n", f, c, d / s, d, s
		printf "http_ratio_alternate_c%d=%.5f\n", c, d / s }'
done
# The server stayed up throughout.
kill -0 "$spid" 2>/dev/null || fail "the server died during the bench"
kill "$spid" 2>/dev/null && wait "$spid" 2>/dev/null
spid=

[ "${HTTP_BENCH_SCALEOUT:-yes}" = no ] && exit 0
# One and two server processes on one registry (bench/scaleout.sh): on
# SQLite, then on PostgreSQL in a private cluster (tests/pg/with-pg.sh),
# when its server programs are installed (sh tools/deps.sh bench).
sh "$top/bench/scaleout.sh" "$build" || fail "bench/scaleout.sh failed"
if command -v initdb >/dev/null 2>&1 || command -v pg_config >/dev/null 2>&1 ||
    ls -d /usr/lib/postgresql/*/bin/initdb >/dev/null 2>&1; then
	TRANSREG_TEST_PG= sh "$top/tests/pg/with-pg.sh" sh -c \
	    'sh "$0" "$1" "$TRANSREG_TEST_PG"' "$top/bench/scaleout.sh" \
	    "$build" || fail "bench/scaleout.sh on PostgreSQL failed"
else
	echo "scaleout: postgresql not measured: no PostgreSQL server" \
	    "installed (sh tools/deps.sh bench)"
fi
