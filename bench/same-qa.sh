#!/bin/sh
# same-qa.sh - the QA of two builds must be identical: a change that makes
# the checks faster must not move a verdict or a number.
# Usage: sh bench/same-qa.sh OLD_TRANSREG NEW_TRANSREG [MKEXAMPLE]
#   Both programs run `check --files MANIFEST --json` (stdout, stderr and
#   exit code) on every manifest of examples/ and tests/ (the malformed
#   ones of tests/bad too: the same error), on the real BSDF XML fixtures
#   of ../shared/fixtures/bsdf-xml/ with a minimal manifest, and, with
#   MKEXAMPLE (default build/mkexample, beside NEW), on the bench's inputs:
#   `mkexample large` (30 x 5000 lattice), `mkexample klems` (scattered
#   spiral sets, nearest-sample quadrature) and `mkexample example`.
#   Then each program submits the example product and the Klems set into
#   a registry of its own and runs `audit --json` and `check SLUG --json`
#   on it; and each submits (with its QA) the example product and the
#   30 x 5000 set, and the runs stored are compared row by row (sqlite3).
#   Prints one line per input and ends `same-qa: N identical, N
#   different`; exits 1 when any output differs.
set -eu

if [ $# -lt 2 ] || [ $# -gt 3 ]; then
	echo "usage: sh bench/same-qa.sh OLD_TRANSREG NEW_TRANSREG [MKEXAMPLE]" >&2
	exit 2
fi
old=$1
new=$2
mkex=${3:-$(dirname "$new")/mkexample}
top=$(cd "$(dirname "$0")/.." && pwd)
LC_ALL=C
export LC_ALL
for b in "$old" "$new"; do
	[ -x "$b" ] || { echo "same-qa: '$b' is not a program" >&2; exit 2; }
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/transreg-sameqa.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
nsame=0
ndiff=0

# compare NAME CMD...: run CMD with OLD then NEW in place of the word
# TRANSREG; stdout, stderr and the exit code must be the same.
compare() {
	name=$1
	shift
	for side in old new; do
		prog=$old
		[ "$side" = new ] && prog=$new
		set +e
		(
			args=
			for a in "$@"; do
				[ "$a" = TRANSREG ] && a=$prog
				args="$args '$(printf '%s' "$a" | sed "s/'/'\\\\''/g")'"
			done
			eval "exec $args"
		) >"$tmp/$side.out" 2>"$tmp/$side.err"
		echo "rc=$?" >>"$tmp/$side.out"
		set -e
		# the program's own path appears in no output; strip it anyway
		sed "s|$prog|TRANSREG|g" "$tmp/$side.err" >"$tmp/$side.err2"
	done
	if cmp -s "$tmp/old.out" "$tmp/new.out" &&
	    cmp -s "$tmp/old.err2" "$tmp/new.err2"; then
		nsame=$((nsame + 1))
		echo "same: $name"
	else
		ndiff=$((ndiff + 1))
		echo "DIFFERENT: $name"
		diff "$tmp/old.out" "$tmp/new.out" | head -20 | sed 's/^/# /'
		diff "$tmp/old.err2" "$tmp/new.err2" | head -5 | sed 's/^/# /'
	fi
}

for m in "$top"/examples/*/manifest.json $(find "$top/tests" -name \
    'manifest*.json' | sort); do
	compare "check ${m#"$top"/}" TRANSREG check --files "$m" --json
done

fx=$top/../shared/fixtures/bsdf-xml
for f in "$fx"/*.xml "$fx"/*.XML; do
	[ -r "$f" ] || continue
	d=$tmp/fx-$(basename "$f")
	mkdir -p "$d"
	cp "$f" "$d/"
	cat >"$d/manifest.json" <<EOF
{ "format": "transreg-submission/1",
  "manufacturer": {"slug": "lbnl", "name": "LBNL"},
  "product": {"slug": "fx", "name": "fx", "type": "other"},
  "measurements": [ {"kind": "bsdf", "format": "bsdf-xml",
                     "file": "$(basename "$f")",
                     "provenance": {"lab": "LBNL"}} ] }
EOF
	compare "check fixture $(basename "$f")" TRANSREG check --files \
	    "$d/manifest.json" --json
done

if [ -x "$mkex" ]; then
	"$mkex" large "$tmp/large" 30 5000 >/dev/null
	"$mkex" klems "$tmp/klems15" 15 2000 >/dev/null
	"$mkex" klems "$tmp/klems5" 5 5000 >/dev/null
	"$mkex" example "$tmp/example" >/dev/null
	for s in large klems15 klems5 example; do
		compare "check mkexample $s" TRANSREG check --files \
		    "$tmp/$s/manifest.json" --json
	done
else
	echo "same-qa: '$mkex' is not built: the bench's inputs not compared" >&2
fi

for side in old new; do
	prog=$old
	[ "$side" = new ] && prog=$new
	db=$tmp/$side.db
	"$prog" --db "$db" init >/dev/null
	"$prog" --db "$db" submit --no-check \
	    "$top/examples/lumen-sandwich-70/manifest.json" >/dev/null
	if [ -x "$mkex" ]; then
		"$prog" --db "$db" submit --no-check \
		    "$tmp/klems15/manifest.json" >/dev/null
	fi
done
# audit stores its runs: each program audits its own registry, and the
# run's JSON (no dates in it) must be the same
compare "audit --json" sh -c '
	if [ "$1" = "$2" ]; then db=$3/old.db; else db=$3/new.db; fi
	exec "$1" --db "$db" audit --json' sh TRANSREG "$old" "$tmp"
compare "check lumen-sandwich-70 --json (stored)" sh -c '
	if [ "$1" = "$2" ]; then db=$3/old.db; else db=$3/new.db; fi
	exec "$1" --db "$db" check lumen-sandwich-70 --json' sh TRANSREG "$old" "$tmp"

# The run each submit stores after it (the QA may run beside the store:
# app/qa.c): the example product and the bench's 30 x 5000 set, each
# program into a registry of its own, then every stored run and result
# but its dates and row ids.
if command -v sqlite3 >/dev/null 2>&1; then
	for side in old new; do
		prog=$old
		[ "$side" = new ] && prog=$new
		db=$tmp/$side-qa.db
		"$prog" --db "$db" init >/dev/null
		for m in "$top/examples/lumen-sandwich-70/manifest.json" \
		    $([ -x "$mkex" ] && echo "$tmp/large/manifest.json"); do
			"$prog" --db "$db" submit "$m" >/dev/null 2>&1
		done
	done
	compare "the QA runs stored by submit" sh -c '
		if [ "$1" = "$2" ]; then db=$3/old-qa.db; else db=$3/new-qa.db; fi
		exec sqlite3 "$db" "SELECT r.version_id, r.ruleset, r.profile,
		    r.params_json, r.derived_json, r.verdict, r.actor, q.seq,
		    q.check_name, q.rule_version, q.verdict, q.reason,
		    q.metrics_json FROM qa_run r JOIN qa_result q
		    ON q.run_id = r.id ORDER BY r.id, q.seq"' sh TRANSREG \
	    "$old" "$tmp"
else
	echo "same-qa: no sqlite3: the runs stored by submit not compared" >&2
fi

echo "same-qa: $nsame identical, $ndiff different"
[ "$ndiff" -eq 0 ]
