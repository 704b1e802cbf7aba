#!/bin/sh
# t_scaleout.sh - two 'transreg serve' processes on one registry, sharing
# nothing but the database (issue 17, item 4): a version submitted and
# published through server A is served by server B, anonymously, with
# the same ETag and the same bytes; B answered 404 for it before A
# published it (B keeps no stale view of who may see what), and after A
# withdraws it B's download states the new status (a new ETag).  On
# PostgreSQL (make check-pg, $TRANSREG_TEST_PG) the two share the
# PostgreSQL database; on SQLite, one registry file in WAL mode, which
# SQLite supports for several processes on one machine.
. "${TR_TEST_SRCDIR:-tests}/cli/lib.sh"

TMPDIR=$T/tmp
mkdir -p "$TMPDIR"
export TMPDIR
db=$(newdb)
P=lumen-sandwich-70
pa=
pb=
trap 'for p in $pa $pb; do kill "$p" 2>/dev/null; wait "$p"; done;
    rm -rf "$T"' EXIT

# start NAME: transreg serve on an ephemeral port; its base URL in $url.
start() {
	"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 2 \
	    >"$T/$1.out" 2>"$T/$1.err" &
	spid=$!
	wait_listen "$T/$1.out" "$spid"
	url=$B
}
# get NAME URL [CURL-ARGS...]: body in $T/NAME.body, headers in
# $T/NAME.hdr, status in $code.
get() {
	name=$1
	u=$2
	shift 2
	rm -f "$T/$name.body"
	code=$(curl -s -o "$T/$name.body" -D "$T/$name.hdr" \
	    -w '%{http_code}' --max-time 120 "$@" "$u")
}
etag() {
	sed -n 's/^ETag: *//Ip' "$T/$1.hdr" | command tr -d '\r' | head -n 1
}

tr --db "$db" init
tr --db "$db" token create --role reviewer --name rev-scale
REV=$(cat "$T/out")
tr --db "$db" token create --role manufacturer --manufacturer lumen-panels \
    --name lab-scale
MFR=$(cat "$T/out")
check "a registry with a reviewer's and a manufacturer's token" \
    [ "$rc" -eq 0 -a -n "$REV" -a -n "$MFR" ]

start a
pa=$spid
A=$url
start b
pb=$spid
B=$url
check "two servers on one registry, on two ports" \
    [ -n "$A" -a -n "$B" -a "$A" != "$B" ]
if [ -z "$A" ] || [ -z "$B" ]; then
	sed 's/^/# /' "$T/a.err" "$T/b.err"
	finish
fi
get a "$A/api/v1/health"
ea=$(jq -r .engine "$T/a.body")
get b "$B/api/v1/health"
eb=$(jq -r .engine "$T/b.body")
if is_pg "$db"; then want=postgresql; else want=sqlite; fi
check "both on the test's engine ($want)" [ "$ea" = "$want" -a "$eb" = "$want" ]

D=api/v1/products/$P/versions/1/exports
# B looks first: nothing there yet, and its workers have answered (and
# could have kept) that.
get b "$B/$D/json"
check "before: B answers 404 for the download" [ "$code" = 404 ]
get b "$B/api/v1/products/$P"
check "before: B answers 404 for the product" [ "$code" = 404 ]

# Submitted and approved through A alone.
mkdir "$T/up"
cp -R "$EX"/. "$T/up"
(cd "$T/up" && tar czf "$T/up.tgz" .)
get a "$A/api/v1/submissions" -H "Authorization: Bearer $MFR" \
    -H 'Content-Type: application/gzip' --data-binary "@$T/up.tgz"
check "submitted through A: 201" [ "$code" = 201 ]
get b "$B/$D/json"
check "submitted, not published: B still 404 to a reader" [ "$code" = 404 ]
get a "$A/api/v1/products/$P/versions/1/review" \
    -H "Authorization: Bearer $REV" -H 'Content-Type: application/json' \
    -d '{"action": "approve", "reason": "scale-out test"}'
check "approved through A: 200 published" \
    [ "$code" = 200 -a "$(jq -r .status "$T/a.body")" = published ]

# Each format's download from both servers: the same status, ETag and
# bytes, and the ETag is the SHA-256 of the bytes.
tr --db "$db" export --list
awk '{ print $1 }' "$T/out" >"$T/formats"
nf=0
same=0
for f in $(cat "$T/formats"); do
	nf=$((nf + 1))
	get a "$A/$D/$f"
	ca=$code
	ta=$(etag a)
	get b "$B/$D/$f"
	tb=$(etag b)
	sum=\"$(sha256sum <"$T/b.body" | cut -d' ' -f1)\"
	if [ "$ca" = 200 ] && [ "$code" = 200 ] && [ -n "$ta" ] &&
	    [ "$ta" = "$tb" ] && [ "$tb" = "$sum" ] &&
	    cmp -s "$T/a.body" "$T/b.body"; then
		same=$((same + 1))
	else
		echo "# $f: A $ca $ta, B $code $tb (sha256 $sum)"
	fi
done
check "every format ($nf) from B: 200, A's ETag and bytes" \
    [ "$nf" -gt 5 -a "$same" = "$nf" ]
# B's download is the one the CLI writes (the files A recorded).
tr --db "$db" export "$P" --format trans-normal --out "$T/cli"
get b "$B/$D/trans-normal"
check "B's trans-normal is the CLI's file" \
    cmp -s "$T/b.body" "$(ls "$T"/cli/*.rad | head -n 1)"
get a "$A/$D/json"
ta=$(etag a)
get b "$B/$D/json" -H "If-None-Match: $ta"
check "B answers 304 to A's ETag of json" [ -n "$ta" -a "$code" = 304 ]
get b "$B/api/v1/products/$P"
check "B's product shows the version published" \
    [ "$code" = 200 -a "$(jq -r '.versions[0].status' "$T/b.body")" = published ]
get a "$A/products/$P"
pga=$code
get b "$B/products/$P"
cmp -s "$T/a.body" "$T/b.body" && samepage=1 || samepage=0
check "the catalog page: 200 from both, the same bytes" \
    [ "$pga" = 200 -a "$code" = 200 -a "$samepage" = 1 ]

# Withdrawn through A: B's next answer states it.
get b "$B/$D/json"
before=$(etag b)
get a "$A/api/v1/products/$P/versions/1/review" \
    -H "Authorization: Bearer $MFR" -H 'Content-Type: application/json' \
    -d '{"action": "withdraw", "reason": "scale-out test"}'
check "withdrawn through A: 200" \
    [ "$code" = 200 -a "$(jq -r .status "$T/a.body")" = withdrawn ]
get b "$B/$D/json"
after=$(etag b)
check "B's json download now states withdrawn, under a new ETag" \
    [ "$code" = 200 -a "$after" != "$before" -a \
    "$(jq -r '.status' "$T/b.body")" = withdrawn ]
get a "$A/$D/json"
cmp -s "$T/a.body" "$T/b.body" && samejson=1 || samejson=0
check "and A's is the same, ETag and bytes" \
    [ "$(etag a)" = "$after" -a "$samejson" = 1 ]

kill -TERM "$pa" "$pb"
wait "$pa"
ra=$?
wait "$pb"
rb=$?
pa=
pb=
check "both servers stop cleanly" [ "$ra" -eq 0 -a "$rb" -eq 0 ]
tr --db "$db" verify
check "the registry verifies after the run" [ "$rc" -eq 0 ]
finish
