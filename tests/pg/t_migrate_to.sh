#!/bin/sh
# t_migrate_to.sh - 'transreg migrate-to': an SQLite registry with two
# versions, QA runs, exports, a token and a review is copied into the
# PostgreSQL test database ($TRANSREG_TEST_PG, which it empties); the
# per-table hash lines cover every table, parents first; show, list,
# verify, export --verify, log, audit --stale, review log and token list
# say the same on both; a second copy is refused; a tampered raw file is
# found by --verify-only; new writes on the copy get fresh ids; without
# a superuser the copy fails and says why.
# Usage: sh tests/pg/t_migrate_to.sh BUILD_DIR
build=${1:-build}
top=$(cd "$(dirname "$0")/../.." && pwd)
case $build in /*) ;; *) build=$top/$build ;; esac
TRANSREG_BIN=$build/transreg
TR_TOP=$top
export TRANSREG_BIN TR_TOP
unset TRANSREG_DB TRANSREG_ACTOR TRANSREG_TOKEN
cd "$top" || exit 1
. tests/cli/lib.sh
: "${TRANSREG_TEST_PG:?run through tests/pg/with-pg.sh, or set it}"
PG=$TRANSREG_TEST_PG
P=lumen-sandwich-70
S=$T/reg.db

pgreset() {
	psql -X -q -v ON_ERROR_STOP=1 -d "$PG" -c \
	    'DROP SCHEMA public CASCADE; CREATE SCHEMA public' >/dev/null 2>&1
}

# The SQLite registry.
tr --db "$S" init
tr --db "$S" submit "$EX/manifest.json"
tr --db "$S" submit "$EX/manifest.json"
check "source: two versions" [ "$(sqlite3 "$S" 'SELECT count(*) FROM product_version')" = 2 ]
tr --db "$S" check $P@1
check "source: a check run" [ "$rc" -eq 0 ]
tr --db "$S" export $P@1 --format json --format bundle --out "$T/exp"
check "source: an export of json and bundle" [ "$rc" -eq 0 ]
J=$T/exp/$P-v1.json
B=$T/exp/$P-v1.tar.gz
tr --db "$S" token create --role reviewer --name rev-anna
REV=$(cat "$T/out")
tr --db "$S" key init --key "$T/reg.key"
tr --db "$S" --token "$REV" review approve $P@1 --reason "looks right" --key "$T/reg.key"
check "source: published with a signed release statement" grep -q 'release statement signed' "$T/out"
check "source: a review approve" [ "$rc" -eq 0 ]
check "source: version 1 published" [ "$(sqlite3 "$S" 'SELECT status FROM product_version WHERE version = 1')" = published ]
# A BSDF XML product (schema 0006: the document, its fields, blocks and
# summary), as it came from LBNL.
mkdir "$T/xml"
cp "$TR_TOP/../shared/fixtures/bsdf-xml/ec60.xml" "$T/xml/"
cat >"$T/xml/manifest.json" <<EOF
{ "format": "transreg-submission/1",
  "manufacturer": {"slug": "lbnl", "name": "LBNL"},
  "product": {"slug": "ec60", "name": "ec60", "type": "other"},
  "measurements": [ {"kind": "bsdf", "format": "bsdf-xml", "file": "ec60.xml",
                     "provenance": {"lab": "LBNL"}} ] }
EOF
tr --db "$S" submit "$T/xml/manifest.json"
check "source: a BSDF XML product" [ "$rc" -eq 0 ]
# The ordinary tables (not schema 0014's FTS5 table and its shadows).
tables=$(sqlite3 "$S" "SELECT name FROM pragma_table_list WHERE schema = 'main' AND type = 'table' AND name NOT LIKE 'sqlite_%' AND name <> 'schema_migration' ORDER BY name")
ntables=$(echo "$tables" | wc -l)
# A signing key and mirrored exports (schema 0007, 0008) need a key file
# and a remote registry: their tables are covered on PostgreSQL by
# tests/cli/t_sign.sh and t_mirror.sh, and may be empty here.
empty=
for t in $tables; do
	case $t in signing_key | mirror_export | mirror_key) continue ;; esac
	[ "$(sqlite3 "$S" "SELECT count(*) FROM \"$t\"")" -gt 0 ] || empty="$empty $t"
done
check "source: every table has rows${empty:+ (not:$empty)}" [ -z "$empty" ]

# The copy.
check "the target is emptied" pgreset
tr --db "$S" -v migrate-to "$PG"
check "migrate-to exits 0" [ "$rc" -eq 0 ]
[ "$rc" -eq 0 ] || sed 's/^/# /' "$T/err"
cp "$T/out" "$T/lines"
cp "$T/err" "$T/progress"
check "one line per table ($ntables)" [ "$(grep -c '^ok  ' "$T/lines")" = "$ntables" -a "$(wc -l <"$T/lines")" = "$ntables" ]
missing=
for t in $tables; do
	grep -qE "^ok  $t +[0-9]+ rows  sha256:[0-9a-f]{16}\$" "$T/lines" || missing="$missing $t"
done
check "every table has its ok line${missing:+ (not:$missing)}" [ -z "$missing" ]
for t in raw_file audit_log review_event; do
	want=$(sqlite3 "$S" "SELECT count(*) FROM $t")
	check "$t: row count $want on the line" grep -qE "^ok  $t +$want rows " "$T/lines"
	check "$t: $want rows in PostgreSQL" [ "$(dbsql "$PG" "SELECT count(*) FROM $t")" = "$want" ]
done
check "says it matches" grep -q 'copied and verified: the target matches the source' "$T/progress"
# Parents first: for every foreign key, the parent is copied before.
sed -n 's/^transreg: copied \([a-z_]*\) ([0-9]* rows)$/\1/p' "$T/progress" >"$T/order"
check "every table is copied once" [ "$(sort "$T/order" | uniq | wc -l)" = "$ntables" -a "$(wc -l <"$T/order")" = "$ntables" ]
badorder=
for t in $tables; do
	for p in $(sqlite3 "$S" "SELECT DISTINCT \"table\" FROM pragma_foreign_key_list('$t')"); do
		[ "$p" = "$t" ] && continue
		[ "$(grep -nx "$p" "$T/order" | cut -d: -f1)" -lt \
		    "$(grep -nx "$t" "$T/order" | cut -d: -f1)" ] ||
		    badorder="$badorder $p>$t"
	done
done
check "parents are copied before children${badorder:+ (not:$badorder)}" [ -z "$badorder" ]
check "bytes survive: a raw file's content" [ "$(dbsql "$PG" "SELECT encode(sha256(content), 'hex') FROM raw_file ORDER BY id LIMIT 1")" = "$(sqlite3 "$S" 'SELECT sha256 FROM raw_file ORDER BY id LIMIT 1')" ]

# The copy says what the source says.
same() {	# same NAME ARGS...: transreg ARGS prints the same on both
	name=$1; shift
	tr --db "$S" "$@"; src_rc=$rc; cp "$T/out" "$T/a"
	tr --db "$PG" "$@"; cp "$T/out" "$T/b"
	if [ "$rc" = "$src_rc" ] && [ -s "$T/a" ] && cmp -s "$T/a" "$T/b"; then
		ok "$name"
	else
		notok "$name (exit $src_rc / $rc)"
		diff "$T/a" "$T/b" | head -10 | sed 's/^/# /'
	fi
}
same "show --json @1 equal" show $P@1 --json
same "show --json @2 equal" show $P@2 --json
same "show equal" show $P
same "list --json equal" list --json
same "verify equal" verify
tr --db "$PG" verify
check "verify passes on the copy" [ "$rc" -eq 0 ]
same "verify --log equal: the same audit chain and head" verify --log
tr --db "$PG" verify --log
check "the audit chain verifies on the copy" [ "$rc" -eq 0 ]
same "verify --release equal" verify --release $P@1
tr --db "$PG" verify --release $P@1
check "the release statement verifies on the copy" [ "$rc" -eq 0 ]
same "export --verify of the json equal" export --verify "$J"
check "export --verify recognises the json" grep -q "$P@1" "$T/b"
same "export --verify of the bundle equal" export --verify "$B"
check "export --verify recognises the bundle" grep -q "$P@1" "$T/b"
same "log --json equal" log --json
same "log equal" log
same "audit --stale --json equal" audit --stale --json
tr --db "$S" audit --stale; cp "$T/err" "$T/a"
tr --db "$PG" audit --stale
check "audit --stale says the same" sh -c "test -s '$T/a' && cmp -s '$T/a' '$T/err'"
same "review log equal" review log $P --json
same "token list equal" token list
same "the reviewer's token works on the copy" --token "$REV" review queue

# A second copy into the now non-empty target.
before=$(dbsum "$PG")
tr --db "$S" migrate-to "$PG"
check "a second migrate-to fails" [ "$rc" -eq 1 ]
check "saying the target holds products" grep -q 'the target registry already holds 2 products; migrate-to copies into an empty registry only' "$T/err"
check "the target is unchanged" [ "$(dbsum "$PG")" = "$before" ]

# --verify-only, then one raw file byte tampered in PostgreSQL.
tr --db "$S" migrate-to --verify-only "$PG"
check "--verify-only: the copy matches" [ "$rc" -eq 0 ]
check "--verify-only: the same lines" cmp -s "$T/out" "$T/lines"
dbsql "$PG" "ALTER TABLE raw_file DISABLE TRIGGER raw_file_noupdate;
    UPDATE raw_file SET content = set_byte(content, 0,
	get_byte(content, 0) # 1) WHERE id = (SELECT min(id) FROM raw_file);
    ALTER TABLE raw_file ENABLE TRIGGER raw_file_noupdate" >/dev/null
tr --db "$S" migrate-to --verify-only "$PG"
check "--verify-only: a tampered byte fails" [ "$rc" -eq 1 ]
check "with one BAD line, raw_file" [ "$(grep -c '^BAD ' "$T/out")" = 1 -a "$(grep -c '^BAD raw_file ' "$T/out")" = 1 ]
check "the others still ok" [ "$(grep -c '^ok  ' "$T/out")" = $((ntables - 1)) ]
check "naming the table" grep -q "the target differs from the source in 1 table: 'raw_file'" "$T/err"
tr --db "$PG" verify -q
check "and verify on the copy finds it" [ "$rc" -eq 1 ]

# New writes on the copy get fresh ids (the sequences were reset).
tr --db "$PG" submit "$EX/manifest.json"
check "submit on the copy: version 3" [ "$rc" -eq 0 -a "$(cat "$T/out")" = "$P@3" ]
tr --db "$PG" token create --role reviewer --name rev-bert
check "a new token on the copy" [ "$rc" -eq 0 ]

# Usage.
tr --db "$S" migrate-to
check "no URI: usage error" [ "$rc" -eq 2 ]
tr --db "$S" migrate-to "$T/other.db"
check "a non-PostgreSQL target: usage error" [ "$rc" -eq 2 ]
tr --db "$PG" migrate-to "$PG"
check "a PostgreSQL source: refused" [ "$rc" -eq 1 ]
check "saying it must be SQLite" grep -q 'must be SQLite' "$T/err"

# Without a superuser: the copy fails, says so, stores nothing.
plain=$(printf '%s' "$PG" | sed -n 's|^\(postgres[a-z]*://\)postgres@|\1tr_plain@|p')
if [ -n "$plain" ]; then
	pgreset
	dbsql "$PG" "DROP ROLE IF EXISTS tr_plain; CREATE ROLE tr_plain LOGIN;
	    GRANT ALL ON SCHEMA public TO tr_plain" >/dev/null 2>&1
	tr --db "$S" migrate-to "$plain"
	check "not a superuser: fails" [ "$rc" -eq 1 ]
	check "saying it needs a superuser" grep -q 'needs a PostgreSQL superuser' "$T/err"
	check "and nothing is copied" [ "$(dbsql "$PG" 'SELECT count(*) FROM product')" = 0 ]
	pgreset
	dbsql "$PG" "DROP ROLE IF EXISTS tr_plain" >/dev/null 2>&1
else
	ok "# SKIP not a with-pg.sh URI: no non-superuser check"
fi
pgreset
finish
