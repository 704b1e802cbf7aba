/* check_energy.c - rules about integrated quantities:
 * gonio-sphere-agreement, energy-conservation and reflectance-split
 * (docs/qa.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qa/qa_int.h"

static const char *const gs_cols[] = {
	"set", "theta_in", "phi_in", "t_gonio", "t_sphere", "gonio_lo",
	"gonio_hi", "sphere_lo", "sphere_hi", "overlap", "ratio",
	"uncovered_frac", NULL
};

int
tr_qa__check_gonio_sphere(struct tr_qa__ctx *c, struct tr_qa_result *r,
    struct tr_err *err)
{
	const struct tr_qa_profile *p = c->p;
	size_t i, k, n = 0, nno = 0, nout = 0;
	double sum_ratio = 0, min_ratio = INFINITY, max_ratio = -INFINITY;
	double first_no = NAN, u_g = NAN, row[12];
	char list[96] = "";
	int rc;

	tr_qa__table_cols(r, gs_cols);
	for (i = 0; i < c->n_sets; i++) {
		const struct tr_qa__set *s = &c->sets[i];
		const struct tr_sphere_curve *cv;

		if (s->gs->kind != TR_KIND_BTDF)
			continue;
		if ((cv = tr_qa__curve_for(c, TR_Q_TRANSMITTANCE,
		    s->gs->side)) == NULL)
			continue;
		if (!isfinite(u_g))
			u_g = s->rel_unc;
		for (k = 0; k < s->gs->n_inc; k++) {
			const struct tr_incidence *inc = &s->gs->inc[k];
			double tg = s->tau[k], ts, us;
			int ov;

			ts = tr_num_interp(cv->theta_deg, cv->value, cv->n,
			    inc->theta_in_deg, 0);
			if (!isfinite(ts)) {
				nout++;
				continue;
			}
			us = tr_qa__curve_abs_unc(c, cv, inc->theta_in_deg, ts);
			row[0] = (double)s->index;
			row[1] = inc->theta_in_deg;
			row[2] = inc->phi_in_deg;
			row[3] = tg;
			row[4] = ts;
			row[5] = tg * (1 - s->rel_unc);
			row[6] = tg * (1 + s->rel_unc);
			row[7] = ts - us;
			row[8] = ts + us;
			ov = row[6] >= row[7] && row[5] <= row[8];
			row[9] = ov;
			row[10] = ts > 0 ? tg / ts : NAN;
			row[11] = s->quad[k].uncovered_frac;
			if ((rc = tr_qa__table_row(r, row, err)) < 0)
				return rc;
			n++;
			if (isfinite(row[10])) {
				sum_ratio += row[10];
				min_ratio = fmin(min_ratio, row[10]);
				max_ratio = fmax(max_ratio, row[10]);
			}
			if (!ov) {
				nno++;
				if (!(inc->theta_in_deg >= first_no))
					first_no = inc->theta_in_deg;
				tr_qa__list_add(list, sizeof(list),
				    inc->theta_in_deg);
			}
		}
	}
	tr_qa__metric(r, "n_angles", (double)n);
	tr_qa__metric(r, "n_no_overlap", (double)nno);
	tr_qa__metric(r, "n_out_of_range", (double)nout);
	tr_qa__metric(r, "mean_ratio", n ? sum_ratio / (double)n : NAN);
	tr_qa__metric(r, "min_ratio", n ? min_ratio : NAN);
	tr_qa__metric(r, "max_ratio", n ? max_ratio : NAN);
	tr_qa__metric(r, "first_no_overlap_deg", first_no);
	tr_qa__metric(r, "gonio_rel_unc", u_g);
	if (n == 0) {
		r->verdict = TR_QA_NA;
		tr_qa__reason(r, "needs a BTDF set and a sphere transmittance "
		    "curve of the same side with common angles");
		return 0;
	}
	if (nno == 0) {
		r->verdict = TR_QA_PASS;
		tr_qa__reason(r, "gonio and sphere agree within uncertainty at "
		    "all %zu incidences; mean T_g/T_s %.3f", n,
		    sum_ratio / (double)n);
	} else {
		r->verdict = (double)nno > p->gs_fail_share * (double)n ?
		    TR_QA_FAIL : TR_QA_WARN;
		tr_qa__reason(r, "no overlap of the error bars at %zu of %zu "
		    "incidences (theta_in %s); mean T_g/T_s %.3f", nno, n, list,
		    sum_ratio / (double)n);
	}
	return 0;
}

static const char *const en_cols[] = {
	"side", "theta_in", "phi_in", "r", "t", "sum", "unc", "r_source",
	"t_source", "verdict", NULL
};

struct comp {
	double	 v, u;			/* value, absolute uncertainty */
	int	 src;			/* 0 gonio, 1 sphere */
};

