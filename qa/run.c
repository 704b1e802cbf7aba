/* run.c - one QA run: prepare every gonio set (quadrature, hemispherical
 * integrals, resolved uncertainty and detection limit), run the rules in
 * order, then fill in the derived quantities. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qa/qa_int.h"

const struct tr_sphere_curve *
tr_qa__curve_for(const struct tr_qa__ctx *c, enum tr_quantity q,
    enum tr_side side)
{
	size_t i;

	for (i = 0; i < c->sub->n_curves; i++)
		if (c->sub->curves[i].quantity == q &&
		    c->sub->curves[i].side == side && c->sub->curves[i].n > 0)
			return &c->sub->curves[i];
	return NULL;
}

double
tr_qa__curve_abs_unc(const struct tr_qa__ctx *c,
    const struct tr_sphere_curve *cv, double theta_deg, double value)
{
	double u;
	size_t k;
	int column = cv->uncertainty != NULL;

	for (k = 0; column && k < cv->n; k++)
		if (!(cv->uncertainty[k] > 0))
			column = 0;
	if (column) {
		u = tr_num_interp(cv->theta_deg, cv->uncertainty, cv->n,
		    theta_deg, 0);
		if (isfinite(u))
			return u;
	}
	u = cv->prov.relative_uncertainty > 0 ? cv->prov.relative_uncertainty :
	    c->p->sphere_default_rel_unc;
	return u * fabs(value);
}

int
tr_qa__same_inc(const struct tr_qa__ctx *c, double th_a, double ph_a,
    double th_b, double ph_b, int any_phi)
{
	double tm = c->p->theta_match_deg;

	if (fabs(th_a - th_b) > tm)
		return 0;
	if (any_phi || (th_a <= tm && th_b <= tm))
		return 1;
	return tr_num_phi_dist(ph_a, ph_b) <= c->p->phi_match_deg;
}

static void
set_release(struct tr_qa__set *s)
{
	size_t i;

	if (s->quad != NULL)
		for (i = 0; i < s->gs->n_inc; i++)
			tr_num_quad_release(&s->quad[i]);
	free(s->quad);
	free(s->tau);
	memset(s, 0, sizeof(*s));
}

static int
set_prepare(struct tr_qa__ctx *c, size_t index, struct tr_qa__set *s,
    struct tr_err *err)
{
	const struct tr_gonio_set *gs = &c->sub->sets[index];
	const struct tr_qa_profile *p = c->p;
	size_t i;
	int rc;

	memset(s, 0, sizeof(*s));
	s->gs = gs;
	s->index = index;
	if (p->rel_unc >= 0)
		s->rel_unc = p->rel_unc;
	else if (gs->prov.relative_uncertainty > 0)
		s->rel_unc = gs->prov.relative_uncertainty;
	else
		s->rel_unc = p->default_rel_unc;
	if (p->detection_limit >= 0)
		s->det_limit = p->detection_limit;
	else if (gs->prov.detection_limit >= 0)
		s->det_limit = gs->prov.detection_limit;
	else {
		s->det_limit = p->default_detection_limit;
		s->det_default = 1;
	}
	s->from_xml = gs->format != NULL && strcmp(gs->format, "bsdf-xml") == 0;
	if (gs->n_inc > TR_MAX_INCIDENCES)
		return tr_err_set(err, TR_ETOOBIG, "set %zu has %zu "
		    "incidences, above the cap of %d", index, gs->n_inc,
		    TR_MAX_INCIDENCES);
	s->quad = calloc(gs->n_inc ? gs->n_inc : 1, sizeof(*s->quad));
	s->tau = calloc(gs->n_inc ? gs->n_inc : 1, sizeof(double));
	if (s->quad == NULL || s->tau == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < gs->n_inc; i++) {
		if ((rc = tr_num_quad_build(&s->quad[i], &gs->inc[i], gs->layout,
		    p->max_hole_deg, err)) < 0) {
			if (err != NULL && err->where[0] == '\0')
				snprintf(err->where, sizeof(err->where),
				    "set %zu (%s %s)", index,
				    tr_kind_name(gs->kind),
				    tr_side_name(gs->side));
			return rc;
		}
		s->tau[i] = tr_num_quad_integrate(&s->quad[i], gs->inc[i].value);
		/* Of a scattered set's rings the checks read only those of
		 * the incidences near normal (the rotational check's ring
		 * deviation): the others go, 80 bytes a sample. */
		if (gs->inc[i].theta_in_deg > p->theta_match_deg)
			tr_num_quad_drop_rings(&s->quad[i]);
	}
	return 0;
}

