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

struct tr_sign_key;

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
	TR_DB_LOAD_RAW = 1 << 0,	/* also load raw file contents */
	TR_DB_LOAD_HEAD = 1 << 1,	/* the version's head (identity,
					 * product, manufacturer, note) and
					 * the product's versions only: no
					 * raw files, measurements, curves or
					 * documents (sub has none) */
	TR_DB_LOAD_NO_VERSIONS = 1 << 2	/* not the product's versions
					 * (n_versions 0): a download's key
					 * needs the head alone */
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

/* The audit chain (schema 0009; docs/trust.md).  A row's hash is the
 * SHA-256 of TR_AUDIT_ROW_TAG and then, each as its length in bytes in
 * decimal, ':', the bytes and '\n' (SQL NULL as "-\n"): id (decimal),
 * at, actor, action, target, detail and prev_hash.  The first chained
 * row's prev_hash is the SHA-256 of TR_AUDIT_PREFIX_TAG and the rows
 * written before schema 0009 (ids up to audit_chain.last_unchained), in
 * id order, each as id, at, actor, action, target, detail. */
#define TR_AUDIT_ROW_TAG	"transreg audit v1\n"
#define TR_AUDIT_PREFIX_TAG	"transreg audit prefix v1\n"
void	tr_db_audit_hash(int64_t id, const char *at, const char *actor,
	    const char *action, const char *target, const char *detail,
	    const char *prev_hash, char hex[65]);

/* Walk the chain: ok = 1, or 0 with bad_id the first entry that does not
 * fit and reason saying why.  head is the last chained entry's hash
 * (head_id; with no chained entry yet, the prefix's hash and head_id 0).
 * Returns 0 even when the chain is broken; negative on an engine
 * error. */
