/* db.c - engine dispatch, statement helpers and migrations. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "common/hash.h"
#include "common/plugin.h"
#include "db/db_int.h"
#include "db/migrate_int.h"

/* Where 'make install' puts the PostgreSQL plugin (the Makefile says). */
#ifndef TR_DB_PG_PLUGIN
#define TR_DB_PG_PLUGIN	NULL
#endif

static int
is_pg_uri(const char *uri)
{
	return strncmp(uri, "postgresql://", 13) == 0 ||
	    strncmp(uri, "postgres://", 11) == 0;
}

/* The engine for uri into *eng: PostgreSQL for postgresql:// and
 * postgres:// (the plugin transreg-pg.so, loaded now: db_int.h), SQLite
 * for anything else (a path, or sqlite:PATH). */
static int
engine_for(const char *uri, const struct tr_db_engine **eng,
    struct tr_err *err)
{
	*eng = &tr_db__sqlite;
	if (!is_pg_uri(uri))
		return 0;
#ifdef TR_WITH_PG
	{
		const struct tr_db_engine *(*get)(void);
		void *dl;
		int rc;

		if ((rc = tr_plugin_open("no PostgreSQL support",
		    TR_DB_PG_PLUGIN_FILE, TR_DB_PG_PLUGIN, "tr_db_pg_plugin_abi",
		    TR_DB_PG_PLUGIN_ABI, &dl, NULL, 0, err)) < 0)
			return rc;
		/* Loaded with RTLD_NODELETE: the engine stays after dlclose. */
		rc = tr_plugin_sym(dl, "tr_db_pg_plugin_engine", &get);
		dlclose(dl);
		if (rc < 0 || (*eng = get()) == NULL)
			return tr_err_set(err, TR_ENOTFOUND, "no PostgreSQL "
			    "support: %s has no engine", TR_DB_PG_PLUGIN_FILE);
		return 0;
	}
#else
	return tr_err_set(err, TR_EUSAGE, "this transreg was built without "
	    "PostgreSQL (make WITH_PG=1)");
#endif
}

/* The migrations in the dialect of db's engine. */
static const struct tr_db__migration *
migrations(const struct tr_db *db)
{
	if (db->eng != &tr_db__sqlite)
		return tr_db__migrations_pg;
	return tr_db__migrations;
}

int
tr_db_open(struct tr_db **out, const char *uri, int flags,
    struct tr_err *err)
{
	const struct tr_db_engine *eng;
	struct tr_db *db;
	int rc;