/* The best incidence of a kind-k set of side that matches (th, ph). */
static int
match_gonio(const struct tr_qa__ctx *c, enum tr_kind k, enum tr_side side,
    double th, double ph, struct comp *out)
{
	double best = INFINITY;
	size_t i, j;

	for (i = 0; i < c->n_sets; i++) {
		const struct tr_qa__set *s = &c->sets[i];

		if (s->gs->kind != k || s->gs->side != side)
			continue;
		for (j = 0; j < s->gs->n_inc; j++) {
			const struct tr_incidence *inc = &s->gs->inc[j];
			double d;

			if (!tr_qa__same_inc(c, th, ph, inc->theta_in_deg,
			    inc->phi_in_deg, c->isotropic))
				continue;
			d = fabs(th - inc->theta_in_deg) +
			    tr_num_phi_dist(ph, inc->phi_in_deg) / 360.0;
			if (d < best) {
				best = d;
				out->v = s->tau[j];
				out->u = s->rel_unc * s->tau[j];
				out->src = 0;
			}
		}
	}
	return isfinite(best);
}

static int
match_curve(const struct tr_qa__ctx *c, enum tr_quantity q,
    enum tr_side side, double th, struct comp *out)
{
	const struct tr_sphere_curve *cv = tr_qa__curve_for(c, q, side);
	double v;

	if (cv == NULL)
		return 0;
	v = tr_num_interp(cv->theta_deg, cv->value, cv->n, th, 0);
	if (!isfinite(v))
		return 0;
	out->v = v;
	out->u = tr_qa__curve_abs_unc(c, cv, th, v);
	out->src = 1;
	return 1;
}

struct en_state {
	size_t		 pairs, over, neg, comps;
	double		 max_sum, max_comp;
	enum tr_qa_verdict v;
	char		 what[160];	/* the worst finding, for the reason */
	enum tr_qa_verdict what_v;
};

static void
finding(struct en_state *e, enum tr_qa_verdict v, const char *msg)
{
	if (v > e->what_v || e->what[0] == '\0') {
		if (v == TR_QA_PASS && e->what[0] != '\0')
			return;
		snprintf(e->what, sizeof(e->what), "%s", msg);
		e->what_v = v;
	}
	e->v = tr_qa__worse(e->v, v);
}

static int
en_pair(struct tr_qa_result *r, struct en_state *e, enum tr_side side,
    double th, double ph, const struct comp *cr, const struct comp *ct,
    struct tr_err *err)
{
	double row[10], sum = cr->v + ct->v, u = cr->u + ct->u;
	enum tr_qa_verdict v;
	char msg[160];

	v = sum <= 1 ? TR_QA_PASS : sum <= 1 + u ? TR_QA_WARN : TR_QA_FAIL;
	row[0] = side;
	row[1] = th;
	row[2] = ph;
	row[3] = cr->v;
	row[4] = ct->v;
	row[5] = sum;
	row[6] = u;
	row[7] = cr->src;
	row[8] = ct->src;
	row[9] = v;
	e->pairs++;
	e->over += sum > 1;
	e->max_sum = fmax(e->max_sum, sum);
	if (v != TR_QA_PASS) {
		snprintf(msg, sizeof(msg), "R + T = %.3f %s 1 + %.3f at "
		    "theta_in %g (%s)", sum, v == TR_QA_FAIL ? ">" : "<=", u,
		    th, tr_side_name(side));
		finding(e, v, msg);
	} else {
		e->v = tr_qa__worse(e->v, v);
	}
	return tr_qa__table_row(r, row, err);
}

