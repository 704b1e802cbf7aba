/* check_symmetry.c - rules about the shape of the distribution:
 * rotational-invariance, ideal-diffuser and reciprocity (docs/qa.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "qa/qa_int.h"

static const char *const rot_cols[] = {
	"set", "theta_in_a", "phi_in_a", "theta_in_b", "phi_in_b", "n",
	"max_rel_dev", "rms_rel_dev", "share_beyond_tol", "tolerance",
	"verdict", NULL
};

/* Azimuthal variation around each outgoing ring at normal incidence. */
static void
ring_dev(const struct tr_qa__set *s, size_t b, struct tr_qa__stat *st)
{
	const struct tr_num_quad *q = &s->quad[b];
	const struct tr_incidence *inc = &s->gs->inc[b];
	size_t r, k;

	for (r = 0; r < q->n_ring; r++) {
		const struct tr_num_ring *g = &q->ring[r];
		double m = 0;

		if (g->n < 3)
			continue;
		for (k = 0; k < g->n; k++)
			m += inc->value[q->order[g->start + k]];
		m /= (double)g->n;
		if (!(m > 0) || m < s->det_limit)
			continue;
		for (k = 0; k < g->n; k++) {
			size_t i = q->order[g->start + k];

			tr_qa__stat_add(st, fabs(inc->value[i] - m) / m,
			    q->weight_sr[i], s->rel_unc);
		}
	}
}

/* Incidence b against incidence a at the same theta_in: b's samples
 * rotated by phi_in(a) - phi_in(b) and evaluated on a. */
static int
pair_dev(const struct tr_qa__set *s, size_t a, size_t b,
    struct tr_qa__stat *st, struct tr_err *err)
{
	const struct tr_incidence *ia = &s->gs->inc[a], *ib = &s->gs->inc[b];
	struct tr_num_eval e;
	double dphi = ib->phi_in_deg - ia->phi_in_deg, va, vb, m;
	size_t k;
	int rc;

	if ((rc = tr_num_eval_init(&e, &s->quad[a], ia, err)) < 0)
		return rc;
	for (k = 0; k < ib->n; k++) {
		if (tr_num_eval(&e, ib->theta_deg[k], ib->phi_deg[k] - dphi,
		    &va) < 0)
			continue;
		vb = ib->value[k];
		m = (va + vb) / 2;
		if (!(m > 0) || m < s->det_limit)
			continue;
		tr_qa__stat_add(st, fabs(va - vb) / (va + vb),
		    s->quad[b].weight_sr[k], s->rel_unc);
	}
	tr_num_eval_release(&e);
	return 0;
}

int
tr_qa__check_rotational(struct tr_qa__ctx *c, struct tr_qa_result *r,
    struct tr_err *err)
{
	const struct tr_qa_profile *p = c->p;
	struct tr_qa__stat all, st;
	enum tr_qa_verdict v = TR_QA_NA, rv;
	size_t i, a, b, rows = 0, nwarn = 0, nfail = 0;
	double worst_tol = NAN, worst_th = NAN, worst_max = -1, row[11];
	int rc;