	*out = NULL;
	if ((rc = tr_hash_global_init(err)) < 0)
		return rc;
	if ((rc = engine_for(uri, &eng, err)) < 0)
		return rc;
	if ((db = calloc(1, sizeof(*db))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	db->eng = eng;
	snprintf(db->uri, sizeof(db->uri), "%s", uri);
	if ((rc = db->eng->open(db, uri, flags, err)) < 0) {
		if (db->conn != NULL)
			db->eng->close(db);
		free(db);
		return rc;
	}
	*out = db;
	return 0;
}

void
tr_db_close(struct tr_db *db)
{
	if (db == NULL)
		return;
	tr_db__search_copy_free(db->scopy);
	if (db->conn != NULL)
		db->eng->close(db);
	free(db);
}

const char *
tr_db_engine_name(const struct tr_db *db)
{
	return db->eng->name;
}

int
tr_db__exec(struct tr_db *db, const char *sql, struct tr_err *err)
{
	return db->eng->exec(db, sql, err);
}

int
tr_db__prepare(struct tr_db *db, const char *sql, struct tr_stmt **out,
    struct tr_err *err)
{
	return db->eng->prepare(db, sql, out, err);
}

int
tr_db__step(struct tr_db *db, struct tr_stmt *st, struct tr_err *err)
{
	return db->eng->step(st, err);
}

void
tr_db__finalize(struct tr_db *db, struct tr_stmt *st)
{
	if (st != NULL)
		db->eng->finalize(st);
}

static int
vbind(struct tr_db *db, struct tr_stmt *st, struct tr_err *err,
    const char *fmt, va_list ap)
{
	const struct tr_db_engine *e = db->eng;
	int i, rc = 0;

	for (i = 1; *fmt != '\0' && rc == 0; fmt++, i++) {
		switch (*fmt) {
		case 'i':
			rc = e->bind_int(st, i, va_arg(ap, int64_t));
			break;
		case 'I': {
			int64_t v = va_arg(ap, int64_t);

			rc = v > 0 ? e->bind_int(st, i, v) : e->bind_null(st, i);
			break;
		}
		case 'r':
			rc = e->bind_real(st, i, va_arg(ap, double));
			break;
		case 'R': {
			double v = va_arg(ap, double);

			rc = v >= 0 ? e->bind_real(st, i, v) :
			    e->bind_null(st, i);
			break;
		}
		case 't': {
			const char *s = va_arg(ap, const char *);

			rc = s ? e->bind_text(st, i, s) : e->bind_null(st, i);
			break;
		}
		case 'b': {
			const void *p = va_arg(ap, const void *);
			size_t n = va_arg(ap, size_t);

			rc = e->bind_blob(st, i, p, n);
			break;
		}
		case 'n':
			rc = e->bind_null(st, i);
			break;
		default:
			return tr_err_set(err, TR_EUSAGE,
			    "bad bind format '%c'", *fmt);
		}
	}
	if (rc < 0)
		return tr_err_set(err, TR_EDB, "cannot bind parameter %d",
		    i - 1);
	return 0;
}

int
tr_db__bind(struct tr_db *db, struct tr_stmt *st, struct tr_err *err,
    const char *fmt, ...)
{
	va_list ap;
	int rc;

	va_start(ap, fmt);
	rc = vbind(db, st, err, fmt, ap);
	va_end(ap);
	return rc;
}

/* Number of '?' parameters in sql, outside quoted strings. */
static size_t
count_params(const char *sql)
{
	size_t n = 0;
	char quote = 0;

	for (; *sql != '\0'; sql++) {
		if (quote != 0)
			quote = *sql == quote ? 0 : quote;
		else if (*sql == '\'' || *sql == '"')
			quote = *sql;
		else if (*sql == '?')
			n++;
	}
	return n;
}

int
tr_db__run(struct tr_db *db, struct tr_err *err, int64_t *id,
    const char *sql, const char *fmt, ...)
{
	struct tr_stmt *st = NULL;
	va_list ap;
	int rc;

	/* A format that disagrees with the SQL would read the wrong
	 * arguments: a programming error, caught before any binding. */
	if (count_params(sql) != strlen(fmt))
		return tr_err_set(err, TR_EUSAGE, "internal: %zu parameters, "
		    "format '%s'", count_params(sql), fmt);
	if ((rc = tr_db__prepare(db, sql, &st, err)) < 0)
		return rc;
	va_start(ap, fmt);
	rc = vbind(db, st, err, fmt, ap);
	va_end(ap);
	if (rc < 0)
		goto done;
	if ((rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (id != NULL)
		*id = rc == 1 ? db->eng->column_int(st, 0) : 0;
	rc = 0;
done:
	tr_db__finalize(db, st);
	return rc;
}

char *
tr_db__col_dup(struct tr_db *db, struct tr_stmt *st, int i)
{
	const char *s;

	if (db->eng->column_type(st, i) == TR_COL_NULL)
		return NULL;
	s = db->eng->column_text(st, i);
	return s ? strdup(s) : NULL;
}

/* One field of a hashed audit row: its length in bytes in decimal, ':',
 * the bytes and '\n'; SQL NULL is "-\n" (docs/trust.md). */
static void
chain_field(struct tr_sha256 *h, const char *s)
{
	char len[32];
	int k;

	if (s == NULL) {
		tr_sha256_update(h, "-\n", 2);
		return;
	}
	k = snprintf(len, sizeof(len), "%zu:", strlen(s));
	tr_sha256_update(h, len, (size_t)k);
	tr_sha256_update(h, s, strlen(s));
	tr_sha256_update(h, "\n", 1);
}

static void
chain_fields(struct tr_sha256 *h, int64_t id, const char *at,
    const char *actor, const char *action, const char *target,
    const char *detail)
{
	char num[32];

	snprintf(num, sizeof(num), "%lld", (long long)id);
	chain_field(h, num);
	chain_field(h, at);
	chain_field(h, actor);
	chain_field(h, action);
	chain_field(h, target);
	chain_field(h, detail);
}

void
tr_db_audit_hash(int64_t id, const char *at, const char *actor,
    const char *action, const char *target, const char *detail,
    const char *prev_hash, char hex[TR_SHA256_HEX])
{
	struct tr_sha256 h;

	tr_sha256_init(&h);
	tr_sha256_update(&h, TR_AUDIT_ROW_TAG, strlen(TR_AUDIT_ROW_TAG));
	chain_fields(&h, id, at, actor, action, target, detail);
	chain_field(&h, prev_hash);
	tr_sha256_final_hex(&h, hex);
}

static void
prefix_init(struct tr_sha256 *h)
{
	tr_sha256_init(h);
	tr_sha256_update(h, TR_AUDIT_PREFIX_TAG, strlen(TR_AUDIT_PREFIX_TAG));
}


/* Where the unchained prefix ends (schema 0009's audit_chain). */
static int
chain_start(struct tr_db *db, int64_t *last_unchained, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT last_unchained FROM audit_chain "
	    "WHERE id = 1", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__step(db, st, err)) == 1) {
		*last_unchained = db->eng->column_int(st, 0);
		rc = 0;
	} else if (rc == 0)
		rc = tr_err_set(err, TR_EDB, "the audit chain has no start "
		    "(table audit_chain is empty)");
	tr_db__finalize(db, st);
	return rc;
}

/* The SHA-256 of the unchained prefix: every row with id <= last, in id
 * order, fields as in a row's hash, after TR_AUDIT_PREFIX_TAG. */
static int
prefix_hash(struct tr_db *db, int64_t last, char hex[TR_SHA256_HEX],
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_sha256 h;
	int rc;

	prefix_init(&h);
	if ((rc = tr_db__prepare(db, "SELECT id, at, actor, action, target, "
	    "detail FROM audit_log WHERE id <= ? ORDER BY id", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", last)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		char *f[5];
		int i;

		for (i = 0; i < 5; i++)
			f[i] = tr_db__col_dup(db, st, i + 1);
		chain_fields(&h, db->eng->column_int(st, 0), f[0], f[1],
		    f[2], f[3], f[4]);
		for (i = 0; i < 5; i++)
			free(f[i]);
	}
done:
	tr_db__finalize(db, st);
	if (rc < 0)
		return rc;
	tr_sha256_final_hex(&h, hex);
	return 0;
}

/* Every write of the log goes through here, inside the caller's write
 * transaction (which holds the write lock on either engine: BEGIN
 * IMMEDIATE, the advisory lock of db_pg.c), so the last row read here is
 * the last row there is.  The new row's id is the last one's + 1, given
 * explicitly because it is hashed: two writers chaining onto the same
 * row would both take that id, and the primary key refuses the second,
 * so the chain cannot fork whatever the locking. */
int
tr_db__audit(struct tr_db *db, const char *now, const char *actor,
    const char *action, const char *target, const char *detail,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	char buf[32], prev[TR_SHA256_HEX], hex[TR_SHA256_HEX];
	int64_t last_id = 0, start, id;
	int has_hash = 0, rc;

	if (now == NULL) {
		tr_db__now(buf);
		now = buf;
	}
	/* A registry not yet at schema 0009 (only while it is being
	 * migrated, or in a test that builds an old one): unchained, as
	 * before; its rows become the chain's prefix. */
	if ((rc = tr_db__run(db, err, &id, "SELECT count(*) FROM "
	    "schema_migration WHERE version = 9", "")) < 0)
		return rc;
	if (id == 0)
		return tr_db__run(db, err, NULL, "INSERT INTO audit_log (at, "
		    "actor, action, target, detail) VALUES (?, ?, ?, ?, ?)",
		    "ttttt", now, actor, action, target, detail);
	if ((rc = chain_start(db, &start, err)) < 0)
		return rc;
	if ((rc = tr_db__prepare(db, "SELECT id, hash FROM audit_log "
	    "ORDER BY id DESC LIMIT 1", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__step(db, st, err)) == 1) {
		const char *h = db->eng->column_text(st, 1);

		last_id = db->eng->column_int(st, 0);
		if (db->eng->column_type(st, 1) != TR_COL_NULL && h != NULL) {
			snprintf(prev, sizeof(prev), "%s", h);
			has_hash = 1;
		}
	}
	tr_db__finalize(db, st);
	if (rc < 0)
		return rc;
	if (!has_hash) {
		/* The first chained row: it chains onto the prefix. */
		if (last_id > start)
			return tr_err_set(err, TR_EDB, "the audit log's last "
			    "entry %lld has no hash; see 'transreg verify "
			    "--log'", (long long)last_id);
		if ((rc = prefix_hash(db, start, prev, err)) < 0)
			return rc;
	}
	id = (last_id > start ? last_id : start) + 1;
	tr_db_audit_hash(id, now, actor, action, target, detail, prev, hex);
	return tr_db__run(db, err, NULL, "INSERT INTO audit_log (id, at, "
	    "actor, action, target, detail, prev_hash, hash) VALUES "
	    "(?, ?, ?, ?, ?, ?, ?, ?)", "itttttt" "t", id, now, actor, action,
	    target, detail, prev, hex);
}

/* A failure of tr_db_verify_log: entry id, and why. */
static int
log_bad(struct tr_log_check *c, int64_t id, const char *fmt, ...)
{
	va_list ap;

	c->ok = 0;
	c->bad_id = id;
	va_start(ap, fmt);
	vsnprintf(c->reason, sizeof(c->reason), fmt, ap);
	va_end(ap);
	return 1;
}

/* One row of the walk; 1 when it does not fit (c filled in). */
static int
log_row(struct tr_log_check *c, struct tr_sha256 *prefix, int64_t id,
    char *const f[7], char want_prev[TR_SHA256_HEX], int64_t *last_id)
{
	char hex[TR_SHA256_HEX];

	if (id <= c->last_unchained) {
		if (f[5] != NULL || f[6] != NULL)
			return log_bad(c, id, "entry %lld predates the chain "
			    "(schema 0009) but carries a hash", (long long)id);
		chain_fields(prefix, id, f[0], f[1], f[2], f[3], f[4]);
		c->n_prefix++;
		*last_id = id;
		return 0;
	}
	if (c->n_chained == 0) {
		tr_sha256_final_hex(prefix, want_prev);
		*last_id = c->last_unchained;
	}
	if (id == *last_id + 2)
		return log_bad(c, id, "entry %lld is missing before entry %lld",
		    (long long)id - 1, (long long)id);
	if (id != *last_id + 1)
		return log_bad(c, id, "entries %lld..%lld are missing before "
		    "entry %lld", (long long)*last_id + 1, (long long)id - 1,
		    (long long)id);
	if (f[5] == NULL || f[6] == NULL)
		return log_bad(c, id, "entry %lld has no hash", (long long)id);
	if (strcmp(f[5], want_prev) != 0) {
		if (c->n_chained == 0)
			return log_bad(c, id, "entry %lld: prev_hash is not the "
			    "hash of the %ld entries that predate the chain "
			    "(one of them was changed or removed)",
			    (long long)id, c->n_prefix);
		return log_bad(c, id, "entry %lld: prev_hash is not the hash "
		    "of entry %lld", (long long)id, (long long)*last_id);
	}
	tr_db_audit_hash(id, f[0], f[1], f[2], f[3], f[4], f[5], hex);
	if (strcmp(hex, f[6]) != 0)
		return log_bad(c, id, "entry %lld does not match its hash "
		    "(its fields were changed)", (long long)id);
	snprintf(want_prev, TR_SHA256_HEX, "%s", f[6]);
	c->n_chained++;
	c->head_id = id;
	snprintf(c->head, sizeof(c->head), "%s", f[6]);
	*last_id = id;
	return 0;
}

int
tr_db_verify_log(struct tr_db *db, struct tr_log_check *c,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_sha256 prefix;
	char want_prev[TR_SHA256_HEX] = "";
	int64_t last_id = 0;
	int rc;

	memset(c, 0, sizeof(*c));
	c->ok = 1;
	if ((rc = chain_start(db, &c->last_unchained, err)) < 0)
		return rc;
	prefix_init(&prefix);
	if ((rc = tr_db__prepare(db, "SELECT id, at, actor, action, target, "
	    "detail, prev_hash, hash FROM audit_log ORDER BY id", &st,
	    err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		char *f[7];
		int i, stop;

		for (i = 0; i < 7; i++)
			f[i] = tr_db__col_dup(db, st, i + 1);
		stop = log_row(c, &prefix, db->eng->column_int(st, 0), f,
		    want_prev, &last_id);
		for (i = 0; i < 7; i++)
			free(f[i]);
		if (stop) {
			rc = 0;
			break;
		}
	}
	tr_db__finalize(db, st);
	if (rc < 0)
		return rc;
	if (c->ok && c->n_chained == 0)
		/* No chained entry yet: the head is the prefix's hash, which
		 * the first chained entry will carry as its prev_hash. */
		tr_sha256_final_hex(&prefix, c->head);
	return 0;
}

void
tr_db__now(char buf[32])
{
	time_t t = time(NULL);
	struct tm tm;

	gmtime_r(&t, &tm);
	strftime(buf, 32, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

static int
latest_known(const struct tr_db *db)
{
	const struct tr_db__migration *m = migrations(db);
	int i, v = 0;

	for (i = 0; m[i].name != NULL; i++)
		v = m[i].version;
	return v;
}

/* Highest applied migration; 0 when the bookkeeping table is missing.
 * SQLite reports a missing table at prepare; PostgreSQL, which prepares
 * nothing ahead, as TR_ENOTFOUND at the first step. */
static int
applied_version(struct tr_db *db, int *have, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_err probe = TR_ERR_INIT;
	int rc;

	*have = 0;
	if (tr_db__prepare(db, "SELECT coalesce(max(version), 0) "
	    "FROM schema_migration", &st, &probe) < 0)
		return 0;		/* no table yet: a new registry */
	if ((rc = tr_db__step(db, st, &probe)) == 1)
		*have = (int)db->eng->column_int(st, 0);
	tr_db__finalize(db, st);
	if (rc == TR_ENOTFOUND)
		return 0;
	if (rc < 0) {
		*err = probe;
		return rc;
	}
	return 0;
}

int
tr_db_schema_version(struct tr_db *db, int *have, int *want,
    struct tr_err *err)
{
	*want = latest_known(db);
	return applied_version(db, have, err);
}

int
tr_db_check_schema(struct tr_db *db, struct tr_err *err)
{
	int have, want, rc;

	if ((rc = tr_db_schema_version(db, &have, &want, err)) < 0)
		return rc;
	if (have == want)
		return 0;
	if (have > want)
		return tr_err_set(err, TR_EDB, "registry schema %d is newer "
		    "than this transreg (%d); upgrade transreg", have, want);
	return tr_err_set(err, TR_EDB, "registry schema %d is older than %d; "
	    "run 'transreg init' to upgrade it", have, want);
}

/* After schema 0014 on SQLite: a registry whose statistics were
 * gathered (sqlite_stat1 has rows for search_entry) gets them again for
 * search_entry, so that the planner does not see 0014's sort indexes
 * without statistics beside older ones that have them (it then took a
 * sort index for a page in slug order and sorted the whole scope). */
static int
restat_search(struct tr_db *db, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_err probe = TR_ERR_INIT;
	int rc, have = 0;

	if (strcmp(db->eng->name, "sqlite") != 0)
		return 0;
	if (tr_db__prepare(db, "SELECT count(*) FROM sqlite_stat1 "
	    "WHERE tbl = 'search_entry'", &st, &probe) < 0)
		return 0;		/* never analyzed */
	if ((rc = tr_db__step(db, st, err)) == 1)
		have = db->eng->column_int(st, 0) > 0;
	tr_db__finalize(db, st);
	if (rc < 0)
		return rc;
	return have ? tr_db__exec(db, "ANALYZE search_entry", err) : 0;
}

int
tr_db_migrate(struct tr_db *db, int *applied, struct tr_err *err)
{
	const struct tr_db__migration *m;
	char now[32], hex[TR_SHA256_HEX];
	int have, n = 0, rc, n_docs = 0;

	if (applied != NULL)
		*applied = 0;
	/* Under the write lock, so that two 'transreg init' at once wait
	 * for each other; each migration re-reads what is applied. */
	if ((rc = db->eng->begin(db, err)) < 0)
		return rc;
	if ((rc = tr_db__exec(db, "CREATE TABLE IF NOT EXISTS schema_migration"
	    " (version INTEGER PRIMARY KEY, name TEXT NOT NULL,"
	    " sha256 TEXT NOT NULL, applied_at TEXT NOT NULL)", err)) < 0 ||
	    (rc = db->eng->commit(db, err)) < 0) {
		db->eng->rollback(db);
		return rc;
	}
	for (m = migrations(db); m->name != NULL; m++) {
		if ((rc = db->eng->begin(db, err)) < 0)
			return rc;
		if ((rc = applied_version(db, &have, err)) < 0) {
			db->eng->rollback(db);
			return rc;
		}
		if (m->version <= have) {
			db->eng->rollback(db);
			continue;
		}
		tr_sha256_hex(m->sql, strlen(m->sql), hex);
		tr_db__now(now);
		if ((rc = tr_db__exec(db, m->sql, err)) < 0 ||
		    (m->version == 11 && (rc = tr_db__backfill_docs(db,
		    &n_docs, err)) < 0) ||
		    (m->version == 14 && (rc = restat_search(db, err)) < 0) ||
		    (rc = tr_db__run(db, err, NULL, "INSERT INTO "
		    "schema_migration (version, name, sha256, applied_at) "
		    "VALUES (?, ?, ?, ?)", "ittt", (int64_t)m->version,
		    m->name, hex, now)) < 0 ||
		    (rc = db->eng->after_migration(db, m->version, err)) < 0 ||
		    (rc = db->eng->commit(db, err)) < 0) {
			db->eng->rollback(db);
			snprintf(err->where, sizeof(err->where),
			    "schema/%s.sql", m->name);
			return rc;
		}
		n++;
	}
	if (applied != NULL)
		*applied = n;
	return 0;
}
