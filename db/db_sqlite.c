/* db_sqlite.c - the SQLite engine: WAL, foreign keys, busy timeout, and
 * a cache of prepared statements per connection.
 *
 * The statement cache: the library prepares the same few SQL texts over
 * and over (a server worker answers each download after looking up the
 * version's state, two or three statements), and parsing them was most
 * of that request's time (docs/performance.md).  A finalized statement
 * whose SQL text is in the cache is reset and kept instead; preparing
 * the same text again (the same bytes: compared in full, whoever owns
 * the string) takes it back.  A statement in use is never handed out
 * twice: a second prepare of its text, while the first is not yet
 * finalized, gets a fresh one.  Least recently used out first; SQLite
 * re-prepares a kept statement itself after a schema change. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sqlite3.h>

#include "db/db_int.h"

#define BUSY_TIMEOUT_MS	30000
#define MMAP_BYTES	"2147418112"	/* SQLite's default maximum */
#define STMT_CACHE	48		/* kept statements per connection */
#define STMT_CACHE_SQL	4096		/* longer texts are not kept */

struct tr_stmt {
	sqlite3_stmt	*st;
	sqlite3		*conn;
	struct sq_conn	*owner;		/* in owner's cache; NULL: not kept */
	char		*sql;		/* its text, when kept */
	int		 in_use;	/* handed out, not finalized yet */
	unsigned long	 used;		/* owner's clock at the last prepare */
};

/* db->conn of this engine. */
struct sq_conn {
	sqlite3		*h;
	unsigned long	 clock;
	struct tr_stmt	*kept[STMT_CACHE];
};

static int
engine_err(sqlite3 *conn, struct tr_err *err, const char *what)
{
	int ec = sqlite3_extended_errcode(conn);
	int code = (ec & 0xff) == SQLITE_BUSY || (ec & 0xff) == SQLITE_LOCKED
	    ? TR_EBUSY : TR_EDB;

	if ((ec & 0xff) == SQLITE_FULL)
		code = TR_EIO;
	return tr_err_set(err, code, "%s: %s", what, sqlite3_errmsg(conn));
}

/* A registry that fails to open for lack of write access: SQLite says
 * only "unable to open database file", so say why (the WAL keeps its -wal
 * and -shm files beside the database, so its directory must be writable
 * too; access() checks a read-only file system even for root). */
static int
open_err(sqlite3 *conn, const char *path, struct tr_err *err)
{
	char dir[4096];
	const char *slash = strrchr(path, '/');
	int n;

	if (access(path, W_OK) != 0)
		return tr_err_sys(err, TR_EIO, path, "registry is not writable");
	n = slash == NULL ? snprintf(dir, sizeof(dir), ".") :
	    snprintf(dir, sizeof(dir), "%.*s", (int)(slash - path + 1), path);
	if (n > 0 && (size_t)n < sizeof(dir) && access(dir, W_OK) != 0)
		return tr_err_sys(err, TR_EIO, path, "registry directory '%s' "
		    "is not writable (SQLite keeps -wal and -shm files there)",
		    dir);
	return engine_err(conn, err, path);
}

static const char *
strip_scheme(const char *uri)
{
	if (strncmp(uri, "sqlite:", 7) == 0)
		return uri + 7;
	return uri;
}

/* A read-only open of a WAL registry needs its -shm file, which SQLite
 * creates beside it; where it cannot (the directory is not writable)
 * and neither -wal nor -shm is there (no connection has it open, no
 * write is pending), the file is opened as immutable instead: read
 * without locks, so it must not change meanwhile (a read-only mount,
 * another user's registry at rest).  The URI of that, into uri; 0 when
 * the plain open will do. */
static int
immutable_uri(const char *path, char *uri, size_t len)
{
	char side[4200], dir[4096];
	const char *slash = strrchr(path, '/'), *p;
	size_t n;
	int k;

	k = slash == NULL ? snprintf(dir, sizeof(dir), ".") :
	    snprintf(dir, sizeof(dir), "%.*s", (int)(slash - path + 1), path);
	if (k < 0 || (size_t)k >= sizeof(dir) || access(dir, W_OK) == 0)
		return 0;
	k = snprintf(side, sizeof(side), "%s-wal", path);
	if (k < 0 || (size_t)k >= sizeof(side) || access(side, F_OK) == 0)
		return 0;
	snprintf(side, sizeof(side), "%s-shm", path);
	if (access(side, F_OK) == 0)
		return 0;
	/* file:PATH?immutable=1, with %, ? and # escaped in PATH */
	n = (size_t)snprintf(uri, len, "file:");
	for (p = path; *p != '\0' && n + 4 < len; p++) {
		if (*p == '%' || *p == '?' || *p == '#')
			n += (size_t)snprintf(uri + n, len - n, "%%%02X",
			    (unsigned char)*p);
		else
			uri[n++] = *p;
	}
	if (*p != '\0' || n + 13 > len)
		return 0;
	snprintf(uri + n, len - n, "?immutable=1");
	return 1;
}

