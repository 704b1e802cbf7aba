/* app.h - the service layer: every operation of several steps that the
 * CLI (cli/) and the server (server/) share, written once here so that
 * both do the same: submit then QA, QA then store, a stored version's
 * export context, a stored version's report.  Above db/, export/ and
 * qa/ (it only calls them), below cli/ and server/; no I/O of its own
 * but what those layers do.  docs/development.md has the layering. */
#ifndef TR_APP_APP_H
#define TR_APP_APP_H

#include <jansson.h>

#include "common/err.h"
#include "common/hash.h"
#include "common/model.h"
#include "db/cache.h"
#include "db/db.h"
#include "export/export.h"
#include "export/report.h"
#include "qa/qa.h"

/* --- QA (app/qa.c) --------------------------------------------------- */

/* Run every QA check on sub under prof (NULL: the defaults) into *run
 * (the caller releases it with tr_qa_run_release whatever the return
 * value) and store the run for slug@version under the profile label,
 * audited as actor (tr_db_qa_store).  Returns 0 or a TR_E* code. */
int	tr_app_qa_store(struct tr_db *db, const struct tr_submission *sub,
	    const struct tr_qa_profile *prof, const char *label,
	    const char *slug, int version, const char *actor,
	    struct tr_qa_run *run, struct tr_err *err);

/* --- audit (app/audit.c) --------------------------------------------- */

#define TR_APP_AUDIT_THREADS_MAX	64

/* Called by tr_app_audit for each version in refs order, once its run
 * is stored: i is its index in refs, run is borrowed for the call.  A
 * negative return (a TR_E* code, err filled in) stops the audit. */
typedef int (*tr_app_audit_row_fn)(void *arg, size_t i,
    const struct tr_version_ref *ref, const struct tr_qa_run *run,
    struct tr_err *err);

/* The number of online processors, 1..TR_APP_AUDIT_THREADS_MAX: the
 * default thread count of an audit. */
int	tr_app_audit_threads_default(void);

/* Re-check refs[0..n): load each version, run every QA check on its
 * stored samples under prof (NULL: the defaults), store the run under
 * label as actor (tr_app_qa_store), then call row (may be NULL).  With
 * threads > 1 (capped at TR_APP_AUDIT_THREADS_MAX) that many threads run
 * the checks while the calling thread loads and stores, at most
 * 2 x threads versions in memory; the runs are stored and the rows
 * called in refs order, and every number is the same as with threads
 * == 1 (one version at a time).  Stops at the first error: the versions
 * before it are stored, none after.  Returns 0 or a TR_E* code. */
int	tr_app_audit(struct tr_db *db, const struct tr_version_ref *refs,
	    size_t n, const struct tr_qa_profile *prof, const char *label,
	    const char *actor, int threads, tr_app_audit_row_fn row,
	    void *arg, struct tr_err *err);

/* The QA run that follows every submission, whoever submits (CLI or
 * server): the default profile, labelled "default", stored for
 * sub->product_slug@version.  *run as above. */
int	tr_app_qa_after_submit(struct tr_db *db,
	    const struct tr_submission *sub, int version, const char *actor,
	    struct tr_qa_run *run, struct tr_err *err);

/* Submit then QA: store sub as who (tr_db_submit_as; its version in
 * *version) and, when qa is nonzero, run the default QA and store it
 * (tr_app_qa_after_submit, audited as actor) into *run, which the caller
 * releases with tr_qa_run_release whatever the return value.  Returns a
 * TR_E* code with err filled in when nothing was stored; else 0, with
 * qa_err->code nonzero when the version is stored but its QA run failed
 * (it can be redone with 'transreg check'). */
int	tr_app_submit(struct tr_db *db, const struct tr_submission *sub,
	    const struct tr_principal *who, const char *actor, int qa,
	    int *version, struct tr_qa_run *run, struct tr_err *qa_err,
	    struct tr_err *err);
/* The same, dropping the raw files' bytes once they are stored and
 * before the QA run (which reads none of them): the raw file list keeps
 * each path, size and hash, data becomes NULL.  For a caller that needs
 * no raw byte afterwards (the CLI), so that a large submission's peak
 * memory does not hold the files and the QA's arrays at once.  A
 * submission of at most TR_APP_QA_OVERLAP_BYTES raw bytes is checked on
 * a second thread while this one stores it (the same run, stored after
 * the submission as before; docs/performance.md). */
