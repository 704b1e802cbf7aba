#!/bin/sh
# concurrency.sh - concurrent submitters on one registry, on each engine.
# Usage: sh tests/pg/concurrency.sh BUILD_DIR [sqlite|postgresql...]
#
# 8 processes each submit 50 manifests (one transaction each) to the same
# registry, spread over 4 products, all at once: every submission must be
# stored (a busy database is waited for, never an error), and each
# product's version numbers must be 1..100, gapless and unique.  Runs on
# SQLite, and on PostgreSQL when $TRANSREG_TEST_PG names a test database
# (which it empties), unless engines are named.  Prints "ok N - ..." lines
# with the figures, and "concurrency: N passed, N failed".
set -u
build=${1:-build}
shift 2>/dev/null || true
top=$(cd "$(dirname "$0")/../.." && pwd)
case $build in /*) ;; *) build=$top/$build ;; esac
bin=$build/transreg
engines=${*:-sqlite${TRANSREG_TEST_PG:+ postgresql}}
NPROC=${TR_CONC_PROCS:-8}
NSUB=${TR_CONC_SUBS:-50}
NPROD=4

T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
n=0
nfail=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
notok() { n=$((n + 1)); nfail=$((nfail + 1)); echo "not ok $n - $1"; }

# NPROD small submissions: the example with one BTDF file and its sphere
# curve, as products conc-p0...
EX=$top/examples/lumen-sandwich-70
p=0
while [ $p -lt $NPROD ]; do
	d=$T/m$p
	mkdir -p "$d/btdf"
	cp "$EX/btdf/t00-c0.txt" "$d/btdf/"
	cp "$EX/sphere.csv" "$d/"
	jq --arg slug "conc-p$p" '.product.slug = $slug |
	    .measurements = [(.measurements[0] |
	    .files = ["btdf/t00-c0.txt"]), .measurements[2]]' \
	    "$EX/manifest.json" >"$d/manifest.json" || exit 1
	p=$((p + 1))
done

run_engine() {
	eng=$1
	case $eng in
	sqlite)
		db=$T/reg.db
		rm -f "$db" "$db-wal" "$db-shm"
		;;
	postgresql)
		db=${TRANSREG_TEST_PG:?no PostgreSQL test database}
		psql -X -q -v ON_ERROR_STOP=1 -d "$db" -c 'DROP SCHEMA public '\
'CASCADE; CREATE SCHEMA public' >/dev/null 2>&1 || {
			notok "$eng: cannot empty the test database"; return; }
		;;
	*)
		notok "unknown engine '$eng'"
		return
		;;
	esac
	if ! "$bin" --db "$db" init >"$T/init.out" 2>&1; then
		notok "$eng: init"
		sed 's/^/#   /' "$T/init.out"
		return
	fi
	# Process k submits products k, k+1, ... in turn, so that all of
	# them race for every product's next number.
	start=$(date +%s)
	k=0
	while [ $k -lt $NPROC ]; do
		set --
		i=0
		while [ $i -lt $NSUB ]; do
			set -- "$@" "$T/m$(( (k + i) % NPROD ))/manifest.json"
			i=$((i + 1))
		done
		TRANSREG_ACTOR=conc$k "$bin" --db "$db" submit "$@" \
		    >"$T/out.$k" 2>"$T/err.$k" &
		k=$((k + 1))
	done
	wait
	secs=$(( $(date +%s) - start ))
	attempted=$((NPROC * NSUB))
	cat "$T"/out.* >"$T/all"
	stored=$(grep -c '^conc-p[0-9]*@[0-9]*$' "$T/all")
	distinct=$(sort -u "$T/all" | grep -c '^conc-p[0-9]*@[0-9]*$')
	# Progress, QA verdicts and the checks that failed or warned (the
	# lines under a verdict) are not errors.
	cat "$T"/err.* | grep -v '^transreg: \[[0-9]*/[0-9]*\] ' |
	    grep -v '^transreg: [a-z0-9-]*@[0-9]*: QA (profile [^)]*): ' |
	    grep -v '^  [a-z-]*  *\(fail\|warn\)  ' |
	    grep -v '^transreg: [0-9]* stored, 0 failed$' >"$T/errors"
	what="$NPROC processes x $NSUB submissions: $stored stored of"
	what="$what $attempted attempted in ${secs}s"
	if [ "$stored" -eq "$attempted" ]; then
		ok "$eng: $what"
	else
		notok "$eng: $what"
	fi
	if [ ! -s "$T/errors" ]; then
		ok "$eng: no error surfaced (busy database waited for)"
	else
		notok "$eng: errors surfaced ($(wc -l <"$T/errors") lines)"
		sort "$T/errors" | uniq -c | sort -rn | head -5 | sed 's/^/#   /'
	fi
	check "$eng: each product@version printed once ($distinct distinct)" \
	    [ "$distinct" -eq "$stored" ]
	# Per product: versions 1..N with N the submissions it got.
	p=0
	bad=
	figures=
	while [ $p -lt $NPROD ]; do
		want=$(grep -c "^conc-p$p@" "$T/all")
		"$bin" --db "$db" show --json "conc-p$p" >"$T/show" 2>&1
		have=$(jq -c '[.versions[].version]' "$T/show" 2>/dev/null)
		expect=$(jq -nc --argjson n "$want" '[range(1; $n + 1)]')
		[ "$have" = "$expect" ] || bad="$bad conc-p$p"
		figures="$figures conc-p$p:$want"
		p=$((p + 1))
	done
	if [ -z "$bad" ] && [ "$stored" -gt 0 ]; then
		ok "$eng: versions gapless and unique per product ($figures )"
	else
		notok "$eng: versions not 1..N for$bad ($figures )"
	fi
	"$bin" --db "$db" verify -q >/dev/null 2>&1
	check "$eng: verify passes afterwards" [ $? -eq 0 ]
	# The audit chain stayed linear under the race (docs/trust.md).
	"$bin" --db "$db" verify --log >"$T/chain" 2>&1
	check "$eng: the audit chain verifies afterwards ($(sed -n \
	    's/^verified the audit chain: \([0-9]*\) entries.*/\1 entries/p' \
	    "$T/chain"))" [ $? -eq 0 ]
}

check() {
	name=$1; shift
	if "$@"; then ok "$name"; else notok "$name"; fi
}

for e in $engines; do
	run_engine "$e"
done
echo "concurrency: $((n - nfail)) passed, $nfail failed"
[ "$nfail" -eq 0 ]
