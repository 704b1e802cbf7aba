/* cache.h - the exports made so far (schema 0013, table export_cache):
 * bytes kept under a key that names everything they depend on, so that
 * an export is made once.  The key is the caller's (app/export.c makes
 * it); this layer only stores, finds and checks the bytes. */
#ifndef TR_DB_CACHE_H
#define TR_DB_CACHE_H

#include <stddef.h>
#include <stdint.h>

#include "common/buf.h"
#include "common/err.h"
#include "db/db.h"

#define TR_DB_CACHE_MAX_FILES	256	/* per entry */

/* One file of an entry.  From tr_db_export_cache_get, body is owned
 * (tr_db_cache_files_release); to tr_db_export_cache_put, borrowed. */
struct tr_db_cache_file {
	char		 name[160];
	char		 media_type[64];
	struct tr_buf	 body;
};

/* What an entry is of, besides its files. */
struct tr_db_cache_entry {
	const char	*key;		/* 64 hex digits */
	int64_t		 version_id;
	const char	*format;
	int		 format_version;
	int		 variant;	/* TR_EXPORT_* flags */
	const char	*tool_version;
};

/* The n_files files kept under key, into files[0..*n-1] (room for
 * TR_DB_CACHE_MAX_FILES; release them with tr_db_cache_files_release
 * whatever the return value).  TR_ENOTFOUND when nothing is kept under
 * key, or when what is kept is incomplete or a body does not match its
 * SHA-256 (then it is not served: the caller makes the export again);
 * else 0 or another TR_E* code. */
int	tr_db_export_cache_get(struct tr_db *db, const char *key,
	    struct tr_db_cache_file *files, size_t *n, struct tr_err *err);
void	tr_db_cache_files_release(struct tr_db_cache_file *files, size_t n);

/* Keep the n files under e->key (one transaction), replacing any entry
 * of the same version, format and variant under another key (it is
 * stale: one of its inputs has changed) and any under the same key (an
 * incomplete or corrupt one, or the same bytes kept by another process
 * meanwhile).  0 or a TR_E* code. */
int	tr_db_export_cache_put(struct tr_db *db,
	    const struct tr_db_cache_entry *e,
	    const struct tr_db_cache_file *files, size_t n,
	    struct tr_err *err);

/* What else an export depends on, as the registry holds it now: the
 * schema version applied, the id of version_id's latest QA run (0 when
 * none) and the current signing key's id ("none" when there is none). */
struct tr_db_cache_inputs {
	int		 schema_version;
	int64_t		 qa_run_id;
	char		 key_id[32];
};
int	tr_db_export_cache_inputs(struct tr_db *db, int64_t version_id,
	    struct tr_db_cache_inputs *in, struct tr_err *err);

/* The head of slug@version (0: the latest) and the inputs above, read
 * together in one statement (a server's download asks on every
 * request), kept in k from one call to the next: row holds the last
 * row's columns as they were compared (each column's type, then its
 * bytes: integers and reals as their bits, text as its length and
 * bytes), head is that row's version head as tr_db_load_version with
 * TR_DB_LOAD_HEAD | TR_DB_LOAD_NO_VERSIONS gives it (owned by k), in
 * the inputs.  When the row read is byte for byte k's, nothing is
 * allocated or copied and *changed is 0; else k holds the new row and
 * *changed is 1.  0, TR_ENOTFOUND (no such product or version; k keeps
 * its last row) or a TR_E* code (k emptied).  k is initialised by
 * tr_db_key_row_init and released by tr_db_key_row_release. */
struct tr_db_key_row {
	struct tr_buf		 row;
	struct tr_version	*head;		/* NULL before the first */
	struct tr_db_cache_inputs in;
};
void	tr_db_key_row_init(struct tr_db_key_row *k);
void	tr_db_key_row_release(struct tr_db_key_row *k);
int	tr_db_export_key_row(struct tr_db *db, const char *slug, int version,
	    struct tr_db_key_row *k, int *changed, struct tr_err *err);

#endif