	tr_qa__table_cols(r, rot_cols);
	tr_qa__stat_init(&all);
	for (i = 0; i < c->n_sets; i++) {
		const struct tr_qa__set *s = &c->sets[i];
		const struct tr_gonio_set *gs = s->gs;

		for (b = 0; b < gs->n_inc; b++) {
			const struct tr_incidence *ib = &gs->inc[b];

			tr_qa__stat_init(&st);
			a = b;
			if (ib->theta_in_deg <= p->theta_match_deg) {
				ring_dev(s, b, &st);
			} else {
				for (a = 0; a < b; a++)
					if (fabs(gs->inc[a].theta_in_deg -
					    ib->theta_in_deg) <=
					    p->theta_match_deg)
						break;
				if (a == b)
					continue;
				if ((rc = pair_dev(s, a, b, &st, err)) < 0)
					return rc;
			}
			if (st.n == 0)
				continue;
			rv = tr_qa__dev_verdict(st.max, tr_qa__stat_share(&st),
			    s->rel_unc, p->outlier_share);
			row[0] = (double)s->index;
			row[1] = gs->inc[a].theta_in_deg;
			row[2] = gs->inc[a].phi_in_deg;
			row[3] = a == b ? NAN : ib->theta_in_deg;
			row[4] = a == b ? NAN : ib->phi_in_deg;
			row[5] = (double)st.n;
			row[6] = st.max;
			row[7] = tr_qa__stat_rms(&st);
			row[8] = tr_qa__stat_share(&st);
			row[9] = s->rel_unc;
			row[10] = rv;
			if ((rc = tr_qa__table_row(r, row, err)) < 0)
				return rc;
			rows++;
			nwarn += rv == TR_QA_WARN;
			nfail += rv == TR_QA_FAIL;
			if (rows == 1 || rv > v || (rv == v &&
			    st.max > worst_max)) {
				worst_tol = s->rel_unc;
				worst_th = ib->theta_in_deg;
				worst_max = st.max;
			}
			v = tr_qa__worse(v, rv);
			tr_qa__stat_merge(&all, &st);
		}
	}
	r->verdict = v;
	tr_qa__metric(r, "n_comparisons", (double)rows);
	tr_qa__metric(r, "n_samples", (double)all.n);
	tr_qa__metric(r, "max_rel_dev", all.n ? all.max : NAN);
	tr_qa__metric(r, "rms_rel_dev", tr_qa__stat_rms(&all));
	tr_qa__metric(r, "share_beyond_tol", tr_qa__stat_share(&all));
	tr_qa__metric(r, "tolerance", worst_tol);
	tr_qa__metric(r, "n_warn", (double)nwarn);
	tr_qa__metric(r, "n_fail", (double)nfail);
	if (p->isotropic >= 0)
		c->isotropic = p->isotropic;
	else
		c->isotropic = v == TR_QA_PASS || v == TR_QA_WARN;
	tr_qa__metric(r, "isotropic", c->isotropic);
	if (v == TR_QA_NA)
		tr_qa__reason(r, "no incidences at the same theta_in on two "
		    "phi_in planes and no normal incidence to compare");
	else if (v == TR_QA_PASS)
		tr_qa__reason(r, "rotationally invariant: deviation at most "
		    "%.1f%% (tolerance %.0f%%) in %zu comparisons",
		    100 * all.max, 100 * worst_tol, rows);
	else if (v == TR_QA_WARN)
		tr_qa__reason(r, "isolated directions deviate up to %.1f%% "
		    "(tolerance %.0f%%) at theta_in %g; %.1f%% of the "
		    "compared hemisphere beyond", 100 * worst_max,
		    100 * worst_tol, worst_th,
		    100 * tr_qa__stat_share(&all));
	else
		tr_qa__reason(r, "not rotationally invariant: deviation up to "
		    "%.1f%% (tolerance %.0f%%) at theta_in %g, %zu of %zu "
		    "comparisons fail", 100 * worst_max, 100 * worst_tol,
		    worst_th, nfail, rows);
	return 0;
}

/* A through peak: more than PEAK_SHARE of the transmitted flux within
 * PEAK_CONE_DEG of the straight-through direction (an ideal diffuser
 * puts sin^2 7.5 = 1.7% there).  Such an incidence is clear glazing or
 * an open weave, not a diffuser: the rule does not apply to it. */
#define PEAK_CONE_DEG	7.5
#define PEAK_SHARE	0.25

static double
through_share(const struct tr_incidence *inc, const struct tr_num_quad *q,
    double tau)
{
	double d2r = TR_NUM_D2R, t[3], v[3], in = 0, c0 = cos(PEAK_CONE_DEG *
	    d2r);
	size_t k;
	/* t's polar angle is theta_in when 0 <= theta_in <= 180 */
	int near_only = inc->theta_in_deg >= 0 && inc->theta_in_deg <= 180;

	if (!(tau > 0))
		return 0;
	t[0] = sin(inc->theta_in_deg * d2r) * cos((inc->phi_in_deg + 180) *
	    d2r);
	t[1] = sin(inc->theta_in_deg * d2r) * sin((inc->phi_in_deg + 180) *
	    d2r);
	t[2] = cos(inc->theta_in_deg * d2r);
	for (k = 0; k < inc->n; k++) {
		/* A direction is at least its theta difference from t (each
		 * is its polar angle from the pole): beyond PEAK_CONE_DEG +
		 * 0.5 degrees the exact dot is below c0 by more than 1e-3 and
		 * the computed one differs from it by about 1e-16, so the
		 * test below would fail: skip its sines and cosines. */
		if (near_only && fabs(inc->theta_deg[k] -
		    inc->theta_in_deg) > PEAK_CONE_DEG + 0.5)
			continue;
		v[0] = sin(inc->theta_deg[k] * d2r) * cos(inc->phi_deg[k] * d2r);
		v[1] = sin(inc->theta_deg[k] * d2r) * sin(inc->phi_deg[k] * d2r);
		v[2] = cos(inc->theta_deg[k] * d2r);
		if (t[0] * v[0] + t[1] * v[1] + t[2] * v[2] >= c0 &&
		    q->weight_sr[k] > 0)
			in += inc->value[k] * q->weight_sr[k];
	}
	return in / tau;
}

