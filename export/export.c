/* export.c - the table of export formats and what every writer shares. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/textw.h"
#include "common/version.h"
#include "export/export.h"
#include "export/formats_int.h"

const struct tr_export_format tr_export_formats[] = {
#define TR_EXPORT_FORMAT(name, version, summary, use, fn, qa_need) \
	{ name, version, summary, use, fn, qa_need },
#include "export/formats_int.h"
#undef TR_EXPORT_FORMAT
	{ NULL, 0, NULL, NULL, NULL, 0 }
};

const struct tr_export_format *
tr_export_format_find(const char *name)
{
	const struct tr_export_format *f;

	for (f = tr_export_formats; f->name != NULL; f++)
		if (strcmp(f->name, name) == 0)
			return f;
	return NULL;
}

int
tr_export_run(const struct tr_export_format *fmt,
    const struct tr_export_ctx *ctx, struct tr_export_out *out,
    struct tr_err *err)
{
	memset(out, 0, sizeof(*out));
	/* The slug is written unquoted (file names, identifiers): refuse
	 * a store that holds anything else rather than write it. */
	if (!tr_slug_valid(ctx->slug))
		return tr_err_set(err, TR_EUSAGE, "export: the product slug is "
		    "not a slug (a-z, 0-9, '-')");
	if ((ctx->flags & (TR_EXPORT_LOW | TR_EXPORT_HIGH)) != 0) {
		if ((ctx->flags & TR_EXPORT_LOW) && (ctx->flags &
		    TR_EXPORT_HIGH))
			return tr_err_set(err, TR_EUSAGE, "export: one variant, "
			    "low or high");
		if (!tr_export_format_has_variants(fmt))
			return tr_err_set(err, TR_EUSAGE, "'%s' has no -1/+1 "
			    "sigma variant (trans-normal, trans-diffuse, "
			    "transdata, bsdf-xml, bsdf-ttree and scene have)%s",
			    fmt->name, strcmp(fmt->name, "json") == 0 ? ": the "
			    "JSON record is the measured values, each curve "
			    "with its -1/+1 sigma band (low, high); a scaled "
			    "copy would pass for a measurement" : "");
		if (strcmp(fmt->name, "bsdf-xml") == 0 && ctx->sub->n_docs > 0)
			return tr_err_set(err, TR_EUSAGE, "bsdf-xml: a product "
			    "that came as BSDF XML goes out as measured, with "
			    "no variant");
	}
	return fmt->write(ctx, out, err);
}

int
tr_export_format_has_variants(const struct tr_export_format *fmt)
{
	static const char *const with[] = { "trans-normal", "trans-diffuse",
		"transdata", "bsdf-xml", "bsdf-ttree", "scene", NULL };
	int i;

	for (i = 0; with[i] != NULL; i++)
		if (strcmp(fmt->name, with[i]) == 0)
			return 1;
	return 0;
}

int
tr_export_format_needs_raw(const struct tr_export_format *fmt)
{
	return strcmp(fmt->name, "bundle") == 0;
}

int
tr_export_out_add(struct tr_export_out *out, const char *name,
    const char *media_type, struct tr_buf **buf, struct tr_err *err)
{
	struct tr_export_file *f;
	size_t n = strlen(name);

	if (out->n >= TR_EXPORT_MAX_FILES)
		return tr_err_set(err, TR_ETOOBIG, "more than %d files in one "
		    "export", TR_EXPORT_MAX_FILES);
	if (n == 0 || n >= sizeof(f->name) || strchr(name, '/') != NULL)
		return tr_err_set(err, TR_EUSAGE, "bad export file name '%s'",
		    name);
	f = &out->file[out->n++];
	memcpy(f->name, name, n + 1);
	f->media_type = media_type;
	tr_buf_init(&f->data, TR_EXPORT_MAX_BYTES);
	*buf = &f->data;
	return 0;
}

void
tr_export_out_release(struct tr_export_out *out)
{
	size_t i;

	if (out == NULL)
		return;
	for (i = 0; i < out->n && i < TR_EXPORT_MAX_FILES; i++)
		tr_buf_release(&out->file[i].data);
	out->n = 0;
}

void
tr_export_memo_init(struct tr_export_memo *m)
{
	memset(m, 0, sizeof(*m));
}

void
tr_export_memo_release(struct tr_export_memo *m)
{
	size_t i;

	if (m == NULL)
		return;
	for (i = 0; i < TR_EXPORT_MAX_FORMATS; i++) {
		tr_export_out_release(m->row[i].out);
		free(m->row[i].out);
	}
	memset(m, 0, sizeof(*m));
}

/* tr_export_run, or what ctx->keep holds of it; an output made here is
 * given to ctx->keep. */
