/* json.c - the JSON record export: an IGSDB-like description of one
 * version with its derived quantities, QA summary, provenance and the
 * SHA-256 of every other export of the same version. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "common/hash.h"
#include "common/version.h"
#include "export/formats_int.h"
#include "export/rad.h"
#include "export/record.h"
#include "qa/json.h"

#define RECORD_FORMAT	"transreg-record/1"

static json_t *
qa_summary(const struct tr_qa_run *run)
{
	json_t *checks = json_array();
	char ruleset[64];
	size_t i;

	for (i = 0; i < run->n_results; i++)
		json_array_append_new(checks, json_pack("{s:s, s:i, s:s, s:s}",
		    "check", run->results[i].name, "rule_version",
		    run->results[i].version, "verdict",
		    tr_qa_verdict_name(run->results[i].verdict), "reason",
		    run->results[i].reason));
	snprintf(ruleset, sizeof(ruleset), "%s/%d", TR_QA_RULESET_NAME,
	    run->ruleset_version);
	return json_pack("{s:s, s:s, s:s, s:o}", "ruleset", ruleset, "profile",
	    "default", "verdict", tr_qa_verdict_name(tr_qa_run_verdict(run)),
	    "checks", checks);
}

static json_t *
jnum(double v)
{
	return isfinite(v) ? json_real(v) : json_null();
}

/* What Radiance will render from each Radiance export, per sphere angle
 * and under a uniform sky, against the measured curve (export/rad.h). */
static json_t *
fidelity(const struct tr_export_ctx *ctx)
{
	static const char *const formats[] = { "trans-normal",
	    "trans-diffuse", "transdata", NULL };
	json_t *o = json_object();
	int i;

	for (i = 0; formats[i] != NULL; i++) {
		struct tr_rad_fidelity f;
		struct tr_err why = TR_ERR_INIT;
		json_t *rows, *reals;
		size_t k;

		memset(&f, 0, sizeof(f));
		if (tr_rad_fidelity(ctx, ctx->flags, formats[i], &f, &why) < 0) {
			json_object_set_new(o, formats[i], json_pack("{s:s}",
			    "unavailable", why.msg));
			tr_rad_fidelity_release(&f);
			continue;
		}
		rows = json_array();
		for (k = 0; k < f.n; k++)
			json_array_append_new(rows, json_pack("{s:o, s:o, s:o, "
			    "s:o, s:o, s:o, s:o}", "theta_deg",
			    jnum(f.row[k].theta_deg),
			    "measured", jnum(f.row[k].measured), "target",
			    jnum(f.row[k].target), "rendered",
			    jnum(f.row[k].rendered), "deviation",
			    jnum(f.row[k].deviation), "reflectance_rendered",
			    jnum(f.row[k].r_rendered), "reflectance_deviation",
			    jnum(f.row[k].r_deviation)));
		reals = json_array();
		for (k = 0; k < f.n_reals && k < 7; k++)
			json_array_append_new(reals, jnum(f.reals[k]));
		json_object_set_new(o, formats[i], json_pack("{s:s, s:s, s:b, "
		    "s:o, s:s, s:o, s:{s:o, s:o, s:o, s:o, s:o, s:o}, s:o, "
		    "s:o, s:o}", "material",
		    f.material, "method", f.method, "fresnel", f.fresnel,
		    "reals", reals, "curve_source", f.curve_source ?
		    f.curve_source : "none", "angles", rows, "uniform_sky",
		    "measured", jnum(f.sky_measured), "target",
		    jnum(f.sky_target), "rendered", jnum(f.sky_rendered),
		    "deviation", jnum(f.sky_deviation),
		    "reflectance_rendered", jnum(f.sky_r_rendered),
		    "reflectance_deviation", jnum(f.sky_r_deviation),
		    "max_abs_deviation", jnum(f.max_abs_deviation),
		    "reflectance_measured", jnum(f.r_measured),
		    "reflectance_max_abs_deviation",
		    jnum(f.r_max_abs_deviation)));
		tr_rad_fidelity_release(&f);
	}
	return o;
}

