/* bundle.c - the bundle export: one .tar.gz (libarchive) holding every
 * other export of the version, the QA report, the raw files as submitted,
 * bundle.json saying which parts it holds (the optional ones among them:
 * the report's PNG and EXR maps need the image plugin) and a SHA256SUMS
 * file over all of them.  Deterministic: entries in a fixed order, mtime
 * = the version's creation time, owner 0, no gzip timestamp.  The reader
 * of bundle.json is ingest/bundleparts.c.
 *
 * The archiving (tar headers, gzip, each entry's SHA-256) runs on a
 * second thread, unless ctx->serial: the entries are handed to it in
 * order, each as a copy, while this thread makes the next ones; the
 * writer thread makes the same libarchive calls in the same order as one
 * thread would, so the bytes are the same. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <archive.h>
#include <archive_entry.h>
#include <jansson.h>

#include "common/hash.h"
#include "export/formats_int.h"
#include "export/report.h"
#include "ingest/bundleparts.h"

struct sink {
	struct tr_buf	*b;
	struct tr_err	*err;
	int		 rc;
};

static la_ssize_t
sink_write(struct archive *a, void *arg, const void *p, size_t n)
{
	struct sink *s = arg;

	(void)a;
	if (s->rc == 0)
		s->rc = tr_buf_add(s->b, p, n, s->err);
	return s->rc == 0 ? (la_ssize_t)n : -1;
}

/* "YYYY-MM-DDTHH:MM:SSZ" to seconds since the epoch; 0 if malformed. */
static time_t
parse_utc(const char *s)
{
	struct tm tm;
	int i;

	if (s == NULL || strlen(s) != 20)
		return 0;
	for (i = 0; i < 19; i++)
		if ((i == 4 || i == 7) ? s[i] != '-' : i == 10 ? s[i] != 'T' :
		    (i == 13 || i == 16) ? s[i] != ':' : (s[i] < '0' ||
		    s[i] > '9'))
			return 0;
	memset(&tm, 0, sizeof(tm));
	tm.tm_year = (s[0] - '0') * 1000 + (s[1] - '0') * 100 +
	    (s[2] - '0') * 10 + (s[3] - '0') - 1900;
	tm.tm_mon = (s[5] - '0') * 10 + (s[6] - '0') - 1;
	tm.tm_mday = (s[8] - '0') * 10 + (s[9] - '0');
	tm.tm_hour = (s[11] - '0') * 10 + (s[12] - '0');
	tm.tm_min = (s[14] - '0') * 10 + (s[15] - '0');
	tm.tm_sec = (s[17] - '0') * 10 + (s[18] - '0');
	return timegm(&tm);
}

/* An entry waiting for the writer thread. */
struct qentry {
	struct qentry	*next;
	char		*path;
	void		*data;
	size_t		 n;
};

struct bundle;

#define QUEUE_MAX	((size_t)64 << 20)	/* bytes waiting, at most (one
					 * entry larger than that waits alone) */

/* The writer thread's queue (FIFO) and its error.  cond is signalled on
 * every change of the queue, both ways. */
struct writer {
	pthread_t	 thread;
	pthread_mutex_t	 lock;
	pthread_cond_t	 cond;
	struct qentry	*head, *tail;
	size_t		 queued;	/* bytes of data in the queue */
	int		 done;		/* no more entries will come */
	int		 rc;		/* its first error; later entries are
					 * dropped */
	struct tr_err	 err;
	struct bundle	*bd;
};

struct bundle {
	struct archive	*a;
	const char	*top;		/* directory inside the archive */
	time_t		 mtime;
	struct tr_buf	 sums;		/* SHA256SUMS */
	struct tr_err	*err;
	json_t		*formats;	/* the exports held, by name */
	size_t		 n_polar, n_png, n_exr;	/* the report's */
	size_t		 n_raw;
	struct writer	*w;		/* NULL: archive on this thread */
};

/* Write entry path now; its SHA-256 goes into bd->sums.  Errors go to
 * err (the writer thread's own, or bd->err). */
