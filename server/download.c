/* download.c - GET /api/v1/products/SLUG/versions/N/exports/FORMAT: the
 * export library's bytes, the same as 'transreg export' writes.  A
 * format of one file is that file; a format of several (transdata,
 * scene) is a .tar.gz of them, written deterministically (fixed order,
 * the version's creation time, owner 0, no gzip time stamp) so that its
 * ETag, the SHA-256 of the body, is stable.  The files are recorded as
 * exports the first time they are served, as the CLI records them, so
 * that 'transreg export --verify' recognises a downloaded file.  Each
 * worker keeps its recent downloads (server_int.h, struct tr_slot: up
 * to 16, 64 MiB, least recently used out first), so that requests
 * alternating between formats do not rebuild each time.  An entry's key
 * is the export cache's (app/export.c), checked on every request from the
 * version's head, status, latest QA run and the registry's signing key,
 * so that a status change, a new QA run or a new key is a new entry. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <archive.h>
#include <archive_entry.h>

#include "app/app.h"
#include "common/hash.h"
#include "common/sign.h"
#include "common/version.h"
#include "db/keys.h"
#include "export/export.h"
#include "qa/qa.h"
#include "server/server_int.h"

/* "YYYY-MM-DDTHH:MM:SSZ" as seconds since the epoch; 0 if malformed. */
static time_t
parse_utc(const char *s)
{
	struct tm tm;
	int i;
	static const int pos[] = { 4, 7, 10, 13, 16 };
	static const char sep[] = "--T::";

	if (s == NULL || strlen(s) < 19)
		return 0;
	for (i = 0; i < 5; i++)
		if (s[pos[i]] != sep[i])
			return 0;
	memset(&tm, 0, sizeof(tm));
	tm.tm_year = (int)strtol(s, NULL, 10) - 1900;
	tm.tm_mon = (int)strtol(s + 5, NULL, 10) - 1;
	tm.tm_mday = (int)strtol(s + 8, NULL, 10);
	tm.tm_hour = (int)strtol(s + 11, NULL, 10);
	tm.tm_min = (int)strtol(s + 14, NULL, 10);
	tm.tm_sec = (int)strtol(s + 17, NULL, 10);
	return timegm(&tm);
}

static la_ssize_t
sink_write(struct archive *a, void *arg, const void *p, size_t n)
{
	struct tr_buf *b = arg;
	struct tr_err err = TR_ERR_INIT;

	(void)a;
	if (tr_buf_add(b, p, n, &err) < 0)
		return -1;
	return (la_ssize_t)n;
}

/* The files of out as one .tar.gz in b. */
static int
tar_gz(const struct tr_export_out *out, time_t mtime, struct tr_buf *b,
    struct tr_err *err)
{
	struct archive *a;
	struct archive_entry *e = NULL;
	size_t i;
	int rc = 0;

