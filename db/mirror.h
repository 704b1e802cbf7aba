/* mirror.h - exports copied from other registries with their signatures
 * (schema 0007; db/mirror.c; 'transreg mirror pull', docs/trust.md).
 * The caller verifies every signature and hash before storing; these
 * functions store and find what was verified. */
#ifndef TR_DB_MIRROR_H
#define TR_DB_MIRROR_H

#include <stddef.h>

#include "common/buf.h"
#include "common/err.h"
#include "common/sign.h"
#include "db/db.h"
#include "db/keys.h"

#define TR_MIRROR_MAX_BYTES	(256UL << 20)	/* an export, as export.h */

/* One verified export of product@version in format. */
struct tr_db_mirror_rec {
	const char	*product;
	int		 version;
	const char	*format;
	const char	*file_name;
	const char	*media_type;
	const void	*body;
	size_t		 len;
	const char	*sha256;
	const char	*signature;	/* the .minisig text */
	const char	*key_id;
};

/* The keys trusted for origin (key_id, public_key, valid_from = when it
 * was first trusted); *out malloc'ed, free it. */
int	tr_db_mirror_keys(struct tr_db *db, const char *origin,
	    struct tr_db_key **out, size_t *n, struct tr_err *err);

/* A trusted key of any origin by its key id, with that origin (the
 * first that trusted it); TR_ENOTFOUND when none. */
int	tr_db_mirror_key_find(struct tr_db *db, const char *key_id,
	    struct tr_db_key *out, char *origin, size_t len,
	    struct tr_err *err);

/* Whether product@version has format mirrored, from any origin (*have 0
 * or 1); TR_EEXISTS if product is this registry's own. */
int	tr_db_mirror_have(struct tr_db *db, const char *origin,
	    const char *product, int version, const char *format, int *have,
	    struct tr_err *err);

/* Store the keys and the exports of one version from origin, in one
 * transaction; an export already mirrored is kept as it is.  TR_EEXISTS
 * as tr_db_mirror_have. */
int	tr_db_mirror_store(struct tr_db *db, const char *origin,
	    const struct tr_sign_pub *keys, size_t nkeys,
	    const struct tr_db_mirror_rec *recs, size_t n, struct tr_err *err);

/* A mirrored export, found by product, version and format, or by its
 * SHA-256 (product NULL); TR_ENOTFOUND when none. */
struct tr_db_mirror_file {
	char		*origin;
	char		*product;
	int		 version;
	char		*format;
	char		*file_name;
	char		*media_type;
	char		*sha256;
	char		*signature;
	char		*key_id;
	char		*fetched_at;	/* tr_db_mirror_each only */
	struct tr_buf	 body;
};
int	tr_db_mirror_get(struct tr_db *db, const char *product, int version,
	    const char *format, const char *sha256,
	    struct tr_db_mirror_file *out, struct tr_err *err);
void	tr_db_mirror_file_release(struct tr_db_mirror_file *f);

/* Every mirrored export, by product, version and format, to fn (body
 * left empty); stops at fn's first non-zero return, which it returns. */
int	tr_db_mirror_each(struct tr_db *db,
	    int (*fn)(const struct tr_db_mirror_file *f, void *arg), void *arg,
	    struct tr_err *err);

#endif
