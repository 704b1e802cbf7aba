/* uncert.c - the uncertainty every export states, and the -1/+1 sigma
 * variants (export --variant low|high).
 *
 * The relative standard uncertainty (1 sigma) of a number is that of the
 * measurement it came from, by the QA run's rules (qa/run.c): a gonio set
 * the profile's rel_unc when set, else its provenance's
 * relative_uncertainty, else the profile's default (the study's 15 %); a
 * sphere curve its provenance's, else the profile's sphere default (the
 * study's 5 %).  T is the transmittance the Radiance materials and the
 * Klems matrices are scaled to: the QA curve's source (the sphere curve
 * of the derived side, else that side's BTDF set).  R is that of Rd and
 * Rs: their source (the BRDF set or sphere reflectance curve of the
 * side); declared surface values state none, and the gonio default is
 * then assumed (said so).  A variant multiplies every transmittance by
 * 1 -/+ u_T and every reflectance by 1 -/+ u_R. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "common/xmlw.h"
#include "export/export.h"
#include "export/formats_int.h"
#include "qa/qa.h"

static const struct tr_gonio_set *
first_set(const struct tr_submission *s, enum tr_kind kind,
    enum tr_side side, size_t *index)
{
	size_t i;

	for (i = 0; i < s->n_sets; i++)
		if (s->sets[i].kind == kind && s->sets[i].side == side &&
		    s->sets[i].n_inc > 0) {
			*index = i;
			return &s->sets[i];
		}
	return NULL;
}

static const struct tr_sphere_curve *
first_curve(const struct tr_submission *s, enum tr_quantity q,
    enum tr_side side)
{
	size_t i;

	for (i = 0; i < s->n_curves; i++)
		if (s->curves[i].quantity == q && s->curves[i].side == side &&
		    s->curves[i].n > 0)
			return &s->curves[i];
	return NULL;
}

static void
of_set(const struct tr_qa_profile *p, const struct tr_gonio_set *g,
    size_t index, double *u, char *why, size_t len)
{
	if (p->rel_unc >= 0) {
		*u = p->rel_unc;
		snprintf(why, len, "gonio set %zu, the QA profile's", index);
	} else if (g->prov.relative_uncertainty > 0) {
		*u = g->prov.relative_uncertainty;
		snprintf(why, len, "gonio set %zu, declared", index);
	} else {
		*u = p->default_rel_unc;
		snprintf(why, len, "gonio set %zu, none declared: the study's "
		    "gonio default", index);
	}
}

static void
of_curve(const struct tr_qa_profile *p, const struct tr_sphere_curve *c,
    double *u, char *why, size_t len)
{
	if (c->prov.relative_uncertainty > 0) {
		*u = c->prov.relative_uncertainty;
		snprintf(why, len, "sphere %s curve (%s), declared",
		    tr_quantity_name(c->quantity), tr_side_name(c->side));
	} else {
		*u = p->sphere_default_rel_unc;
		snprintf(why, len, "sphere %s curve (%s), none declared: the "
		    "study's sphere default", tr_quantity_name(c->quantity),
		    tr_side_name(c->side));
	}
}

void
tr_export__uncertainty(const struct tr_export_ctx *ctx,
    struct tr_export__unc *u)
{
	const struct tr_submission *s = ctx->sub;
	struct tr_qa_profile defprof;
	const struct tr_qa_profile *p;
	const struct tr_gonio_set *g;
	const struct tr_sphere_curve *c;
	enum tr_side side = TR_SIDE_FRONT;
	enum tr_qa_source rsrc = TR_QA_SRC_NONE;
	size_t index;

	memset(u, 0, sizeof(*u));
	u->t = u->r = NAN;
	tr_qa_profile_init(&defprof);
	p = ctx->qa != NULL ? &ctx->qa->profile : &defprof;
	if (ctx->qa != NULL) {
		side = ctx->qa->derived.side;
		rsrc = ctx->qa->derived.rd.source;
	}
	u->sign = (ctx->flags & TR_EXPORT_LOW) ? -1 :
	    (ctx->flags & TR_EXPORT_HIGH) ? 1 : 0;
	if ((c = first_curve(s, TR_Q_TRANSMITTANCE, side)) != NULL)
		of_curve(p, c, &u->t, u->t_why, sizeof(u->t_why));
	else if ((g = first_set(s, TR_KIND_BTDF, side, &index)) != NULL)
		of_set(p, g, index, &u->t, u->t_why, sizeof(u->t_why));
	if (rsrc == TR_QA_SRC_SPHERE && (c = first_curve(s, TR_Q_REFLECTANCE,
	    side)) != NULL)
		of_curve(p, c, &u->r, u->r_why, sizeof(u->r_why));
	else if (rsrc == TR_QA_SRC_GONIO && (g = first_set(s, TR_KIND_BRDF,
	    side, &index)) != NULL)
		of_set(p, g, index, &u->r, u->r_why, sizeof(u->r_why));
	else if ((g = first_set(s, TR_KIND_BRDF, side, &index)) != NULL)
		of_set(p, g, index, &u->r, u->r_why, sizeof(u->r_why));
	else if (s->diffuse_reflectance >= 0) {
		u->r = p->default_rel_unc;
		snprintf(u->r_why, sizeof(u->r_why), "declared surface "
		    "values, which state none: the study's gonio default "
		    "assumed");
	}
	u->ft = isfinite(u->t) ? 1 + u->sign * u->t : 1;
	u->fr = isfinite(u->r) ? 1 + u->sign * u->r : 1;
}

const char *
tr_export__variant_name(int flags)
{
	return (flags & TR_EXPORT_LOW) ? "low" : (flags & TR_EXPORT_HIGH) ?
	    "high" : NULL;
}

int
tr_export__uncertainty_lines(const struct tr_export_ctx *ctx,
    const char *prefix, struct tr_buf *b, struct tr_err *err)
{
	struct tr_export__unc u;
	char t[TR_XMLW_NUM_MAX], r[TR_XMLW_NUM_MAX], ft[TR_XMLW_NUM_MAX],
	    fr[TR_XMLW_NUM_MAX];
	int rc;

	tr_export__uncertainty(ctx, &u);
	if (isfinite(u.t))
		tr_xmlw_fixed_trim(t, u.t * 100, 2);
	else
		snprintf(t, sizeof(t), "-");
	if (isfinite(u.r))
		tr_xmlw_fixed_trim(r, u.r * 100, 2);
	else
		snprintf(r, sizeof(r), "-");
	if ((rc = tr_buf_printf(b, err, "%suncertainty: 1 sigma, relative "
	    "(the study: gonio 15 %%, sphere 5 %%, unless declared): "
	    "transmittance %s %% (%s), reflectance %s %% (%s)\n", prefix, t,
	    isfinite(u.t) ? u.t_why : "no transmittance data", r,
	    isfinite(u.r) ? u.r_why : "no reflectance data")) < 0)
		return rc;
	if (u.sign == 0)
		return tr_buf_printf(b, err, "%svariant: nominal (the export "
		    "variants low and high are the -1/+1 sigma materials)\n",
		    prefix);
	tr_xmlw_fixed(ft, u.ft, 4);
	tr_xmlw_fixed(fr, u.fr, 4);
	return tr_buf_printf(b, err, "%svariant: %s (%s1 sigma): every "
	    "transmittance below is the measured one x %s, every reflectance "
	    "x %s; not a measurement, a bound for a simulation\n", prefix,
	    u.sign < 0 ? "low" : "high", u.sign < 0 ? "-" : "+", ft, fr);
}
