/* export.c - the table of export formats and what every writer shares. */
#include <stdio.h>
#include <string.h>

#include "common/version.h"
#include "export/export.h"
#include "export/formats_int.h"

const struct tr_export_format tr_export_formats[] = {
#define TR_EXPORT_FORMAT(name, version, summary, fn) \
	{ name, version, summary, fn },
#include "export/formats_int.h"
#undef TR_EXPORT_FORMAT
	{ NULL, 0, NULL, NULL }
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
	return fmt->write(ctx, out, err);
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
tr_export_basename(const struct tr_export_ctx *ctx, char *buf, size_t len)
{
	snprintf(buf, len, "%s-v%d", ctx->slug, ctx->version);
}

int
tr_export_header(const struct tr_export_ctx *ctx,
    const struct tr_export_format *fmt, const char *prefix,
    struct tr_buf *b, struct tr_err *err)
{
	const struct tr_submission *s = ctx->sub;

	return tr_buf_printf(b, err,
	    "%sproduct: %s@%d (%s)\n"
	    "%sname: %s\n"
	    "%smanufacturer: %s (%s)\n"
	    "%sexport: %s/%d\n"
	    "%stransreg: %s\n"
	    "%scontent-sha256: %s\n"
	    "%sversion-created: %s\n",
	    prefix, ctx->slug, ctx->version, ctx->status,
	    prefix, s->product_name ? s->product_name : "",
	    prefix, s->manufacturer_name ? s->manufacturer_name : "",
	    s->manufacturer_slug ? s->manufacturer_slug : "",
	    prefix, fmt->name, fmt->version,
	    prefix, TR_VERSION,
	    prefix, s->content_sha256,
	    prefix, ctx->created_at ? ctx->created_at : "");
}
