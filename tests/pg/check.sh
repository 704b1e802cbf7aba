#!/bin/sh
# check.sh - what 'make check-pg' runs inside tests/pg/with-pg.sh: the
# concurrency check on SQLite and PostgreSQL, then the whole test suite
# (unit and CLI tests) against $TRANSREG_TEST_PG.
# Usage: sh tests/pg/check.sh BUILD_DIR
set -u
build=${1:-build}
: "${TRANSREG_TEST_PG:?run through tests/pg/with-pg.sh, or set it}"
top=$(cd "$(dirname "$0")/../.." && pwd)
sh "$top/tests/pg/concurrency.sh" "$build" sqlite postgresql
crc=$?
sh "$top/tests/pg/t_migrate_to.sh" "$build" || crc=1
sh "$top/tests/run.sh" "$build"
rc=$?
[ "$crc" -eq 0 ] && [ "$rc" -eq 0 ]