/* Which side the derived quantities describe: front unless only the
 * back has data. */
static enum tr_side
derived_side(const struct tr_submission *sub)
{
	size_t i;
	int back = 0;

	for (i = 0; i < sub->n_sets; i++) {
		if (sub->sets[i].side == TR_SIDE_FRONT)
			return TR_SIDE_FRONT;
		back = 1;
	}
	for (i = 0; i < sub->n_curves; i++) {
		if (sub->curves[i].side == TR_SIDE_FRONT)
			return TR_SIDE_FRONT;
		back = 1;
	}
	return back ? TR_SIDE_BACK : TR_SIDE_FRONT;
}

struct tv {
	double	th, v;
};

static int
tv_cmp(const void *pa, const void *pb)
{
	const struct tv *a = pa, *b = pb;

	return a->th < b->th ? -1 : a->th > b->th;
}

/* T_dh(theta_in) of the BTDF sets of side: incidences within
 * theta_match of each other are averaged (phi_in planes). */
static int
gonio_curve(const struct tr_qa__ctx *c, enum tr_side side,
    struct tr_qa_curve *out, struct tr_err *err)
{
	struct tv *a = NULL;
	size_t n = 0, i, k, m;

	memset(out, 0, sizeof(*out));
	for (i = 0; i < c->n_sets; i++)
		if (c->sets[i].gs->kind == TR_KIND_BTDF &&
		    c->sets[i].gs->side == side)
			n += c->sets[i].gs->n_inc;
	if (n == 0)
		return 0;
	if ((a = malloc(n * sizeof(*a))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	n = 0;
	for (i = 0; i < c->n_sets; i++) {
		const struct tr_qa__set *s = &c->sets[i];

		if (s->gs->kind != TR_KIND_BTDF || s->gs->side != side)
			continue;
		for (k = 0; k < s->gs->n_inc; k++) {
			a[n].th = s->gs->inc[k].theta_in_deg;
			a[n++].v = s->tau[k];
		}
	}
	qsort(a, n, sizeof(*a), tv_cmp);
	out->theta_deg = malloc(n * sizeof(double));
	out->value = malloc(n * sizeof(double));
	if (out->theta_deg == NULL || out->value == NULL) {
		free(a);
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	for (i = 0; i < n; i = k) {
		double st = 0, sv = 0;

		for (k = i; k < n && a[k].th - a[i].th <= c->p->theta_match_deg;
		    k++) {
			st += a[k].th;
			sv += a[k].v;
		}
		m = k - i;
		out->theta_deg[out->n] = st / (double)m;
		out->value[out->n++] = sv / (double)m;
	}
	free(a);
	return 0;
}

static int
derive(struct tr_qa__ctx *c, struct tr_qa_derived *d, struct tr_err *err)
{
	const struct tr_sphere_curve *cv;
	const struct tr_submission *sub = c->sub;
	int rc;

	d->side = derived_side(sub);
	d->cone_half_angle_deg = c->p->cone_half_angle_deg;
	d->t0.value = d->tdd.value = d->rdh.value = NAN;
	d->rd.value = d->rs.value = NAN;
	if ((rc = gonio_curve(c, d->side, &d->tdh_gonio, err)) < 0)
		return rc;
	cv = tr_qa__curve_for(c, TR_Q_TRANSMITTANCE, d->side);
	if (cv != NULL) {
		d->tdh_sphere.theta_deg = malloc(cv->n * sizeof(double));
		d->tdh_sphere.value = malloc(cv->n * sizeof(double));
		if (d->tdh_sphere.theta_deg == NULL ||
		    d->tdh_sphere.value == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		memcpy(d->tdh_sphere.theta_deg, cv->theta_deg,
		    cv->n * sizeof(double));
		memcpy(d->tdh_sphere.value, cv->value, cv->n * sizeof(double));
		d->tdh_sphere.n = cv->n;
	}
	if (d->tdh_sphere.n > 0 &&
	    d->tdh_sphere.theta_deg[0] <= c->p->theta_match_deg) {
		d->t0.value = d->tdh_sphere.value[0];
		d->t0.source = TR_QA_SRC_SPHERE;
	} else if (d->tdh_gonio.n > 0 &&
	    d->tdh_gonio.theta_deg[0] <= c->p->theta_match_deg) {
		d->t0.value = d->tdh_gonio.value[0];
		d->t0.source = TR_QA_SRC_GONIO;
	}
	if (d->tdh_sphere.n >= 2) {
		d->tdd.value = tr_num_tdd(d->tdh_sphere.theta_deg,
		    d->tdh_sphere.value, d->tdh_sphere.n);
		d->tdd.source = TR_QA_SRC_SPHERE;
	} else if (d->tdh_gonio.n >= 2) {
		d->tdd.value = tr_num_tdd(d->tdh_gonio.theta_deg,
		    d->tdh_gonio.value, d->tdh_gonio.n);
		d->tdd.source = TR_QA_SRC_GONIO;
	}
	if (!isfinite(d->tdd.value)) {
		d->tdd.value = NAN;
		d->tdd.source = TR_QA_SRC_NONE;
	}
	if (c->have_split) {
		d->rdh.value = c->rdh_mean;
		d->rdh.source = TR_QA_SRC_GONIO;
		d->rd.value = c->rd_mean;
		d->rd.source = TR_QA_SRC_GONIO;
		d->rs.value = c->rs_mean;
		d->rs.source = TR_QA_SRC_GONIO;
	} else {
		if (sub->diffuse_reflectance >= 0) {
			d->rd.value = sub->diffuse_reflectance;
			d->rd.source = TR_QA_SRC_DECLARED;
		}
		if (sub->specular_reflectance >= 0) {
			d->rs.value = sub->specular_reflectance;
			d->rs.source = TR_QA_SRC_DECLARED;
		}
	}
	return 0;
}

typedef int (*check_fn)(struct tr_qa__ctx *, struct tr_qa_result *,
    struct tr_err *);

static int	run(const struct tr_submission *sub,
		    const struct tr_qa_profile *prof, unsigned need,
		    int threads, struct tr_qa_run *out, struct tr_err *err);

int
tr_qa_run_checks(const struct tr_submission *sub,
    const struct tr_qa_profile *prof, struct tr_qa_run *out,
    struct tr_err *err)
{
	return run(sub, prof, TR_QA_NEED_ALL, 1, out, err);
}

int
tr_qa_run_checks_threads(const struct tr_submission *sub,
    const struct tr_qa_profile *prof, int threads, struct tr_qa_run *out,
    struct tr_err *err)
{
	return run(sub, prof, TR_QA_NEED_ALL, threads, out, err);
}

int
tr_qa_run_some(const struct tr_submission *sub,
    const struct tr_qa_profile *prof, unsigned need, struct tr_qa_run *out,
    struct tr_err *err)
{
	return run(sub, prof, need, 1, out, err);
}

/* The rule that runs on a thread of its own (tr_qa_run_checks_threads):
 * the noise check, its harmonic fits about half of a run's time.  It
 * reads the prepared sets and the profile, which nothing changes while
 * the checks run, and writes only its own result and error; it reads
 * nothing an earlier rule decides (isotropy) or a later one (the split's
 * means), and no rule reads its result. */
#define SIDE_RULE	TR_QA_NOISE_FLOOR

struct side_job {
	check_fn		 fn;
	struct tr_qa__ctx	*c;
	struct tr_qa_result	*r;
	struct tr_err		 err;
	int			 rc;
};

static void *
side_run(void *arg)
{
	struct side_job *j = arg;

	j->rc = j->fn(j->c, j->r, &j->err);
	return NULL;
}

static int
run(const struct tr_submission *sub, const struct tr_qa_profile *prof,
    unsigned need, int threads, struct tr_qa_run *out, struct tr_err *err)
{
	/* In rule order; rotational invariance first: it decides isotropy. */
	static const check_fn fns[TR_QA_N_RULES] = {
		tr_qa__check_rotational,
		tr_qa__check_diffuser,
		tr_qa__check_gonio_sphere,
		tr_qa__check_energy,
		tr_qa__check_reciprocity,
		tr_qa__check_noise,
		tr_qa__check_coverage,
		tr_qa__check_provenance,
		tr_qa__check_split
	};
	struct tr_qa__ctx c;
	struct side_job side;
	pthread_t th;
	size_t i, n_run = 0, failed = TR_QA_N_RULES;
	int rc = 0, beside = 0;

	for (i = 0; i < TR_QA_N_RULES; i++)
		if (need & (1u << i))
			n_run = i + 1;
	memset(out, 0, sizeof(*out));
	out->ruleset_version = TR_QA_RULESET_VERSION;
	if (prof != NULL)
		out->profile = *prof;
	else
		tr_qa_profile_init(&out->profile);
	out->n_results = TR_QA_N_RULES;
	for (i = 0; i < TR_QA_N_RULES; i++)
		tr_qa__result_init(&out->results[i], (enum tr_qa_rule)i);
	memset(&c, 0, sizeof(c));
	c.sub = sub;
	c.p = &out->profile;
	c.isotropic = out->profile.isotropic > 0;
	if (sub->n_sets > TR_MAX_SETS)
		return tr_err_set(err, TR_ETOOBIG, "%zu measurement sets, "
		    "above the cap of %d", sub->n_sets, TR_MAX_SETS);
	c.sets = calloc(sub->n_sets ? sub->n_sets : 1, sizeof(*c.sets));
	if (c.sets == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	/* Nothing to run, nothing derived: no set is read either. */
	for (i = 0; (n_run > 0 || (need & TR_QA_NEED_DERIVED)) &&
	    i < sub->n_sets; i++) {
		c.n_sets = i + 1;
		if ((rc = set_prepare(&c, i, &c.sets[i], err)) < 0)
			goto done;
	}
	/* With a second thread, the side rule runs there while this one
	 * runs the others in order; the error returned is that of the
	 * first rule in rule order that failed, as on one thread (where the
	 * rules after it are not run: the results are incomplete either
	 * way). */
	if (threads > 1 && n_run > SIDE_RULE && c.n_sets > 0) {
		memset(&side, 0, sizeof(side));
		side.fn = fns[SIDE_RULE];
		side.c = &c;
		side.r = &out->results[SIDE_RULE];
		beside = pthread_create(&th, NULL, side_run, &side) == 0;
	}
	for (i = 0; i < n_run; i++) {
		if (beside && i == SIDE_RULE)
			continue;
		if ((rc = fns[i](&c, &out->results[i], err)) < 0) {
			failed = i;
			break;
		}
	}
	if (beside) {
		pthread_join(th, NULL);
		if (side.rc < 0 && failed > SIDE_RULE) {
			rc = side.rc;
			if (err != NULL)
				*err = side.err;
		}
	}
	if (rc < 0)
		goto done;
	/* The derived reflectances (Rd, Rs, R_dh) are the split check's
	 * means (c.have_split): it runs for them when it was not asked for.
	 * It reads the prepared sets alone. */
	if ((need & TR_QA_NEED_DERIVED) && n_run < TR_QA_N_RULES &&
	    (rc = fns[TR_QA_N_RULES - 1](&c, &out->results[TR_QA_N_RULES - 1],
	    err)) < 0)
		goto done;
	if (need & TR_QA_NEED_DERIVED)
		rc = derive(&c, &out->derived, err);
done:
	for (i = 0; i < c.n_sets; i++)
		set_release(&c.sets[i]);
	free(c.sets);
	return rc;
}