/* Run every other writer and list its files' hashes; a format that
 * cannot be made from these data is listed with the reason. */
static int
other_exports(const struct tr_export_ctx *ctx, json_t *files,
    json_t *unavailable, struct tr_err *err)
{
	const struct tr_export_format *f;

	for (f = tr_export_formats; f->name != NULL; f++) {
		struct tr_export_out tmp;
		const struct tr_export_out *out;
		struct tr_err why = TR_ERR_INIT;
		size_t i;
		int rc;

		if (strcmp(f->name, "json") == 0 || strcmp(f->name, "bundle")
		    == 0)
			continue;
		rc = tr_export__other(ctx, f, &tmp, &out, &why);
		if (rc == TR_ENOMEM) {
			tr_export_out_release(&tmp);
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		}
		if (rc < 0) {
			json_array_append_new(unavailable, json_pack("{s:s, s:s}",
			    "format", f->name, "reason", why.msg));
			tr_export_out_release(&tmp);
			continue;
		}
		for (i = 0; i < out->n; i++) {
			char hex[TR_SHA256_HEX];

			tr_sha256_hex(out->file[i].data.data ?
			    (const void *)out->file[i].data.data : "",
			    out->file[i].data.len, hex);
			json_array_append_new(files, json_pack("{s:s, s:i, s:s, "
			    "s:s, s:I}", "format", f->name, "format_version",
			    f->version, "file", out->file[i].name, "sha256", hex,
			    "size", (json_int_t)out->file[i].data.len));
		}
		tr_export_out_release(&tmp);
	}
	return 0;
}

/* The uncertainty of the record's numbers (export/uncert.c). */
static json_t *
uncertainty(const struct tr_export_ctx *ctx)
{
	struct tr_export__unc u;

	tr_export__uncertainty(ctx, &u);
	return json_pack("{s:s, s:{s:o, s:s}, s:{s:o, s:s}}",
	    "meaning", "relative standard uncertainty (1 sigma); the study: "
	    "gonio 15 %, sphere 5 %, unless the manifest declares other",
	    "transmittance", "relative", jnum(u.t), "from",
	    isfinite(u.t) ? u.t_why : "no transmittance data",
	    "reflectance", "relative", jnum(u.r), "from",
	    isfinite(u.r) ? u.r_why : "no reflectance data");
}

/* T(theta), the QA curve the exports are made from, with its band:
 * value (1 -/+ u_T) at every angle. */
static json_t *
transmittance_curve(const struct tr_export_ctx *ctx)
{
	const struct tr_qa_derived *d = &ctx->qa->derived;
	const struct tr_qa_curve *cv = d->tdh_sphere.n > 0 ? &d->tdh_sphere :
	    &d->tdh_gonio;
	struct tr_export__unc u;
	json_t *pts = json_array();
	size_t i;

	tr_export__uncertainty(ctx, &u);
	for (i = 0; i < cv->n; i++)
		json_array_append_new(pts, json_pack("{s:o, s:o, s:o, s:o}",
		    "theta_deg", jnum(cv->theta_deg[i]), "value",
		    jnum(cv->value[i]), "low", jnum(isfinite(u.t) ?
		    cv->value[i] * (1 - u.t) : NAN), "high",
		    jnum(isfinite(u.t) ? cv->value[i] * (1 + u.t) : NAN)));
	return json_pack("{s:s, s:s, s:o, s:s, s:o}", "source",
	    cv->n == 0 ? "none" : d->tdh_sphere.n > 0 ? "sphere" : "gonio",
	    "side", tr_side_name(d->side), "relative_uncertainty", jnum(u.t),
	    "band", "low = value (1 - u), high = value (1 + u): the -1/+1 "
	    "sigma variants' curve", "points", pts);
}

static int
json_write(const struct tr_export_ctx *ctx, struct tr_export_out *out,
    struct tr_err *err);

/* The other writers run through a memo (this one's, unless the caller
 * has one), so that the scene takes the models they already made. */