#define TR_APP_QA_OVERLAP_BYTES	(8u << 20)
int	tr_app_submit_drop_raw(struct tr_db *db, struct tr_submission *sub,
	    const struct tr_principal *who, const char *actor, int qa,
	    int *version, struct tr_qa_run *run, struct tr_err *qa_err,
	    struct tr_err *err);

/* --- a stored version (app/version.c) -------------------------------- */

/* The export context of version v of product slug, as every export
 * writes it (CLI and server downloads alike): the default QA profile's
 * run over v's data into *run (stored nowhere; the caller releases it
 * with tr_qa_run_release whatever the return value), and *ec pointing
 * at v, slug and *run, with flags (TR_EXPORT_* of export/export.h).
 * Returns 0 or a TR_E* code. */
int	tr_app_export_ctx(const struct tr_version *v, const char *slug,
	    int flags, struct tr_qa_run *run, struct tr_export_ctx *ec,
	    struct tr_err *err);
/* The same for the n formats fmt only: the QA run holds what they read
 * (the union of their qa_need, tr_qa_run_some), so that a writer that
 * reads one rule's verdict does not wait for every check.  The context
 * is for those formats only. */
int	tr_app_export_ctx_for(const struct tr_version *v, const char *slug,
	    int flags, const struct tr_export_format *const *fmt, size_t n,
	    struct tr_qa_run *run, struct tr_export_ctx *ec,
	    struct tr_err *err);
/* The same, taking the verdicts from the version's latest stored QA run
 * instead of running the checks, when the formats read nothing but
 * verdicts (no derived quantity) and that run is this build's: the
 * default profile with today's default parameters, ruleset
 * TR_QA_RULESET_VERSION, and each verdict read of a rule at today's
 * version.  Otherwise (no such run, a read or parse failure of it) the
 * checks run as in tr_app_export_ctx_for.  *run then holds the verdicts
 * and the default profile only. */
int	tr_app_export_ctx_stored(struct tr_db *db, const struct tr_version *v,
	    const char *slug, int flags,
	    const struct tr_export_format *const *fmt, size_t n,
	    struct tr_qa_run *run, struct tr_export_ctx *ec,
	    struct tr_err *err);

/* The report of version v of product slug under prof (NULL: the
 * defaults) labelled label: its QA run (stored nowhere: a report is a
 * view) and the report itself, written into dir (tr_report_write, wrote
 * called per file) or built in memory with its plots
 * (tr_report_build_maps); per_incidence_scale and, for the build,
 * no_images (the maps named but not encoded) as in struct
 * tr_report_info.  Returns 0 or a TR_E* code. */
int	tr_app_report_write(const char *dir, const struct tr_version *v,
	    const char *slug, const struct tr_qa_profile *prof,
	    const char *label, int per_incidence_scale,
	    void (*wrote)(const char *path, void *arg), void *arg,
	    struct tr_err *err);
int	tr_app_report_build(struct tr_export_out *out,
	    struct tr_report_map **maps, size_t *n_maps,
	    const struct tr_version *v, const char *slug,
	    const struct tr_qa_profile *prof, const char *label,
	    int per_incidence_scale, int no_images, struct tr_err *err);

/* --- exports, made once and kept (app/export.c) ---------------------- */

/* An exporter makes a version's exports through the registry's export
 * cache (schema 0013): an export made before from the same inputs is
 * read back (checked against its SHA-256) instead of being made again,
 * and one made is kept.  The key holds every input the bytes depend on
 * (app/export.c says which: the version, its status, its latest QA run,
 * the signing key, the format and variant, this build, the image
 * plugin), so a stale entry is never served.  TR_APP_EXPORT_NOCACHE
 * makes every export afresh and keeps nothing ('transreg export
 * --no-cache', TRANSREG_EXPORT_CACHE=off). */
enum tr_app_export_opts {
	TR_APP_EXPORT_NOCACHE = 1 << 0,
	TR_APP_EXPORT_NOKEEP = 1 << 1	/* read kept exports, keep none
					 * (a read-only registry) */
};
struct tr_app_export_stats {
	unsigned	kept;		/* outputs read from the cache */
	unsigned	made;		/* outputs made (nested ones too) */
	unsigned	put_failed;	/* made but not kept (a write error) */
};
struct tr_app_exporter;			/* opaque */

