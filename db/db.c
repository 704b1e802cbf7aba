/* db.c - engine dispatch, statement helpers and migrations. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "common/hash.h"
#include "db/db_int.h"
#include "db/migrate_int.h"

static int
is_pg_uri(const char *uri)
{
	return strncmp(uri, "postgresql://", 13) == 0 ||
	    strncmp(uri, "postgres://", 11) == 0;
}

/* The engine for uri: PostgreSQL for postgresql:// and postgres://,
 * SQLite for anything else (a path, or sqlite:PATH).  NULL when the
 * engine is not built in. */
static const struct tr_db_engine *
engine_for(const char *uri)
{
	if (is_pg_uri(uri)) {
#ifdef TR_WITH_PG
		return &tr_db__pg;
#else
		return NULL;
#endif
	}
	return &tr_db__sqlite;
}

/* The migrations in the dialect of db's engine. */
static const struct tr_db__migration *
migrations(const struct tr_db *db)
{
#ifdef TR_WITH_PG
	if (db->eng == &tr_db__pg)
		return tr_db__migrations_pg;
#endif
	(void)db;
	return tr_db__migrations;
}

int
tr_db_open(struct tr_db **out, const char *uri, int flags,
    struct tr_err *err)
{
	struct tr_db *db;
	int rc;

	*out = NULL;
	if ((rc = tr_hash_global_init(err)) < 0)
		return rc;
	if (engine_for(uri) == NULL)
		return tr_err_set(err, TR_EUSAGE, "this transreg was built "
		    "without PostgreSQL (make WITH_PG=1)");
	if ((db = calloc(1, sizeof(*db))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	db->eng = engine_for(uri);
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

int
tr_db__audit(struct tr_db *db, const char *now, const char *actor,
    const char *action, const char *target, const char *detail,
    struct tr_err *err)
{
	char buf[32];

	if (now == NULL) {
		tr_db__now(buf);
		now = buf;
	}
	return tr_db__run(db, err, NULL, "INSERT INTO audit_log (at, actor, "
	    "action, target, detail) VALUES (?, ?, ?, ?, ?)", "ttttt", now,
	    actor, action, target, detail);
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

int
tr_db_migrate(struct tr_db *db, int *applied, struct tr_err *err)
{
	const struct tr_db__migration *m;
	char now[32], hex[TR_SHA256_HEX];
	int have, n = 0, rc;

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
