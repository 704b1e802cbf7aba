#!/bin/sh
# crash.sh - crash consistency on SQLite: a submit killed with SIGKILL at
# random moments.
# Usage: sh tests/reliability/crash.sh BUILD_DIR
#
# Times an uninterrupted submit of the example product, then runs
# $TR_CRASH_TRIALS (100) submits of it into one registry, each killed
# with SIGKILL after a random delay between 0 and 1.1 times that duration
# (some land before the transaction starts, some inside it, as the -wal
# file's mtime shows, some after it ends).  After each: PRAGMA
# integrity_check and foreign_key_check pass, the registry holds the whole
# submission or none of it (every version has the rows of a complete one,
# the count grew by 0 or 1, and by 1 when the submit had exited 0), and
# 'transreg verify' passes.  The seed is printed; TR_CRASH_SEED repeats a
# run.
set -u
build=${1:-build}
top=$(cd "$(dirname "$0")/../.." && pwd)
case $build in /*) ;; *) build=$top/$build ;; esac
bin=$build/transreg
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
. "$top/tests/reliability/lib.sh"
TRIALS=${TR_CRASH_TRIALS:-100}
SEED=${TR_CRASH_SEED:-$(( $(date +%s) % 100000 ))}
db=$T/reg.db
man=$EX/manifest.json

"$bin" --db "$db" init >/dev/null 2>&1 || { notok "init"; summary crash; exit; }
# The reference: one complete submission, and how long a submit takes
# (the median of three, in milliseconds).
"$bin" --db "$db" submit "$man" >/dev/null 2>&1 ||
    { notok "a plain submit"; summary crash; exit; }
ref=$(vshape "$db" | head -n 1 | cut -d'|' -f3-)
for i in 1 2 3; do
	t0=$(now_ms)
	"$bin" --db "$db" submit "$man" >/dev/null 2>&1
	echo $(( $(now_ms) - t0 ))
done >"$T/times"
dur=$(sort -n "$T/times" | sed -n 2p)
[ "$dur" -ge 1 ] || dur=1
echo "# submit takes ${dur} ms; shape of a version: $ref; seed $SEED"

# The delays, in seconds, uniform in [0, 1.1 * dur].
awk -v n="$TRIALS" -v d="$dur" -v s="$SEED" 'BEGIN { srand(s)
    for (i = 0; i < n; i++) printf "%.4f\n", rand() * 1.1 * d / 1000 }' \
    >"$T/delays"

passed=0
killed_none=0
killed_mid=0
killed_whole=0
finished=0
trial=0
while read -r delay; do
	trial=$((trial + 1))
	before=$(nversions "$db")
	wal0=$(stat -c %y "$db-wal" 2>/dev/null)
	"$bin" --db "$db" submit "$man" >/dev/null 2>"$T/err" &
	pid=$!
	sleep "$delay"
	kill -9 "$pid" 2>/dev/null
	{ wait "$pid"; } 2>/dev/null
	rc=$?
	wal1=$(stat -c %y "$db-wal" 2>/dev/null)
	after=$(nversions "$db")
	why=
	if ! consistent "$db" "$ref" >"$T/why"; then
		why="inconsistent: $(head -n 1 "$T/why")"
	elif [ "$after" -ne "$before" ] && [ "$after" -ne $((before + 1)) ]; then
		why="versions went from $before to $after"
	elif [ "$rc" -eq 0 ] && [ "$after" -ne $((before + 1)) ]; then
		why="submit exited 0 but nothing was stored"
	elif [ "$rc" -ne 0 ] && [ "$rc" -ne 137 ]; then
		why="submit exited $rc: $(head -n 1 "$T/err")"
	elif ! "$bin" --db "$db" verify -q >"$T/verify" 2>&1; then
		why="verify fails: $(head -n 1 "$T/verify")"
	fi
	if [ -n "$why" ]; then
		notok "trial $trial (kill after ${delay}s): $why"
		# Go on from a clean registry, so one failure is not 100.
		rm -f "$db" "$db-wal" "$db-shm"
		"$bin" --db "$db" init >/dev/null 2>&1
		"$bin" --db "$db" submit "$man" >/dev/null 2>&1
		continue
	fi
	passed=$((passed + 1))
	if [ "$rc" -eq 0 ]; then
		finished=$((finished + 1))
	elif [ "$after" -gt "$before" ]; then
		killed_whole=$((killed_whole + 1))
	elif [ "$wal1" != "$wal0" ]; then
		killed_mid=$((killed_mid + 1))
	else
		killed_none=$((killed_none + 1))
	fi
done <"$T/delays"
what="$passed of $TRIALS SIGKILLed submits left the registry consistent"
what="$what ($killed_none killed before writing, $killed_mid killed"
what="$what mid-transaction and rolled back, $killed_whole killed after"
what="$what commit, $finished finished first)"
check "$what" [ "$passed" -eq "$TRIALS" ]
check "some kills landed inside the transaction ($killed_mid)" \
    [ "$killed_mid" -gt 0 ]
check "the registry holds $(nversions "$db") whole versions, verify passes" \
    sh -c '"$0" --db "$1" verify -q >/dev/null 2>&1' "$bin" "$db"
summary crash