/* Begin exporting version v of product slug (borrowed: it outlives the
 * exporter), loaded with load_flags (TR_DB_LOAD_HEAD is enough: the body
 * is loaded here only when an export must be made), for the n formats
 * fmt (what the QA run reads, as in tr_app_export_ctx_stored) with flags
 * (TR_EXPORT_*) and opts.  *out is freed with tr_app_exporter_free.
 * Returns 0 or a TR_E* code. */
int	tr_app_exporter_open(struct tr_app_exporter **out, struct tr_db *db,
	    const struct tr_version *v, int load_flags, const char *slug,
	    int flags, const struct tr_export_format *const *fmt, size_t n,
	    int opts, struct tr_err *err);
/* A server worker's memo of the last versions it keyed downloads of
 * (up to TR_APP_KEY_MEMO_VERSIONS, the least recently used replaced):
 * for each, its head and the key's other inputs as the registry held
 * them at the last call (db/cache.h, struct tr_db_key_row: one
 * statement), the image plugin's identity generation, the hash of all
 * of them (the key's base) and the last keys made from it per format
 * and flags.  tr_app_key_memo_get reads the row again and compares it,
 * column by column, with that version's last one (and the plugin's
 * generation with the last one): when nothing changed, nothing is
 * allocated or hashed and the keys are the ones made before.
 * Initialised by tr_app_key_memo_init, freed by
 * tr_app_key_memo_release; one caller at a time. */
#define TR_APP_KEY_MEMO_KEYS		8
#define TR_APP_KEY_MEMO_VERSIONS	4
struct tr_app_key_ver {
	struct tr_db_key_row	 kr;
	unsigned long		 plugin_gen;
	struct tr_sha256	 base;
	int			 valid;
	unsigned long		 used;		/* the memo's tick */
	struct {
		const struct tr_export_format *fmt;
		int		 flags;
		char		 hex[TR_SHA256_HEX];
	}			 key[TR_APP_KEY_MEMO_KEYS];
	size_t			 n_key, next_key;
};
struct tr_app_key_memo {
	struct tr_app_key_ver	 ver[TR_APP_KEY_MEMO_VERSIONS];
	size_t			 cur;		/* of the last get */
	unsigned long		 tick;
	/* How often a base was made again (the inputs had changed, or the
	 * version was not held) and how often the memo held it (for tests
	 * and profiles). */
	unsigned long		 n_made, n_same;
};
void	tr_app_key_memo_init(struct tr_app_key_memo *m);
void	tr_app_key_memo_release(struct tr_app_key_memo *m);
/* Read slug@version's head and the key's inputs into m (above); *head
 * is the head (borrowed from m until the next call).  0, TR_ENOTFOUND,
 * or a TR_E* code. */
int	tr_app_key_memo_get(struct tr_app_key_memo *m, struct tr_db *db,
	    const char *slug, int version, const struct tr_version **head,
	    struct tr_err *err);
/* The export cache's key (64 hex digits) of format fmt with flags of
 * the version of m's last get: what tr_app_exporter_key of an exporter of that version
 * gives. */
void	tr_app_key_memo_key(struct tr_app_key_memo *m,
	    const struct tr_export_format *fmt, int flags,
	    char hex[TR_SHA256_HEX]);
/* tr_app_exporter_open of the version of m's last get (its head, loaded with
 * TR_DB_LOAD_HEAD, borrowed from m: m is not to be read again before
 * the exporter is freed), with the key's base taken from m instead of
 * read and made again. */
int	tr_app_exporter_open_memo(struct tr_app_exporter **out,
	    struct tr_db *db, struct tr_app_key_memo *m, const char *slug,
	    int flags, const struct tr_export_format *const *fmt, size_t n,
	    int opts, struct tr_err *err);
/* Format fmt (one of those given to open) into *out (release it with
 * tr_export_out_release whatever the return value): kept bytes when the
 * cache has them, else made (the context made once, on the first miss)
 * and kept.  Returns what tr_export_run would. */
int	tr_app_exporter_run(struct tr_app_exporter *x,
	    const struct tr_export_format *fmt, struct tr_export_out *out,
	    struct tr_err *err);
/* The key (64 hex digits) format fmt with the exporter's flags is kept
 * under in the export cache, whether the cache is on or off: it names
 * every input of the bytes, so the server keys its workers' downloads
 * by it too. */
void	tr_app_exporter_key(const struct tr_app_exporter *x,
	    const struct tr_export_format *fmt, char hex[TR_SHA256_HEX]);
const struct tr_app_export_stats *tr_app_exporter_stats(
	    const struct tr_app_exporter *x);
