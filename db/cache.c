/* cache.c - the exports made so far (schema 0013; db/cache.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/hash.h"
#include "db/cache.h"
#include "db/db_int.h"
#include "db/keys.h"

void
tr_db_cache_files_release(struct tr_db_cache_file *files, size_t n)
{
	size_t i;

	for (i = 0; files != NULL && i < n; i++)
		tr_buf_release(&files[i].body);
}

int
tr_db_export_cache_get(struct tr_db *db, const char *key,
    struct tr_db_cache_file *files, size_t *n, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	char hex[TR_SHA256_HEX];
	int64_t want = -1;
	size_t got = 0;
	int rc, bad = 0;

	*n = 0;
	if ((rc = tr_db__prepare(db, "SELECT seq, n_files, file_name, "
	    "media_type, sha256, size, body FROM export_cache WHERE "
	    "cache_key = ? ORDER BY seq", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "t", key)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_db_cache_file *f;
		const char *name = db->eng->column_text(st, 2);
		const char *media = db->eng->column_text(st, 3);
		const char *sum = db->eng->column_text(st, 4);
		const void *p;
		size_t len;

		if (want < 0)
			want = db->eng->column_int(st, 1);
		if (db->eng->column_int(st, 0) != (int64_t)got ||
		    db->eng->column_int(st, 1) != want ||
		    want > TR_DB_CACHE_MAX_FILES || name == NULL ||
		    media == NULL || sum == NULL ||
		    strlen(name) >= sizeof(f->name) ||
		    strlen(media) >= sizeof(f->media_type)) {
			bad = 1;	/* not what put wrote: a miss */
			break;
		}
		f = &files[got];
		snprintf(f->name, sizeof(f->name), "%s", name);
		snprintf(f->media_type, sizeof(f->media_type), "%s", media);
		tr_buf_init(&f->body, 0);
		got++;
		p = db->eng->column_blob(st, 6, &len);
		if ((int64_t)len != db->eng->column_int(st, 5) ||
		    (len > 0 && p == NULL)) {
			bad = 1;
			break;
		}
		tr_sha256_hex(len > 0 ? p : "", len, hex);
		if (strcmp(hex, sum) != 0) {
			bad = 1;
			break;
		}
		if (len > 0 && (rc = tr_buf_add(&f->body, p, len, err)) < 0)
			goto done;
	}
	if (rc < 0)
		goto done;
	*n = got;
	if (bad || want < 0 || (int64_t)got != want)
		rc = tr_err_set(err, TR_ENOTFOUND, "no export kept under this "
		    "key");
	else
		rc = 0;
done:
	tr_db__finalize(db, st);
	if (rc < 0) {
		tr_db_cache_files_release(files, got);
		*n = 0;
	}
	return rc;
}

int
tr_db_export_cache_put(struct tr_db *db, const struct tr_db_cache_entry *e,
    const struct tr_db_cache_file *files, size_t n, struct tr_err *err)
{
	char now[32], hex[TR_SHA256_HEX];
	size_t i;
	int rc;

	if (n == 0 || n > TR_DB_CACHE_MAX_FILES)
		return tr_err_set(err, TR_EUSAGE, "an export kept has 1 to %d "
		    "files, not %zu", TR_DB_CACHE_MAX_FILES, n);
	tr_db__now(now);
	if ((rc = db->eng->begin(db, err)) < 0)
		return rc;
	if ((rc = tr_db__run(db, err, NULL, "DELETE FROM export_cache WHERE "
	    "cache_key = ? OR (version_id = ? AND format = ? AND variant = ?)",
	    "titi", e->key, e->version_id, e->format, (int64_t)e->variant)) < 0)
		goto fail;
	for (i = 0; i < n; i++) {
		const struct tr_db_cache_file *f = &files[i];

		tr_sha256_hex(f->body.len > 0 ? (const void *)f->body.data : "",
		    f->body.len, hex);
		if ((rc = tr_db__run(db, err, NULL, "INSERT INTO export_cache "
		    "(cache_key, seq, n_files, version_id, format, "
		    "format_version, variant, tool_version, file_name, "
		    "media_type, sha256, size, body, created_at) VALUES (?, ?, "
		    "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", "tiiitiittttibt",
		    e->key, (int64_t)i, (int64_t)n, e->version_id, e->format,
		    (int64_t)e->format_version, (int64_t)e->variant,
		    e->tool_version, f->name, f->media_type, hex,
		    (int64_t)f->body.len, f->body.len > 0 ?
		    (const void *)f->body.data : (const void *)"",
		    f->body.len, now)) < 0)
			goto fail;
	}
	return db->eng->commit(db, err);
fail:
	db->eng->rollback(db);
	return rc;
}