	tr_buf_init(b, TR_EXPORT_MAX_BYTES);
	if ((a = archive_write_new()) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if (archive_write_set_format_ustar(a) != ARCHIVE_OK ||
	    archive_write_add_filter_gzip(a) != ARCHIVE_OK ||
	    archive_write_set_options(a, "gzip:!timestamp") != ARCHIVE_OK ||
	    archive_write_set_bytes_in_last_block(a, 1) != ARCHIVE_OK ||
	    archive_write_open(a, b, NULL, sink_write, NULL) != ARCHIVE_OK) {
		rc = tr_err_set(err, TR_ERROR, "libarchive: %s",
		    archive_error_string(a));
		goto done;
	}
	for (i = 0; i < out->n && rc == 0; i++) {
		const struct tr_export_file *f = &out->file[i];
		size_t len = strlen(f->name);

		if ((e = archive_entry_new()) == NULL) {
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
			break;
		}
		archive_entry_set_pathname(e, f->name);
		archive_entry_set_filetype(e, AE_IFREG);
		archive_entry_set_perm(e, len > 3 &&
		    strcmp(f->name + len - 3, ".sh") == 0 ? 0755 : 0644);
		archive_entry_set_size(e, (la_int64_t)f->data.len);
		archive_entry_set_mtime(e, mtime, 0);
		archive_entry_set_uid(e, 0);
		archive_entry_set_gid(e, 0);
		if (archive_write_header(a, e) != ARCHIVE_OK ||
		    (f->data.len > 0 && archive_write_data(a, f->data.data,
		    f->data.len) != (la_ssize_t)f->data.len))
			rc = tr_err_set(err, TR_ERROR, "libarchive: %s",
			    archive_error_string(a));
		archive_entry_free(e);
	}
	if (archive_write_close(a) != ARCHIVE_OK && rc == 0)
		rc = tr_err_set(err, TR_ERROR, "libarchive: %s",
		    archive_error_string(a));
done:
	archive_write_free(a);
	if (rc < 0)
		tr_buf_release(b);
	return rc;
}

/* Record the files of out, and whole (the .tar.gz of them) when not
 * NULL, unless the last of these is already recorded for this version
 * and format (a download served before). */
static int
record(struct tr_req *r, const struct tr_export_format *fmt,
    const struct tr_export_out *out, const struct tr_bcache_entry *whole,
    const char *slug, int version, struct tr_err *err)
{
	struct tr_db_export_rec recs[TR_EXPORT_MAX_FILES + 1];
	char (*hex)[TR_SHA256_HEX];
	struct tr_export_match m;
	size_t i;
	int rc, seen = 0;

	if (out->n == 0)
		return 0;
	if ((hex = calloc(out->n + 1, sizeof(*hex))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < out->n; i++) {
		const struct tr_export_file *f = &out->file[i];

		tr_sha256_hex(f->data.data ? (const void *)f->data.data : "",
		    f->data.len, hex[i]);
		recs[i].format = fmt->name;
		recs[i].format_version = fmt->version;
		recs[i].file_name = f->name;
		recs[i].sha256 = hex[i];
		recs[i].size = f->data.len;
		recs[i].tool_version = TR_VERSION;
	}
	/* A .tar.gz of several files is recorded too, so that 'export
	 * --verify' recognises the download itself. */
	if (whole != NULL) {
		tr_sha256_hex(whole->body.data ? (const void *)whole->body.data :
		    "", whole->body.len, hex[i]);
		recs[i] = recs[0];
		recs[i].file_name = whole->name;
		recs[i].sha256 = hex[i];
		recs[i].size = whole->body.len;
		i++;
	}
	memset(&m, 0, sizeof(m));
	rc = tr_db_export_lookup(r->db, hex[i - 1], &m, err);
	if (rc == 0) {
		seen = strcmp(m.slug, slug) == 0 && m.version == version &&
		    strcmp(m.format, fmt->name) == 0;
		tr_export_match_release(&m);
	} else if (rc != TR_ENOTFOUND)
		goto done;
	rc = seen ? 0 : tr_db_export_record(r->db, slug, version, recs, i,
	    r->who.label[0] ? r->who.label : "http:anonymous", err);
done:
	free(hex);
	return rc < 0 ? rc : 0;
}

/* The key of the download of format fmt (flags 0 or a variant) of
 * slug@version in this worker's cache, into key: the product, version
 * and format, then the export cache's key, which names every input of
 * the bytes (app/export.c: the version, its status, its latest QA run,
 * the registry's signing key, this build...), so that a new QA run or a
 * new key is another entry even with the export cache off.  The head
 * and the inputs are one statement, compared with the worker's last
 * (r->slot->exp_memo): when they are the same, the key is the one made
 * before.  *v is the head (borrowed from the memo until its next use).
 * 0; 1 when there is no such version (resp not filled); or -1 with resp
 * filled. */
static int
download_key(struct tr_req *r, struct tr_resp *resp, const char *slug,
    int version, const struct tr_export_format *fmt, int flags,
    const struct tr_version **v, char *key, size_t key_len)
{
	struct tr_err err = TR_ERR_INIT;
	char hex[TR_SHA256_HEX];
	int n;

	if (tr_app_key_memo_get(&r->slot->exp_memo, r->db, slug, version, v,
	    &err) < 0) {
		if (err.code == TR_ENOTFOUND)
			return 1;
		tr_srv__from_err(resp, &err);
		return -1;
	}
	tr_app_key_memo_key(&r->slot->exp_memo, fmt, flags, hex);
	n = snprintf(key, key_len, "%s@%d/%s%s/%s", slug, (*v)->version,
	    fmt->name, flags == TR_EXPORT_LOW ? "-low" : flags ==
	    TR_EXPORT_HIGH ? "-high" : "", hex);
	if (n < 0 || (size_t)n >= key_len) {
		tr_srv__error(resp, 500, "internal", "cache key too long");
		return -1;
	}
	return 0;
}

/* The exporter of fmt (flags) of the memo's version, for a download
 * that is not in the worker's cache.  0, or -1 with resp filled. */
static int
open_export(struct tr_req *r, struct tr_resp *resp, const char *slug,
    const struct tr_export_format *fmt, int flags,
    struct tr_app_exporter **x)
{
	struct tr_err err = TR_ERR_INIT;

	if (tr_app_exporter_open_memo(x, r->db, &r->slot->exp_memo, slug,
	    flags, &fmt, 1, r->srv->o.no_export_cache ? TR_APP_EXPORT_NOCACHE :
	    0, &err) < 0) {
		tr_srv__from_err(resp, &err);
		return -1;
	}
	return 0;
}

/* Build the body of format fmt of v (slug's, with exporter x of
 * open_export) into e (key set by the caller), recording its files;
 * flags 0 or a variant (TR_EXPORT_LOW or TR_EXPORT_HIGH).  0, or -1
 * with resp filled.  The body is loaded by the exporter only when the
 * registry's export cache does not hold this export already. */
static int
build(struct tr_req *r, struct tr_resp *resp, const char *slug,
    const struct tr_version *v, struct tr_app_exporter *x,
    const struct tr_export_format *fmt, int flags,
    struct tr_bcache_entry *e)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_export_out *out = NULL;
	char hex[TR_SHA256_HEX], base[170];
	int rc = -1;

	if ((out = malloc(sizeof(*out))) == NULL) {
		tr_srv__error(resp, 500, "internal", "out of memory");
		goto done;
	}
	out->n = 0;
	/* As the CLI makes it (the default profile's run over the same
	 * data: the stored run's verdicts when the format reads nothing
	 * else and that run is this build's, else the checks the format
	 * reads), or as it was kept when it was made. */
	if (tr_app_exporter_run(x, fmt, out, &err) < 0) {
		tr_srv__from_err(resp, &err);
		goto done;
	}
	if (out->n == 1) {
		struct tr_export_file *f = &out->file[0];

		e->body = f->data;		/* moved */
		f->data.data = NULL;
		f->data.len = f->data.cap = 0;
		e->ctype = f->media_type;
		snprintf(e->name, sizeof(e->name), "%s", f->name);
	} else {
		if (tar_gz(out, parse_utc(v->created_at), &e->body,
		    &err) < 0) {
			tr_srv__from_err(resp, &err);
			goto done;
		}
		e->ctype = "application/gzip";
		/* SLUG-vN[-low|-high]-FORMAT.tar.gz */
		tr_export_basename_of(slug, v->version, flags, base,
		    sizeof(base));
		snprintf(e->name, sizeof(e->name), "%s-%s.tar.gz", base,
		    fmt->name);
	}
	if (record(r, fmt, out, out->n > 1 ? e : NULL, slug, v->version,
	    &err) < 0) {
		tr_srv__from_err(resp, &err);
		goto done;
	}
	tr_sha256_hex(e->body.data ? (const void *)e->body.data : "",
	    e->body.len, hex);
	snprintf(e->tag, sizeof(e->tag), "\"%s\"", hex);
	rc = 0;
done:
	if (rc < 0)
		tr_buf_release(&e->body);
	if (out != NULL)
		tr_export_out_release(out);
	free(out);
	return rc;
}

/* The signature of the download c (key ckey in the cache), made with
 * the server's key if that is still the registry's current key: the
 * .minisig of the same bytes, cached beside them under the key id. */
static const struct tr_bcache_entry *
signature(struct tr_req *r, struct tr_resp *resp, const char *slug,
    int version, const struct tr_export_format *fmt,
    const struct tr_bcache_entry *c)
{
	const struct tr_sign_key *k = r->srv->o.key;
	const struct tr_bcache_entry *s;
	struct tr_err err = TR_ERR_INIT;
	struct tr_bcache_entry e;
	struct tr_sign_pub p;
	struct tr_db_key cur;
	char hex[TR_SHA256_HEX], id[TR_SIGN_ID_HEX], b64[TR_SIGN_PUB_B64];
	char comment[TR_SIGN_COMMENT_MAX];
	size_t n;

	if (k == NULL) {
		tr_srv__error(resp, 404, "not_found", "this server does not "
		    "sign its exports (it was started without a key)");
		return NULL;
	}
	tr_sign_key_pub(k, &p);
	tr_sign_id_hex(p.id, id);
	tr_sign_pub_b64(&p, b64);
	/* Rotated since the server started: sign nothing more with it. */
	if (tr_db_key_current(r->db, &cur, &err) < 0 ||
	    strcmp(cur.key_id, id) != 0 || strcmp(cur.public_key, b64) != 0) {
		if (err.code != 0 && err.code != TR_ENOTFOUND)
			tr_srv__from_err(resp, &err);
		else
			tr_srv__error(resp, 503, "key_retired", "this server's "
			    "signing key %s is no longer the registry's current "
			    "key; restart it with the current one", id);
		return NULL;
	}
	memset(&e, 0, sizeof(e));
	n = (size_t)snprintf(e.key, sizeof(e.key), "%s#minisig/%s", c->key,
	    id);
	if (n >= sizeof(e.key)) {
		tr_srv__error(resp, 500, "internal", "cache key too long");
		return NULL;
	}
	if ((s = tr_bcache_get(&r->slot->exp, e.key)) != NULL)
		return s;
	/* The tag is the body's SHA-256 in quotes. */
	n = strlen(c->tag);
	if (n != TR_SHA256_HEX + 1) {
		tr_srv__error(resp, 500, "internal", "bad cache tag");
		return NULL;
	}
	memcpy(hex, c->tag + 1, TR_SHA256_HEX - 1);
	hex[TR_SHA256_HEX - 1] = '\0';
	if (tr_sign_export_comment(slug, version, fmt->name, c->name, hex,
	    comment, sizeof(comment), &err) < 0 ||
	    tr_sign_file(k, c->body.data, c->body.len, comment, &e.body,
	    &err) < 0) {
		tr_srv__from_err(resp, &err);
		return NULL;
	}
	e.ctype = "text/plain; charset=us-ascii";
	snprintf(e.name, sizeof(e.name), "%.180s.minisig", c->name);
	tr_sha256_hex(e.body.data, e.body.len, hex);
	snprintf(e.tag, sizeof(e.tag), "\"%s\"", hex);
	return tr_bcache_put(&r->slot->exp, &e);	/* c is stale now */
}

void
tr_srv_export(struct tr_req *r, struct tr_resp *resp, const char *slug,
    int version, const char *format)
{
	const struct tr_export_format *fmt;
	const struct tr_bcache_entry *c;
	struct tr_bcache_entry e;
	const struct tr_version *v = NULL;
	struct tr_app_exporter *x = NULL;
	char name[64], vname[64];
	size_t len = strlen(format);
	int sig = 0, flags = 0, rc;

	/* FORMAT.minisig: the signature of the download FORMAT. */
	if (len > 8 && strcmp(format + len - 8, ".minisig") == 0 &&
	    len - 8 < sizeof(name)) {
		memcpy(name, format, len - 8);
		name[len - 8] = '\0';
		format = name;
		sig = 1;
	}
	/* FORMAT-low, FORMAT-high: the -1/+1 sigma variant of FORMAT (no
	 * format's name ends so). */
	len = strlen(format);
	if (tr_export_format_find(format) == NULL && len < sizeof(vname) &&
	    ((len > 4 && strcmp(format + len - 4, "-low") == 0) ||
	    (len > 5 && strcmp(format + len - 5, "-high") == 0))) {
		int low = strcmp(format + len - 4, "-low") == 0;

		memcpy(vname, format, len - (low ? 4 : 5));
		vname[len - (low ? 4 : 5)] = '\0';
		if ((fmt = tr_export_format_find(vname)) != NULL) {
			if (!tr_export_format_has_variants(fmt)) {
				tr_srv__error(resp, 404, "not_found", "export "
				    "format '%s' has no -1/+1 sigma variant",
				    fmt->name);
				return;
			}
			flags = low ? TR_EXPORT_LOW : TR_EXPORT_HIGH;
			format = vname;
		}
	}
	fmt = tr_export_format_find(format);
	if (fmt == NULL && tr_srv_mirror_export(r, resp, slug, version, format,
	    sig))
		return;
	if (fmt == NULL) {
		tr_srv__error(resp, 404, "not_found", "no export format "
		    "'%.40s'", format);
		return;
	}
	/* Who may see it, and the status the bytes state, every time: from
	 * the version's head, which the key is made of too. */
	memset(&e, 0, sizeof(e));
	if ((rc = download_key(r, resp, slug, version, fmt, flags, &v, e.key,
	    sizeof(e.key))) < 0)
		return;
	if (rc == 1 && tr_srv_mirror_export(r, resp, slug, version, format,
	    sig))
		return;
	if (rc == 1 || !tr_access_may_see(&r->who, v->status,
	    v->sub.manufacturer_slug)) {
		tr_srv__not_found(resp, slug, version);
		return;
	}
	if ((c = tr_bcache_get(&r->slot->exp, e.key)) == NULL) {
		if (open_export(r, resp, slug, fmt, flags, &x) < 0)
			return;
		if (build(r, resp, slug, v, x, fmt, flags, &e) < 0) {
			tr_app_exporter_free(x);
			return;
		}
		tr_app_exporter_free(x);
		c = tr_bcache_put(&r->slot->exp, &e);
	}
	if (sig && (c = signature(r, resp, slug, version, fmt, c)) == NULL)
		return;
	snprintf(resp->etag, sizeof(resp->etag), "%s", c->tag);
	resp->cache = "no-cache";
	if (tr_srv__etag_matches(tr_srv__header(r, "If-None-Match"),
	    resp->etag)) {
		resp->status = 304;
		return;
	}
	if (tr_srv__copy(resp, 200, c->ctype, c->body.data ?
	    (const void *)c->body.data : "", c->body.len) == 0)
		snprintf(resp->disposition, sizeof(resp->disposition),
		    "attachment; filename=\"%s\"", c->name);
}

/* The size of the download of fmt of slug@version in status: from this
 * worker's cache, else the export records (any worker's, any earlier
 * run's download since the last status change), else built now, as a
 * download would build it (recorded, and kept in the cache for the
 * download that likely follows).  0, or -1 when it cannot be had. */
int
tr_srv__export_size(struct tr_req *r, const char *slug, int version,
    const char *status, const struct tr_export_format *fmt, size_t *size)
{
	struct tr_err err = TR_ERR_INIT;
	const struct tr_bcache_entry *c;
	struct tr_bcache_entry e;
	struct tr_resp scratch;
	const struct tr_version *v = NULL;
	struct tr_app_exporter *x = NULL;
	char tarball[200];
	int64_t n;
	int rc = -1;

	(void)status;		/* the key names it, and all else */
	memset(&e, 0, sizeof(e));
	memset(&scratch, 0, sizeof(scratch));
	if (download_key(r, &scratch, slug, version, fmt, 0, &v, e.key,
	    sizeof(e.key)) != 0)
		goto done;
	if ((c = tr_bcache_get(&r->slot->exp, e.key)) != NULL) {
		*size = c->body.len;
		rc = 0;
		goto done;
	}
	snprintf(tarball, sizeof(tarball), "%s-v%d-%s.tar.gz", slug, version,
	    fmt->name);
	if (tr_db_export_download_size(r->db, slug, version, fmt->name,
	    fmt->version, TR_VERSION, tarball, &n, &err) == 0 && n >= 0) {
		*size = (size_t)n;
		rc = 0;
		goto done;
	}
	if (open_export(r, &scratch, slug, fmt, 0, &x) < 0 ||
	    build(r, &scratch, slug, v, x, fmt, 0, &e) < 0)
		goto done;
	*size = e.body.len;
	tr_bcache_put(&r->slot->exp, &e);
	rc = 0;
done:
	free(scratch.data);
	tr_app_exporter_free(x);
	return rc;
}