int
tr_export__json(const struct tr_export_ctx *ctx, struct tr_export_out *out,
    struct tr_err *err)
{
	struct tr_export_memo *memo;
	struct tr_export_ctx c;
	int rc;

	if (ctx->memo != NULL)
		return json_write(ctx, out, err);
	if ((memo = malloc(sizeof(*memo))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	tr_export_memo_init(memo);
	c = *ctx;
	c.memo = memo;
	rc = json_write(&c, out, err);
	tr_export_memo_release(memo);
	free(memo);
	return rc;
}

static int
json_write(const struct tr_export_ctx *ctx, struct tr_export_out *out,
    struct tr_err *err)
{
	const struct tr_export_format *self = tr_export_format_find("json");
	const struct tr_submission *s = ctx->sub;
	json_t *root, *sets = json_array(), *curves = json_array();
	json_t *files = json_array(), *unavailable = json_array();
	struct tr_buf *b;
	char base[180], name[200], *text = NULL;
	size_t i;
	int rc;

	for (i = 0; i < s->n_sets; i++)
		json_array_append_new(sets, tr_record_set(&s->sets[i]));
	for (i = 0; i < s->n_curves; i++)
		json_array_append_new(curves, tr_record_curve(&s->curves[i]));
	if ((rc = other_exports(ctx, files, unavailable, err)) < 0) {
		json_decref(sets);
		json_decref(curves);
		json_decref(files);
		json_decref(unavailable);
		return rc;
	}
	root = json_pack("{s:s, s:{s:s, s:i, s:s}, s:{s:s, s:o, s:s, s:o, "
	    "s:o}, s:{s:s, s:s, s:o}, s:i, s:s, s:s, s:s, s:o, s:o, s:o, s:o, "
	    "s:o, s:o, s:o, s:o, s:o}",
	    "format", RECORD_FORMAT,
	    "export", "format", self ? self->name : "json", "format_version",
	    self ? self->version : 1, "transreg", TR_VERSION,
	    "product", "slug", ctx->slug, "name",
	    tr_record_str(s->product_name), "type", s->product_type ?
	    s->product_type : "", "thickness_mm",
	    tr_record_num(s->thickness_mm), "description",
	    tr_record_str(s->description),
	    "manufacturer", "slug", s->manufacturer_slug ?
	    s->manufacturer_slug : "", "name", s->manufacturer_name ?
	    s->manufacturer_name : "", "contact",
	    tr_record_str(s->manufacturer_contact),
	    "version", ctx->version, "status", ctx->status,
	    "created_at", ctx->created_at ? ctx->created_at : "",
	    "content_sha256", s->content_sha256,
	    "note", tr_record_str(s->note),
	    "surface", json_pack("{s:o, s:o}", "diffuse_reflectance",
	    tr_record_num(s->diffuse_reflectance), "specular_reflectance",
	    tr_record_num(s->specular_reflectance)),
	    "derived", tr_qa_derived_json(&ctx->qa->derived),
	    "qa", qa_summary(ctx->qa),
	    "measurements", sets, "sphere_curves", curves,
	    "raw_files", tr_record_raw_files(s),
	    "exports", files, "exports_unavailable", unavailable);
	if (root != NULL) {
		json_object_set_new(root, "radiance_fidelity", fidelity(ctx));
		json_object_set_new(root, "uncertainty", uncertainty(ctx));
		json_object_set_new(root, "transmittance_curve",
		    transmittance_curve(ctx));
	}
	json_object_set_new(root, "summary", tr_record_summary(ctx->sub));
	if (root == NULL)
		return tr_err_set(err, TR_ENOMEM, "cannot build the JSON record");
	text = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(10) |
	    JSON_PRESERVE_ORDER);
	json_decref(root);
	if (text == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	tr_export_basename(ctx, base, sizeof(base));
	snprintf(name, sizeof(name), "%s.json", base);
	if ((rc = tr_export_out_add(out, name, "application/json", &b,
	    err)) == 0 && (rc = tr_buf_puts(b, text, err)) == 0)
		rc = tr_buf_puts(b, "\n", err);
	free(text);
	return rc;
}
