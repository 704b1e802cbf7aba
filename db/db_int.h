/* db_int.h - inside db/: the engine method table and the statement
 * helpers that store.c is written against.  SQL here uses '?' for
 * parameters; an engine rewrites them if its dialect differs. */
#ifndef TR_DB_DB_INT_H
#define TR_DB_DB_INT_H

#include <stddef.h>
#include <stdint.h>

#include "common/err.h"
#include "db/db.h"

struct tr_stmt;

enum tr_coltype { TR_COL_NULL, TR_COL_INT, TR_COL_REAL, TR_COL_TEXT,
	TR_COL_BLOB };

struct tr_db_engine {
	const char	*name;
	int	(*open)(struct tr_db *db, const char *uri, int flags,
		    struct tr_err *err);
	void	(*close)(struct tr_db *db);
	/* Run a script of statements without parameters. */
	int	(*exec)(struct tr_db *db, const char *sql, struct tr_err *err);
	/* Start a write transaction that holds the write lock from the start
	 * (SQLite: BEGIN IMMEDIATE). */
	int	(*begin)(struct tr_db *db, struct tr_err *err);
	int	(*commit)(struct tr_db *db, struct tr_err *err);
	void	(*rollback)(struct tr_db *db);
	int	(*prepare)(struct tr_db *db, const char *sql,
		    struct tr_stmt **out, struct tr_err *err);
	/* Parameters are numbered from 1. */
	int	(*bind_null)(struct tr_stmt *st, int i);
	int	(*bind_int)(struct tr_stmt *st, int i, int64_t v);
	int	(*bind_real)(struct tr_stmt *st, int i, double v);
	int	(*bind_text)(struct tr_stmt *st, int i, const char *s);
	int	(*bind_blob)(struct tr_stmt *st, int i, const void *p,
		    size_t n);
	/* 1 = a row, 0 = done, < 0 = error (err filled in). */
	int	(*step)(struct tr_stmt *st, struct tr_err *err);
	int	(*reset)(struct tr_stmt *st);
	/* Columns are numbered from 0; text and blobs are borrowed until the
	 * next step, reset or finalize. */
	enum tr_coltype (*column_type)(struct tr_stmt *st, int i);
	int64_t	(*column_int)(struct tr_stmt *st, int i);
	double	(*column_real)(struct tr_stmt *st, int i);
	const char *(*column_text)(struct tr_stmt *st, int i);
	const void *(*column_blob)(struct tr_stmt *st, int i, size_t *n);
	void	(*finalize)(struct tr_stmt *st);
	/* Migrations: engine-specific bookkeeping after one is applied. */
	int	(*after_migration)(struct tr_db *db, int version,
		    struct tr_err *err);
	/* on != 0: the reads until the call with on == 0 copy large BLOBs
	 * out once (a whole version's samples and files), so they are not
	 * to be kept mapped: SQLite reads them without its memory map,
	 * whose touched pages would count in the process's resident size
	 * beside the copies (docs/performance.md).  A no-op elsewhere. */
	int	(*bulk_reads)(struct tr_db *db, int on, struct tr_err *err);
	/* A stamp of what the connection would read now: out[] is the same
	 * between two calls only if no write was committed in between, by
	 * this connection or any other (SQLite: PRAGMA data_version and
	 * schema_version, and the connection's own total changes).  1 with
	 * out[] filled in, 0 when there is none (inside a transaction, or
	 * an error); NULL for an engine without one (PostgreSQL). */
	int	(*stamp)(struct tr_db *db, uint64_t out[3]);
};

struct tr_db {
	const struct tr_db_engine *eng;
	void	*conn;			/* engine connection */
	char	 uri[1024];
	struct tr_search_copy *scopy;	/* db/search.c: the search table's
					 * copy for counts; NULL: none yet */
};

struct tr_search_copy;
/* Free the connection's copy of the search table (db/search.c). */
void	tr_db__search_copy_free(struct tr_search_copy *c);

extern const struct tr_db_engine tr_db__sqlite;

