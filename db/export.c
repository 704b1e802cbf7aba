/* export.c - recording exported files and recognising them. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db/db_int.h"

static int
record(struct tr_db *db, const char *slug, int version,
    const struct tr_db_export_rec *recs, size_t n, const char *actor,
    struct tr_err *err)
{
	char now[32], target[256];
	int64_t vid;
	size_t i;
	int rc;

	if ((rc = tr_db__run(db, err, &vid, "SELECT v.id FROM product_version "
	    "v JOIN product p ON p.id = v.product_id WHERE p.slug = ? AND "
	    "v.version = ?", "ti", slug, (int64_t)version)) < 0)
		return rc;
	if (vid == 0)
		return tr_err_set(err, TR_ENOTFOUND, "no version %d of product "
		    "'%s'", version, slug);
	tr_db__now(now);
	for (i = 0; i < n; i++)
		if ((rc = tr_db__run(db, err, NULL, "INSERT INTO export_file "
		    "(version_id, format, format_version, file_name, sha256, "
		    "size, tool_version, created_at) VALUES (?, ?, ?, ?, ?, ?, "
		    "?, ?) ON CONFLICT DO NOTHING", "itittitt", vid,
		    recs[i].format, (int64_t)recs[i].format_version,
		    recs[i].file_name, recs[i].sha256, (int64_t)recs[i].size,
		    recs[i].tool_version, now)) < 0)
			return rc;
	snprintf(target, sizeof(target), "%s@%d", slug, version);
	return tr_db__audit(db, now, actor, "export", target,
	    n > 0 ? recs[0].format : "", err);
}

int
tr_db_export_record(struct tr_db *db, const char *slug, int version,
    const struct tr_db_export_rec *recs, size_t n, const char *actor,
    struct tr_err *err)
{
	int rc;

	if ((rc = db->eng->begin(db, err)) < 0)
		return rc;
	if ((rc = record(db, slug, version, recs, n, actor, err)) < 0 ||
	    (rc = db->eng->commit(db, err)) < 0) {
		db->eng->rollback(db);
		return rc;
	}
	return 0;
}

void
tr_export_match_release(struct tr_export_match *m)
{
	if (m == NULL)
		return;
	free(m->slug);
	free(m->status);
	free(m->format);
	free(m->file_name);
	free(m->tool_version);
	memset(m, 0, sizeof(*m));
}

static char *
text(struct tr_db *db, struct tr_stmt *st, int i)
{
	const char *s = db->eng->column_text(st, i);

	return strdup(s ? s : "");
}

int
tr_db_export_lookup(struct tr_db *db, const char *sha256,
    struct tr_export_match *out, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	memset(out, 0, sizeof(*out));
	if ((rc = tr_db__prepare(db, "SELECT p.slug, v.version, v.status, "
	    "(SELECT max(version) FROM product_version x WHERE x.product_id = "
	    "p.id), e.format, e.format_version, e.file_name, e.tool_version "
	    "FROM export_file e JOIN product_version v ON v.id = e.version_id "
	    "JOIN product p ON p.id = v.product_id WHERE e.sha256 = ? "
	    "ORDER BY e.id DESC LIMIT 1", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "t", sha256)) < 0 ||
	    (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 0) {
		rc = tr_err_set(err, TR_ENOTFOUND, "no recorded export has "
		    "this content");
		goto done;
	}
	out->slug = text(db, st, 0);
	out->version = (int)db->eng->column_int(st, 1);
	out->status = text(db, st, 2);
	out->latest_version = (int)db->eng->column_int(st, 3);
	out->format = text(db, st, 4);
	out->format_version = (int)db->eng->column_int(st, 5);
	out->file_name = text(db, st, 6);
	out->tool_version = text(db, st, 7);
	rc = 0;
done:
	tr_db__finalize(db, st);
	return rc;
}

int
tr_db_export_download_size(struct tr_db *db, const char *slug, int version,
    const char *format, int format_version, const char *tool_version,
    const char *tarball, int64_t *size, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	char *single = NULL;
	int64_t single_size = -1;
	int rc, several = 0;

	*size = -1;
	if ((rc = tr_db__prepare(db, "SELECT e.file_name, e.size FROM "
	    "export_file e JOIN product_version v ON v.id = e.version_id "
	    "JOIN product p ON p.id = v.product_id WHERE p.slug = ? AND "
	    "v.version = ? AND e.format = ? AND e.format_version = ? AND "
	    "e.tool_version = ? AND e.created_at > coalesce((SELECT max(r.at) "
	    "FROM review_event r WHERE r.version_id = v.id), '') "
	    "ORDER BY e.id DESC", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "titit", slug, (int64_t)version,
	    format, (int64_t)format_version, tool_version)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		const char *name = db->eng->column_type(st, 0) == TR_COL_NULL ?
		    NULL : db->eng->column_text(st, 0);
		int64_t n = db->eng->column_int(st, 1);

		if (name == NULL)
			continue;
		if (tarball != NULL && strcmp(name, tarball) == 0) {
			*size = n;
			rc = 0;
			goto done;
		}
		if (single == NULL) {
			if ((single = tr_strdup(name)) == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				goto done;
			}
			single_size = n;
		} else if (strcmp(single, name) != 0)
			several = 1;
	}
	if (rc < 0)
		goto done;
	if (single != NULL && !several) {
		*size = single_size;
		rc = 0;
	} else
		rc = tr_err_set(err, TR_ENOTFOUND, "no recorded download of "
		    "'%s' since the last status change", format);
done:
	free(single);
	tr_db__finalize(db, st);
	return rc;
}
