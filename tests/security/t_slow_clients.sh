# t_slow_clients.sh - finding 3 of issue 12: slow clients.  A client
# trickling its request head (a byte a second) is cut off by the
# deadline for the whole head (--head-timeout), one trickling a body by
# the deadline for the whole body (--body-timeout), although neither is
# ever idle for --timeout; one address gets at most --per-address
# connections; and with 256 half-sent requests from one address holding
# the server, health and reads still answer (the reserve: the oldest
# unfinished request head gives way).  perl (Debian's essential
# perl-base) holds the sockets; every wait is bounded.
. tests/cli/lib.sh
. tests/security/lib.sh
db=$(newdb)
setup_registry "$db"

# trickle PORT HEAD BYTES: send HEAD, then BYTES one a second; print
# "closed after N s" when the server closes, "still open" after 20 s.
trickle() {
	perl -MIO::Socket::INET -MTime::HiRes=time -e '
	my ($port, $head, $drip) = @ARGV;
	$head =~ s/\\r\\n/\r\n/g;
	my $s = IO::Socket::INET->new(PeerAddr => "127.0.0.1",
	    PeerPort => $port) or die "connect: $!";
	$SIG{PIPE} = "IGNORE";
	my $t0 = time;
	syswrite($s, $head);
	for my $i (0 .. 19) {
		my $rin = "";
		vec($rin, fileno($s), 1) = 1;
		if (select(my $rout = $rin, undef, undef, 1) > 0) {
			my $n = sysread($s, my $buf, 4096);
			if (!defined $n || $n == 0) {
				printf "closed after %d s\n", time - $t0;
				exit 0;
			}
			# an answer: read until the server closes
			next;
		}
		syswrite($s, substr($drip, $i % length($drip), 1));
	}
	print "still open\n";' "$@" 2>&1
}

start_server h "$db" --threads 2 --timeout 10 --head-timeout 3 \
    --body-timeout 3 || { notok "server with deadlines starts"; finish; }
res=$(trickle "$PORT" 'GET /api/v1/health HTTP/1.1\r\nHost: x\r\n' \
    'X-Slow: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa')
check "a head trickled a byte a second is cut off by --head-timeout 3 ($res)" \
    sh -c "echo '$res' | grep -Eq '^closed after [3-6] s$'"
res=$(trickle "$PORT" "POST /api/v1/products/$P/versions/1/review HTTP/1.1\\r\\nHost: x\\r\\nAuthorization: Bearer $REV\\r\\nContent-Type: application/json\\r\\nContent-Length: 1000\\r\\n\\r\\n" \
    '{"action": "reject", "reason": "slow"                                                     ')
check "a body trickled a byte a second is cut off by --body-timeout 3 ($res)" \
    sh -c "echo '$res' | grep -Eq '^closed after [3-6] s$'"
req "$B/api/v1/health"
check "and the server goes on serving" [ "$code" = 200 ]
stop_server

# hold PORT N SECONDS: open N connections, each with half a request
# head; print how many the server closed within SECONDS, keep the rest
# open for 8 s more (in the background), then close them.
hold() {
	perl -MIO::Socket::INET -e '
	my ($port, $n, $secs) = @ARGV;
	$SIG{PIPE} = "IGNORE";
	my @s;
	for (1 .. $n) {
		my $s = IO::Socket::INET->new(PeerAddr => "127.0.0.1",
		    PeerPort => $port) or last;
		syswrite($s, "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n");
		push @s, $s;
	}
	sleep $secs;
	my $closed = 0;
	for my $s (@s) {
		my $rin = "";
		vec($rin, fileno($s), 1) = 1;
		if (select(my $rout = $rin, undef, undef, 0) > 0) {
			my $k = sysread($s, my $buf, 100);
			$closed++ if !defined $k || $k == 0;
		}
	}
	print scalar(@s) - $closed, " open, $closed closed\n";
	close STDOUT;
	sleep 8;' "$@"
}

start_server p "$db" --threads 2 --per-address 8 ||
    { notok "server with --per-address 8 starts"; finish; }
rm -f "$T/held"
hold "$PORT" 12 2 >"$T/held" &
hpid=$!
i=0
while [ "$i" -lt 100 ] && [ ! -s "$T/held" ]; do sleep 0.1; i=$((i + 1)); done
check "12 connections from one address, --per-address 8: 8 kept ($(cat "$T/held"))" \
    [ "$(cat "$T/held")" = "8 open, 4 closed" ]
kill "$hpid" 2>/dev/null
wait "$hpid" 2>/dev/null
stop_server

# The issue's case: 256 half-sent requests from one address (allowed
# here: --per-address 256), then health and a read.
start_server r "$db" --threads 2 --per-address 256 --timeout 60 \
    --head-timeout 60 || { notok "server with --per-address 256 starts"; finish; }
rm -f "$T/held"
hold "$PORT" 256 2 >"$T/held" &
hpid=$!
i=0
while [ "$i" -lt 200 ] && [ ! -s "$T/held" ]; do sleep 0.1; i=$((i + 1)); done
held=$(sed -n 's/^\([0-9]*\) open.*/\1/p' "$T/held")
check "256 half-sent requests: most stay open, the reserve closed the oldest ($(cat "$T/held"))" \
    [ "${held:-0}" -ge 200 -a "${held:-0}" -le $((256 - 16)) ]
req --max-time 5 "$B/api/v1/health"
check "with 256 half-sent requests held, health answers" [ "$code" = 200 ]
req --max-time 5 "$B/api/v1/products"
check "and so do reads" [ "$code" = 200 ]
kill "$hpid" 2>/dev/null
wait "$hpid" 2>/dev/null
stop_server

# Bad values are usage errors.
for bad in "--per-address 0" "--per-address 257" "--head-timeout 0" \
    "--body-timeout 0" "--head-timeout 3601"; do
	# shellcheck disable=SC2086
	tr --db "$db" serve --listen 127.0.0.1:0 $bad
	check "serve $bad: usage error" [ "$rc" -eq 2 ]
done
finish