/* The PostgreSQL engine (db_pg.c, libpq) is the plugin transreg-pg.so,
 * loaded by db.c (common/plugin.h) when a PostgreSQL URI is opened; its
 * two entry points keep these names, which dlsym looks up.  The engine
 * table and struct tr_db are its interface: TR_DB_PG_PLUGIN_ABI changes
 * with either (it holds their sizes, so that a changed table cannot go
 * unnoticed). */
#define TR_DB_PG_PLUGIN_FILE	"transreg-pg.so"
#define TR_DB_PG_PLUGIN_ABI	((int)(1000000 + \
    100 * sizeof(struct tr_db_engine) + sizeof(struct tr_db)))
int	tr_db_pg_plugin_abi(void);
const struct tr_db_engine *tr_db_pg_plugin_engine(void);

/* Thin wrappers over db->eng, so callers read like SQL. */
int	tr_db__exec(struct tr_db *db, const char *sql, struct tr_err *err);
int	tr_db__prepare(struct tr_db *db, const char *sql,
	    struct tr_stmt **out, struct tr_err *err);
int	tr_db__step(struct tr_db *db, struct tr_stmt *st, struct tr_err *err);
void	tr_db__finalize(struct tr_db *db, struct tr_stmt *st);

/* Bind a list: fmt characters i (int64_t), r (double), t (const char *,
 * NULL binds NULL), b (const void *, size_t), n (NULL), R (double, NULL
 * when < 0), I (int64_t, NULL when <= 0). */
int	tr_db__bind(struct tr_db *db, struct tr_stmt *st, struct tr_err *err,
	    const char *fmt, ...);

/* Prepare, bind and run a statement that returns no rows, or at most one
 * row whose first column is an integer (*id, may be NULL). */
int	tr_db__run(struct tr_db *db, struct tr_err *err, int64_t *id,
	    const char *sql, const char *fmt, ...);

/* A version's head: its columns (18, from 0) and where they come from,
 * with the product's slug and the version (0: the latest) as the three
 * parameters "tii" (slug, version, version); tr_db__head_from_row reads
 * them from the current row into v (slug is the product's) and
 * *product_id (db/load.c; also db/cache.c's key row). */
#define TR_DB__HEAD_COLS "v.id, v.version, v.status, v.created_at, " \
    "v.name, v.type, v.thickness_mm, v.description, v.note, " \
    "v.diffuse_reflectance, v.specular_reflectance, v.submitter, " \
    "v.content_sha256, v.manifest_json, m.slug, m.name, m.contact, p.id"
#define TR_DB__HEAD_NCOLS 18
#define TR_DB__HEAD_FROM "FROM product p " \
    "JOIN manufacturer m ON m.id = p.manufacturer_id " \
    "JOIN product_version v ON v.product_id = p.id " \
    "WHERE p.slug = ? AND (v.version = ? OR (? = 0 AND v.version = " \
    "(SELECT max(version) FROM product_version x WHERE " \
    "x.product_id = p.id)))"
struct tr_version;
void	tr_db__head_from_row(struct tr_db *db, struct tr_stmt *st,
	    const char *slug, struct tr_version *v, int64_t *product_id);
/* TR_ENOTFOUND naming what a (slug, version) lookup did not find:
 * version 0 means the product's latest. */
int	tr_db__no_version(struct tr_err *err, const char *slug, int version);

/* Column i as a malloc'ed string, NULL for SQL NULL (or no memory). */
char	*tr_db__col_dup(struct tr_db *db, struct tr_stmt *st, int i);

/* One audit_log row: at now ("YYYY-MM-DDTHH:MM:SSZ"; NULL: the current
 * time), actor, action, target and detail. */
int	tr_db__audit(struct tr_db *db, const char *now, const char *actor,
	    const char *action, const char *target, const char *detail,
	    struct tr_err *err);

/* Schema 0011 (db/store.c): every version stored before 0006, which has
 * bsdf-xml sets but no bsdf_doc, gets its documents and its bsdf_summary
 * row, read again from its raw files (kept byte for byte); a file the
 * reader refuses is left as it was.  *n_docs: documents stored.  Runs
 * in the caller's transaction. */
int	tr_db__backfill_docs(struct tr_db *db, int *n_docs,
	    struct tr_err *err);

/* Current UTC time as "YYYY-MM-DDTHH:MM:SSZ". */
void	tr_db__now(char buf[32]);

#endif
