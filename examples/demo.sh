#!/bin/sh
# demo.sh - the main job, end to end, on the embedded SQLite registry:
# create a registry, submit the example product, publish it, show it,
# verify it.
# Usage: sh examples/demo.sh path/to/transreg   (make demo does this)
set -eu
bin=${1:-build/transreg}
top=$(cd "$(dirname "$0")/.." && pwd)
dir=$(dirname "$bin")/demo
db=$dir/transreg.db
mkdir -p "$dir"
rm -f "$db" "$db-wal" "$db-shm"

say() { printf '\n$ %s\n' "$*"; }

say transreg --db "$db" init
"$bin" --db "$db" init
say transreg --db "$db" submit examples/lumen-sandwich-70/manifest.json
"$bin" --db "$db" submit "$top/examples/lumen-sandwich-70/manifest.json"
say transreg --db "$db" review approve lumen-sandwich-70@1 --reason "demo"
"$bin" --db "$db" review approve lumen-sandwich-70@1 --reason "demo"
say transreg --db "$db" list
"$bin" --db "$db" list
say transreg --db "$db" show lumen-sandwich-70
"$bin" --db "$db" show lumen-sandwich-70
say transreg --db "$db" check lumen-sandwich-70
"$bin" --db "$db" check lumen-sandwich-70
say transreg --db "$db" report lumen-sandwich-70 --out "$dir/report"
"$bin" --db "$db" report lumen-sandwich-70 --out "$dir/report"
say transreg --db "$db" export lumen-sandwich-70 --format all --out "$dir/export"
"$bin" --db "$db" export lumen-sandwich-70 --format all --out "$dir/export" |
    awk -F'\t' '{ printf "%-14s %s\n", $1, $2 }'
say transreg --db "$db" verify -q
"$bin" --db "$db" verify -q
printf '\nThe registry is %s; the QA report is %s/report/index.html;\n' \
    "$db" "$dir"
printf 'the exports are in %s/export/.\n' "$dir"
printf 'Try: %s --db %s show --json lumen-sandwich-70\n' "$bin" "$db"
printf 'Serve it: %s --db %s serve --listen 127.0.0.1:8080\n' "$bin" "$db"
