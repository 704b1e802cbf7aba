/* keys.c - the registry's public signing keys (keys.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db/db_int.h"
#include "db/keys.h"

#define KEY_COLS "key_id, public_key, valid_from, " \
	"coalesce(valid_until, ''), created_by"

static void
copy_col(struct tr_db *db, struct tr_stmt *st, int i, char *buf, size_t len)
{
	const char *s = db->eng->column_text(st, i);

	snprintf(buf, len, "%s", s ? s : "");
}

static void
row(struct tr_db *db, struct tr_stmt *st, struct tr_db_key *k)
{
	copy_col(db, st, 0, k->key_id, sizeof(k->key_id));
	copy_col(db, st, 1, k->public_key, sizeof(k->public_key));
	copy_col(db, st, 2, k->valid_from, sizeof(k->valid_from));
	copy_col(db, st, 3, k->valid_until, sizeof(k->valid_until));
	copy_col(db, st, 4, k->created_by, sizeof(k->created_by));
}

/* One key by a query with at most one text argument (NULL: none). */
static int
one(struct tr_db *db, const char *sql, const char *arg,
    struct tr_db_key *out, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	memset(out, 0, sizeof(*out));
	if ((rc = tr_db__prepare(db, sql, &st, err)) < 0)
		return rc;
	if ((arg != NULL && (rc = tr_db__bind(db, st, err, "t", arg)) < 0) ||
	    (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 0) {
		rc = arg ? tr_err_set(err, TR_ENOTFOUND, "key %.20s is not "
		    "one of this registry's signing keys", arg) :
		    tr_err_set(err, TR_ENOTFOUND, "this registry has no "
		    "signing key; see 'transreg key init'");
		goto done;
	}
	row(db, st, out);
	rc = 0;
done:
	tr_db__finalize(db, st);
	return rc;
}

int
tr_db_key_current(struct tr_db *db, struct tr_db_key *out,
    struct tr_err *err)
{
	return one(db, "SELECT " KEY_COLS " FROM signing_key WHERE "
	    "valid_until IS NULL", NULL, out, err);
}

int
tr_db_key_find(struct tr_db *db, const char *key_id, struct tr_db_key *out,
    struct tr_err *err)
{
	return one(db, "SELECT " KEY_COLS " FROM signing_key WHERE key_id = ?",
	    key_id, out, err);
}

static int
add(struct tr_db *db, const struct tr_sign_pub *p, int rotate,
    const char *actor, struct tr_err *err)
{
	struct tr_db_key cur;
	struct tr_err e2 = TR_ERR_INIT;
	char now[32], hex[TR_SIGN_ID_HEX], b64[TR_SIGN_PUB_B64];
	int rc;

	rc = tr_db_key_current(db, &cur, &e2);
	if (rc < 0 && rc != TR_ENOTFOUND) {
		*err = e2;
		return rc;
	}
	if (rc == 0 && !rotate)
		return tr_err_set(err, TR_EEXISTS, "this registry already has "
		    "a signing key (%s); 'transreg key rotate' replaces it",
		    cur.key_id);
	if (rc == TR_ENOTFOUND && rotate)
		return tr_err_set(err, TR_ENOTFOUND, "this registry has no "
		    "signing key to rotate; see 'transreg key init'");
	tr_db__now(now);
	tr_sign_id_hex(p->id, hex);
	tr_sign_pub_b64(p, b64);
	if (rc == 0 && (rc = tr_db__run(db, err, NULL, "UPDATE signing_key SET "
	    "valid_until = ? WHERE key_id = ? AND valid_until IS NULL", "tt",
	    now, cur.key_id)) < 0)
		return rc;
	if ((rc = tr_db__run(db, err, NULL, "INSERT INTO signing_key (key_id, "
	    "public_key, valid_from, created_by) VALUES (?, ?, ?, ?)", "tttt",
	    hex, b64, now, actor)) < 0)
		return rc;
	return tr_db__audit(db, now, actor, "key", hex, rotate ? "rotate" :
	    "init", err);
}

int
tr_db_key_add(struct tr_db *db, const struct tr_sign_pub *p, int rotate,
    const char *actor, struct tr_err *err)
{
	int rc;

	if ((rc = db->eng->begin(db, err)) < 0)
		return rc;
	if ((rc = add(db, p, rotate, actor, err)) < 0 ||
	    (rc = db->eng->commit(db, err)) < 0) {
		db->eng->rollback(db);
		return rc;
	}
	return 0;
}

int
tr_db_key_list(struct tr_db *db, struct tr_db_key **out, size_t *n,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_db_key *v = NULL, *nv;
	size_t cap = 0;
	int rc;

	*out = NULL;
	*n = 0;
	if ((rc = tr_db__prepare(db, "SELECT " KEY_COLS " FROM signing_key "
	    "ORDER BY id", &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		if (*n == cap) {
			cap = cap ? cap * 2 : 4;
			if ((nv = realloc(v, cap * sizeof(*v))) == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				break;
			}
			v = nv;
		}
		row(db, st, &v[(*n)++]);
	}
	tr_db__finalize(db, st);
	if (rc < 0) {
		free(v);
		*n = 0;
		return rc;
	}
	*out = v;
	return 0;
}
