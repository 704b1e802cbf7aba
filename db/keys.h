/* keys.h - the registry's public signing keys and their validity
 * (schema 0006; db/keys.c).  The secret keys are never stored here. */
#ifndef TR_DB_KEYS_H
#define TR_DB_KEYS_H

#include <stddef.h>

#include "common/err.h"
#include "common/sign.h"
#include "db/db.h"

struct tr_db_key {
	char	key_id[TR_SIGN_ID_HEX];		/* as minisign prints it */
	char	public_key[TR_SIGN_PUB_B64];	/* minisign's base64 line */
	char	valid_from[32];
	char	valid_until[32];		/* "" while current */
	char	created_by[128];
};

/* Add p as the current key, valid from now, audited as "key".  Without
 * rotate, TR_EEXISTS if the registry has a current key; with rotate,
 * TR_ENOTFOUND if it has none, else that key is retired (valid until
 * now) in the same transaction. */
int	tr_db_key_add(struct tr_db *db, const struct tr_sign_pub *p,
	    int rotate, const char *actor, struct tr_err *err);

/* The current key (TR_ENOTFOUND: none); the key of key_id, current or
 * retired (TR_ENOTFOUND: not this registry's). */
int	tr_db_key_current(struct tr_db *db, struct tr_db_key *out,
	    struct tr_err *err);
int	tr_db_key_find(struct tr_db *db, const char *key_id,
	    struct tr_db_key *out, struct tr_err *err);

/* Every key, oldest first; *out is malloc'ed (free it), *n its count. */
int	tr_db_key_list(struct tr_db *db, struct tr_db_key **out, size_t *n,
	    struct tr_err *err);

#endif