static void
en_component(struct en_state *e, const char *what, double th, double v,
    double u)
{
	char msg[160];

	e->comps++;
	e->max_comp = fmax(e->max_comp, v);
	if (v <= 1) {
		e->v = tr_qa__worse(e->v, TR_QA_PASS);
		return;
	}
	snprintf(msg, sizeof(msg), "%s %.3f above 1 at theta_in %g", what, v,
	    th);
	finding(e, v - u > 1 ? TR_QA_FAIL : TR_QA_WARN, msg);
}

int
tr_qa__check_energy(struct tr_qa__ctx *c, struct tr_qa_result *r,
    struct tr_err *err)
{
	struct en_state e;
	struct comp cr, ct;
	size_t i, j, k;
	int side, rc;
	char msg[160];

	memset(&e, 0, sizeof(e));
	e.v = TR_QA_NA;
	e.max_sum = e.max_comp = -INFINITY;
	tr_qa__table_cols(r, en_cols);
	/* Single components: negative BSDF values, integrals above 1. */
	for (i = 0; i < c->n_sets; i++) {
		const struct tr_qa__set *s = &c->sets[i];

		for (j = 0; j < s->gs->n_inc; j++) {
			const struct tr_incidence *inc = &s->gs->inc[j];

			for (k = 0; k < inc->n; k++)
				e.neg += inc->value[k] < 0;
			en_component(&e, s->gs->kind == TR_KIND_BTDF ? "tau" :
			    "rho", inc->theta_in_deg, s->tau[j],
			    s->rel_unc * fabs(s->tau[j]));
		}
	}
	for (i = 0; i < c->sub->n_curves; i++) {
		const struct tr_sphere_curve *cv = &c->sub->curves[i];

		for (k = 0; k < cv->n; k++) {
			if (cv->value[k] < 0)
				e.neg++;
			en_component(&e, cv->quantity == TR_Q_TRANSMITTANCE ?
			    "sphere T" : "sphere R", cv->theta_deg[k],
			    cv->value[k], tr_qa__curve_abs_unc(c, cv,
			    cv->theta_deg[k], cv->value[k]));
		}
	}
	if (e.neg > 0) {
		snprintf(msg, sizeof(msg), "%zu negative values", e.neg);
		finding(&e, TR_QA_FAIL, msg);
	}
	/* R + T per incidence, same lit side. */
	for (side = TR_SIDE_FRONT; side <= TR_SIDE_BACK; side++) {
		for (i = 0; i < c->n_sets; i++) {
			const struct tr_qa__set *s = &c->sets[i];

			if (s->gs->side != (enum tr_side)side)
				continue;
			for (j = 0; j < s->gs->n_inc; j++) {
				const struct tr_incidence *inc = &s->gs->inc[j];
				double th = inc->theta_in_deg;
				double ph = inc->phi_in_deg;

				if (s->gs->kind == TR_KIND_BRDF) {
					cr.v = s->tau[j];
					cr.u = s->rel_unc * s->tau[j];
					cr.src = 0;
					if (!match_gonio(c, TR_KIND_BTDF, side,
					    th, ph, &ct) && !match_curve(c,
					    TR_Q_TRANSMITTANCE, side, th, &ct))
						continue;
				} else {
					/* BTDF: only when no BRDF matches
					 * (that pair is counted above). */
					if (match_gonio(c, TR_KIND_BRDF, side,
					    th, ph, &cr) || !match_curve(c,
					    TR_Q_REFLECTANCE, side, th, &cr))
						continue;
					ct.v = s->tau[j];
					ct.u = s->rel_unc * s->tau[j];
					ct.src = 0;
				}
				if ((rc = en_pair(r, &e, side, th, ph, &cr, &ct,
				    err)) < 0)
					return rc;
			}
		}
		/* Both sphere curves: at the transmittance angles. */
		{
			const struct tr_sphere_curve *tc = tr_qa__curve_for(c,
			    TR_Q_TRANSMITTANCE, side);

			for (k = 0; tc != NULL && k < tc->n; k++) {
				if (!match_curve(c, TR_Q_REFLECTANCE, side,
				    tc->theta_deg[k], &cr))
					continue;
				ct.v = tc->value[k];
				ct.u = tr_qa__curve_abs_unc(c, tc,
				    tc->theta_deg[k], ct.v);
				ct.src = 1;
				if ((rc = en_pair(r, &e, side,
				    tc->theta_deg[k], NAN, &cr, &ct, err)) < 0)
					return rc;
			}
		}
	}
	r->verdict = e.v;
	tr_qa__metric(r, "n_pairs", (double)e.pairs);
	tr_qa__metric(r, "n_pairs_above_1", (double)e.over);
	tr_qa__metric(r, "max_sum", e.pairs ? e.max_sum : NAN);
	tr_qa__metric(r, "min_absorptance", e.pairs ? 1 - e.max_sum : NAN);
	tr_qa__metric(r, "n_negative", (double)e.neg);
	tr_qa__metric(r, "max_component", e.comps ? e.max_comp : NAN);
	tr_qa__metric(r, "isotropic_matching", c->isotropic);
	if (e.v == TR_QA_NA)
		tr_qa__reason(r, "no measurements");
	else if (e.v != TR_QA_PASS)
		tr_qa__reason(r, "%s", e.what);
	else if (e.pairs > 0)
		tr_qa__reason(r, "R + T <= 1 at all %zu incidences (max %.3f); "
		    "no component above 1, no negative values", e.pairs,
		    e.max_sum);
	else
		tr_qa__reason(r, "no component above 1, no negative values; no "
		    "R + T pairs (needs reflectance and transmittance of one "
		    "side)");
	return 0;
}