static const char *const dif_cols[] = {
	"set", "theta_in", "phi_in", "tau", "f_lambert", "max_rel_dev",
	"rms_rel_dev", "share_beyond_tol", "tolerance", "verdict", NULL
};

int
tr_qa__check_diffuser(struct tr_qa__ctx *c, struct tr_qa_result *r,
    struct tr_err *err)
{
	const struct tr_qa_profile *p = c->p;
	struct tr_qa__stat all, st;
	enum tr_qa_verdict v = TR_QA_NA, rv;
	size_t i, b, k, rows = 0, low = 0, nfail = 0, npeak = 0;
	double row[10], worst_th = NAN, worst_max = -1, worst_tol = NAN,
	    peak_max = 0;
	int rc;

	tr_qa__table_cols(r, dif_cols);
	tr_qa__stat_init(&all);
	for (i = 0; i < c->n_sets; i++) {
		const struct tr_qa__set *s = &c->sets[i];

		if (s->gs->kind != TR_KIND_BTDF)
			continue;
		for (b = 0; b < s->gs->n_inc; b++) {
			const struct tr_incidence *inc = &s->gs->inc[b];
			const struct tr_num_quad *q = &s->quad[b];
			double fl;

			if (!(q->covered_sr > 0))
				continue;
			fl = s->tau[b] / q->covered_sr;
			if (!(fl > 0) || fl < s->det_limit) {
				low++;
				continue;
			}
			{
				double sh = through_share(inc, q, s->tau[b]);

				if (sh > PEAK_SHARE) {
					npeak++;
					peak_max = sh > peak_max ? sh :
					    peak_max;
					continue;
				}
			}
			tr_qa__stat_init(&st);
			for (k = 0; k < inc->n; k++) {
				double d = fabs(inc->value[k] - fl) / fl;

				if (q->weight_sr[k] > 0)
					tr_qa__stat_add(&st, d, q->weight_sr[k],
					    s->rel_unc);
			}
			if (st.n == 0)
				continue;
			rv = tr_qa__dev_verdict(st.max, tr_qa__stat_share(&st),
			    s->rel_unc, p->outlier_share);
			row[0] = (double)s->index;
			row[1] = inc->theta_in_deg;
			row[2] = inc->phi_in_deg;
			row[3] = s->tau[b];
			row[4] = fl;
			row[5] = st.max;
			row[6] = tr_qa__stat_rms(&st);
			row[7] = tr_qa__stat_share(&st);
			row[8] = s->rel_unc;
			row[9] = rv;
			if ((rc = tr_qa__table_row(r, row, err)) < 0)
				return rc;
			rows++;
			nfail += rv == TR_QA_FAIL;
			if (rows == 1 || rv > v || (rv == v &&
			    st.max > worst_max)) {
				worst_max = st.max;
				worst_th = inc->theta_in_deg;
				worst_tol = s->rel_unc;
			}
			v = tr_qa__worse(v, rv);
			tr_qa__stat_merge(&all, &st);
		}
	}
	/* A through peak anywhere: a clear or open product, to which the
	 * rule does not apply (the other incidences are its scattered light
	 * where nothing goes straight through).  export/rad.c then splits
	 * the through part off (metric n_through_peak). */
	if (npeak > 0)
		v = TR_QA_NA;
	r->verdict = v;
	tr_qa__metric(r, "n_incidences", (double)rows);
	tr_qa__metric(r, "n_low_signal_skipped", (double)low);
	tr_qa__metric(r, "n_through_peak", (double)npeak);
	tr_qa__metric(r, "max_rel_dev", all.n ? all.max : NAN);
	tr_qa__metric(r, "rms_rel_dev", tr_qa__stat_rms(&all));
	tr_qa__metric(r, "share_beyond_tol", tr_qa__stat_share(&all));
	tr_qa__metric(r, "tolerance", worst_tol);
	if (v == TR_QA_NA && npeak > 0)
		tr_qa__reason(r, "through peak, not a diffuser: at %zu of %zu "
		    "incidences more than %.0f%% (up to %.0f%%) of the "
		    "transmitted flux lies within %.1f deg of the "
		    "straight-through direction (an ideal diffuser puts %.1f%% "
		    "there)", npeak, npeak + rows, 100 * PEAK_SHARE,
		    100 * peak_max, PEAK_CONE_DEG, 100 * pow(sin(PEAK_CONE_DEG *
		    M_PI / 180), 2));
	else if (v == TR_QA_NA)
		tr_qa__reason(r, "no BTDF incidence above the detection limit");
	else if (v == TR_QA_PASS)
		tr_qa__reason(r, "an ideal diffuser in transmission: BTDF "
		    "within %.1f%% of tau/pi (tolerance %.0f%%) at %zu "
		    "incidences", 100 * all.max, 100 * worst_tol, rows);
	else if (v == TR_QA_WARN)
		tr_qa__reason(r, "nearly an ideal diffuser: isolated "
		    "directions deviate up to %.1f%% from tau/pi at "
		    "theta_in %g (tolerance %.0f%%)", 100 * worst_max,
		    worst_th, 100 * worst_tol);
	else
		tr_qa__reason(r, "not an ideal diffuser: BTDF deviates up to "
		    "%.1f%% from tau/pi at theta_in %g (tolerance %.0f%%); %zu "
		    "of %zu incidences fail", 100 * worst_max, worst_th,
		    100 * worst_tol, nfail, rows);
	return 0;
}