static int
run_keep(const struct tr_export_format *f, const struct tr_export_ctx *ctx,
    struct tr_export_out *out, struct tr_err *why)
{
	int rc;

	memset(out, 0, sizeof(*out));
	if (ctx->keep != NULL && ctx->keep->get(ctx->keep->arg, f, ctx->flags,
	    out) == 1)
		return 0;
	tr_export_out_release(out);
	if ((rc = tr_export_run(f, ctx, out, why)) == 0 && ctx->keep != NULL)
		ctx->keep->put(ctx->keep->arg, f, ctx->flags, out);
	return rc;
}

int
tr_export_run_kept(const struct tr_export_format *fmt,
    const struct tr_export_ctx *ctx, struct tr_export_out *out,
    struct tr_err *err)
{
	struct tr_export_out tmp;
	const struct tr_export_out *o;
	size_t i;
	int rc;

	memset(out, 0, sizeof(*out));
	rc = tr_export__other(ctx, fmt, &tmp, &o, err);
	if (o == &tmp) {		/* made here, for the caller alone */
		*out = tmp;
		return rc;
	}
	if (rc < 0)
		return rc;
	for (i = 0; i < o->n; i++) {	/* the memo's: a copy */
		struct tr_buf *b;

		if ((rc = tr_export_out_add(out, o->file[i].name,
		    o->file[i].media_type, &b, err)) < 0 ||
		    (o->file[i].data.len > 0 && (rc = tr_buf_add(b,
		    o->file[i].data.data, o->file[i].data.len, err)) < 0))
			return rc;
	}
	return 0;
}

int
tr_export__other(const struct tr_export_ctx *ctx,
    const struct tr_export_format *f, struct tr_export_out *tmp,
    const struct tr_export_out **out, struct tr_err *why)
{
	size_t k = (size_t)(f - tr_export_formats);
	struct tr_export_memo_row *r;

	memset(tmp, 0, sizeof(*tmp));
	if (ctx->memo == NULL || k >= TR_EXPORT_MAX_FORMATS) {
		*out = tmp;
		return run_keep(f, ctx, tmp, why);
	}
	r = &ctx->memo->row[k];
	if (!r->done) {
		if ((r->out = malloc(sizeof(*r->out))) == NULL) {
			*out = tmp;
			return tr_err_set(why, TR_ENOMEM, "out of memory");
		}
		tr_err_clear(&r->why);
		r->rc = run_keep(f, ctx, r->out, &r->why);
		if (r->rc == TR_ENOMEM) {	/* not kept: may pass */
			*why = r->why;
			tr_export_out_release(r->out);
			free(r->out);
			r->out = NULL;
			*out = tmp;
			return TR_ENOMEM;
		}
		r->done = 1;
	}
	*out = r->out;
	if (r->rc < 0)
		*why = r->why;
	return r->rc;
}

void
tr_export_basename_of(const char *slug, int version, int flags, char *buf,
    size_t len)
{
	const char *v = tr_export__variant_name(flags);

	snprintf(buf, len, "%s-v%d%s%s", slug, version, v != NULL ? "-" : "",
	    v != NULL ? v : "");
}

void
tr_export_basename(const struct tr_export_ctx *ctx, char *buf, size_t len)
{
	tr_export_basename_of(ctx->slug, ctx->version, ctx->flags, buf, len);
}

int
tr_export_header(const struct tr_export_ctx *ctx,
    const struct tr_export_format *fmt, const char *prefix,
    struct tr_buf *b, struct tr_err *err)
{
	const struct tr_submission *s = ctx->sub;
	struct tr_textw w;

	/* Names and dates are registry text: one line each, through the
	 * sanitizer, so that nothing in them can end the comment. */
	tr_textw_init(&w, b, err);
	tr_textw_printf(&w, "%sproduct: %s@%d (", prefix, ctx->slug,
	    ctx->version);
	tr_textw_text(&w, ctx->status);
	tr_textw_printf(&w, ")\n%sname: ", prefix);
	tr_textw_text(&w, s->product_name);
	tr_textw_printf(&w, "\n%smanufacturer: ", prefix);
	tr_textw_text(&w, s->manufacturer_name);
	tr_textw_printf(&w, " (");
	tr_textw_text(&w, s->manufacturer_slug);
	tr_textw_printf(&w, ")\n%sexport: %s/%d\n%stransreg: %s\n"
	    "%scontent-sha256: ", prefix, fmt->name, fmt->version, prefix,
	    TR_VERSION, prefix);
	tr_textw_text(&w, s->content_sha256);
	tr_textw_printf(&w, "\n%sversion-created: ", prefix);
	tr_textw_text(&w, ctx->created_at);
	tr_textw_printf(&w, "\n");
	if (w.rc < 0)
		return w.rc;
	return tr_export__uncertainty_lines(ctx, prefix, b, err);
}