static int
write_entry(struct bundle *bd, struct tr_err *err, const char *path,
    const void *data, size_t n)
{
	struct archive_entry *e;
	char full[512], hex[TR_SHA256_HEX];
	int len, rc = 0;

	len = snprintf(full, sizeof(full), "%s/%s", bd->top, path);
	if (len < 0 || (size_t)len >= 256)
		return tr_err_set(err, TR_ETOOBIG, "bundle path '%s' is too "
		    "long for a tar header", path);
	if ((e = archive_entry_new()) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	archive_entry_set_pathname(e, full);
	archive_entry_set_filetype(e, AE_IFREG);
	archive_entry_set_perm(e, 0644);
	archive_entry_set_size(e, (la_int64_t)n);
	archive_entry_set_mtime(e, bd->mtime, 0);
	archive_entry_set_uid(e, 0);
	archive_entry_set_gid(e, 0);
	if (archive_write_header(bd->a, e) != ARCHIVE_OK ||
	    (n > 0 && archive_write_data(bd->a, data, n) != (la_ssize_t)n))
		rc = tr_err_set(err, TR_EIO, "bundle: %s",
		    archive_error_string(bd->a));
	archive_entry_free(e);
	if (rc == 0 && strcmp(path, "SHA256SUMS") != 0) {
		tr_sha256_hex(n ? data : "", n, hex);
		rc = tr_buf_printf(&bd->sums, err, "%s  %s\n", hex, path);
	}
	return rc;
}

static void
qentry_free(struct qentry *q)
{
	if (q == NULL)
		return;
	free(q->path);
	free(q->data);
	free(q);
}

static void *
writer_run(void *arg)
{
	struct writer *w = arg;
	struct bundle *bd = w->bd;

	for (;;) {
		struct qentry *q;

		pthread_mutex_lock(&w->lock);
		while (w->head == NULL && !w->done)
			pthread_cond_wait(&w->cond, &w->lock);
		q = w->head;
		if (q != NULL && (w->head = q->next) == NULL)
			w->tail = NULL;
		if (q != NULL) {
			w->queued -= q->n;
			pthread_cond_broadcast(&w->cond);
		}
		pthread_mutex_unlock(&w->lock);
		if (q == NULL)
			return NULL;
		if (w->rc == 0)
			w->rc = write_entry(bd, &w->err, q->path, q->data,
			    q->n);
		qentry_free(q);
	}
}

/* Stop the writer thread once it has written every entry handed to it.
 * Returns the writer's first error (its message copied into err), or 0
 * (err untouched). */
static int
writer_finish(struct bundle *bd, struct tr_err *err)
{
	struct writer *w = bd->w;
	struct qentry *q;
	int rc;

	if (w == NULL)
		return 0;
	pthread_mutex_lock(&w->lock);
	w->done = 1;
	pthread_cond_broadcast(&w->cond);
	pthread_mutex_unlock(&w->lock);
	pthread_join(w->thread, NULL);
	while ((q = w->head) != NULL) {
		w->head = q->next;
		qentry_free(q);
	}
	pthread_cond_destroy(&w->cond);
	pthread_mutex_destroy(&w->lock);
	if ((rc = w->rc) < 0)
		*err = w->err;
	free(w);
	bd->w = NULL;
	return rc;
}

/* Start the writer thread; without one (it could not be made) the
 * entries are written on this thread. */
static void
writer_start(struct bundle *bd)
{
	struct writer *w;

	if ((w = calloc(1, sizeof(*w))) == NULL)
		return;
	w->bd = bd;
	w->err = (struct tr_err)TR_ERR_INIT;
	if (pthread_mutex_init(&w->lock, NULL) != 0) {
		free(w);
		return;
	}
	if (pthread_cond_init(&w->cond, NULL) != 0) {
		pthread_mutex_destroy(&w->lock);
		free(w);
		return;
	}
	if (pthread_create(&w->thread, NULL, writer_run, w) != 0) {
		pthread_cond_destroy(&w->cond);
		pthread_mutex_destroy(&w->lock);
		free(w);
		return;
	}
	bd->w = w;
}

/* Entry path (under the bundle's directory) with n bytes of data: written
 * now, or handed to the writer thread as a copy.  A failure of the
 * writer's shows at writer_finish. */
static int
add_entry(struct bundle *bd, const char *path, const void *data, size_t n)
{
	struct writer *w = bd->w;
	struct qentry *q;
	size_t lp = strlen(path);

	if (w == NULL)
		return write_entry(bd, bd->err, path, data, n);
	if ((q = calloc(1, sizeof(*q))) == NULL ||
	    (q->path = malloc(lp + 1)) == NULL ||
	    (n > 0 && (q->data = malloc(n)) == NULL)) {
		qentry_free(q);
		return tr_err_set(bd->err, TR_ENOMEM, "out of memory");
	}
	memcpy(q->path, path, lp + 1);
	if (n > 0)
		memcpy(q->data, data, n);
	q->n = n;
	pthread_mutex_lock(&w->lock);
	while (w->head != NULL && w->queued + n > QUEUE_MAX)
		pthread_cond_wait(&w->cond, &w->lock);
	if (w->tail != NULL)
		w->tail->next = q;
	else
		w->head = q;
	w->tail = q;
	w->queued += n;
	pthread_cond_broadcast(&w->cond);
	pthread_mutex_unlock(&w->lock);
	return 0;
}

static int
add_exports(struct bundle *bd, const struct tr_export_ctx *ctx)
{
	const struct tr_export_format *f;
	int rc = 0;

	for (f = tr_export_formats; f->name != NULL && rc == 0; f++) {
		struct tr_export_out tmp;
		const struct tr_export_out *out;
		struct tr_err why = TR_ERR_INIT;
		size_t i;

		if (strcmp(f->name, "bundle") == 0)
			continue;
		rc = tr_export__other(ctx, f, &tmp, &out, &why);
		if (rc < 0 && rc != TR_ENOMEM) {
			rc = 0;		/* not made from these data; the JSON
					 * record says why */
			tr_export_out_release(&tmp);
			continue;
		}
		if (rc < 0)
			rc = tr_err_set(bd->err, rc, "%s", why.msg);
		for (i = 0; rc == 0 && i < out->n; i++)
			rc = add_entry(bd, out->file[i].name,
			    out->file[i].data.data, out->file[i].data.len);
		if (rc == 0)
			json_array_append_new(bd->formats,
			    json_string(f->name));
		tr_export_out_release(&tmp);
	}
	return rc;
}

/* The QA report of the default profile, under report/. */
static int
add_report(struct bundle *bd, const struct tr_export_ctx *ctx)
{
	struct tr_report_info info;
	struct tr_export_out out;
	char path[300];
	size_t i;
	int rc;

	memset(&info, 0, sizeof(info));
	info.product = ctx->slug;
	info.version = ctx->version;
	info.created_at = ctx->created_at;
	memset(&out, 0, sizeof(out));
	rc = tr_report_build(&out, ctx->sub, ctx->qa, &info, bd->err);
	for (i = 0; rc == 0 && i < out.n; i++) {
		const char *nm = out.file[i].name;
		size_t len = strlen(nm);

		if (strncmp(nm, "btdf-", 5) == 0 && len > 4) {
			if (strcmp(nm + len - 4, ".png") == 0)
				bd->n_png++;
			else if (strcmp(nm + len - 4, ".exr") == 0)
				bd->n_exr++;
			else if (strcmp(nm + len - 4, ".svg") == 0 &&
			    (len < 10 || strcmp(nm + len - 10, "-scale.svg")
			    != 0) && strcmp(nm, "btdf-scale.svg") != 0)
				bd->n_polar++;
		}
		snprintf(path, sizeof(path), "report/%s", out.file[i].name);
		rc = add_entry(bd, path, out.file[i].data.data,
		    out.file[i].data.len);
	}
	tr_export_out_release(&out);
	return rc;
}

static int
add_raw(struct bundle *bd, const struct tr_submission *s)
{
	char path[4200];
	size_t i;
	int rc = 0;

	for (i = 0; i < s->n_raw && rc == 0; i++) {
		if (s->raw[i].data == NULL && s->raw[i].size > 0)
			return tr_err_set(bd->err, TR_EUSAGE, "bundle needs the "
			    "raw files loaded");
		snprintf(path, sizeof(path), "raw/%s", s->raw[i].path);
		rc = add_entry(bd, path, s->raw[i].data, s->raw[i].size);
	}
	bd->n_raw = s->n_raw;
	return rc;
}

/* bundle.json: what the bundle holds, the optional parts said outright
 * (TR_BUNDLE_PARTS_VERSION; docs/exports.md, "bundle"). */
static int
add_parts(struct bundle *bd, const struct tr_export_ctx *ctx)
{
	const char *maps = bd->n_polar == 0 ? "not-applicable" :
	    bd->n_png == bd->n_polar && bd->n_exr == bd->n_polar ? "included" :
	    "missing";
	json_t *j;
	char *text;
	int rc;

	j = json_pack("{s:i, s:s, s:i, s:O, s:{s:s, s:i, s:i, s:i, s:s?}, "
	    "s:i}", "bundle_parts", TR_BUNDLE_PARTS_VERSION, "product",
	    ctx->slug, "version", ctx->version, "exports", bd->formats,
	    "report", "maps", maps, "polar_plots", (int)bd->n_polar,
	    "png_maps", (int)bd->n_png, "exr_maps", (int)bd->n_exr,
	    "maps_missing_because", strcmp(maps, "missing") == 0 ?
	    "made without image support: the OpenImageIO plugin "
	    "(transreg-image.so) was not found" : NULL, "raw_files",
	    (int)bd->n_raw);
	if (j == NULL)
		return tr_err_set(bd->err, TR_ENOMEM, "out of memory");
	text = json_dumps(j, JSON_INDENT(2) | JSON_SORT_KEYS);
	json_decref(j);
	if (text == NULL)
		return tr_err_set(bd->err, TR_ENOMEM, "out of memory");
	rc = add_entry(bd, "bundle.json", text, strlen(text));
	free(text);
	return rc;
}


static int bundle_write(const struct tr_export_ctx *ctx,
    struct tr_export_out *out, struct tr_err *err);

/* Every other writer runs once, through a memo (this one's, unless the
 * caller has one): the JSON record and the scene take what the bundle's
 * own pass already made. */
int
tr_export__bundle(const struct tr_export_ctx *ctx, struct tr_export_out *out,
    struct tr_err *err)
{
	struct tr_export_memo *memo;
	struct tr_export_ctx c;
	int rc;

	if (ctx->memo != NULL)
		return bundle_write(ctx, out, err);
	if ((memo = malloc(sizeof(*memo))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	tr_export_memo_init(memo);
	c = *ctx;
	c.memo = memo;
	rc = bundle_write(&c, out, err);
	tr_export_memo_release(memo);
	free(memo);
	return rc;
}

static int
bundle_write(const struct tr_export_ctx *ctx, struct tr_export_out *out,
    struct tr_err *err)
{
	struct bundle bd;
	struct sink sk;
	struct tr_buf *b;
	char top[180], name[200];
	struct tr_err sink_err = TR_ERR_INIT;
	int rc, wrc;

	tr_export_basename(ctx, top, sizeof(top));
	snprintf(name, sizeof(name), "%s.tar.gz", top);
	if ((rc = tr_export_out_add(out, name, "application/gzip", &b,
	    err)) < 0)
		return rc;
	memset(&bd, 0, sizeof(bd));
	bd.top = top;
	bd.mtime = parse_utc(ctx->created_at);
	bd.err = err;
	tr_buf_init(&bd.sums, 1 << 20);
	if ((bd.formats = json_array()) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	sk.b = b;
	sk.err = &sink_err;	/* written by the writer thread */
	sk.rc = 0;
	if ((bd.a = archive_write_new()) == NULL) {
		json_decref(bd.formats);
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	if (archive_write_set_format_ustar(bd.a) != ARCHIVE_OK ||
	    archive_write_add_filter_gzip(bd.a) != ARCHIVE_OK ||
	    archive_write_set_options(bd.a, "gzip:!timestamp") != ARCHIVE_OK ||
	    archive_write_set_bytes_in_last_block(bd.a, 1) != ARCHIVE_OK ||
	    archive_write_open(bd.a, &sk, NULL, sink_write, NULL) !=
	    ARCHIVE_OK) {
		rc = tr_err_set(err, TR_ERROR, "bundle: %s",
		    archive_error_string(bd.a));
		goto done;
	}
	if (!ctx->serial)
		writer_start(&bd);
	rc = add_exports(&bd, ctx);
	if (rc == 0)
		rc = add_report(&bd, ctx);
	if (rc == 0)
		rc = add_raw(&bd, ctx->sub);
	if (rc == 0)
		rc = add_parts(&bd, ctx);
	/* the writer's first error came before this thread's, if any */
	if ((wrc = writer_finish(&bd, err)) < 0)
		rc = wrc;
	if (rc < 0 || (rc = add_entry(&bd, "SHA256SUMS", bd.sums.data,
	    bd.sums.len)) < 0)
		goto done;
	if (archive_write_close(bd.a) != ARCHIVE_OK) {
		if (sk.rc < 0)
			*err = sink_err;
		rc = sk.rc < 0 ? sk.rc : tr_err_set(err, TR_EIO, "bundle: %s",
		    archive_error_string(bd.a));
	}
done:
	(void)writer_finish(&bd, err);	/* not started: a no-op */
	archive_write_free(bd.a);
	tr_buf_release(&bd.sums);
	json_decref(bd.formats);
	return rc;
}
