# t_http_errors.sh - finding 6 of issue 12: the access log escapes '"'
# and '\' (a request cannot forge a field), and libmicrohttpd's own
# error answers (400, 413, 414, 431) carry the security headers of the
# application's answers.  Raw requests from perl (perl-base).
. tests/cli/lib.sh
. tests/security/lib.sh
db=$(newdb)
setup_registry "$db"
start_server s "$db" --threads 1 || { notok "server starts"; finish; }

# raw REQUEST: send it (\r\n written as such), print the answer's head.
raw() {
	perl -MIO::Socket::INET -e '
	my ($port, $req, $pad) = @ARGV;
	$req =~ s/\\r\\n/\r\n/g;
	$req =~ s/PAD/"a" x $pad/e;
	$SIG{PIPE} = "IGNORE";
	my $s = IO::Socket::INET->new(PeerAddr => "127.0.0.1",
	    PeerPort => $port) or die "connect: $!";
	syswrite($s, $req);
	local $SIG{ALRM} = sub { exit 0 };
	alarm 10;
	my $all = "";
	while (sysread($s, my $buf, 65536)) { $all .= $buf; }
	$all =~ s/\r\n\r\n.*//s;
	print $all, "\n";' "$PORT" "$@" | command tr -d '\r'
}

raw 'GET /x"%20200%200%20admin\y HTTP/1.0\r\n\r\n' >/dev/null
i=0
while [ "$i" -lt 50 ] && ! grep -q '^127.0.0.1 "GET /x' "$T/s.err"; do
	sleep 0.1; i=$((i + 1))
done
line=$(grep '^127.0.0.1 "GET /x' "$T/s.err")
printf "# %s\n" "$line"
check "the access log escapes \" and \\ in the path" \
    [ "$line" = '127.0.0.1 "GET /x\" 200 0 admin\\y" 404 '"$(echo "$line" | awk '{print $(NF-1)}')"' -' ]

# The headers every answer must carry.
secure() {
	grep -qx "Content-Security-Policy: default-src 'none'; img-src 'self'; style-src 'self'" "$1" &&
	    grep -qx 'X-Content-Type-Options: nosniff' "$1" &&
	    grep -qx 'X-Frame-Options: DENY' "$1" &&
	    grep -qx 'Referrer-Policy: no-referrer' "$1"
}
raw 'GET / HTTP/1.1\r\nHost: x\r\nA header line without a colon\r\n\r\n' >"$T/h400"
check "libmicrohttpd's 400 (a header line without a colon)" grep -q '^HTTP/1.1 400' "$T/h400"
check "carries the security headers" secure "$T/h400"
raw 'POST /api/v1/health HTTP/1.1\r\nHost: x\r\nContent-Length: 99999999999999999999999\r\n\r\n' >"$T/h413"
check "libmicrohttpd's 413 (an unreadable Content-Length)" grep -q '^HTTP/1.1 413' "$T/h413"
check "carries the security headers" secure "$T/h413"
raw 'GET /PAD HTTP/1.1\r\nHost: x\r\n\r\n' 200000 >"$T/h414"
check "libmicrohttpd's 414 (a 200 kB path)" grep -q '^HTTP/1.1 414' "$T/h414"
check "carries the security headers" secure "$T/h414"
raw 'GET / HTTP/1.1\r\nHost: x\r\nX-Big: PAD\r\n\r\n' 200000 >"$T/h431"
check "libmicrohttpd's 431 (a 200 kB header)" grep -q '^HTTP/1.1 431' "$T/h431"
check "carries the security headers" secure "$T/h431"
req "$B/api/v1/health"
check "the application's answers keep them, once" \
    [ "$code" = 200 -a "$(grep -ci '^Content-Security-Policy:' "$T/hdr")" = 1 ]
stop_server
finish
