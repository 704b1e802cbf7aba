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
# The maps need the image plugin (transreg-image.so beside the program,
# or installed): say which report this is.
nmaps=$(ls "$dir/report" | grep -c '^btdf-.*\.png$' || :)
if [ "$nmaps" -gt 0 ]; then
	printf '\nThe report has %s PNG and %s EXR maps (image plugin found).\n' \
	    "$nmaps" "$nmaps"
else
	printf '\nThe report has NO PNG or EXR maps: this transreg found no image '
	printf 'plugin\n(transreg-image.so, OpenImageIO; build it with '
	printf "'make', after 'sh tools/deps.sh').\n"
fi
say transreg --db "$db" export lumen-sandwich-70 --format all --out "$dir/export"
"$bin" --db "$db" export lumen-sandwich-70 --format all --out "$dir/export" |
    awk -F'\t' '{ printf "%-14s %s\n", $1, $2 }'
say transreg --db "$db" export --verify "$dir/export/lumen-sandwich-70-v1.tar.gz"
"$bin" --db "$db" export --verify "$dir/export/lumen-sandwich-70-v1.tar.gz"
say transreg --db "$db" verify -q
"$bin" --db "$db" verify -q
printf '\nThe registry is %s; the QA report is %s/report/index.html;\n' \
    "$db" "$dir"
printf 'the exports are in %s/export/.\n' "$dir"
printf 'Try: %s --db %s show --json lumen-sandwich-70\n' "$bin" "$db"
printf 'Serve it: %s --db %s serve --listen 127.0.0.1:8080\n' "$bin" "$db"