struct tr_log_check {
	int64_t	 last_unchained;	/* entries 1..this predate the chain */
	long	 n_prefix;		/* of those, how many there are */
	long	 n_chained;		/* entries checked after them */
	int64_t	 head_id;
	char	 head[65];
	int	 ok;
	int64_t	 bad_id;
	char	 reason[256];
};
int	tr_db_verify_log(struct tr_db *db, struct tr_log_check *c,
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
/* The same without each result's metrics and table (check, rule_version,
 * verdict, reason only): what a page of verdicts needs. */
int	tr_db_qa_latest_verdicts_json(struct tr_db *db, const char *slug,
	    int version, char **out, struct tr_err *err);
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

/* The size in *size of the download of format (format_version, made by
 * tool_version) of slug@version as recorded since the version's last
 * status change (a download's bytes state the status): the record named
 * tarball (a format of several files is served as that .tar.gz; NULL
 * for none), else the one file a format of one file was recorded as.
 * TR_ENOTFOUND when there is no such record (build it to know). */
int	tr_db_export_download_size(struct tr_db *db, const char *slug,
	    int version, const char *format, int format_version,
	    const char *tool_version, const char *tarball, int64_t *size,
	    struct tr_err *err);

/* ---- access: tokens, roles, review (schema 0004; db/access.c) ----
 *
 * A principal is who acts: anonymous (a reader with no token), or the
 * holder of a token with a role.  The local operator (the CLI without a
 * token) is an admin whose label is its audit actor ("cli:USER").  Role
 * checks are the tr_access_* functions; the tr_db_* writes below call
 * them and refuse with TR_EPERM.  docs/review.md. */

enum tr_role {
	TR_ROLE_ANONYMOUS = 0,
	TR_ROLE_MANUFACTURER,		/* bound to one manufacturer */
	TR_ROLE_REVIEWER,
	TR_ROLE_ADMIN
};

#define TR_LABEL_MAX	64		/* token labels: [A-Za-z0-9._-]+ */
#define TR_TOKEN_LEN	47		/* "trg_" + 43 base64url characters */
#define TR_REASON_MAX	2000		/* review and override reasons */

struct tr_principal {
	enum tr_role	 role;
	char		 label[128];	/* audit actor; "" when anonymous */
	char		 manufacturer[128];	/* slug; manufacturer role */
};

/* "anonymous", "manufacturer", "reviewer", "admin". */
const char	*tr_role_name(enum tr_role role);
/* The role named name (not "anonymous"): 0, or TR_EUSAGE. */
int	tr_role_parse(const char *name, enum tr_role *out,
	    struct tr_err *err);

/* Fill p: an anonymous reader; the local operator (an admin audited as
 * label, truncated to fit). */
void	tr_principal_anonymous(struct tr_principal *p);
void	tr_principal_local(struct tr_principal *p, const char *label);

/* Role checks: 0 when p may, else TR_EPERM with a message. */
/* Submit a version of a product of manufacturer mfr_slug: admins, and
 * manufacturers for their own (the product's existing owner is checked
 * by tr_db_submit). */
int	tr_access_may_submit(const struct tr_principal *p,
	    const char *mfr_slug, struct tr_err *err);
/* Change a version of manufacturer mfr_slug from status from to to:
 * the transition must be in the table, and publishing and rejecting are
 * for reviewers and admins; withdrawing also for the owning
 * manufacturer; retracting (a submitted version taken back before
 * review) for the owning manufacturer and admins only. */
int	tr_access_may_transition(const struct tr_principal *p,
	    const char *from, const char *to, const char *mfr_slug,
	    struct tr_err *err);
/* Create, list and revoke tokens: admins. */
int	tr_access_may_admin(const struct tr_principal *p, struct tr_err *err);
/* 1 when p may read a version of manufacturer mfr_slug in status: every
 * principal sees published and withdrawn versions; manufacturers also
 * every version of their own; reviewers and admins everything. */
int	tr_access_may_see(const struct tr_principal *p, const char *status,
	    const char *mfr_slug);

/* The transition table: 1 when a version may go from status from to to
 * (submitted -> published | rejected | retracted, published ->
 * withdrawn).  The
 * database refuses any other (trigger product_version_transition). */
int	tr_status_transition_allowed(const char *from, const char *to);

/* Create a token for label (unique) with role and, for the manufacturer
 * role only, mfr_slug.  by must be an admin.  token (TR_TOKEN_LEN + 1
 * bytes) gets the secret, which is shown once: only its hash is kept.
 * TR_EEXISTS when the label is taken.  Audited as "token.create". */
int	tr_db_token_create(struct tr_db *db, const struct tr_principal *by,
	    const char *label, enum tr_role role, const char *mfr_slug,
	    char token[TR_TOKEN_LEN + 1], struct tr_err *err);

/* Authenticate a token string into *out.  An unknown, malformed or
 * revoked token is TR_EPERM. */
int	tr_db_token_authenticate(struct tr_db *db, const char *token,
	    struct tr_principal *out, struct tr_err *err);

/* Revoke the token labelled label (by an admin); TR_ENOTFOUND when
 * there is none, TR_EEXISTS when it is already revoked.  Audited as
 * "token.revoke". */
int	tr_db_token_revoke(struct tr_db *db, const struct tr_principal *by,
	    const char *label, struct tr_err *err);

/* Every token, by label (never its secret or hash).  revoked_at is NULL
 * while it is valid; manufacturer NULL except for that role.  Strings
 * are borrowed for the call; cb returns nonzero to stop. */
struct tr_token_row {
	const char	*label, *role, *manufacturer, *created_at,
			*created_by, *revoked_at;
};
int	tr_db_token_each(struct tr_db *db, const struct tr_principal *by,
	    int (*cb)(const struct tr_token_row *row, void *arg), void *arg,
	    struct tr_err *err);

/* Submit as principal by: tr_access_may_submit, then tr_db_submit with
 * by->label as the actor. */
int	tr_db_submit_as(struct tr_db *db, const struct tr_submission *sub,
	    const struct tr_principal *by, int *version_out,
	    struct tr_err *err);

/* A review decision on slug@version. */
struct tr_review_req {
	const char	*to;		/* published, rejected, retracted,
					 * withdrawn */
	const char	*reason;	/* required */
	const char	*override_reason;	/* publishing past failed or
					 * missing QA; else must be NULL */
	int		 superseded_by;	/* withdrawn: the version that
					 * replaces it; 0 = the newest later
					 * published version, if any */
	const struct tr_sign_key *key;	/* publishing: the registry's
					 * current key, to sign the release
					 * statement (db/release.h) in the
					 * same transaction; NULL: none */
};

/* Move slug@version to req->to in one transaction: the role check, the
 * transition table, the QA rule (publishing needs the latest stored QA
 * run to be pass or warn, else an override reason, which is recorded),
 * a review event and the audit entry ("version.publish", ...).
 * TR_EPERM for a refused role or transition, TR_EUSAGE for a missing
 * reason or a needless override. */
int	tr_db_review(struct tr_db *db, const struct tr_principal *by,
	    const char *slug, int version, const struct tr_review_req *req,
	    struct tr_err *err);

/* Review events of slug (version 0 = every version), oldest first.
 * Strings are borrowed for the call; NULLs where not applicable. */
struct tr_review_event {
	const char	*product;
	int		 version;
	const char	*from, *to, *reason, *override_reason, *qa_verdict;
	int		 superseded_by;	/* 0 when none */
	const char	*actor, *at;
};
int	tr_db_review_each(struct tr_db *db, const char *slug, int version,
	    int (*cb)(const struct tr_review_event *ev, void *arg),
	    void *arg, struct tr_err *err);

/* What a reader is told about slug@version (0 = latest): its status and
 * owner and, when withdrawn, the reason and superseding version; when
 * published with an override, the override reason.  Strings malloc'ed;
 * release with tr_version_state_release. */
struct tr_version_state {
	int	 version;
	char	*status;
	char	*manufacturer;		/* slug */
	char	*withdrawn_reason;	/* NULL unless withdrawn */
	int	 superseded_by;		/* 0 when none */
	char	*override_reason;	/* NULL unless published past QA */
};
int	tr_db_version_state(struct tr_db *db, const char *slug, int version,
	    struct tr_version_state *out, struct tr_err *err);
void	tr_version_state_release(struct tr_version_state *s);
/* The same without the reasons (one statement; withdrawn_reason and
 * override_reason left NULL, superseded_by 0): what a download needs,
 * its status and owner, on every request. */
int	tr_db_version_status(struct tr_db *db, const char *slug, int version,
	    struct tr_version_state *out, struct tr_err *err);

/* Whether principal p may see slug@version (0 = latest): *yes gets
 * tr_access_may_see of its status and owner.  TR_ENOTFOUND as
 * tr_db_load_version. */
int	tr_db_may_see_version(struct tr_db *db, const struct tr_principal *p,
	    const char *slug, int version, int *yes, struct tr_err *err);

/* ---- search: the catalog's product listing (db/search.c) ---- */

#define TR_SEARCH_LIMIT_DEFAULT	20
#define TR_SEARCH_LIMIT_MAX	100	/* rows per page */
#define TR_SEARCH_OFFSET_MAX	1000000L
#define TR_SEARCH_TEXT_MAX	200	/* bytes of the query text */
#define TR_SEARCH_SUM_COLS	14	/* = TR_SUM_N (qa/summary.h) */

/* What to look for; every field is optional.  Strings NULL or "" match
 * anything; a bound that is NaN is absent. */
struct tr_search {
	const char	*text;		/* in slug, name or manufacturer name,
					 * case-insensitive (ASCII), as a
					 * substring: % and _ are literal */
	const char	*manufacturer;	/* slug, exact */
	const char	*type;		/* product type, exact */
	double		 t0_min, t0_max;	/* T(0), of the latest QA run */
	double		 tdd_min, tdd_max;	/* T_dd, likewise */
	const char	*qa;		/* verdict of the latest QA run:
					 * pass, warn, fail, not-applicable,
					 * or "none" (never checked) */
	/* The BSDF XML summary (qa/summary.h, TR_SUM_N columns): a range
	 * per column, NaN absent; products without that figure do not
	 * match a range on it. */
	double		 sum_min[TR_SEARCH_SUM_COLS];
	double		 sum_max[TR_SEARCH_SUM_COLS];
	const char	*sort;		/* NULL or "": by slug; else one of
					 * slug, name, manufacturer, type,
					 * t0, tdd, qa, created or a summary
					 * column name ("t_vis_front"), a
					 * leading '-' for descending;
					 * unknown values fail with
					 * TR_EUSAGE */
	long		 limit;		/* 0: TR_SEARCH_LIMIT_DEFAULT */
	long		 offset;
};

/* Fill q with "everything, first page". */
void	tr_search_init(struct tr_search *q);

/* One product as the catalog lists it: its latest version that the
 * principal may see. */
struct tr_search_row {
	char	*slug;
	char	*manufacturer;		/* slug */
	char	*manufacturer_name;
	char	*name;
	char	*type;
	int	 version;
	char	*status;
	char	*created_at;
	char	*qa_verdict;		/* NULL: never checked */
	double	 t0, tdd;		/* NaN when unknown */
	double	 sum[TR_SEARCH_SUM_COLS];	/* the BSDF XML summary,
						 * NaN when unknown */
	int	 n_versions;		/* versions the principal may see */
};

struct tr_search_result {
	long			 total;	/* matches, over every page */
	size_t			 n;
	struct tr_search_row	*rows;
};

/* Products matching q that p may see (tr_access_may_see: anonymous
 * readers see published and withdrawn versions only; a product with no
 * visible version is not listed), by slug, q->limit from q->offset.
 * Every value is a bound parameter.  TR_EUSAGE for a limit outside
 * 1..TR_SEARCH_LIMIT_MAX, a negative or too large offset, a text above
 * TR_SEARCH_TEXT_MAX, a bound outside 0..1, min > max, an unknown QA
 * verdict or sort key, naming the field.  Rows come in q->sort's order
 * (unknown values last), then by slug.  Release *out with tr_search_result_release
 * whatever the return value. */
int	tr_db_search_products(struct tr_db *db, const struct tr_search *q,
	    const struct tr_principal *p, struct tr_search_result *out,
	    struct tr_err *err);
void	tr_search_result_release(struct tr_search_result *r);

/* ---- migrate-to: copy a registry into PostgreSQL (db/migrate_to.c) ---- */

/* Copy every table of the SQLite registry src (but schema_migration)
 * into the PostgreSQL registry dst, whose schema must be current and
 * which must be empty (TR_EEXISTS otherwise), in one dst transaction:
 * parents first, rows in id order, with the triggers off
 * (session_replication_role = replica: TR_EPERM unless a superuser),
 * then each identity sequence set to max(id).  progress (may be NULL)
 * is called after each table with its row count.  On error nothing is
 * stored. */
int	tr_db_copy_to(struct tr_db *src, struct tr_db *dst,
	    void (*progress)(const char *table, long rows, void *arg),
	    void *arg, struct tr_err *err);

/* SHA-256 (hex) of every row of table in db, in id order, each value as
 * a type tag, its length and its bytes (integers in decimal, reals as
 * %.17g), so that equal data hash equal on either engine.  The columns
 * are those of the table in the SQLite registry schema_src (may be db).
 * *rows gets the row count. */
int	tr_db_table_hash(struct tr_db *db, struct tr_db *schema_src,
	    const char *table, char hex[65], long *rows, struct tr_err *err);

/* One table compared by tr_db_compare_to; strings borrowed for the
 * call. */
struct tr_table_cmp {
	const char	*table;
	long		 src_rows, dst_rows;
	const char	*src_sha256, *dst_sha256;
	int		 ok;		/* rows and hashes equal */
};

/* Hash every table of tr_db_copy_to in the SQLite registry src and in
 * dst; cb (may be NULL) is called per table and *n_bad (may be NULL)
 * gets how many differ.  Returns 0 even when some differ; negative on
 * an engine error. */
int	tr_db_compare_to(struct tr_db *src, struct tr_db *dst,
	    void (*cb)(const struct tr_table_cmp *c, void *arg), void *arg,
	    long *n_bad, struct tr_err *err);

#endif
