# t_upload_memory.sh - finding 2 of issue 12: memory before
# authentication.  16 anonymous clients each streaming a 60 MiB upload
# must be refused (401) from their headers, before any body is read, so
# the server's peak RSS (VmHWM) barely moves; a reviewer's upload is 403
# likewise; a manufacturer's 60 MiB upload is streamed to a temporary
# file, not held in memory (peak RSS grows by far less than the body);
# uploads in flight hold at most 4 x --max-upload (a fifth is 503).
. tests/cli/lib.sh
. tests/security/lib.sh
# The server's temporary files in a directory of this test's own, so
# that counting them is not disturbed by other tests running beside it.
mkdir "$T/tmp"
TMPDIR=$T/tmp
export TMPDIR
db=$(newdb)
setup_registry "$db"
MiB=1048576
head -c $((60 * MiB)) /dev/zero >"$T/big"
start_server s "$db" --threads 4 || { notok "server starts"; finish; }
req "$B/api/v1/health"
check "the server answers" [ "$code" = 200 ]
hwm0=$(kib VmHWM)

# upload TOKEN: POST $T/big streamed (-T, no Expect: so that the body is
# sent without waiting), status to stdout.
upload() {
	if [ -n "$1" ]; then set -- -H "Authorization: Bearer $1"; else shift; fi
	curl -s -o /dev/null -w '%{http_code}\n' --max-time 60 -X POST \
	    -H 'Expect:' -H 'Content-Type: application/gzip' "$@" \
	    -T "$T/big" "$B/api/v1/submissions"
}
: >"$T/codes"
i=0
upids=
while [ "$i" -lt 16 ]; do
	upload "" >>"$T/codes" 2>/dev/null &
	upids="$upids $!"
	i=$((i + 1))
done
for p in $upids; do wait "$p"; done
hwm1=$(kib VmHWM)
grow=$(( (hwm1 - hwm0) / 1024 ))
echo "# 16 anonymous 60 MiB uploads: VmHWM $((hwm0 / 1024)) -> $((hwm1 / 1024)) MiB"
check "16 anonymous 60 MiB uploads: peak RSS grows by less than 32 MiB ($grow MiB)" \
    [ "$grow" -lt 32 ]
check "the server refused them with 401 (access log)" \
    [ "$(grep -c '"POST /api/v1/submissions" 401 ' "$T/s.err")" = 16 ]
check "no upload file is left behind" \
    [ "$(ls "$TMPDIR" | grep -c '^transreg-upload-')" = 0 ]

stop_server

# One server per measurement, so that each peak starts from its own.
start_server r "$db" --threads 4 || { notok "server starts"; finish; }
req "$B/api/v1/health"
hwm1=$(kib VmHWM)
upload "$REV" >"$T/codes" 2>/dev/null
hwm2=$(kib VmHWM)
check "a reviewer's upload: 403 from the headers" \
    grep -q '"POST /api/v1/submissions" 403 ' "$T/r.err"
check "and no memory for its body ($(( (hwm2 - hwm1) / 1024 )) MiB)" \
    [ $(( (hwm2 - hwm1) / 1024 )) -lt 16 ]
stop_server

start_server m "$db" --threads 4 || { notok "server starts"; finish; }
req "$B/api/v1/health"
hwm2=$(kib VmHWM)
upload "$MFR" >"$T/codes" 2>/dev/null
hwm3=$(kib VmHWM)
grow=$(( (hwm3 - hwm2) / 1024 ))
echo "# a manufacturer's 60 MiB upload: VmHWM $((hwm2 / 1024)) -> $((hwm3 / 1024)) MiB"
check "a manufacturer's 60 MiB upload is read (422: no tarball)" \
    [ "$(cat "$T/codes")" = 422 ]
check "streamed to a file: peak RSS grows by less than 24 MiB ($grow MiB)" \
    [ "$grow" -lt 24 ]
check "its temporary file is removed" \
    [ "$(ls "$TMPDIR" | grep -c '^transreg-upload-')" = 0 ]
stop_server

# The budget of uploads in flight, 4 x --max-upload: four uploads that
# declare the cap and send nothing yet hold it; a fifth is 503.
start_server b "$db" --threads 2 --max-upload 1048576 ||
    { notok "server starts"; finish; }
perl -MIO::Socket::INET -e '
	my ($port, $tok) = @ARGV;
	my @s;
	for (1 .. 4) {
		my $s = IO::Socket::INET->new(PeerAddr => "127.0.0.1",
		    PeerPort => $port) or die "connect: $!";
		syswrite($s, "POST /api/v1/submissions HTTP/1.1\r\nHost: x\r\n" .
		    "Authorization: Bearer $tok\r\nContent-Type: application/gzip\r\n" .
		    "Content-Length: 1048576\r\n\r\n");
		push @s, $s;
	}
	print "held\n";
	close STDOUT;
	sleep 6;' "$PORT" "$MFR" >"$T/held" &
hpid=$!
i=0
while [ "$i" -lt 100 ] && [ ! -s "$T/held" ]; do sleep 0.1; i=$((i + 1)); done
sleep 0.5
head -c 1000 /dev/zero >"$T/small"
req -H "Authorization: Bearer $MFR" -H 'Content-Type: application/gzip' \
    --data-binary "@$T/small" "$B/api/v1/submissions"
check "four uploads in flight hold the budget: a fifth is 503 busy" \
    [ "$code" = 503 -a "$(jq -r .error.code "$T/body")" = busy ]
kill "$hpid" 2>/dev/null
wait "$hpid" 2>/dev/null
i=0
while [ "$i" -lt 50 ]; do
	req -H "Authorization: Bearer $MFR" -H 'Content-Type: application/gzip' \
	    --data-binary "@$T/small" "$B/api/v1/submissions"
	[ "$code" = 422 ] && break
	sleep 0.1
	i=$((i + 1))
done
check "once they are gone, the budget is free again (422: no tarball)" [ "$code" = 422 ]
stop_server
finish
