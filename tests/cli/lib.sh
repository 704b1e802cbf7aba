# lib.sh - shared by the CLI tests (sourced).  Each test runs the built
# binary in its own mktemp -d directory and prints "ok N - name" or
# "not ok N - name".
set -u
: "${TRANSREG_BIN:?run through tests/run.sh}"
: "${TR_TOP:?run through tests/run.sh}"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
n=0
nfail=0
EX=$TR_TOP/examples/lumen-sandwich-70

ok() { n=$((n + 1)); echo "ok $n - $1"; }
notok() { n=$((n + 1)); nfail=$((nfail + 1)); echo "not ok $n - $1"; }

# check NAME COND...: ok if the command succeeds.
check() {
	name=$1; shift
	if "$@"; then ok "$name"; else notok "$name"; fi
}

# tr ARGS...: run transreg; stdout in $T/out, stderr in $T/err, status $rc.
tr() {
	"$TRANSREG_BIN" "$@" >"$T/out" 2>"$T/err"
	rc=$?
	return 0
}

# A logical fingerprint of a registry: every row of every table.
dbsum() {
	sqlite3 "$1" .dump | sha256sum | cut -d' ' -f1
}

finish() {
	[ "$nfail" -eq 0 ]
	exit $?
}