static const char *const rec_cols[] = {
	"set", "theta_in_a", "phi_in_a", "theta_in_b", "phi_in_b", "n",
	"mean_rel_err", "max_rel_err", "share_beyond_tol", "tolerance",
	"verdict", NULL
};

/* All pairs of one BRDF set.  *pairs counts towards TR_QA_MAX_PAIRS. */
static int
recip_set(struct tr_qa__ctx *c, const struct tr_qa__set *s,
    struct tr_qa_result *r, struct tr_qa__stat *all, size_t *pairs,
    enum tr_qa_verdict *v, size_t *nfail, struct tr_err *err)
{
	const struct tr_gonio_set *gs = s->gs;
	const struct tr_qa_profile *p = c->p;
	struct tr_num_eval *ev;
	struct tr_qa__stat st;
	double tol = 2 * s->rel_unc / (1 + s->rel_unc), row[11];
	size_t a, b, k, nd;
	int rc = 0;

	nd = c->isotropic && p->recip_dphi_deg > 0 ?
	    (size_t)ceil(360.0 / p->recip_dphi_deg - 1e-9) : 1;
	if (nd > 360)
		nd = 360;
	if ((ev = calloc(gs->n_inc ? gs->n_inc : 1, sizeof(*ev))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (a = 0; a < gs->n_inc; a++)
		if ((rc = tr_num_eval_init(&ev[a], &s->quad[a], &gs->inc[a],
		    err)) < 0)
			goto done;
	for (a = 0; a < gs->n_inc; a++) {
		const struct tr_incidence *ia = &gs->inc[a];

		for (b = a + 1; b < gs->n_inc; b++) {
			const struct tr_incidence *ib = &gs->inc[b];
			enum tr_qa_verdict rv;

			if (*pairs >= TR_QA_MAX_PAIRS)
				goto done;
			(*pairs)++;
			tr_qa__stat_init(&st);
			for (k = 0; k < nd; k++) {
				double d = nd > 1 ? (double)k *
				    p->recip_dphi_deg : ib->phi_in_deg -
				    ia->phi_in_deg, x, y, mx;

				/* f(a -> b) against f(b -> a); with isotropy
				 * any relative azimuth d: F(a, b, d) against
				 * F(b, a, -d). */
				if (tr_num_eval(&ev[a], ib->theta_in_deg,
				    ia->phi_in_deg + d, &x) < 0 ||
				    tr_num_eval(&ev[b], ia->theta_in_deg,
				    ib->phi_in_deg - d, &y) < 0)
					continue;
				mx = fmax(x, y);
				if (!(mx > 0) || mx < s->det_limit)
					continue;
				tr_qa__stat_add(&st, fabs(x - y) / mx, 1, tol);
			}
			if (st.n == 0)
				continue;
			rv = tr_qa__dev_verdict(st.max, tr_qa__stat_share(&st),
			    tol, p->outlier_share);
			row[0] = (double)s->index;
			row[1] = ia->theta_in_deg;
			row[2] = ia->phi_in_deg;
			row[3] = ib->theta_in_deg;
			row[4] = ib->phi_in_deg;
			row[5] = (double)st.n;
			row[6] = tr_qa__stat_mean(&st);
			row[7] = st.max;
			row[8] = tr_qa__stat_share(&st);
			row[9] = tol;
			row[10] = rv;
			if ((rc = tr_qa__table_row(r, row, err)) < 0)
				goto done;
			*nfail += rv == TR_QA_FAIL;
			*v = tr_qa__worse(*v, rv);
			tr_qa__stat_merge(all, &st);
		}
	}
done:
	for (a = 0; a < gs->n_inc; a++)
		tr_num_eval_release(&ev[a]);
	free(ev);
	return rc;
}

int
tr_qa__check_reciprocity(struct tr_qa__ctx *c, struct tr_qa_result *r,
    struct tr_err *err)
{
	struct tr_qa__stat all;
	enum tr_qa_verdict v = TR_QA_NA;
	size_t i, pairs = 0, nfail = 0;
	double tol = NAN;
	int rc;

	tr_qa__table_cols(r, rec_cols);
	tr_qa__stat_init(&all);
	for (i = 0; i < c->n_sets; i++) {
		const struct tr_qa__set *s = &c->sets[i];

		if (s->gs->kind != TR_KIND_BRDF)
			continue;
		if ((rc = recip_set(c, s, r, &all, &pairs, &v, &nfail,
		    err)) < 0)
			return rc;
		if (!isfinite(tol))
			tol = 2 * s->rel_unc / (1 + s->rel_unc);
	}
	r->verdict = v;
	tr_qa__metric(r, "n_pairs", (double)r->table.nrows +
	    (double)r->table.dropped);
	tr_qa__metric(r, "n_comparisons", (double)all.n);
	tr_qa__metric(r, "min_rel_err", all.n ? all.min : NAN);
	tr_qa__metric(r, "mean_rel_err", tr_qa__stat_mean(&all));
	tr_qa__metric(r, "max_rel_err", all.n ? all.max : NAN);
	tr_qa__metric(r, "share_beyond_tol", tr_qa__stat_share(&all));
	tr_qa__metric(r, "tolerance", tol);
	tr_qa__metric(r, "isotropic", c->isotropic);
	tr_qa__metric(r, "pairs_truncated", pairs >= TR_QA_MAX_PAIRS);
	if (v == TR_QA_NA)
		tr_qa__reason(r, "no BRDF incidence pairs whose reversed "
		    "directions are both measured or interpolable");
	else if (v == TR_QA_PASS)
		tr_qa__reason(r, "reciprocal: relative error mean %.1f%%, max "
		    "%.1f%% (tolerance %.0f%%) over %zu comparisons",
		    100 * tr_qa__stat_mean(&all), 100 * all.max, 100 * tol,
		    all.n);
	else if (v == TR_QA_WARN)
		tr_qa__reason(r, "isolated reciprocity errors up to %.1f%% "
		    "(tolerance %.0f%%, mean %.1f%%)", 100 * all.max,
		    100 * tol, 100 * tr_qa__stat_mean(&all));
	else
		tr_qa__reason(r, "reciprocity violated: relative error mean "
		    "%.1f%%, max %.1f%% (tolerance %.0f%%); %zu incidence "
		    "pairs fail", 100 * tr_qa__stat_mean(&all), 100 * all.max,
		    100 * tol, nfail);
	return 0;
}
