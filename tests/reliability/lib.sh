# lib.sh - shared by the reliability checks (sourced): ok/notok counting,
# and what a registry must satisfy after anything went wrong.
# Needs $bin (the transreg under test) and $T (a scratch directory).
set -u
n=0
nfail=0
top=$(cd "$(dirname "$0")/../.." && pwd)
EX=$top/examples/lumen-sandwich-70

ok() { n=$((n + 1)); echo "ok $n - $1"; }
notok() { n=$((n + 1)); nfail=$((nfail + 1)); echo "not ok $n - $1"; }
check() {
	name=$1; shift
	if "$@"; then ok "$name"; else notok "$name"; fi
}

# now_ms: wall clock in milliseconds.
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

# vshape DB: one line per stored version of every product: the product,
# the version, and the rows that belong to it (raw files, measurement
# sets, incidences, sphere curves, provenance, its audit entry).  Two
# complete submissions of one manifest have the same shape.
vshape() {
	sqlite3 "$1" "SELECT p.slug, v.version,
	    (SELECT count(*) FROM raw_file r WHERE r.version_id = v.id),
	    (SELECT count(*) FROM measurement_set m WHERE m.version_id = v.id),
	    (SELECT count(*) FROM incidence i JOIN measurement_set m
		ON i.set_id = m.id WHERE m.version_id = v.id),
	    (SELECT count(*) FROM sphere_curve s WHERE s.version_id = v.id),
	    (SELECT count(*) FROM provenance o WHERE o.version_id = v.id),
	    (SELECT count(*) FROM audit_log a WHERE a.action = 'version.submit'
		AND a.target = p.slug || '@' || v.version)
	    FROM product_version v JOIN product p ON v.product_id = p.id
	    ORDER BY p.slug, v.version"
}

# consistent DB REF: PRAGMA integrity_check and foreign_key_check pass,
# every version has the shape REF (one complete submission's vshape row
# without its slug and number), versions are 1..N per product, and every
# QA run has all its results.
# Prints why not on stdout.
consistent() {
	ic=$(sqlite3 "$1" 'PRAGMA integrity_check' 2>&1)
	[ "$ic" = ok ] || { echo "integrity_check: $ic" | head -3; return 1; }
	fk=$(sqlite3 "$1" 'PRAGMA foreign_key_check' 2>&1)
	[ -z "$fk" ] || { echo "foreign_key_check: $fk" | head -3; return 1; }
	# A stored QA run (submit runs QA after its transaction) is whole:
	# all runs have as many results as the first.
	qa=$(sqlite3 "$1" "SELECT count(*) FROM qa_run r WHERE
	    (SELECT count(*) FROM qa_result q WHERE q.run_id = r.id) !=
	    (SELECT count(*) FROM qa_result q WHERE q.run_id =
		(SELECT min(id) FROM qa_run))" 2>&1)
	[ "$qa" = 0 ] || { echo "partial QA runs: $qa"; return 1; }
	vshape "$1" | awk -F'|' -v ref="$2" '
	    { rest = $0; sub(/^[^|]*\|[^|]*\|/, "", rest)
	      if (rest != ref) {
		print "partial version " $1 "@" $2 ": " rest; bad = 1 }
	      if ($2 != ++seen[$1]) { print "gap at " $1 "@" $2; bad = 1 } }
	    END { exit bad }'
}

# nversions DB: how many versions the registry holds.
nversions() { sqlite3 "$1" 'SELECT count(*) FROM product_version'; }

# summary NAME: the closing line of one check script.
summary() {
	echo "# $1: $((n - nfail)) passed, $nfail failed"
	[ "$nfail" -eq 0 ]
}
