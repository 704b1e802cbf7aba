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
