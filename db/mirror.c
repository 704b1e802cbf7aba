/* mirror.c - mirrored exports and the keys trusted for them (mirror.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db/db_int.h"
#include "db/mirror.h"

int
tr_db_mirror_keys(struct tr_db *db, const char *origin,
    struct tr_db_key **out, size_t *n, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_db_key *v = NULL, *nv;
	size_t cap = 0;
	const char *s;
	int rc;

	*out = NULL;
	*n = 0;
	if ((rc = tr_db__prepare(db, "SELECT key_id, public_key, trusted_at "
	    "FROM mirror_key WHERE origin = ? ORDER BY id", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "t", origin)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		if (*n == cap) {
			cap = cap ? cap * 2 : 4;
			if ((nv = realloc(v, cap * sizeof(*v))) == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				break;
			}
			v = nv;
		}
		memset(&v[*n], 0, sizeof(v[*n]));
		s = db->eng->column_text(st, 0);
		snprintf(v[*n].key_id, sizeof(v[*n].key_id), "%s", s ? s : "");
		s = db->eng->column_text(st, 1);
		snprintf(v[*n].public_key, sizeof(v[*n].public_key), "%s",
		    s ? s : "");
		s = db->eng->column_text(st, 2);
		snprintf(v[*n].valid_from, sizeof(v[*n].valid_from), "%s",
		    s ? s : "");
		(*n)++;
	}
done:
	tr_db__finalize(db, st);
	if (rc < 0) {
		free(v);
		*n = 0;
		return rc;
	}
	*out = v;
	return 0;
}

int
tr_db_mirror_key_find(struct tr_db *db, const char *key_id,
    struct tr_db_key *out, char *origin, size_t len, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	const char *s;
	int rc;

	memset(out, 0, sizeof(*out));
	if ((rc = tr_db__prepare(db, "SELECT key_id, public_key, trusted_at, "
	    "origin FROM mirror_key WHERE key_id = ? ORDER BY id LIMIT 1", &st,
	    err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "t", key_id)) < 0 ||
	    (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 0) {
		rc = tr_err_set(err, TR_ENOTFOUND, "key %.20s is not trusted "
		    "for any mirrored registry", key_id);
		goto done;
	}
	s = db->eng->column_text(st, 0);
	snprintf(out->key_id, sizeof(out->key_id), "%s", s ? s : "");
	s = db->eng->column_text(st, 1);
	snprintf(out->public_key, sizeof(out->public_key), "%s", s ? s : "");
	s = db->eng->column_text(st, 2);
	snprintf(out->valid_from, sizeof(out->valid_from), "%s", s ? s : "");
	s = db->eng->column_text(st, 3);
	snprintf(origin, len, "%s", s ? s : "");
	rc = 0;
done:
	tr_db__finalize(db, st);
	return rc;
}

static int
owner_check(struct tr_db *db, const char *product, struct tr_err *err)
{
	int64_t own = 0;
	int rc;

	if ((rc = tr_db__run(db, err, &own, "SELECT count(*) FROM product "
	    "WHERE slug = ?", "t", product)) < 0)
		return rc;
	if (own > 0)
		return tr_err_set(err, TR_EEXISTS, "product '%s' is this "
		    "registry's own; it is not mirrored over it", product);
	return 0;
}

int
tr_db_mirror_have(struct tr_db *db, const char *origin, const char *product,
    int version, const char *format, int *have, struct tr_err *err)
{
	int64_t n = 0;
	int rc;

	(void)origin;
	*have = 0;
	if ((rc = owner_check(db, product, err)) < 0)
		return rc;
	if ((rc = tr_db__run(db, err, &n, "SELECT count(*) FROM mirror_export "
	    "WHERE product = ? AND version = ? AND format = ?", "tit", product,
	    (int64_t)version, format)) < 0)
		return rc;
	*have = n > 0;
	return 0;
}

static int
store(struct tr_db *db, const char *origin, const struct tr_sign_pub *keys,
    size_t nkeys, const struct tr_db_mirror_rec *recs, size_t n,
    struct tr_err *err)
{
	char now[32], id[TR_SIGN_ID_HEX], b64[TR_SIGN_PUB_B64];
	size_t i;
	int rc;

	tr_db__now(now);
	for (i = 0; i < nkeys; i++) {
		tr_sign_id_hex(keys[i].id, id);
		tr_sign_pub_b64(&keys[i], b64);
		if ((rc = tr_db__run(db, err, NULL, "INSERT INTO mirror_key "
		    "(origin, key_id, public_key, trusted_at) VALUES (?, ?, ?, "
		    "?) ON CONFLICT DO NOTHING", "tttt", origin, id, b64,
		    now)) < 0)
			return rc;
	}
	for (i = 0; i < n; i++) {
		if ((rc = owner_check(db, recs[i].product, err)) < 0 ||
		    (rc = tr_db__run(db, err, NULL, "INSERT INTO mirror_export "
		    "(origin, product, version, format, file_name, media_type, "
		    "body, sha256, signature, key_id, fetched_at) VALUES (?, ?, "
		    "?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT DO NOTHING",
		    "ttitttbtttt", origin, recs[i].product,
		    (int64_t)recs[i].version, recs[i].format, recs[i].file_name,
		    recs[i].media_type, recs[i].body ? recs[i].body : "",
		    recs[i].len, recs[i].sha256, recs[i].signature,
		    recs[i].key_id, now)) < 0)
			return rc;
	}
	return 0;
}

int
tr_db_mirror_store(struct tr_db *db, const char *origin,
    const struct tr_sign_pub *keys, size_t nkeys,
    const struct tr_db_mirror_rec *recs, size_t n, struct tr_err *err)
{
	int rc;

	if ((rc = db->eng->begin(db, err)) < 0)
		return rc;
	if ((rc = store(db, origin, keys, nkeys, recs, n, err)) < 0 ||
	    (rc = db->eng->commit(db, err)) < 0) {
		db->eng->rollback(db);
		return rc;
	}
	return 0;
}

void
tr_db_mirror_file_release(struct tr_db_mirror_file *f)
{
	if (f == NULL)
		return;
	free(f->origin);
	free(f->product);
	free(f->format);
	free(f->file_name);
	free(f->media_type);
	free(f->sha256);
	free(f->signature);
	free(f->key_id);
	free(f->fetched_at);
	tr_buf_release(&f->body);
	memset(f, 0, sizeof(*f));
}

int
tr_db_mirror_get(struct tr_db *db, const char *product, int version,
    const char *format, const char *sha256, struct tr_db_mirror_file *out,
    struct tr_err *err)
{
	static const char cols[] = "SELECT origin, product, version, format, "
	    "file_name, media_type, sha256, signature, key_id, body FROM "
	    "mirror_export ";
	struct tr_stmt *st = NULL;
	char sql[512];
	const void *p;
	size_t len = 0;
	int rc;

	memset(out, 0, sizeof(*out));
	tr_buf_init(&out->body, TR_MIRROR_MAX_BYTES);
	snprintf(sql, sizeof(sql), "%s%s", cols, product != NULL ?
	    "WHERE product = ? AND version = ? AND format = ?" :
	    "WHERE sha256 = ? ORDER BY id LIMIT 1");
	if ((rc = tr_db__prepare(db, sql, &st, err)) < 0)
		return rc;
	if ((rc = product != NULL ? tr_db__bind(db, st, err, "tit", product,
	    (int64_t)version, format) : tr_db__bind(db, st, err, "t",
	    sha256)) < 0 || (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 0) {
		rc = tr_err_set(err, TR_ENOTFOUND, "not mirrored");
		goto done;
	}
	out->origin = tr_db__col_dup(db, st, 0);
	out->product = tr_db__col_dup(db, st, 1);
	out->version = (int)db->eng->column_int(st, 2);
	out->format = tr_db__col_dup(db, st, 3);
	out->file_name = tr_db__col_dup(db, st, 4);
	out->media_type = tr_db__col_dup(db, st, 5);
	out->sha256 = tr_db__col_dup(db, st, 6);
	out->signature = tr_db__col_dup(db, st, 7);
	out->key_id = tr_db__col_dup(db, st, 8);
	p = db->eng->column_blob(st, 9, &len);
	if (out->origin == NULL || out->product == NULL || out->format == NULL ||
	    out->file_name == NULL || out->media_type == NULL ||
	    out->sha256 == NULL || out->signature == NULL ||
	    out->key_id == NULL || (len > 0 && (p == NULL ||
	    tr_buf_add(&out->body, p, len, err) < 0))) {
		tr_db_mirror_file_release(out);
		rc = err->code ? err->code : tr_err_set(err, TR_ENOMEM,
		    "out of memory");
		goto done;
	}
	rc = 0;
done:
	tr_db__finalize(db, st);
	return rc;
}

int
tr_db_mirror_each(struct tr_db *db,
    int (*fn)(const struct tr_db_mirror_file *f, void *arg), void *arg,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_db_mirror_file f;
	int rc, stop = 0;

	if ((rc = tr_db__prepare(db, "SELECT origin, product, version, format, "
	    "file_name, media_type, sha256, key_id, fetched_at FROM "
	    "mirror_export ORDER BY product, version, format", &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		memset(&f, 0, sizeof(f));
		f.origin = tr_db__col_dup(db, st, 0);
		f.product = tr_db__col_dup(db, st, 1);
		f.version = (int)db->eng->column_int(st, 2);
		f.format = tr_db__col_dup(db, st, 3);
		f.file_name = tr_db__col_dup(db, st, 4);
		f.media_type = tr_db__col_dup(db, st, 5);
		f.sha256 = tr_db__col_dup(db, st, 6);
		f.key_id = tr_db__col_dup(db, st, 7);
		f.fetched_at = tr_db__col_dup(db, st, 8);
		if (f.origin == NULL || f.product == NULL || f.format == NULL ||
		    f.file_name == NULL || f.media_type == NULL ||
		    f.sha256 == NULL || f.key_id == NULL ||
		    f.fetched_at == NULL) {
			tr_db_mirror_file_release(&f);
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
			break;
		}
		stop = fn(&f, arg);
		tr_db_mirror_file_release(&f);
		if (stop != 0)
			break;
	}
	tr_db__finalize(db, st);
	return rc < 0 ? rc : stop;
}
