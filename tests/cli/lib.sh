# lib.sh - shared by the CLI tests (sourced).  Each test runs the built
# binary in its own mktemp -d directory and prints "ok N - name" or
# "not ok N - name".
set -u
: "${TRANSREG_BIN:?run through tests/run.sh}"
: "${TR_TOP:?run through tests/run.sh}"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
n=0
nfail=0
EX=$TR_TOP/examples/lumen-sandwich-70

ok() { n=$((n + 1)); echo "ok $n - $1"; }
notok() { n=$((n + 1)); nfail=$((nfail + 1)); echo "not ok $n - $1"; }
# skip NAME REASON: a check that could not run (an optional tool is
# missing): "ok N - NAME # SKIP REASON", which tests/run.sh counts as
# skipped, never as passed.
skip() { n=$((n + 1)); echo "ok $n - $1 # SKIP $2"; }

# check NAME COND...: ok if the command succeeds.
check() {
	name=$1; shift
	if "$@"; then ok "$name"; else notok "$name"; fi
}

# tr ARGS...: run transreg; stdout in $T/out, stderr in $T/err, status $rc.
tr() {
	"$TRANSREG_BIN" "$@" >"$T/out" 2>"$T/err"
	rc=$?
	return 0
}

# wait_listen FILE PID: the base URL (http://127.0.0.1:PORT) that the
# server PID announced in FILE ("listening on URL/"), in $B; empty when
# the server exits or says nothing within 10 s.
wait_listen() {
	B=
	wl_i=0
	while [ "$wl_i" -lt 100 ]; do
		B=$(sed -n 's|^listening on \(http://127\.0\.0\.1:[0-9]*\)/$|\1|p' \
		    "$1" 2>/dev/null)
		[ -n "$B" ] && break
		kill -0 "$2" 2>/dev/null || break
		sleep 0.1
		wl_i=$((wl_i + 1))
	done
}

# bsdf_product DIR FILE SLUG [NAME [MSLUG MNAME]]: DIR holds a copy of
# the BSDF XML file FILE and the least a manifest for it can say (type
# other; the manufacturer and the lab LBNL unless MSLUG and MNAME say).
bsdf_product() {
	bp_f=$(basename "$2")
	mkdir -p "$1"
	cp "$2" "$1/"
	cat >"$1/manifest.json" <<EOF
{ "format": "transreg-submission/1",
  "manufacturer": {"slug": "${5:-lbnl}", "name": "${6:-LBNL}"},
  "product": {"slug": "$3", "name": "${4:-$3}", "type": "other"},
  "measurements": [ {"kind": "bsdf", "format": "bsdf-xml", "file": "$bp_f",
                     "provenance": {"lab": "${6:-LBNL}"}} ] }
EOF
}

# dark_product DIR [NAME]: DIR is a copy of the example ($EX) with the
# sphere curve's values halved, as product dark-panel (named NAME, else
# "Dark Panel") of manufacturer umbra.
dark_product() {
	cp -R "$EX" "$1"
	awk -F, '/^#/ || /theta/ { print; next }
	    { printf "%s,%.5f,%.5f\n", $1, $2 / 2, $3 / 2 }' "$EX/sphere.csv" \
	    >"$1/sphere.csv"
	jq --arg n "${2:-Dark Panel}" '.product.slug = "dark-panel" |
	    .product.name = $n |
	    .manufacturer.slug = "umbra" | .manufacturer.name = "Umbra Ltd"' \
	    "$EX/manifest.json" >"$1/manifest.json"
}

# sql_version DB: product old-panel of Old Co with a version 1 stored in
# SQL, behind transreg's back (no QA run, no files).
sql_version() {
	dbsql "$1" "INSERT INTO manufacturer (slug, name, created_at) VALUES
	    ('old-co', 'Old Co', '2026-01-01T00:00:00Z')"
	sql_product "$1" old-panel 'Old Panel' translucent-panel
}