void	tr_app_exporter_free(struct tr_app_exporter *x);	/* NULL: no-op */

/* Make every format's nominal export of slug@version (0 = latest) and
 * keep it in the export cache, so that the first download is read back
 * instead of made: 'transreg review approve' and the server's review
 * route call it once the version is published, 'transreg export
 * --warm' for a registry or product after an upgrade (a new build
 * invalidates every key).  TR_APP_WARM_VARIANTS adds the -1/+1 sigma
 * variants of the formats that have them.  cb (may be NULL) is told of
 * each format and variant: TR_APP_WARM_KEPT (kept already), _MADE (made
 * and kept), _NOT_KEPT (made, but keeping it failed), _FAILED (e says
 * why); *st (zeroed by the caller) counts them.  A format that fails
 * does not stop the others.  Returns 0, or a TR_E* code when the
 * version cannot be loaded or an exporter cannot be opened. */
enum tr_app_warm_opts {
	TR_APP_WARM_VARIANTS = 1 << 8
};
enum tr_app_warm_result {
	TR_APP_WARM_KEPT,
	TR_APP_WARM_MADE,
	TR_APP_WARM_NOT_KEPT,
	TR_APP_WARM_FAILED
};
struct tr_app_warm_stats {
	unsigned	kept, made, not_kept, failed;
};
int	tr_app_export_warm(struct tr_db *db, const char *slug, int version,
	    int opts, void (*cb)(const char *slug, int version,
	    const struct tr_export_format *fmt, int flags, int result,
	    const struct tr_err *e, void *arg),
	    void *arg,
	    struct tr_app_warm_stats *st, struct tr_err *err);

/* --- the catalog's search (app/search.c) ------------------------------ */

/* One product of a search as the API lists it (docs/server.md) and
 * 'transreg list --json' prints it: identity, latest visible version,
 * QA verdict, T(0) and T_dd (null when unknown), the versions the caller
 * may see, url when not NULL, and the BSDF XML summary columns it has.
 * NULL when out of memory. */
json_t	*tr_app_search_row_json(const struct tr_search_row *w,
	    const char *url);

/* --- several versions side by side (app/compare.c) ------------------- */

/* What 'transreg compare' and the catalog's compare page show of one
 * version: its T_dh(theta_in) curve (the sphere's when it has one, else
 * the goniophotometer's; source says which, NULL when neither), T(0),
 * T_dd and R_dh (NaN when unknown) and the verdict, all from a QA run
 * under the default profile.  name, type, status and verdict are
 * borrowed (from the version, which must outlive the item). */
#define TR_APP_COMPARE_MAX	8	/* versions on one comparison */
struct tr_app_cmp_item {
	char		 label[160];	/* slug@version */
	const char	*name, *type, *status, *verdict, *source;
	size_t		 n;
	double		*theta_deg, *value;	/* owned */
	double		 t0, tdd, rdh;
};

/* Fill it from version v of product slug.  Returns 0 or a TR_E* code;
 * release it with tr_app_compare_item_release either way. */
int	tr_app_compare_item(const struct tr_version *v, const char *slug,
	    struct tr_app_cmp_item *it, struct tr_err *err);
void	tr_app_compare_item_release(struct tr_app_cmp_item *it);

/* The product page's numbers of slug@version (T(0), T_dd, R_dh and the
 * verdict; no curve) from its latest stored QA run, when that run is
 * this build's (the default profile with today's default parameters,
 * ruleset TR_QA_RULESET_VERSION, every rule at today's version) and
 * each number, rounded to decimals places, is the one the unrounded
 * value gives: what tr_app_compare_item gives them, without running the
 * checks.  Returns 1 with it filled in (verdict static, nothing to
 * release), or 0 when the checks must run instead (no such run, a read
 * or parse failure of it, a number too close to a rounding boundary). */
int	tr_app_page_numbers_stored(struct tr_db *db, const char *slug,
	    int version, int decimals, struct tr_app_cmp_item *it);

/* The union of the n items' angles, increasing, each once, into *theta
 * (malloc'ed, the caller frees) and *n_theta.  0 or TR_ENOMEM. */
int	tr_app_compare_angles(const struct tr_app_cmp_item *it, size_t n,
	    double **theta, size_t *n_theta, struct tr_err *err);

/* it's value at exactly theta_deg, or NaN when it has none there. */
double	tr_app_compare_at(const struct tr_app_cmp_item *it, double theta_deg);

#endif