static int
sq_open(struct tr_db *db, const char *uri, int flags, struct tr_err *err)
{
	const char *path = strip_scheme(uri);
	sqlite3 *conn = NULL;
	struct sq_conn *sc;
	struct stat st;
	char ro_uri[8300];
	int oflags;

	if (*path == '\0')
		return tr_err_set(err, TR_EUSAGE, "empty database path");
	if (!(flags & TR_DB_CREATE) && stat(path, &st) != 0)
		return tr_err_sys(err, errno == ENOENT ? TR_ENOTFOUND : TR_EIO,
		    path, "no registry here (run 'transreg init')");
	oflags = (flags & TR_DB_READONLY) ? SQLITE_OPEN_READONLY :
	    SQLITE_OPEN_READWRITE | ((flags & TR_DB_CREATE) ?
	    SQLITE_OPEN_CREATE : 0);
	oflags |= SQLITE_OPEN_NOMUTEX;
	if ((flags & TR_DB_READONLY) && immutable_uri(path, ro_uri,
	    sizeof(ro_uri)))
		oflags |= SQLITE_OPEN_URI;
	if ((sc = calloc(1, sizeof(*sc))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if (sqlite3_open_v2((oflags & SQLITE_OPEN_URI) ? ro_uri : path, &conn,
	    oflags, NULL) != SQLITE_OK) {
		tr_err_set(err, TR_EDB, "cannot open registry: %s",
		    conn ? sqlite3_errmsg(conn) : "out of memory");
		snprintf(err->where, sizeof(err->where), "%s", path);
		sqlite3_close(conn);
		free(sc);
		return TR_EDB;
	}
	sqlite3_extended_result_codes(conn, 1);
	sqlite3_busy_timeout(conn, BUSY_TIMEOUT_MS);
	sc->h = conn;
	db->conn = sc;
	if (sqlite3_exec(conn, "PRAGMA foreign_keys = ON", NULL, NULL, NULL)
	    != SQLITE_OK)
		return open_err(conn, path, err);
	/* A new registry gets 8 KiB pages (an existing one keeps its own:
	 * the pragma changes nothing once the file has tables): a submit is
	 * mostly BLOBs, and 8 KiB pages halve its page writes to the WAL and
	 * the checkpoint's reads back (30 x 5000 samples: 8 923 pwrite and
	 * 3 849 pread calls became 3 889 and 1 955) for about 4 % more file.
	 * Statement journals (a multi-row write inside the submit's
	 * transaction) stay in memory instead of a temporary file.  The
	 * write-ahead log is checkpointed from 500 pages on, about 4 MB,
	 * which is SQLite's default size (1 000 pages of 4 KiB): a large
	 * submit is then copied into the database as its own transaction
	 * commits, while its QA checks still run on the other thread
	 * (app/qa.c), instead of by the last connection's close after
	 * them.  The same pages are written and synced; only the moment
	 * moves (docs/performance.md). */
	if (!(flags & TR_DB_READONLY) && sqlite3_exec(conn,
	    "PRAGMA page_size = 8192; "
	    "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL; "
	    "PRAGMA temp_store = MEMORY; PRAGMA wal_autocheckpoint = 500",
	    NULL, NULL, NULL) != SQLITE_OK)
		return open_err(conn, path, err);
	/* Reads through a memory map of the file instead of a pread and
	 * a copy per page: a search over every product touches each
	 * product's rows (docs/performance.md).  Writes still go through
	 * the WAL as before; SQLite caps the size at its compiled-in
	 * maximum. */
	if (sqlite3_exec(conn, "PRAGMA mmap_size = " MMAP_BYTES, NULL, NULL,
	    NULL) != SQLITE_OK)
		return open_err(conn, path, err);
	/* A file that is not a database shows up here, not at open. */
	if (sqlite3_exec(conn, "SELECT count(*) FROM sqlite_schema", NULL,
	    NULL, NULL) != SQLITE_OK) {
		engine_err(conn, err, "cannot read registry");
		snprintf(err->where, sizeof(err->where), "%s", path);
		return err->code;
	}
	return 0;
}

static sqlite3 *
handle(struct tr_db *db)
{
	return ((struct sq_conn *)db->conn)->h;
}

static void
stmt_free(struct tr_stmt *s)
{
	sqlite3_finalize(s->st);
	free(s->sql);
	free(s);
}

static void
sq_close(struct tr_db *db)
{
	struct sq_conn *sc = db->conn;
	size_t i;

	for (i = 0; i < STMT_CACHE; i++) {
		struct tr_stmt *s = sc->kept[i];

		if (s == NULL)
			continue;
		if (s->in_use)
			s->owner = NULL;	/* finalized by its user */
		else
			stmt_free(s);
	}
	/* A statement still in use keeps the handle until finalized. */
	sqlite3_close_v2(sc->h);
	free(sc);
	db->conn = NULL;
}

static int
sq_exec(struct tr_db *db, const char *sql, struct tr_err *err)
{
	if (sqlite3_exec(handle(db), sql, NULL, NULL, NULL) != SQLITE_OK)
		return engine_err(handle(db), err, "database");
	return 0;
}

static int
sq_begin(struct tr_db *db, struct tr_err *err)
{
	return sq_exec(db, "BEGIN IMMEDIATE", err);
}

static int
sq_commit(struct tr_db *db, struct tr_err *err)
{
	return sq_exec(db, "COMMIT", err);
}

static void
sq_rollback(struct tr_db *db)
{
	if (!sqlite3_get_autocommit(handle(db)))
		sqlite3_exec(handle(db), "ROLLBACK", NULL, NULL, NULL);
}

static int
sq_prepare(struct tr_db *db, const char *sql, struct tr_stmt **out,
    struct tr_err *err)
{
	struct sq_conn *sc = db->conn;
	struct tr_stmt *s, *old = NULL;
	size_t i, free_i = STMT_CACHE, old_i = 0, n = strlen(sql);

	sc->clock++;
	for (i = 0; i < STMT_CACHE; i++) {
		s = sc->kept[i];
		if (s == NULL) {
			free_i = i;
			continue;
		}
		if (!s->in_use && strcmp(s->sql, sql) == 0) {
			s->in_use = 1;
			s->used = sc->clock;
			*out = s;
			return 0;
		}
		if (!s->in_use && (old == NULL || s->used < old->used)) {
			old = s;
			old_i = i;
		}
	}
	if ((s = calloc(1, sizeof(*s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	s->conn = sc->h;
	if (sqlite3_prepare_v3(sc->h, sql, (int)n + 1, n < STMT_CACHE_SQL ?
	    SQLITE_PREPARE_PERSISTENT : 0, &s->st, NULL) != SQLITE_OK) {
		free(s);
		return engine_err(sc->h, err, "database");
	}
	s->in_use = 1;
	s->used = sc->clock;
	/* Keep it: in a free place, else instead of the least recently
	 * used statement not in use. */
	if (n < STMT_CACHE_SQL && (free_i < STMT_CACHE || old != NULL) &&
	    (s->sql = malloc(n + 1)) != NULL) {
		memcpy(s->sql, sql, n + 1);
		if (free_i == STMT_CACHE) {
			stmt_free(old);
			free_i = old_i;
		}
		sc->kept[free_i] = s;
		s->owner = sc;
	}
	*out = s;
	return 0;
}

static int
sq_bind_null(struct tr_stmt *s, int i)
{
	return sqlite3_bind_null(s->st, i) == SQLITE_OK ? 0 : TR_EDB;
}

static int
sq_bind_int(struct tr_stmt *s, int i, int64_t v)
{
	return sqlite3_bind_int64(s->st, i, v) == SQLITE_OK ? 0 : TR_EDB;
}

static int
sq_bind_real(struct tr_stmt *s, int i, double v)
{
	return sqlite3_bind_double(s->st, i, v) == SQLITE_OK ? 0 : TR_EDB;
}

static int
sq_bind_text(struct tr_stmt *s, int i, const char *v)
{
	return sqlite3_bind_text(s->st, i, v, -1, SQLITE_TRANSIENT) ==
	    SQLITE_OK ? 0 : TR_EDB;
}

static int
sq_bind_blob(struct tr_stmt *s, int i, const void *p, size_t n)
{
	static const char empty = 0;

	return sqlite3_bind_blob64(s->st, i, p ? p : &empty, n,
	    SQLITE_TRANSIENT) == SQLITE_OK ? 0 : TR_EDB;
}

static int
sq_step(struct tr_stmt *s, struct tr_err *err)
{
	int rc = sqlite3_step(s->st);

	if (rc == SQLITE_ROW)
		return 1;
	if (rc == SQLITE_DONE)
		return 0;
	return engine_err(s->conn, err, "database");
}

static int
sq_reset(struct tr_stmt *s)
{
	sqlite3_reset(s->st);
	sqlite3_clear_bindings(s->st);
	return 0;
}

static enum tr_coltype
sq_column_type(struct tr_stmt *s, int i)
{
	switch (sqlite3_column_type(s->st, i)) {
	case SQLITE_INTEGER:	return TR_COL_INT;
	case SQLITE_FLOAT:	return TR_COL_REAL;
	case SQLITE_TEXT:	return TR_COL_TEXT;
	case SQLITE_BLOB:	return TR_COL_BLOB;
	default:		return TR_COL_NULL;
	}
}

static int64_t
sq_column_int(struct tr_stmt *s, int i)
{
	return sqlite3_column_int64(s->st, i);
}

static double
sq_column_real(struct tr_stmt *s, int i)
{
	return sqlite3_column_double(s->st, i);
}

static const char *
sq_column_text(struct tr_stmt *s, int i)
{
	return (const char *)sqlite3_column_text(s->st, i);
}

static const void *
sq_column_blob(struct tr_stmt *s, int i, size_t *n)
{
	const void *p = sqlite3_column_blob(s->st, i);

	*n = (size_t)sqlite3_column_bytes(s->st, i);
	return p;
}

static void
sq_finalize(struct tr_stmt *s)
{
	if (s == NULL)
		return;
	if (s->owner == NULL) {
		stmt_free(s);
		return;
	}
	/* Kept: ready for its next prepare, holding no read transaction
	 * and no bound copies. */
	sqlite3_reset(s->st);
	sqlite3_clear_bindings(s->st);
	s->in_use = 0;
}

static int
sq_after_migration(struct tr_db *db, int version, struct tr_err *err)
{
	char sql[64];

	snprintf(sql, sizeof(sql), "PRAGMA user_version = %d", version);
	return sq_exec(db, sql, err);
}

static int
sq_bulk_reads(struct tr_db *db, int on, struct tr_err *err)
{
	return sq_exec(db, on ? "PRAGMA mmap_size = 0" :
	    "PRAGMA mmap_size = " MMAP_BYTES, err);
}

/* What the connection would read now: PRAGMA data_version changes when
 * another connection (or process) commits, schema_version when the
 * schema changes, sqlite3_total_changes64 when this connection writes;
 * none is meaningful inside a transaction (its own writes could still
 * be rolled back), so there is no stamp there. */
static int
sq_stamp(struct tr_db *db, uint64_t out[3])
{
	static const char *const sql[2] = { "PRAGMA data_version",
	    "PRAGMA schema_version" };
	struct tr_err err = TR_ERR_INIT;
	struct tr_stmt *st;
	int i, rc;

	if (!sqlite3_get_autocommit(handle(db)))
		return 0;
	for (i = 0; i < 2; i++) {
		if (sq_prepare(db, sql[i], &st, &err) < 0)
			return 0;
		rc = sq_step(st, &err);
		out[i] = rc == 1 ? (uint64_t)sq_column_int(st, 0) : 0;
		sq_finalize(st);
		if (rc != 1)
			return 0;
	}
	out[2] = (uint64_t)sqlite3_total_changes64(handle(db));
	return sqlite3_get_autocommit(handle(db));
}

const struct tr_db_engine tr_db__sqlite = {
	"sqlite",
	sq_open, sq_close, sq_exec, sq_begin, sq_commit, sq_rollback,
	sq_prepare, sq_bind_null, sq_bind_int, sq_bind_real, sq_bind_text,
	sq_bind_blob, sq_step, sq_reset, sq_column_type, sq_column_int,
	sq_column_real, sq_column_text, sq_column_blob, sq_finalize,
	sq_after_migration, sq_bulk_reads, sq_stamp
};