static const char *const sp_cols[] = {
	"set", "theta_in", "phi_in", "rho", "rs_cone", "f_bg", "rs", "rd",
	"lambda_cone", NULL
};

/* Specular and diffuse reflectance of one BRDF incidence. */
static int
split_one(const struct tr_qa__ctx *c, const struct tr_qa__set *s, size_t j,
    struct tr_num_cone_ws *w, double *row, struct tr_err *err)
{
	const struct tr_qa_profile *p = c->p;
	const struct tr_incidence *inc = &s->gs->inc[j];
	const struct tr_num_quad *q = &s->quad[j];
	double th = inc->theta_in_deg, ph = inc->phi_in_deg + 180;
	double ic, lc, ia, la, fbg, rs;
	int rc;

	if ((rc = tr_num_cone_annulus_ws(w, q, inc, th, ph,
	    p->cone_half_angle_deg,
	    p->cone_half_angle_deg + p->cone_bg_width_deg, &ic, &lc, &ia, &la,
	    err)) < 0)
		return rc;
	if (la > 0)
		fbg = ia / la;
	else if (q->covered_sr - lc > 0)
		fbg = (s->tau[j] - ic) / (q->covered_sr - lc);
	else
		fbg = 0;
	rs = fmax(0.0, ic - fbg * lc);
	row[0] = (double)s->index;
	row[1] = th;
	row[2] = inc->phi_in_deg;
	row[3] = s->tau[j];
	row[4] = ic;
	row[5] = fbg;
	row[6] = rs;
	row[7] = s->tau[j] - rs;
	row[8] = lc;
	return 0;
}

static enum tr_qa_verdict
compare(double got, double want, double u, double floor_abs, double *diff)
{
	double tol = u * want + floor_abs;

	*diff = got - want;
	if (fabs(*diff) <= tol)
		return TR_QA_PASS;
	return fabs(*diff) <= 2 * tol ? TR_QA_WARN : TR_QA_FAIL;
}

int
tr_qa__check_split(struct tr_qa__ctx *c, struct tr_qa_result *r,
    struct tr_err *err)
{
	const struct tr_qa_profile *p = c->p;
	const struct tr_submission *sub = c->sub;
	enum tr_side side = TR_SIDE_FRONT;
	double row[9], srd = 0, srs = 0, srho = 0, u = NAN, dd = NAN, ds = NAN;
	enum tr_qa_verdict v = TR_QA_PASS;
	struct tr_num_cone_ws *w = NULL;
	size_t i, j, n = 0;
	int rc, have_front = 0;