int
tr_db_export_cache_inputs(struct tr_db *db, int64_t version_id,
    struct tr_db_cache_inputs *in, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	const char *k;
	int rc;

	/* One statement: a server's download asks on every request. */
	memset(in, 0, sizeof(*in));
	if ((rc = tr_db__prepare(db, "SELECT (SELECT coalesce(max(version), "
	    "0) FROM schema_migration), (SELECT coalesce(max(id), 0) FROM "
	    "qa_run WHERE version_id = ?), coalesce((SELECT key_id FROM "
	    "signing_key WHERE valid_until IS NULL ORDER BY key_id LIMIT 1), "
	    "'none')", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", version_id)) < 0 ||
	    (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 0) {
		rc = tr_err_set(err, TR_EDB, "export cache inputs: no row");
		goto done;
	}
	in->schema_version = (int)db->eng->column_int(st, 0);
	in->qa_run_id = db->eng->column_int(st, 1);
	k = db->eng->column_text(st, 2);
	snprintf(in->key_id, sizeof(in->key_id), "%s", k != NULL ? k : "none");
	rc = 0;
done:
	tr_db__finalize(db, st);
	return rc;
}

/* --- a version's head and the inputs, one statement, compared -------- */

/* The columns of the key row: the head's (TR_DB__HEAD_COLS), then the
 * inputs'; how each is compared: i an integer, r a real (its bits), t
 * text. */
static const char key_row_kind[] = "iittttrttrrttttttiiit";
#define KEY_ROW_NCOLS	((int)sizeof(key_row_kind) - 1)

enum { COL_NULL = 'n', COL_VAL = 'v' };

/* Column i's bytes: *p and *n (an integer or real's 8 bytes into
 * scratch); 0 when SQL NULL. */
static int
col_bytes(struct tr_db *db, struct tr_stmt *st, int i, unsigned char
    scratch[8], const void **p, size_t *n)
{
	if (db->eng->column_type(st, i) == TR_COL_NULL)
		return 0;
	switch (key_row_kind[i]) {
	case 'i': {
		int64_t v = db->eng->column_int(st, i);

		memcpy(scratch, &v, 8);
		*p = scratch;
		*n = 8;
		break;
	}
	case 'r': {
		double v = db->eng->column_real(st, i);

		memcpy(scratch, &v, 8);
		*p = scratch;
		*n = 8;
		break;
	}
	default:
		*p = db->eng->column_text(st, i);
		*n = *p != NULL ? strlen(*p) : 0;
		if (*p == NULL)
			return 0;
		break;
	}
	return 1;
}

/* Whether the current row of st is the one row holds. */
static int
row_same(struct tr_db *db, struct tr_stmt *st, const struct tr_buf *row)
{
	unsigned char scratch[8];
	const unsigned char *r = row->data;
	size_t off = 0, n;
	const void *p;
	int i;

	if (r == NULL)
		return 0;
	for (i = 0; i < KEY_ROW_NCOLS; i++) {
		int has = col_bytes(db, st, i, scratch, &p, &n);

		if (off >= row->len)
			return 0;
		if (!has) {
			if (r[off++] != COL_NULL)
				return 0;
			continue;
		}
		if (r[off++] != COL_VAL || row->len - off < sizeof(n) ||
		    memcmp(r + off, &n, sizeof(n)) != 0)
			return 0;
		off += sizeof(n);
		if (row->len - off < n || memcmp(r + off, p, n) != 0)
			return 0;
		off += n;
	}
	return off == row->len;
}

/* The current row of st into row, replacing what it held. */
static int
row_put(struct tr_db *db, struct tr_stmt *st, struct tr_buf *row,
    struct tr_err *err)
{
	unsigned char scratch[8], tag;
	const void *p;
	size_t n;
	int i, rc;

	row->len = 0;
	for (i = 0; i < KEY_ROW_NCOLS; i++) {
		int has = col_bytes(db, st, i, scratch, &p, &n);

		tag = has ? COL_VAL : COL_NULL;
		if ((rc = tr_buf_add(row, &tag, 1, err)) < 0 ||
		    (has && ((rc = tr_buf_add(row, &n, sizeof(n), err)) < 0 ||
		    (n > 0 && (rc = tr_buf_add(row, p, n, err)) < 0))))
			return rc;
	}
	return 0;
}

void
tr_db_key_row_init(struct tr_db_key_row *k)
{
	memset(k, 0, sizeof(*k));
	tr_buf_init(&k->row, 0);
}

void
tr_db_key_row_release(struct tr_db_key_row *k)
{
	tr_buf_release(&k->row);
	tr_version_free(k->head);
	k->head = NULL;
	memset(&k->in, 0, sizeof(k->in));
}

int
tr_db_export_key_row(struct tr_db *db, const char *slug, int version,
    struct tr_db_key_row *k, int *changed, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_version *v = NULL;
	const char *key;
	int64_t product_id;
	int rc;

	*changed = 0;
	if ((rc = tr_db__prepare(db, "SELECT " TR_DB__HEAD_COLS ", "
	    "(SELECT coalesce(max(version), 0) FROM schema_migration), "
	    "(SELECT coalesce(max(id), 0) FROM qa_run WHERE version_id = "
	    "v.id), coalesce((SELECT key_id FROM signing_key WHERE "
	    "valid_until IS NULL ORDER BY key_id LIMIT 1), 'none') "
	    TR_DB__HEAD_FROM, &st, err)) < 0)
		goto fail;
	if ((rc = tr_db__bind(db, st, err, "tii", slug, (int64_t)version,
	    (int64_t)version)) < 0 ||
	    (rc = tr_db__step(db, st, err)) < 0)
		goto fail;
	if (rc == 0) {
		rc = tr_db__no_version(err, slug, version);
		tr_db__finalize(db, st);
		return rc;
	}
	/* The product's slug is the parameter, not a column: the row of
	 * another product is another version id. */
	if (k->head != NULL && strcmp(k->head->sub.product_slug ?
	    k->head->sub.product_slug : "", slug) == 0 &&
	    row_same(db, st, &k->row)) {
		tr_db__finalize(db, st);
		return 0;
	}
	if ((v = calloc(1, sizeof(*v))) == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto fail;
	}
	tr_submission_init(&v->sub);
	tr_db__head_from_row(db, st, slug, v, &product_id);
	if (v->status == NULL || v->created_at == NULL ||
	    v->sub.product_slug == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto fail;
	}
	if ((rc = row_put(db, st, &k->row, err)) < 0)
		goto fail;
	tr_version_free(k->head);
	k->head = v;
	k->in.schema_version = (int)db->eng->column_int(st,
	    TR_DB__HEAD_NCOLS);
	k->in.qa_run_id = db->eng->column_int(st, TR_DB__HEAD_NCOLS + 1);
	key = db->eng->column_text(st, TR_DB__HEAD_NCOLS + 2);
	snprintf(k->in.key_id, sizeof(k->in.key_id), "%s", key != NULL ? key :
	    "none");
	tr_db__finalize(db, st);
	*changed = 1;
	return 0;
fail:
	tr_db__finalize(db, st);
	tr_version_free(v);
	tr_db_key_row_release(k);
	tr_db_key_row_init(k);
	return rc;
}