# sql_product DB SLUG NAME TYPE: one more such product of Old Co (made by
# sql_version), version 1 named NAME, of type TYPE.
sql_product() {
	dbsql "$1" "INSERT INTO product (slug, manufacturer_id, created_at)
	    SELECT '$2', id, '2026-01-01T00:00:00Z' FROM manufacturer
	    WHERE slug = 'old-co'"
	dbsql "$1" "INSERT INTO product_version (product_id, version, name,
	    type, submitter, created_at, content_sha256, manifest_json)
	    SELECT id, 1, '$3', '$4', 'cli:old',
	    '2026-01-01T00:00:00Z', 'h', '{}' FROM product
	    WHERE slug = '$2'"
}

# The engine of registry $1: true when it is a PostgreSQL URI.
is_pg() {
	case $1 in postgresql://* | postgres://*) return 0 ;; esac
	return 1
}

# bare_program DIR DB: a copy of the program in DIR with none of its
# plugins beside it, except the PostgreSQL engine's when DB is a
# PostgreSQL registry (the copy opens it through that plugin).
bare_program() {
	mkdir -p "$1"
	cp "$TRANSREG_BIN" "$1/transreg"
	if is_pg "$2"; then
		cp "$(dirname "$TRANSREG_BIN")/transreg-pg.so" "$1/"
	fi
}

# newdb [NAME]: where a test keeps a new, empty registry: $T/NAME.db, or
# under $TRANSREG_TEST_PG that database, emptied (one registry at a time).
newdb() {
	if [ -n "${TRANSREG_TEST_PG:-}" ]; then
		psql -X -q -v ON_ERROR_STOP=1 -d "$TRANSREG_TEST_PG" -c \
		    'DROP SCHEMA public CASCADE; CREATE SCHEMA public' \
		    >/dev/null 2>&1 || echo "# cannot empty $TRANSREG_TEST_PG" >&2
		echo "$TRANSREG_TEST_PG"
	else
		echo "$T/${1:-reg}.db"
	fi
}

# dbexists DB: the registry has been created (its schema, for PostgreSQL).
dbexists() {
	if is_pg "$1"; then
		[ -n "$(dbsql "$1" 'SELECT max(version) FROM schema_migration' \
		    2>/dev/null)" ]
	else
		[ -f "$1" ]
	fi
}

# dbsql DB SQL: run SQL in the registry behind transreg's back (sqlite3
# or psql), rows on stdout, errors on stderr.
dbsql() {
	if is_pg "$1"; then
		psql -X -q -tA -v ON_ERROR_STOP=1 -d "$1" -c "$2"
	else
		sqlite3 "$1" "$2"
	fi
}

# A logical fingerprint of a registry: every row of every table (for
# PostgreSQL ordered by the first column, the id).
dbsum() {
	if is_pg "$1"; then
		psql -X -q -tA -v ON_ERROR_STOP=1 -d "$1" <<-'EOF' |
		SELECT format('SELECT %L', tablename),
		    format('COPY (SELECT * FROM %I ORDER BY 1) TO STDOUT',
		    tablename)
		FROM pg_tables WHERE schemaname = current_schema()
		ORDER BY tablename
		\gexec
		EOF
		    sha256sum | cut -d' ' -f1
	else
		sqlite3 "$1" .dump | sha256sum | cut -d' ' -f1
	fi
}

# The highest schema migration number, and how many migrations come
# after number $1 (numbers may have gaps while branches are apart).
latest_schema() {
	ls "$TR_TOP/schema/" | sed -n 's/^0*\([0-9][0-9]*\)_.*\.sql$/\1/p' |
	    sort -n | tail -n 1
}
migrations_after() {
	ls "$TR_TOP/schema/" | sed -n 's/^0*\([0-9][0-9]*\)_.*\.sql$/\1/p' |
	    awk -v n="$1" '$1 > n { c++ } END { print c + 0 }'
}

finish() {
	[ "$nfail" -eq 0 ]
	exit $?
}