	tr_qa__table_cols(r, sp_cols);
	for (i = 0; i < c->n_sets; i++)
		if (c->sets[i].gs->kind == TR_KIND_BRDF &&
		    c->sets[i].gs->side == TR_SIDE_FRONT)
			have_front = 1;
	if (!have_front)
		side = TR_SIDE_BACK;
	for (i = 0; i < c->n_sets; i++) {
		const struct tr_qa__set *s = &c->sets[i];

		if (s->gs->kind != TR_KIND_BRDF)
			continue;
		if (w == NULL && (rc = tr_num_cone_ws_new(&w, err)) < 0)
			return rc;
		for (j = 0; j < s->gs->n_inc; j++) {
			if ((rc = split_one(c, s, j, w, row, err)) < 0 ||
			    (rc = tr_qa__table_row(r, row, err)) < 0) {
				tr_num_cone_ws_free(w);
				return rc;
			}
			if (s->gs->side != side)
				continue;
			if (!isfinite(u))
				u = s->rel_unc;
			srho += row[3];
			srs += row[6];
			srd += row[7];
			n++;
		}
	}
	tr_num_cone_ws_free(w);
	tr_qa__metric(r, "cone_half_angle_deg", p->cone_half_angle_deg);
	tr_qa__metric(r, "n_incidences", (double)n);
	if (n == 0) {
		r->verdict = TR_QA_NA;
		tr_qa__reason(r, "no BRDF to split");
		return 0;
	}
	c->have_split = 1;
	c->rdh_mean = srho / (double)n;
	c->rs_mean = srs / (double)n;
	c->rd_mean = srd / (double)n;
	tr_qa__metric(r, "rdh_mean", c->rdh_mean);
	tr_qa__metric(r, "rs_mean", c->rs_mean);
	tr_qa__metric(r, "rd_mean", c->rd_mean);
	tr_qa__metric(r, "rd_declared", sub->diffuse_reflectance >= 0 ?
	    sub->diffuse_reflectance : NAN);
	tr_qa__metric(r, "rs_declared", sub->specular_reflectance >= 0 ?
	    sub->specular_reflectance : NAN);
	tr_qa__metric(r, "tolerance_rel", u);
	if (sub->diffuse_reflectance >= 0)
		v = tr_qa__worse(v, compare(c->rd_mean,
		    sub->diffuse_reflectance, u, p->split_abs_floor, &dd));
	if (sub->specular_reflectance >= 0)
		v = tr_qa__worse(v, compare(c->rs_mean,
		    sub->specular_reflectance, u, p->split_abs_floor, &ds));
	tr_qa__metric(r, "rd_diff", dd);
	tr_qa__metric(r, "rs_diff", ds);
	r->verdict = v;
	if (sub->diffuse_reflectance < 0 && sub->specular_reflectance < 0)
		tr_qa__reason(r, "Rd %.3f, Rs %.3f (cone %g deg, %zu "
		    "incidences); no declared values to compare", c->rd_mean,
		    c->rs_mean, p->cone_half_angle_deg, n);
	else {
		char drd[32] = "none", drs[32] = "none";

		if (sub->diffuse_reflectance >= 0)
			snprintf(drd, sizeof(drd), "%.3f",
			    sub->diffuse_reflectance);
		if (sub->specular_reflectance >= 0)
			snprintf(drs, sizeof(drs), "%.3f",
			    sub->specular_reflectance);
		tr_qa__reason(r, "Rd %.3f (declared %s), Rs %.3f (declared "
		    "%s), cone %g deg: %s %.0f%% + %g", c->rd_mean, drd,
		    c->rs_mean, drs, p->cone_half_angle_deg,
		    v == TR_QA_PASS ? "agree within" : v == TR_QA_WARN ?
		    "within twice" : "beyond twice", 100 * u,
		    p->split_abs_floor);
	}
	return 0;
}
