# lib.sh - shared by the security tests (sourced after tests/cli/lib.sh):
# a registry with tokens and the example published, and servers on
# 127.0.0.1 port 0 that the test stops (and the EXIT trap stops, too).
# Every wait is a bounded loop.
spids=
trap 'for p in $spids; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done;
    rm -rf "$T"' EXIT
P=lumen-sandwich-70

# setup_registry DB: init, tokens $REV $MFR $OTH, the example published.
setup_registry() {
	tr --db "$1" init
	tr --db "$1" token create --role reviewer --name rev-anna
	REV=$(cat "$T/out")
	tr --db "$1" token create --role manufacturer --manufacturer lumen-panels \
	    --name lumen-lab
	MFR=$(cat "$T/out")
	tr --db "$1" token create --role manufacturer --manufacturer other-co \
	    --name other-lab
	OTH=$(cat "$T/out")
	tr --db "$1" submit "$EX/manifest.json"
	tr --db "$1" review approve "$P@1" --reason "published for the test"
	check "a registry with the example published and tokens" \
	    [ "$rc" -eq 0 -a -n "$REV" -a -n "$MFR" -a -n "$OTH" ]
}

# start_server NAME DB [SERVE-OPTIONS...]: sets $B (http://127.0.0.1:PORT),
# $PORT and $SPID; stdout in $T/NAME.out, the log in $T/NAME.err.
# Returns 1 when it does not announce its port within 10 s.
start_server() {
	sname=$1; sdb=$2; shift 2
	: >"$T/$sname.out"
	"$TRANSREG_BIN" --db "$sdb" serve --listen 127.0.0.1:0 "$@" \
	    >"$T/$sname.out" 2>"$T/$sname.err" &
	SPID=$!
	spids="$spids $SPID"
	wait_listen "$T/$sname.out" "$SPID"
	PORT=${B##*:}
	if [ -z "$B" ]; then
		sed 's/^/# /' "$T/$sname.err" | head -5
		return 1
	fi
	return 0
}

# stop_server: SIGTERM to $SPID, wait for it.
stop_server() {
	kill -TERM "$SPID" 2>/dev/null
	wait "$SPID" 2>/dev/null
	spids=$(echo "$spids" | sed "s/ $SPID\$//; s/ $SPID / /")
}

# kib FIELD: VmRSS or VmHWM of the server $SPID, in KiB.
kib() {
	sed -n "s/^$1:[[:space:]]*\([0-9]*\) kB/\1/p" "/proc/$SPID/status"
}

# req [CURL-ARGS...] URL: body in $T/body, headers in $T/hdr, $code.
req() {
	rm -f "$T/body"
	code=$(curl -s -o "$T/body" -D "$T/hdr" -w '%{http_code}' \
	    --max-time 60 "$@")
}
hdr() {
	sed -n "s/^$1: *//Ip" "$T/hdr" | command tr -d '\r' | head -n 1
}
