#!/bin/sh
# with-pg.sh - run a command against a PostgreSQL test database.
# Usage: sh tests/pg/with-pg.sh CMD [ARG...]
#
# With $TRANSREG_TEST_PG already set (a database the tests may wipe), just
# runs CMD.  Otherwise starts a private cluster: initdb in a mktemp -d
# directory, the server listening on 127.0.0.1 only, on a free port, its
# socket in that directory; creates the database transreg_test; exports
# TRANSREG_TEST_PG=postgresql://postgres@127.0.0.1:PORT/transreg_test;
# runs CMD; stops the cluster and removes the directory, also when CMD
# fails or the script is interrupted.  Exits with CMD's status.
#
# The server refuses to run as root: as root, the cluster belongs to the
# 'postgres' user (from Debian's postgresql package).  Authentication is
# 'trust', which is safe only because nothing but loopback is listened on
# and the cluster lives as long as CMD.
set -u

if [ $# -eq 0 ]; then
	echo "usage: sh tests/pg/with-pg.sh CMD [ARG...]" >&2
	exit 2
fi
if [ -n "${TRANSREG_TEST_PG:-}" ]; then
	"$@"
	exit $?
fi

die() { echo "with-pg: $*" >&2; exit 1; }

# The server's programs: pg_config's, else the newest Debian install.
bindir=$(pg_config --bindir 2>/dev/null || true)
if [ ! -x "$bindir/initdb" ] || [ ! -x "$bindir/pg_ctl" ]; then
	bindir=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
fi
[ -x "$bindir/initdb" ] && [ -x "$bindir/pg_ctl" ] ||
    die "no PostgreSQL server found (apt-get install postgresql)"

dir=$(mktemp -d "${TMPDIR:-/tmp}/transreg-pg.XXXXXX") || die "mktemp failed"
if [ "$(id -u)" = 0 ]; then
	id postgres >/dev/null 2>&1 || die "no 'postgres' user to run the server"
	chown postgres "$dir"
	if command -v runuser >/dev/null 2>&1; then
		as_pg() { (cd "$dir" && runuser -u postgres -- "$@"); }
	else
		as_pg() { (cd "$dir" && su postgres -s /bin/sh -c '"$0" "$@"' "$@"); }
	fi
else
	as_pg() { (cd "$dir" && "$@"); }
fi
chmod 700 "$dir"

started=
cleanup() {
	if [ -n "$started" ]; then
		as_pg "$bindir/pg_ctl" -D "$dir/data" -m fast -w stop \
		    >/dev/null 2>&1
	fi
	rm -rf "$dir"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

as_pg "$bindir/initdb" -D "$dir/data" -U postgres -A trust -E UTF8 \
    --locale=C --no-sync >"$dir/initdb.log" 2>&1 ||
    { cat "$dir/initdb.log" >&2; die "initdb failed"; }

# A free loopback port: try a few; the server fails to start on a busy one.
port=
tries=0
while [ $tries -lt 20 ]; do
	tries=$((tries + 1))
	p=$(( 20000 + ($$ * 7 + tries * 3571 + $(date +%s) % 1000 * 131) % 40000 ))
	if as_pg "$bindir/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w \
	    -t 60 -o "-c listen_addresses=127.0.0.1 -p $p -k $dir \
	    -c fsync=off -c synchronous_commit=off -c full_page_writes=off \
	    -c max_connections=50" start >/dev/null 2>&1; then
		port=$p
		started=1
		break
	fi
done
[ -n "$port" ] || { cat "$dir/server.log" >&2 2>/dev/null; \
    die "cannot start the server"; }

"$bindir/createdb" -h 127.0.0.1 -p "$port" -U postgres transreg_test ||
    die "createdb failed"
TRANSREG_TEST_PG=postgresql://postgres@127.0.0.1:$port/transreg_test
export TRANSREG_TEST_PG
version=$("$bindir/postgres" -V | sed 's/^[^0-9]*\([0-9.]*\).*/\1/')
echo "# PostgreSQL $version at $TRANSREG_TEST_PG"

"$@"
exit $?
