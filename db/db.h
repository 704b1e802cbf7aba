/* db.h - the registry store.  SQLite by default; other engines are chosen
 * by URI scheme behind the same calls (db_int.h).
 *
 * All writes go through these functions, each in one transaction that
 * also appends to the audit log; on any error nothing is stored. */
#ifndef TR_DB_DB_H
#define TR_DB_DB_H

#include <stddef.h>
#include <stdint.h>

#include "common/err.h"
#include "common/model.h"

struct tr_db;				/* opaque */

enum tr_db_open_flags {
	TR_DB_CREATE = 1 << 0,		/* create the file if missing */
	TR_DB_READONLY = 1 << 1
};

/* Open the registry at uri (a path, or "sqlite:PATH").  Without
 * TR_DB_CREATE a missing registry is TR_ENOTFOUND.  *out is freed with
 * tr_db_close(). */
int	tr_db_open(struct tr_db **out, const char *uri, int flags,
	    struct tr_err *err);
void	tr_db_close(struct tr_db *db);	/* NULL is a no-op */

/* Apply every migration not yet applied, each in its own transaction.
 * *applied (may be NULL) gets how many were applied. */
int	tr_db_migrate(struct tr_db *db, int *applied, struct tr_err *err);

/* TR_OK if the schema is at the latest version, else TR_EDB with a
 * message telling to run 'transreg init'. */
int	tr_db_check_schema(struct tr_db *db, struct tr_err *err);
/* Latest migration this build knows, and what the database has. */
int	tr_db_schema_version(struct tr_db *db, int *have, int *want,
	    struct tr_err *err);

/* Store a whole submission as the next version of its product.  actor
 * names who did it (audit log).  On success *version_out gets the new
 * version number.  A product owned by another manufacturer is TR_EPERM.
 * Busy databases are retried within the busy timeout. */
int	tr_db_submit(struct tr_db *db, const struct tr_submission *sub,
	    const char *actor, int *version_out, struct tr_err *err);

/* One product, as listed. */
struct tr_product_row {
	char	*slug;
	char	*manufacturer;		/* slug */
	char	*name;			/* of the latest version */
	char	*type;
	int	 latest_version;
	char	*latest_status;
	int	 n_versions;
};

struct tr_product_list {
	size_t			 n;
	struct tr_product_row	*rows;
};

/* All products, by slug.  Free with tr_product_list_release. */
int	tr_db_list_products(struct tr_db *db, struct tr_product_list *out,
	    struct tr_err *err);
void	tr_product_list_release(struct tr_product_list *l);

/* One version summary. */
struct tr_version_row {
	int	 version;
	char	*status;
	char	*created_at;
	char	*submitter;
	char	*note;
	char	*content_sha256;
};

/* A stored version, loaded.  sub holds the data model (raw files with
 * their bytes when loaded with TR_DB_LOAD_RAW); versions lists every
 * version of the product. */
struct tr_version {
	int64_t			 id;
	int			 version;
	char			*status;
	char			*created_at;
	char			*manufacturer_name;
	struct tr_submission	 sub;
	size_t			 n_versions;
	struct tr_version_row	*versions;
};

enum tr_db_load_flags {
	TR_DB_LOAD_RAW = 1 << 0		/* also load raw file contents */
};

/* Load product slug at version (0 = latest).  TR_ENOTFOUND when either is
 * missing.  *out is freed with tr_version_free. */
int	tr_db_load_version(struct tr_db *db, const char *slug, int version,
	    int flags, struct tr_version **out, struct tr_err *err);
void	tr_version_free(struct tr_version *v);

/* Audit log, oldest first; cb returns nonzero to stop. */
struct tr_audit_row {
	int64_t		 id;
	const char	*at, *actor, *action, *target, *detail;
};
int	tr_db_audit_each(struct tr_db *db,
	    int (*cb)(const struct tr_audit_row *row, void *arg), void *arg,
	    struct tr_err *err);

/* Re-hash every stored raw file.  cb is called for each file with ok = 1
 * when size and SHA-256 match, 0 when not; *n_checked and *n_bad (may be
 * NULL) get the counts.  Returns 0 even when files are bad (check
 * *n_bad); negative on an engine error. */
struct tr_verify_item {
	const char	*product;
	int		 version;
	const char	*path;
	int		 ok;
	const char	*reason;	/* when !ok */
};
int	tr_db_verify(struct tr_db *db,
	    void (*cb)(const struct tr_verify_item *item, void *arg),
	    void *arg, long *n_checked, long *n_bad, struct tr_err *err);

/* Name of the engine ("sqlite"). */
const char	*tr_db_engine_name(const struct tr_db *db);

/* ---- QA runs (schema 0002) ---- */

/* One check's result as stored: metrics and tables as a JSON text. */
struct tr_db_qa_result {
	const char	*check;
	int		 rule_version;
	const char	*verdict;	/* pass, warn, fail, not-applicable */
	const char	*reason;
	const char	*metrics_json;
};

struct tr_db_qa_run {
	const char	*ruleset;	/* "transreg-qa/1" */
	const char	*profile;	/* its label */
	const char	*params_json;
	const char	*derived_json;
	const char	*verdict;	/* the run's worst verdict */
	size_t		 n_results;
	const struct tr_db_qa_result *results;
};

/* Append a QA run to slug@version (one transaction, audited as
 * "qa.run").  *run_id (may be NULL) gets its id. */
int	tr_db_qa_store(struct tr_db *db, const char *slug, int version,
	    const struct tr_db_qa_run *run, const char *actor,
	    int64_t *run_id, struct tr_err *err);

/* Every stored version, by product then version, with its latest QA run
 * (ruleset and verdict NULL when it has none). */
struct tr_version_ref {
	char	*slug;
	int	 version;
	char	*status;
	char	*qa_ruleset;
	char	*qa_verdict;
	char	*qa_at;
};
int	tr_db_list_versions(struct tr_db *db, struct tr_version_ref **out,
	    size_t *n, struct tr_err *err);
void	tr_version_refs_free(struct tr_version_ref *refs, size_t n);

/* The latest QA run of slug@version: *out is a JSON text (malloc'ed,
 * NULL when there is none) of {"ruleset", "profile", "verdict", "at",
 * "actor", "parameters", "derived", "results": [...]}. */
int	tr_db_qa_latest_json(struct tr_db *db, const char *slug, int version,
	    char **out, struct tr_err *err);

/* ---- exports (schema 0003) ---- */

struct tr_db_export_rec {
	const char	*format;
	int		 format_version;
	const char	*file_name;
	const char	*sha256;
	size_t		 size;
	const char	*tool_version;
};

/* Record the files of one export of slug@version (one transaction,
 * audited as "export").  A file already recorded is not recorded again. */
int	tr_db_export_record(struct tr_db *db, const char *slug, int version,
	    const struct tr_db_export_rec *recs, size_t n, const char *actor,
	    struct tr_err *err);

/* What an exported file is, found by its SHA-256. */
struct tr_export_match {
	char	*slug;
	int	 version;
	char	*status;
	int	 latest_version;	/* of the product */
	char	*format;
	int	 format_version;
	char	*file_name;
	char	*tool_version;
};

/* Look up sha256 among recorded exports: TR_ENOTFOUND when none.  The
 * match is the newest record; release it with tr_export_match_release. */
int	tr_db_export_lookup(struct tr_db *db, const char *sha256,
	    struct tr_export_match *out, struct tr_err *err);
void	tr_export_match_release(struct tr_export_match *m);

#endif
