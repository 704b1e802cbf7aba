/* release.h - signed release statements (schema 0009; db/release.c;
 * docs/trust.md, "Release statements").  When a version is published
 * with the registry's current key at hand, the publishing transaction
 * stores a statement of what was published, signed in minisign's format:
 *
 *	transreg release v1
 *	product=SLUG
 *	version=N
 *	content_sha256=HEX
 *	qa_verdict=pass|warn|fail|none
 *	qa_override=yes|no
 *	reviewer=LABEL
 *	published_at=YYYY-MM-DDTHH:MM:SSZ
 *	audit_head=ID HEX
 *	key_id=KEYID
 *	export=FORMAT FILE SHA256	(one line per export recorded then)
 *
 * each line ending in '\n'.  A value's bytes outside [A-Za-z0-9._~:@/+-]
 * are written as %XX (upper-case hex), so no value holds a space or a
 * new line.  audit_head is the publishing entry of the audit log and
 * its chain hash, which anchors the chain up to that entry.  The
 * signature's trusted comment is "transreg release product=SLUG
 * version=N sha256=HEX", HEX the statement's SHA-256. */
#ifndef TR_DB_RELEASE_H
#define TR_DB_RELEASE_H

#include <stdint.h>

#include "common/err.h"
#include "common/sign.h"
#include "db/db.h"

/* Inside db/: build, sign with k and store the statement of version vid
 * (slug@version) just published (the caller's transaction; the audit
 * entry of the publishing already written).  TR_EPERM if k is not the
 * registry's current key. */
int	tr_db__release_make(struct tr_db *db, const struct tr_sign_key *k,
	    int64_t vid, const char *slug, int version, const char *verdict,
	    int overridden, const char *reviewer, const char *now,
	    struct tr_err *err);

struct tr_db_release {
	char	*statement;		/* the text signed */
	char	*signature;		/* its .minisig */
	char	 key_id[TR_SIGN_ID_HEX];
	char	 created_at[32];
};

/* The statement of slug@version: TR_ENOTFOUND when it has none.
 * Release with tr_db_release_free. */
int	tr_db_release_get(struct tr_db *db, const char *slug, int version,
	    struct tr_db_release *out, struct tr_err *err);
void	tr_db_release_free(struct tr_db_release *r);

/* Check a statement: its signature by the registry key it names
 * (current or retired), the trusted comment's hash, that it names
 * slug@version (slug NULL: any), that content_sha256 is the stored
 * version's, and that audit_head is the hash the audit log holds for
 * that entry.  0, or TR_EVERIFY with what failed in err. */
int	tr_db_release_check(struct tr_db *db, const struct tr_db_release *r,
	    const char *slug, int version, struct tr_err *err);

/* Every stored statement, oldest first, checked as above: cb gets the
 * product, version and 0 or the failure; *n_bad counts failures. */
int	tr_db_release_check_all(struct tr_db *db,
	    void (*cb)(const char *slug, int version, const struct tr_err *e,
	    void *arg), void *arg, long *n_checked, long *n_bad,
	    struct tr_err *err);

#endif
