/* test_qa.c - the QA engine on analytic cases.  Expected numbers come
 * from closed forms written out here (or the tables of goniophotometry.md),
 * never from the code under test. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/model.h"
#include "ingest/ingest.h"
#include "num/angle.h"
#include "num/curve.h"
#include "num/harmonic.h"
#include "num/num_int.h"
#include "num/quad.h"
#include "qa/qa.h"
#include "tests/unit/test.h"

#define PI	3.14159265358979323846
#define D2R	(PI / 180.0)

#ifdef TR_QA_TEST_VERBOSE
#define NOTE(...)	fprintf(stderr, __VA_ARGS__)
#else
#define NOTE(...)	((void)0)
#endif

/* --- models ------------------------------------------------------------ */

struct model {
	double	a, b;			/* scale factors, per model */
	double	ripple;			/* cos 6 phi amplitude */
	double	noise;			/* uniform +-noise, relative */
	double	sigma_deg, cut_deg;	/* Gaussian lobe */
	double	lobe;			/* lobe height (sr^-1) */
	uint64_t rng;
};

typedef double (*bsdf_fn)(struct model *m, double thi, double phi,
    double tho, double pho);

/* splitmix64, uniform in [-1, 1). */
static double
rnd(struct model *m)
{
	uint64_t z = (m->rng += UINT64_C(0x9e3779b97f4a7c15));

	z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
	z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
	z ^= z >> 31;
	return 2.0 * ((double)(z >> 11) / 9007199254740992.0) - 1.0;
}

static double
f_lambert(struct model *m, double thi, double phi, double tho, double pho)
{
	(void)thi, (void)phi, (void)tho, (void)pho;
	return m->a / PI;
}

/* tau/pi with an azimuthal cos^2 term of +-30 %, fixed in the frame. */
static double
f_cos2(struct model *m, double thi, double phi, double tho, double pho)
{
	double c = cos(pho * D2R);

	(void)thi, (void)phi, (void)tho;
	return m->a / PI * (1 + 0.6 * (c * c - 0.5));
}

static double
f_cos_theta(struct model *m, double thi, double phi, double tho, double pho)
{
	(void)thi, (void)phi, (void)pho;
	return m->a * cos(tho * D2R);
}

static double
f_ripple(struct model *m, double thi, double phi, double tho, double pho)
{
	(void)thi, (void)phi, (void)tho;
	return m->a * (1 + m->ripple * cos(6 * pho * D2R)) *
	    (1 + m->noise * rnd(m));
}

/* Reciprocal: a + b cos(theta_i) cos(theta_o). */
static double
f_symmetric(struct model *m, double thi, double phi, double tho, double pho)
{
	(void)phi, (void)pho;
	return m->a + m->b * cos(thi * D2R) * cos(tho * D2R);
}

/* Not reciprocal: depends on the incidence only. */
static double
f_asymmetric(struct model *m, double thi, double phi, double tho, double pho)
{
	double s = sin(thi * D2R);

	(void)phi, (void)tho, (void)pho;
	return m->a * (1 + s * s);
}

static void
unit(double th, double ph, double v[3])
{
	v[0] = sin(th * D2R) * cos(ph * D2R);
	v[1] = sin(th * D2R) * sin(ph * D2R);
	v[2] = cos(th * D2R);
}

/* Lambertian b / pi plus a Gaussian lobe around the mirror direction
 * (theta_i, phi_i + 180), cut at cut_deg. */
static double
f_lobe(struct model *m, double thi, double phi, double tho, double pho)
{
	double u[3], w[3], g;

	unit(thi, phi + 180, u);
	unit(tho, pho, w);
	g = acos(fmin(1.0, u[0] * w[0] + u[1] * w[1] + u[2] * w[2])) / D2R;
	if (g > m->cut_deg)
		return m->b / PI;
	return m->b / PI + m->lobe * exp(-g * g / (2 * m->sigma_deg *
	    m->sigma_deg));
}

/* Lobe only, unit height: for the normalisation. */
static double
f_lobe_only(struct model *m, double thi, double phi, double tho, double pho)
{
	struct model k = *m;

	k.b = 0;
	k.lobe = 1;
	return f_lobe(&k, thi, phi, tho, pho);
}

/* Exact projected solid angle of a sector, written out independently. */
static double
lambda_sector(double t1, double t2, double dphi)
{
	double s1 = sin(t1 * D2R), s2 = sin(t2 * D2R);

	return dphi * D2R / 2 * (s2 * s2 - s1 * s1);
}

/* --- building submissions ----------------------------------------------- */

static void
prov_full(struct tr_provenance *p, double unc, int gonio)
{
	tr_provenance_init(p);
	p->lab = tr_strdup("Test Lab");
	p->instrument = tr_strdup("test goniophotometer");
	p->method = tr_strdup("synthetic");
	p->operator_name = tr_strdup("T. Est");
	p->measured_on = tr_strdup("2024-01-15");
	p->sample_id = tr_strdup("S1");
	p->sample_size = tr_strdup("300 x 300 mm");
	p->orientation = tr_strdup("front = exterior");
	p->relative_uncertainty = unc;
	if (gonio) {
		p->illuminated_diameter_mm = 150;
		p->detector_solid_angle_sr = 0.01;
		p->detection_limit = 0.015;
	}
}

static struct tr_submission *
sub_new(void)
{
	struct tr_submission *s = malloc(sizeof(*s));

	CHECK(s != NULL);
	tr_submission_init(s);
	s->sets = calloc(8, sizeof(*s->sets));
	s->curves = calloc(4, sizeof(*s->curves));
	CHECK(s->sets != NULL && s->curves != NULL);
	return s;
}

static struct tr_gonio_set *
add_set(struct tr_submission *s, enum tr_kind k, enum tr_layout l,
    size_t n_inc, double unc)
{
	struct tr_gonio_set *g = &s->sets[s->n_sets++];

	g->kind = k;
	g->side = TR_SIDE_FRONT;
	g->layout = l;
	prov_full(&g->prov, unc, 1);
	g->inc = calloc(n_inc, sizeof(*g->inc));
	CHECK(g->inc != NULL);
	g->n_inc = n_inc;
	return g;
}

/* Rings theta = 0, dth, ..., max_th (the pole once) by phi = 0, dph, ... */
static void
fill_lattice(struct tr_incidence *inc, double thi, double phi, double dth,
    double max_th, double dph, bsdf_fn f, struct model *m)
{
	struct tr_err err = TR_ERR_INIT;
	int nr = (int)lround(max_th / dth), np = (int)lround(360 / dph);
	size_t k = 0;
	int i, j;

	CHECK_INT(tr_incidence_alloc(inc, 1 + (size_t)nr * (size_t)np, 0,
	    &err), 0);
	inc->theta_in_deg = thi;
	inc->phi_in_deg = phi;
	for (i = 0; i <= nr; i++)
		for (j = 0; j < (i ? np : 1); j++) {
			inc->theta_deg[k] = i * dth;
			inc->phi_deg[k] = j * dph;
			inc->value[k] = f(m, thi, phi, i * dth, j * dph);
			k++;
		}
}

/* Sectors dth x dph over the whole hemisphere; each value is the mean of
 * f over sub x sub points uniform in projected solid angle (sub == 0:
 * the value at the centre). */
static void
fill_sectors(struct tr_incidence *inc, double thi, double phi, double dth,
    double dph, int sub, bsdf_fn f, struct model *m)
{
	struct tr_err err = TR_ERR_INIT;
	int nt = (int)lround(90 / dth), np = (int)lround(360 / dph);
	size_t k = 0;
	int i, j, a, b;

	CHECK_INT(tr_incidence_alloc(inc, (size_t)nt * (size_t)np, 1, &err), 0);
	inc->theta_in_deg = thi;
	inc->phi_in_deg = phi;
	for (i = 0; i < nt; i++)
		for (j = 0; j < np; j++, k++) {
			double t1 = i * dth, t2 = t1 + dth, p1 = j * dph, s = 0;

			inc->theta_lo_deg[k] = t1;
			inc->theta_hi_deg[k] = t2;
			inc->phi_lo_deg[k] = p1;
			inc->phi_hi_deg[k] = p1 + dph;
			inc->theta_deg[k] = (t1 + t2) / 2;
			inc->phi_deg[k] = p1 + dph / 2;
			if (sub == 0) {
				inc->value[k] = f(m, thi, phi, (t1 + t2) / 2,
				    p1 + dph / 2);
				continue;
			}
			for (a = 0; a < sub; a++) {
				double u1 = pow(sin(t1 * D2R), 2);
				double u2 = pow(sin(t2 * D2R), 2);
				double u = u1 + (a + 0.5) * (u2 - u1) / sub;
				double th = asin(sqrt(u)) / D2R;

				for (b = 0; b < sub; b++)
					s += f(m, thi, phi, th, p1 + (b + 0.5) *
					    dph / sub);
			}
			inc->value[k] = s / (sub * sub);
		}
}

static struct tr_sphere_curve *
add_curve(struct tr_submission *s, enum tr_quantity q, size_t n, double unc)
{
	struct tr_sphere_curve *c = &s->curves[s->n_curves++];
	struct tr_err err = TR_ERR_INIT;

	c->quantity = q;
	c->side = TR_SIDE_FRONT;
	prov_full(&c->prov, unc, 0);
	CHECK_INT(tr_sphere_curve_alloc(c, n, &err), 0);
	return c;
}

static const struct tr_qa_result *
run_one(const struct tr_submission *s, const struct tr_qa_profile *p,
    struct tr_qa_run *run, const char *name)
{
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(tr_qa_run_checks(s, p, run, &err), 0);
	return tr_qa_run_result(run, name);
}

#define METRIC(r, n)	tr_qa_result_metric((r), (n))

/* --- integration --------------------------------------------------------- */

void
qa_sector_lambda_exact(void)
{
	/* Klems Full: band edges and patches per band (bsdf-xml.md). */
	static const double edge[] = { 0, 5, 15, 25, 35, 45, 55, 65, 75, 90 };
	static const int per[] = { 1, 8, 16, 20, 24, 24, 24, 16, 12 };
	double sum = 0, sumo = 0, biased = 0;
	int i, j;

	for (i = 0; i < 18; i++)
		for (j = 0; j < 24; j++) {
			sum += tr_num_sector_lambda_sr(5.0 * i, 5.0 * i + 5, 15);
			sumo += tr_num_sector_omega_sr(5.0 * i, 5.0 * i + 5, 15);
			biased += tr_num_sector_omega_sr(5.0 * i, 5.0 * i + 5,
			    15) * cos((5.0 * i + 2.5) * D2R);
		}
	CHECK_NEAR(sum, PI, 1e-12);
	CHECK_NEAR(sumo, 2 * PI, 1e-12);
	/* The Omega cos(theta_mid) weight overshoots by 0.095 %. */
	CHECK_NEAR(biased / PI - 1, 0.00095, 0.00001);
	/* Klems patches by the sin^2 form. */
	CHECK_NEAR(tr_num_sector_lambda_sr(0, 5, 360), 0.023864, 5e-7);
	CHECK_NEAR(tr_num_sector_lambda_sr(0, 5, 360), PI * pow(sin(5 * D2R),
	    2), 1e-15);
	CHECK_NEAR(tr_num_sector_lambda_sr(5, 15, 45), PI / 8 *
	    (pow(sin(15 * D2R), 2) - pow(sin(5 * D2R), 2)), 1e-15);
	CHECK_NEAR(tr_num_sector_lambda_sr(75, 90, 30), PI / 12 *
	    (1 - pow(sin(75 * D2R), 2)), 1e-15);
	CHECK_NEAR(tr_num_sector_omega_sr(5, 15, 45), PI / 4 *
	    (cos(5 * D2R) - cos(15 * D2R)), 1e-15);
	sum = 0;
	for (i = 0; i < 9; i++)
		for (j = 0; j < per[i]; j++)
			sum += tr_num_sector_lambda_sr(edge[i], edge[i + 1],
			    360.0 / per[i]);
	CHECK_NEAR(sum, PI, 1e-12);
}

void
qa_sector_lambertian(void)
{
	struct tr_incidence inc;
	struct model m = { .a = 0.37 };
	struct tr_err err = TR_ERR_INIT;
	double tau = 0, cov = 0;

	memset(&inc, 0, sizeof(inc));
	fill_sectors(&inc, 30, 0, 5, 15, 0, f_lambert, &m);
	CHECK_INT(tr_qa_hemispherical(&inc, TR_LAYOUT_SECTORS, &tau, &cov,
	    &err), 0);
	CHECK_NEAR(tau, 0.37, 1e-12);
	CHECK_NEAR(cov, 1, 1e-12);
	tr_incidence_release(&inc);
	/* Klems-like 10 x 30 sectors: still exact. */
	fill_sectors(&inc, 0, 0, 10, 30, 0, f_lambert, &m);
	CHECK_INT(tr_qa_hemispherical(&inc, TR_LAYOUT_SECTORS, &tau, NULL,
	    &err), 0);
	CHECK_NEAR(tau, 0.37, 1e-12);
	tr_incidence_release(&inc);
}

void
qa_lattice_lambertian(void)
{
	struct tr_incidence inc;
	struct tr_num_quad q;
	struct model m = { .a = 0.24 };
	struct tr_err err = TR_ERR_INIT;
	double s875 = pow(sin(87.5 * D2R), 2), c875 = cos(87.5 * D2R), tau;

	memset(&inc, 0, sizeof(inc));
	/* The example files' lattice: 0..85 by 5, phi by 15, pole once. */
	fill_lattice(&inc, 0, 0, 5, 85, 15, f_lambert, &m);
	CHECK_INT(inc.n, 409);
	CHECK_INT(tr_num_quad_build(&q, &inc, TR_LAYOUT_POINTS, 20, &err), 0);
	CHECK_INT(q.method, TR_NUM_QUAD_LATTICE);
	CHECK_INT(q.n_ring, 18);
	/* The pole cell is the cap 0..2.5 degrees. */
	CHECK_NEAR(q.weight_sr[0], PI * pow(sin(2.5 * D2R), 2), 1e-15);
	/* Cells stop at 87.5: the 87.5..90 band (cos^2 87.5 = 0.19 % of
	 * pi) is reported, not extrapolated; so tau = 0.24 sin^2 87.5. */
	CHECK_NEAR(q.covered_sr, PI * s875, 1e-12);
	CHECK_NEAR(q.uncovered_frac, c875 * c875, 1e-12);
	tau = tr_num_quad_integrate(&q, inc.value);
	CHECK_NEAR(tau, 0.24 * s875, 1e-12);
	CHECK_NEAR(tau, 0.24, 0.24 * 0.0020);
	NOTE("lattice lambertian: tau %.12f of 0.24 (%.4f%% short)\n", tau,
	    100 * (1 - tau / 0.24));
	tr_num_quad_release(&q);
	tr_incidence_release(&inc);

	/* f = a cos(theta): exact over 0..87.5 is 2 pi a (1 - cos^3)/3; the
	 * midpoint cells are second order, 5-degree rings: < 0.1 %. */
	m.a = 0.1;
	fill_lattice(&inc, 0, 0, 5, 85, 15, f_cos_theta, &m);
	CHECK_INT(tr_num_quad_build(&q, &inc, TR_LAYOUT_POINTS, 20, &err), 0);
	tau = tr_num_quad_integrate(&q, inc.value);
	CHECK_NEAR(tau / (2 * PI * 0.1 * (1 - pow(c875, 3)) / 3), 1, 1e-3);
	tr_num_quad_release(&q);
	tr_incidence_release(&inc);
}

void
qa_nearest_fallback(void)
{
	struct tr_incidence inc;
	struct tr_num_quad q;
	struct model m = { .a = 0.3 };
	struct tr_err err = TR_ERR_INIT;
	size_t k, n = 2000;
	double tau;

	/* Irregular: a Fibonacci spiral, uniform in projected solid angle. */
	memset(&inc, 0, sizeof(inc));
	CHECK_INT(tr_incidence_alloc(&inc, n, 0, &err), 0);
	for (k = 0; k < n; k++) {
		inc.theta_deg[k] = asin(sqrt((k + 0.5) / n)) / D2R;
		inc.phi_deg[k] = fmod(k * 137.50776405003785, 360);
		inc.value[k] = 0.3 / PI;
	}
	CHECK_INT(tr_num_quad_build(&q, &inc, TR_LAYOUT_POINTS, 20, &err), 0);
	CHECK_INT(q.method, TR_NUM_QUAD_NEAREST);
	/* Every 1-degree cell is within 10 degrees of a sample. */
	CHECK_NEAR(q.covered_sr, PI, 1e-12);
	CHECK_NEAR(tr_num_quad_integrate(&q, inc.value), 0.3, 1e-12);
	tr_num_quad_release(&q);
	/* a cos(theta): exact 2 pi a / 3; Voronoi cells of 2000 samples. */
	for (k = 0; k < n; k++)
		inc.value[k] = f_cos_theta(&m, 0, 0, inc.theta_deg[k], 0);
	CHECK_INT(tr_num_quad_build(&q, &inc, TR_LAYOUT_POINTS, 20, &err), 0);
	tau = tr_num_quad_integrate(&q, inc.value);
	NOTE("nearest a cos theta: %.6f vs %.6f\n", tau, 2 * PI * 0.3 / 3);
	CHECK_NEAR(tau / (2 * PI * 0.3 / 3), 1, 0.01);
	tr_num_quad_release(&q);
	/* Half the hemisphere missing: uncovered, not extrapolated.  Cells
	 * within 10 degrees of the samples count, so the uncovered share
	 * is (1/pi) int_10^90 (pi - 2 asin(sin 10 / sin t)) sin t cos t dt
	 * = 0.3900 (midpoint rule below), less the samples' inset from the
	 * edges (about half a spacing). */
	for (k = 0; k < n; k++)
		inc.phi_deg[k] = fmod(inc.phi_deg[k], 180);
	CHECK_INT(tr_num_quad_build(&q, &inc, TR_LAYOUT_POINTS, 20, &err), 0);
	{
		double a = 10 * D2R, want = 0, t;
		int i, nn = 20000;

		for (i = 0; i < nn; i++) {
			t = a + (PI / 2 - a) * (i + 0.5) / nn;
			want += (PI - 2 * asin(sin(a) / sin(t))) * sin(t) *
			    cos(t);
		}
		want *= (PI / 2 - a) / nn / PI;
		NOTE("half hemisphere: uncovered %.4f, closed form %.4f\n",
		    q.uncovered_frac, want);
		CHECK_NEAR(want, 0.3900, 1e-4);
		CHECK_NEAR(q.uncovered_frac, want, 0.01);
	}
	tr_num_quad_release(&q);
	tr_incidence_release(&inc);
}

/* --- checks -------------------------------------------------------------- */

/* A points BTDF at theta_in 0 (phi 0), and 30, 60 on phi 0 and 90. */
static struct tr_submission *
btdf_planes(bsdf_fn f, struct model *m)
{
	static const double inc[][2] = {
		{ 0, 0 }, { 30, 0 }, { 60, 0 }, { 30, 90 }, { 60, 90 }
	};
	struct tr_submission *s = sub_new();
	struct tr_gonio_set *g = add_set(s, TR_KIND_BTDF, TR_LAYOUT_POINTS, 5,
	    0.15);
	size_t i;

	for (i = 0; i < 5; i++)
		fill_lattice(&g->inc[i], inc[i][0], inc[i][1], 5, 85, 15, f, m);
	return s;
}

void
qa_lambertian_invariant_diffuse(void)
{
	struct model m = { .a = 0.2 };
	struct tr_submission *s = btdf_planes(f_lambert, &m);
	struct tr_qa_run run;
	const struct tr_qa_result *r;

	r = run_one(s, NULL, &run, "rotational-invariance");
	CHECK(r != NULL);
	CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
	CHECK_INT(METRIC(r, "n_comparisons"), 3);	/* 2 pairs + normal */
	CHECK_NEAR(METRIC(r, "max_rel_dev"), 0, 1e-12);
	CHECK_NEAR(METRIC(r, "tolerance"), 0.15, 0);
	r = tr_qa_run_result(&run, "ideal-diffuser");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
	CHECK_INT(METRIC(r, "n_incidences"), 5);
	CHECK_NEAR(METRIC(r, "max_rel_dev"), 0, 1e-12);
	CHECK_NEAR(METRIC(r, "rms_rel_dev"), 0, 1e-12);
	CHECK_STR(r->name, "ideal-diffuser");
	CHECK_INT(r->version, 1);
	CHECK_INT(run.ruleset_version, TR_QA_RULESET_VERSION);
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

void
qa_rotational_cos2_fails(void)
{
	struct model m = { .a = 0.2 };
	struct tr_submission *s = btdf_planes(f_cos2, &m);
	struct tr_qa_run run;
	const struct tr_qa_result *r;

	r = run_one(s, NULL, &run, "rotational-invariance");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	/* Around each ring f / mean - 1 = 0.3 cos 2 phi; between the planes
	 * (rotated by 90 degrees) |a - b| / (a + b) = 0.3 |cos 2 phi|. */
	CHECK_NEAR(METRIC(r, "max_rel_dev"), 0.3, 1e-9);
	/* The RMS is weighted by projected solid angle W of the rings
	 * (0.3 / sqrt 2 each); the pole cell P enters the two pair
	 * comparisons with deviation 0, the ring check not at all. */
	{
		double pc = PI * pow(sin(2.5 * D2R), 2);
		double w = PI * pow(sin(87.5 * D2R), 2) - pc;

		CHECK_NEAR(METRIC(r, "rms_rel_dev"), 0.3 / sqrt(2) *
		    sqrt(3 * w / (3 * w + 2 * pc)), 1e-9);
	}
	CHECK_INT(METRIC(r, "isotropic"), 0);
	CHECK_CONTAINS(r->reason, "not rotationally invariant");
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

/* Sphere T_s(theta) = 0.24 - 0.002 theta at 0..75 by 5 (uncertainty 5 %);
 * gonio sector-grid BTDF at the same angles with T_g = k T_s, k = 0.75
 * from theta_low on, 0.95 below. */
static struct tr_submission *
gonio_sphere_case(double theta_low)
{
	struct tr_submission *s = sub_new();
	struct tr_gonio_set *g = add_set(s, TR_KIND_BTDF, TR_LAYOUT_SECTORS,
	    16, 0.15);
	struct tr_sphere_curve *c = add_curve(s, TR_Q_TRANSMITTANCE, 16, 0.05);
	struct model m;
	size_t k;

	memset(&m, 0, sizeof(m));
	for (k = 0; k < 16; k++) {
		double th = 5.0 * k, ts = 0.24 - 0.002 * th;

		c->theta_deg[k] = th;
		c->value[k] = ts;
		c->uncertainty[k] = 0.05 * ts;
		m.a = (th >= theta_low ? 0.75 : 0.95) * ts;
		fill_sectors(&g->inc[k], th, 0, 5, 15, 0, f_lambert, &m);
	}
	return s;
}

void
qa_gonio_sphere_overlap(void)
{
	struct tr_submission *s = gonio_sphere_case(60);
	struct tr_qa_run run;
	const struct tr_qa_result *r;
	size_t k;

	r = run_one(s, NULL, &run, "gonio-sphere-agreement");
	/* Overlap iff T_g (1 + 0.15) >= T_s (1 - 0.05): k >= 0.826. */
	CHECK_STR(tr_qa_verdict_name(r->verdict), "warn");
	CHECK_INT(r->table.nrows, 16);
	for (k = 0; k < r->table.nrows; k++) {
		double th = tr_qa_table_get(&r->table, k, "theta_in");

		CHECK_INT(tr_qa_table_get(&r->table, k, "overlap"), th < 60);
		CHECK_NEAR(tr_qa_table_get(&r->table, k, "ratio"), th < 60 ?
		    0.95 : 0.75, 1e-12);
	}
	CHECK_INT(METRIC(r, "n_no_overlap"), 4);
	CHECK_NEAR(METRIC(r, "first_no_overlap_deg"), 60, 0);
	CHECK_NEAR(METRIC(r, "mean_ratio"), (12 * 0.95 + 4 * 0.75) / 16,
	    1e-12);
	CHECK_CONTAINS(r->reason, "60, 65, 70, 75");
	tr_qa_run_release(&run);
	tr_submission_free(s);

	s = gonio_sphere_case(20);		/* 12 of 16 without overlap */
	r = run_one(s, NULL, &run, "gonio-sphere-agreement");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	tr_qa_run_release(&run);
	s->n_curves = 0;			/* no sphere: not applicable */
	tr_sphere_curve_release(&s->curves[0]);
	r = run_one(s, NULL, &run, "gonio-sphere-agreement");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "not-applicable");
	tr_qa_run_release(&run);
	tr_submission_free(s);

	s = gonio_sphere_case(100);		/* all overlap */
	r = run_one(s, NULL, &run, "gonio-sphere-agreement");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

static struct tr_submission *
energy_case(double rho, double tau)
{
	struct tr_submission *s = sub_new();
	struct tr_gonio_set *r = add_set(s, TR_KIND_BRDF, TR_LAYOUT_SECTORS, 2,
	    0.10);
	struct tr_gonio_set *t = add_set(s, TR_KIND_BTDF, TR_LAYOUT_SECTORS, 2,
	    0.15);
	struct model mr = { .a = rho }, mt = { .a = tau };

	fill_sectors(&r->inc[0], 0, 0, 5, 15, 0, f_lambert, &mr);
	fill_sectors(&r->inc[1], 30, 0, 5, 15, 0, f_lambert, &mr);
	fill_sectors(&t->inc[0], 0, 0, 5, 15, 0, f_lambert, &mt);
	fill_sectors(&t->inc[1], 30, 0, 5, 15, 0, f_lambert, &mt);
	return s;
}

void
qa_energy_violation(void)
{
	struct tr_submission *s = energy_case(0.6, 0.6);
	struct tr_qa_run run;
	const struct tr_qa_result *r;

	/* 1.2 > 1 + 0.1 x 0.6 + 0.15 x 0.6 = 1.15 */
	r = run_one(s, NULL, &run, "energy-conservation");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	CHECK_INT(METRIC(r, "n_pairs"), 2);
	CHECK_NEAR(METRIC(r, "max_sum"), 1.2, 1e-12);
	CHECK_CONTAINS(r->reason, "R + T = 1.200 > 1 + 0.150");
	tr_qa_run_release(&run);
	tr_submission_free(s);

	s = energy_case(0.55, 0.5);		/* 1.05 <= 1 + 0.13: warn */
	r = run_one(s, NULL, &run, "energy-conservation");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "warn");
	tr_qa_run_release(&run);
	tr_submission_free(s);

	s = energy_case(0.3, 0.4);
	r = run_one(s, NULL, &run, "energy-conservation");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
	CHECK_NEAR(METRIC(r, "min_absorptance"), 0.3, 1e-12);
	tr_qa_run_release(&run);
	s->sets[1].inc[1].value[7] = -0.001;	/* a negative BSDF */
	r = run_one(s, NULL, &run, "energy-conservation");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	CHECK_INT(METRIC(r, "n_negative"), 1);
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

/* Closed form of integral_a^b (b - theta)/(b - a) sin 2 theta, radians,
 * by parts: cos 2a / 2 - (sin 2b - sin 2a) / (4 (b - a)). */
static double
falling(double a, double b)
{
	return cos(2 * a) / 2 - (sin(2 * b) - sin(2 * a)) / (4 * (b - a));
}

void
qa_tdd_scheme(void)
{
	/* goniophotometry.md section 4: weights and the clear-glass curve. */
	static const double w[16] = {
		0.002535, 0.015115, 0.029771, 0.043523, 0.055952, 0.066680,
		0.075383, 0.081796, 0.085723, 0.087045, 0.085723, 0.081796,
		0.075383, 0.066680, 0.055952, 0.068408
	};
	static const double glass[16] = {
		0.84, 0.84, 0.84, 0.84, 0.839, 0.837, 0.833, 0.827, 0.818,
		0.803, 0.779, 0.741, 0.682, 0.593, 0.466, 0.297
	};
	double th[19], v[19], one[16], hand, sw = 0;
	int k;

	for (k = 0; k <= 18; k++) {
		th[k] = 5.0 * k;
		v[k] = 0.37;
	}
	CHECK_NEAR(tr_num_tdd(th, v, 19), 0.37, 1e-9);	/* constant to 90 */
	v[18] = 0.5;		/* a measured 90-degree point wins */
	CHECK_NEAR(tr_num_tdd(th, v, 19), 0.37 + 0.13 * (-falling(85 * D2R,
	    90 * D2R) + (1 - cos(10 * D2R)) / 2), 1e-12);
	for (k = 0; k < 16; k++)
		one[k] = 1;
	/* tau = 1 on 0..75, then linear to 0 at 90. */
	hand = (1 - cos(150 * D2R)) / 2 + falling(75 * D2R, 90 * D2R);
	CHECK_NEAR(tr_num_tdd(th, one, 16), hand, 1e-12);
	CHECK_NEAR(tr_num_tdd(th, one, 16), 0.977465, 5e-7);
	CHECK_NEAR(tr_num_tdd(th, glass, 16), 0.714338, 5e-7);
	for (k = 0; k < 16; k++)
		sw += w[k] * glass[k];
	CHECK_NEAR(tr_num_tdd(th, glass, 16), sw, 5e-6);
	NOTE("tdd: ones %.9f hand %.9f glass %.9f table %.9f\n",
	    tr_num_tdd(th, one, 16), hand, tr_num_tdd(th, glass, 16), sw);
	/* A curve starting at 10: flat below it. */
	CHECK_NEAR(tr_num_tdd(th + 2, one + 2, 14), hand, 1e-12);
	CHECK(isnan(tr_num_tdd(th, one, 0)));
	v[1] = 0;
	th[1] = 0;		/* not increasing */
	CHECK(isnan(tr_num_tdd(th, v, 19)));
	th[1] = 5;
	/* Interpolation. */
	CHECK_NEAR(tr_num_interp(th, glass, 16, 72.5, 0), (0.466 + 0.297) / 2,
	    1e-15);
	CHECK_NEAR(tr_num_interp(th, glass, 16, 75, 0), 0.297, 0);
	CHECK_NEAR(tr_num_interp(th, glass, 16, 0, 0), 0.84, 0);
	CHECK(isnan(tr_num_interp(th, glass, 16, 80, 0)));
	CHECK_NEAR(tr_num_interp(th, glass, 16, 80, 1), 0.297 * 10 / 15, 1e-15);
	CHECK_NEAR(tr_num_interp(th, glass, 16, 90, 1), 0, 0);
	CHECK(isnan(tr_num_interp(th + 2, glass + 2, 14, 5, 0)));
	CHECK_NEAR(tr_num_interp(th + 2, glass + 2, 14, 5, 1), 0.84, 0);
}

void
qa_ripple_detected(void)
{
	struct tr_submission *s = sub_new();
	struct tr_gonio_set *g = add_set(s, TR_KIND_BTDF, TR_LAYOUT_POINTS, 2,
	    0.15);
	struct model low = { .a = 0.02, .ripple = 0.05, .noise = 0.04,
	    .rng = 1 };
	struct model clean = { .a = 0.08, .noise = 0.04, .rng = 2 };
	struct tr_qa_run run;
	const struct tr_qa_result *r;

	fill_lattice(&g->inc[0], 60, 0, 5, 85, 15, f_ripple, &low);
	fill_lattice(&g->inc[1], 20, 0, 5, 85, 15, f_ripple, &clean);
	r = run_one(s, NULL, &run, "noise-floor");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "warn");
	CHECK_INT(METRIC(r, "n_ripple"), 1);
	CHECK_INT(METRIC(r, "n_ripple_low_signal"), 1);
	CHECK_INT(tr_qa_table_get(&r->table, 0, "ripple"), 1);
	CHECK_INT(tr_qa_table_get(&r->table, 0, "low_signal"), 1);
	CHECK_INT(tr_qa_table_get(&r->table, 1, "ripple"), 0);
	CHECK_INT(tr_qa_table_get(&r->table, 1, "low_signal"), 0);
	/* The coherent 6th harmonic recovers the 5 % ripple. */
	CHECK_NEAR(tr_qa_table_get(&r->table, 0, "amp_ripple"), 0.05, 0.005);
	CHECK(tr_qa_table_get(&r->table, 1, "amp_ripple") < 0.01);
	NOTE("ripple: low %.4f (5: %.4f, 7: %.4f), clean %.4f\n",
	    tr_qa_table_get(&r->table, 0, "amp_ripple"),
	    tr_qa_table_get(&r->table, 0, "amp_below"),
	    tr_qa_table_get(&r->table, 0, "amp_above"),
	    tr_qa_table_get(&r->table, 1, "amp_ripple"));
	CHECK_CONTAINS(r->reason, "6-fold");
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

/* BTDF lattice (0..max_out) at the given incidences, sphere 0..s_max. */
static struct tr_submission *
coverage_case(const double *thi, size_t n, double max_out, double s_max,
    double s_step)
{
	struct tr_submission *s = sub_new();
	struct tr_gonio_set *g = add_set(s, TR_KIND_BTDF, TR_LAYOUT_POINTS, n,
	    0.15);
	struct tr_sphere_curve *c;
	struct model m = { .a = 0.2 };
	size_t k, ns = (size_t)lround(s_max / s_step) + 1;

	for (k = 0; k < n; k++)
		fill_lattice(&g->inc[k], thi[k], 0, 5, max_out, 15, f_lambert,
		    &m);
	c = add_curve(s, TR_Q_TRANSMITTANCE, ns, 0.05);
	for (k = 0; k < ns; k++) {
		c->theta_deg[k] = s_step * k;
		c->value[k] = 0.2;
		c->uncertainty[k] = 0.01;
	}
	return s;
}

/* --- least-squares harmonics on any sampling ----------------------------- */

/* The fit made the plain way and with the AVX build of its normal
 * equations and/or the basis rows kept for the residuals (what
 * tr_num_harm_fit does) gives the same bits: 400 fits of random bands
 * (rings, scattered, noisy, subsets by idx, every order), each field
 * compared byte for byte.  On a processor without AVX the AVX cases are
 * the plain code again. */
static double
u01(struct model *m)
{
	return (rnd(m) + 1) / 2;
}

void
num_harm_fit_isa_same(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct model m = { .rng = 11 };
	static double th[10000], ph[10000], v[10000];
	static size_t idx[10000];
	int t, fitted = 0, radial = 0;

	for (t = 0; t < 400; t++) {
		struct tr_num_harm h0, h1;
		/* every 50th above the rows kept (2^18 doubles) */
		size_t n = t % 50 ? 15 + (size_t)(u01(&m) * 2985) : 10000;
		size_t k, ni = 0;
		int mm = (int)(u01(&m) * (TR_NUM_HARM_MAX + 1)), r0, r1;
		int ring = t % 5 == 0;

		if (mm > TR_NUM_HARM_MAX)
			mm = TR_NUM_HARM_MAX;
		for (k = 0; k < n; k++) {
			th[k] = ring ? 30 : 10 * t % 80 + 10 * u01(&m);
			ph[k] = t % 3 ? 360 * u01(&m) : 360.0 * (double)k /
			    (double)n - 180;
			v[k] = 1 + 0.5 * cos(3 * ph[k] * D2R) + 0.02 * (th[k] -
			    40) + 0.1 * (u01(&m) - 0.5);
			if (u01(&m) < 0.7)
				idx[ni++] = k;
		}
		r0 = tr_num__harm_fit_isa(th, ph, v, t % 2 ? idx : NULL,
		    t % 2 ? ni : n, mm, 0, &h0, &err);
		r1 = tr_num__harm_fit_isa(th, ph, v, t % 2 ? idx : NULL,
		    t % 2 ? ni : n, mm, 1 + t % 3, &h1, &err);
		CHECK_INT(r0, r1);
		CHECK_INT(h0.radial, h1.radial);
		CHECK_INT(h0.n, h1.n);
		CHECK(memcmp(&h0.theta_c_deg, &h1.theta_c_deg, sizeof(double))
		    == 0);
		CHECK(memcmp(&h0.max_gap_deg, &h1.max_gap_deg, sizeof(double))
		    == 0);
		CHECK(memcmp(&h0.rms, &h1.rms, sizeof(double)) == 0);
		CHECK(memcmp(h0.a, h1.a, sizeof(h0.a)) == 0);
		CHECK(memcmp(h0.b, h1.b, sizeof(h0.b)) == 0);
		fitted += r0 == 0;
		radial += r0 == 0 && h0.radial;
	}
	/* The cases did exercise both systems. */
	CHECK(fitted > 300);
	CHECK(radial > 200);
	CHECK(fitted - radial > 40);
}


/* One random incidence for the kernels' sameness tests: case t % 4 is a
 * regular lattice (poles and rings of 1 to 10 degrees, phi steps of 2 to
 * 30, to a random largest theta), a full sector grid, scattered points
 * (the nearest-sample quadrature) or a lattice whose phi starts off the
 * grid; the values random (a few zero). */
static enum tr_layout
random_incidence(struct tr_incidence *inc, int t, struct model *m)
{
	static const double dths[] = { 1, 2.5, 5, 10 };
	static const double dphs[] = { 2, 5, 7.5, 15, 30 };
	static const double sdths[] = { 5, 10, 15 };
	static const double sdphs[] = { 5, 10, 15, 30 };
	struct tr_err err = TR_ERR_INIT;
	struct model lm = { .a = 0.3 };
	double thi = 80 * u01(m), phi = 360 * u01(m);
	size_t k;

	switch (t % 4) {
	case 1:
		fill_sectors(inc, thi, phi, sdths[t / 4 % 3],
		    sdphs[t / 12 % 4], 0, f_lambert, &lm);
		break;
	case 2:
		CHECK_INT(tr_incidence_alloc(inc, 200 + (size_t)(u01(m) *
		    800), 0, &err), 0);
		inc->theta_in_deg = thi;
		inc->phi_in_deg = phi;
		for (k = 0; k < inc->n; k++) {
			inc->theta_deg[k] = 90 * u01(m);
			inc->phi_deg[k] = 360 * u01(m);
		}
		break;
	default:
		fill_lattice(inc, thi, phi, dths[t / 4 % 4], 20 + 70 * u01(m),
		    dphs[t / 16 % 5], f_lambert, &lm);
		if (t % 4 == 3)
			for (k = 1; k < inc->n; k++)
				inc->phi_deg[k] += 1.25;
		break;
	}
	for (k = 0; k < inc->n; k++)
		inc->value[k] = u01(m) < 0.05 ? 0 : 0.5 * u01(m);
	return t % 4 == 1 ? TR_LAYOUT_SECTORS : TR_LAYOUT_POINTS;
}

/* The split check's cone and annulus integrals made the plain way (each
 * split cell's columns made again, each count a bisection) and as the
 * library makes them (columns kept per pass, their cos and sin kept from
 * call to call, counts from the last row's) give the same bits: 160
 * incidences of every quadrature, each about 6 axes (random, on the
 * sample grid, at the pole and the horizon) and radii (random, on ring
 * spacings, zero, beyond the hemisphere). */
void
num_cones_way_same(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct model m = { .rng = 23 };
	struct tr_num_cone_ws *w;
	int t, a, nonempty = 0, calls = 0;

	/* one table of columns over every case: it fills up, and keeps
	 * columns of one incidence for the next */
	CHECK_INT(tr_num_cone_ws_new(&w, &err), 0);
	for (t = 0; t < 160; t++) {
		struct tr_incidence inc;
		struct tr_num_quad q;
		enum tr_layout lay;

		memset(&inc, 0, sizeof(inc));
		lay = random_incidence(&inc, t, &m);
		CHECK_INT(tr_num_quad_build(&q, &inc, lay, 10, &err), 0);
		for (a = 0; a < (t % 4 == 2 ? 3 : 7); a++) {
			double th, ph, rc, ro, o0[4], o1[4], o2[4];
			int r0, r1, r2;

			th = a == 0 ? 0 : a == 1 ? 90 : a == 2 ?
			    5 * floor(18 * u01(&m)) : 89.9 * u01(&m);
			ph = a < 4 ? 15 * floor(24 * u01(&m)) : 360 * u01(&m);
			rc = a == 3 ? 0 : a == 4 ? 5 : a == 5 ? 2.5 :
			    0.3 + 25 * u01(&m);
			ro = a == 6 ? 120 : rc + (a == 2 ? 0 : 30 * u01(&m));
			r0 = tr_num__cone_annulus_way(w, &q, &inc, th, ph, rc,
			    ro, &o0[0], &o0[1], &o0[2], &o0[3], 0, &err);
			r1 = tr_num__cone_annulus_way(NULL, &q, &inc, th, ph,
			    rc, ro, &o1[0], &o1[1], &o1[2], &o1[3], 1, &err);
			r2 = tr_num_cone_annulus_ws(w, &q, &inc, th, ph, rc,
			    ro, &o2[0], &o2[1], &o2[2], &o2[3], &err);
			CHECK_INT(r0, 0);
			CHECK_INT(r1, 0);
			CHECK_INT(r2, 0);
			CHECK(memcmp(o0, o1, sizeof(o0)) == 0);
			CHECK(memcmp(o0, o2, sizeof(o0)) == 0);
			calls++;
			/* both regions met covered cells */
			nonempty += o0[1] > 0 && o0[3] > 0;
		}
		tr_num_quad_release(&q);
		tr_incidence_release(&inc);
	}
	tr_num_cone_ws_free(w);
	CHECK(calls > 900);
	CHECK(nonempty > 500);
}

/* Drop about frac of inc's samples (the pole kept), keeping the rest in
 * order: holes of every size in any quadrature. */
static void
drop_samples(struct tr_incidence *inc, double frac, int sectors,
    struct model *m)
{
	size_t k, n = 0;

	for (k = 0; k < inc->n; k++) {
		if (k > 0 && u01(m) < frac)
			continue;
		inc->theta_deg[n] = inc->theta_deg[k];
		inc->phi_deg[n] = inc->phi_deg[k];
		inc->value[n] = inc->value[k];
		if (sectors) {
			inc->theta_lo_deg[n] = inc->theta_lo_deg[k];
			inc->theta_hi_deg[n] = inc->theta_hi_deg[k];
			inc->phi_lo_deg[n] = inc->phi_lo_deg[k];
			inc->phi_hi_deg[n] = inc->phi_hi_deg[k];
		}
		n++;
	}
	inc->n = n;
}

/* The coverage's largest gap searched the plain way (every uncovered
 * test direction) and as the library searches (only those its own row
 * bounds below the gap so far) gives the same bits: 400 incidences of
 * every quadrature, whole, cut at a random theta, with a few or many
 * samples dropped (holes of one cell to most of the hemisphere, many
 * directions at the same distance), a single sample, and a full sector
 * grid (no hole). */
void
num_max_gap_way_same(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_num_gap_ws *w;
	struct model m = { .rng = 41 };
	int t, holes = 0, none = 0, big = 0;

	CHECK_INT(tr_num_gap_ws_new(&w, &err), 0);
	for (t = 0; t < 400; t++) {
		struct tr_incidence inc;
		struct tr_num_quad q;
		enum tr_layout lay;
		double g0, g1, frac;
		int r0, r1;

		memset(&inc, 0, sizeof(inc));
		lay = random_incidence(&inc, t, &m);
		frac = t % 5 == 0 ? 0 : t % 5 == 1 ? 0.02 : t % 5 == 2 ? 0.3 :
		    t % 5 == 3 ? 0.9 : 1;
		drop_samples(&inc, frac, lay == TR_LAYOUT_SECTORS, &m);
		if (tr_num_quad_build(&q, &inc, lay, 10, &err) < 0) {
			tr_incidence_release(&inc);
			continue;
		}
		/* the library's way first: the table still holds the last
		 * case's directions, which it must not keep */
		r1 = tr_num__max_gap_way(w, &q, &inc, 1, &g1);
		r0 = tr_num__max_gap_way(w, &q, &inc, 0, &g0);
		CHECK_INT(r0, 0);
		CHECK_INT(r1, 0);
		CHECK(memcmp(&g0, &g1, sizeof(g0)) == 0);
		holes += g0 > 0 && g0 < 180;
		none += g0 == 0;
		big += g0 > 90;
		tr_num_quad_release(&q);
		tr_incidence_release(&inc);
	}
	tr_num_gap_ws_free(w);
	/* The cases had holes, large ones, and no hole. */
	CHECK(holes > 250);
	CHECK(big > 20);
	CHECK(none > 5);
}

/* An analytic band function: a radial gradient and harmonics 3, 6, 7. */
static double
band_f(double th, double ph)
{
	double t = th - 45, p = ph * D2R;

	return 2 + 0.03 * t + 0.5 * cos(3 * p) - 0.2 * sin(6 * p) +
	    0.1 * cos(7 * p) + 0.004 * t * cos(p);
}

void
num_harm_fit_analytic(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_num_harm hf;
	struct model m = { .rng = 7 };
	double th[400], ph[400], v[400], re, im;
	int k, j;

	/* Scattered points in 40..50 degrees: the model is exact, so the
	 * fit recovers it (the mean theta is 45 up to sampling: shift). */
	for (k = 0; k < 400; k++) {
		th[k] = 45 + 5 * rnd(&m);
		ph[k] = 180 + 180 * rnd(&m);
		v[k] = band_f(th[k], ph[k]);
	}
	CHECK_INT(tr_num_harm_fit(th, ph, v, NULL, 400, 7, &hf, &err), 0);
	CHECK_INT(hf.radial, 1);
	CHECK_NEAR(hf.a[0], 2 + 0.03 * (hf.theta_c_deg - 45), 1e-9);
	CHECK_NEAR(hf.a[3], 0.5, 1e-9);
	CHECK_NEAR(hf.b[3], 0, 1e-9);
	CHECK_NEAR(hf.b[6], -0.2, 1e-9);
	CHECK_NEAR(hf.a[6], 0, 1e-9);
	CHECK_NEAR(hf.a[7], 0.1, 1e-9);
	CHECK_NEAR(hf.a[1], 0.004 * (hf.theta_c_deg - 45), 1e-9);
	CHECK_NEAR(hf.a[5], 0, 1e-9);
	CHECK(hf.rms < 1e-9);
	/* One regular ring of 15: the fit is the discrete Fourier transform,
	 * written out here: a_m = (2/n) sum f cos(m phi). */
	for (k = 0; k < 15; k++) {
		th[k] = 30;
		ph[k] = 24.0 * k;
		v[k] = 1 + 0.3 * cos(6 * (ph[k] - 90) * D2R) +
		    0.05 * rnd(&m);
	}
	CHECK_INT(tr_num_harm_fit(th, ph, v, NULL, 15, 7, &hf, &err), 0);
	CHECK_INT(hf.radial, 0);
	for (j = 0; j <= 7; j++) {
		re = im = 0;
		for (k = 0; k < 15; k++) {
			re += v[k] * cos(j * ph[k] * D2R);
			im += v[k] * sin(j * ph[k] * D2R);
		}
		CHECK_NEAR(hf.a[j], (j ? 2 : 1) * re / 15, 1e-12);
		CHECK_NEAR(hf.b[j], j ? 2 * im / 15 : 0, 1e-12);
	}
	/* What cannot determine harmonic 7: 14 samples, a half circle. */
	CHECK_INT(tr_num_harm_fit(th, ph, v, NULL, 14, 7, &hf, &err), 1);
	for (k = 0; k < 100; k++) {
		th[k] = 30 + 0.1 * k;
		ph[k] = 1.8 * k;
		v[k] = 1;
	}
	CHECK_INT(tr_num_harm_fit(th, ph, v, NULL, 100, 7, &hf, &err), 1);
	CHECK(hf.max_gap_deg > 180);
	CHECK_INT(tr_num_harm_fit(th, ph, v, NULL, 100, TR_NUM_HARM_MAX + 1,
	    &hf, &err), TR_ERANGE);
	v[3] = NAN;
	CHECK_INT(tr_num_harm_fit(th, ph, v, NULL, 100, 7, &hf, &err),
	    TR_ERANGE);
}

enum { SAMP_RANDOM, SAMP_GOLDEN, SAMP_SPIRAL };

/* The example's BTDF shape: tau / pi (1 + 0.3 (cos theta_out - 2/3)),
 * a = tau / pi, times a 6-fold ripple fixed to the plane of incidence,
 * times +-noise.  b > 0 adds a Gaussian forward lobe of height b a. */
static double
f_scatter(struct model *m, double thi, double phi, double tho, double pho)
{
	double v = m->a * (1 + 0.3 * (cos(tho * D2R) - 2.0 / 3.0));

	if (m->b > 0) {
		double u[3], w[3], g;

		unit(thi, phi + 180, u);
		unit(tho, pho, w);
		g = acos(fmin(1.0, u[0] * w[0] + u[1] * w[1] + u[2] * w[2])) /
		    D2R;
		v += m->b * m->a * exp(-g * g / (2 * 15.0 * 15.0));
	}
	v *= 1 + m->ripple * cos(6 * (pho - phi) * D2R);
	return v * (1 + m->noise * rnd(m));
}

/* n scattered outgoing directions: deterministic uniform random in
 * projected solid angle, a golden-angle spiral, or a PAB-Opto style
 * spiral of 10-degree azimuth steps whose theta grows 3 degrees a turn. */
static void
fill_scattered(struct tr_incidence *inc, int how, size_t n, double thi,
    double phi, bsdf_fn f, struct model *m)
{
	struct tr_err err = TR_ERR_INIT;
	struct model pos = { .rng = 99 + (uint64_t)thi };
	size_t k;

	CHECK_INT(tr_incidence_alloc(inc, n, 0, &err), 0);
	inc->theta_in_deg = thi;
	inc->phi_in_deg = phi;
	for (k = 0; k < n; k++) {
		double th, ph;

		if (how == SAMP_RANDOM) {
			th = asin(sqrt((rnd(&pos) + 1) / 2)) / D2R;
			ph = 180 + 180 * rnd(&pos);
		} else if (how == SAMP_GOLDEN) {
			th = asin(sqrt((k + 0.5) / (double)n)) / D2R;
			ph = fmod(137.50776405 * (double)k, 360);
		} else {
			th = 90.0 * (double)k / (double)n;
			ph = fmod(10.0 * (double)k, 360);
		}
		inc->theta_deg[k] = th;
		inc->phi_deg[k] = ph;
		inc->value[k] = f(m, thi, phi, th, ph);
	}
}

static const double sc_thi[] = { 0, 15, 30, 45, 60, 75 };

/* A scattered-sample product: six incidences in the plane phi_in = 90,
 * tau/pi 0.08 up to 45 degrees, 0.03 and 0.022 (low signal, below 2.5 x
 * the 0.015 limit) at 60 and 75, with ripple r60 and r75 there. */
static struct tr_submission *
scattered_product(int how, double r60, double r75, double lobe)
{
	struct tr_submission *s = sub_new();
	struct tr_gonio_set *g = add_set(s, TR_KIND_BTDF, TR_LAYOUT_POINTS, 6,
	    0.10);
	size_t i;

	g->format = tr_strdup("pab-opto");
	for (i = 0; i < 6; i++) {
		struct model m = { .a = sc_thi[i] < 60 ? 0.08 : sc_thi[i] < 70 ?
		    0.03 : 0.022, .b = lobe, .noise = 0.04, .rng = 10 + i };

		m.ripple = sc_thi[i] == 60 ? r60 : sc_thi[i] == 75 ? r75 : 0;
		fill_scattered(&g->inc[i], how, 1080, sc_thi[i], 90, f_scatter,
		    &m);
	}
	return s;
}

void
qa_ripple_scattered(void)
{
	static const char *const hows[] = { "random", "golden", "spiral" };
	struct tr_qa_run run;
	const struct tr_qa_result *r;
	int how;
	size_t i;

	(void)hows;
	for (how = SAMP_RANDOM; how <= SAMP_SPIRAL; how++) {
		struct tr_submission *s = scattered_product(how, 0.10, 0.30, 0);

		r = run_one(s, NULL, &run, "noise-floor");
		CHECK_STR(tr_qa_verdict_name(r->verdict), "warn");
		CHECK_INT(METRIC(r, "n_ripple"), 2);
		CHECK_INT(METRIC(r, "n_ripple_low_signal"), 2);
		CHECK_CONTAINS(r->reason, "6-fold azimuthal ripple at 2 "
		    "incidences (theta_in 60, 75)");
		for (i = 0; i < 6; i++) {
			double want = sc_thi[i] == 60 ? 0.10 : sc_thi[i] == 75 ?
			    0.30 : 0;

			CHECK(tr_qa_table_get(&r->table, i, "n_bands") >= 5);
			CHECK_NEAR(tr_qa_table_get(&r->table, i, "amp_ripple"),
			    want, 0.01);
			CHECK_INT(tr_qa_table_get(&r->table, i, "ripple"),
			    want > 0);
			CHECK_INT(tr_qa_table_get(&r->table, i, "low_signal"),
			    sc_thi[i] >= 60);
			/* 0.022 (1 - 0.3) (1 + 0.3 (cos 90 - 2/3)) = 0.0123:
			 * the troughs near the horizon at 75 are below the
			 * limit, the rest is above it. */
			if (sc_thi[i] == 75)
				CHECK(tr_qa_table_get(&r->table, i,
				    "share_below") > 0.01 &&
				    tr_qa_table_get(&r->table, i,
				    "share_below") < 0.25);
			else
				CHECK_NEAR(tr_qa_table_get(&r->table, i,
				    "share_below"), 0, 0);
		}
		CHECK_INT(METRIC(r, "n_below_limit_warn"), 0);
		NOTE("%s: A6 at 60 %.4f, 75 %.4f (5: %.4f, 7: %.4f)\n",
		    hows[how], tr_qa_table_get(&r->table, 4, "amp_ripple"),
		    tr_qa_table_get(&r->table, 5, "amp_ripple"),
		    tr_qa_table_get(&r->table, 5, "amp_below"),
		    tr_qa_table_get(&r->table, 5, "amp_above"));
		tr_qa_run_release(&run);
		tr_submission_free(s);

		/* The same product without the artefact, with and without
		 * a forward lobe, passes. */
		s = scattered_product(how, 0, 0, 0);
		r = run_one(s, NULL, &run, "noise-floor");
		CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
		CHECK_INT(METRIC(r, "n_ripple"), 0);
		CHECK_INT(METRIC(r, "n_low_signal"), 2);
		tr_qa_run_release(&run);
		tr_submission_free(s);
		s = scattered_product(how, 0, 0, 0.5);
		r = run_one(s, NULL, &run, "noise-floor");
		CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
		CHECK_INT(METRIC(r, "n_ripple"), 0);
		for (i = 0; i < 6; i++)
			CHECK(tr_qa_table_get(&r->table, i, "amp_ripple") <
			    0.02);
		tr_qa_run_release(&run);
		tr_submission_free(s);
	}
}

/* tau/pi = a inside theta_out < cut_deg (= m->sigma_deg), b outside. */
static double
f_step(struct model *m, double thi, double phi, double tho, double pho)
{
	(void)thi, (void)phi, (void)pho;
	return tho < m->sigma_deg ? m->a : m->b;
}

void
qa_below_limit_per_incidence(void)
{
	struct tr_submission *s = sub_new();
	struct tr_gonio_set *g = add_set(s, TR_KIND_BTDF, TR_LAYOUT_POINTS, 6,
	    0.10);
	/* cos^2(cut) = 0.74: 74 % of pi lies outside theta_out = cut. */
	double cut = acos(sqrt(0.74)) / D2R, all;
	struct model dark = { .a = 0.05, .b = 0.01, .sigma_deg = cut };
	struct model clear = { .a = 0.05, .b = 0.05, .sigma_deg = cut };
	struct tr_qa_run run;
	const struct tr_qa_result *r;
	size_t i;

	for (i = 0; i < 6; i++)
		fill_lattice(&g->inc[i], sc_thi[i], 0, 1, 89, 5, f_step,
		    sc_thi[i] == 75 ? &dark : &clear);
	r = run_one(s, NULL, &run, "noise-floor");
	/* The lattice cells split at ring midpoints: within a degree. */
	CHECK_NEAR(tr_qa_table_get(&r->table, 5, "share_below"), 0.74, 0.02);
	CHECK_NEAR(tr_qa_table_get(&r->table, 0, "share_below"), 0, 0);
	all = METRIC(r, "share_below_limit");
	CHECK_NEAR(all, 0.74 / 6, 0.005);
	CHECK(all < 0.25);		/* the average alone would pass */
	CHECK_STR(tr_qa_verdict_name(r->verdict), "warn");
	CHECK_INT(METRIC(r, "n_below_limit_warn"), 1);
	CHECK_NEAR(METRIC(r, "max_share_below_limit"), 0.74, 0.02);
	CHECK_CONTAINS(r->reason, "below the detection limit 0.015 sr^-1 at "
	    "1 incidences (theta_in 75)");
	NOTE("below: %s\n", r->reason);
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

void
qa_coverage_verdicts(void)
{
	static const double full[] = { 0, 15, 30, 45, 60, 75 };
	static const double to45[] = { 0, 15, 30, 45 };
	static const double to60[] = { 0, 15, 30, 45, 60 };
	struct tr_submission *s;
	struct tr_qa_run run;
	const struct tr_qa_result *r;

	s = coverage_case(full, 6, 85, 75, 5);
	r = run_one(s, NULL, &run, "coverage");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
	/* 87.5..90 uncovered: test directions at 88.5, 89.5 degrees, 2
	 * degrees from the covered 87.5 row. */
	CHECK_NEAR(METRIC(r, "max_gap_deg"), 4, 1e-9);
	CHECK_NEAR(METRIC(r, "uncovered_frac_max"), pow(cos(87.5 * D2R), 2),
	    1e-12);
	tr_qa_run_release(&run);
	tr_submission_free(s);

	s = coverage_case(to60, 5, 85, 75, 5);
	r = run_one(s, NULL, &run, "coverage");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "warn");
	CHECK_CONTAINS(r->reason, "reach only 60");
	tr_qa_run_release(&run);
	tr_submission_free(s);

	s = coverage_case(to45, 4, 85, 75, 5);
	r = run_one(s, NULL, &run, "coverage");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	tr_qa_run_release(&run);
	tr_submission_free(s);

	/* Outgoing scan to 60: 62.5..90 uncovered, a 55-degree band. */
	s = coverage_case(full, 6, 60, 75, 5);
	r = run_one(s, NULL, &run, "coverage");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	CHECK_NEAR(METRIC(r, "max_gap_deg"), 2 * (89.5 - 62.5), 1e-9);
	CHECK_NEAR(METRIC(r, "uncovered_frac_max"), pow(cos(62.5 * D2R), 2),
	    1e-12);
	CHECK_CONTAINS(r->reason, "holes");
	tr_qa_run_release(&run);
	tr_submission_free(s);

	/* Sphere 0..60 by 10: warn (range and step). */
	s = coverage_case(full, 6, 85, 60, 10);
	r = run_one(s, NULL, &run, "coverage");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "warn");
	CHECK_NEAR(METRIC(r, "sphere_step_max"), 10, 0);
	tr_qa_run_release(&run);
	tr_submission_free(s);

	/* Sphere 0..45 by 15: fail. */
	s = coverage_case(full, 6, 85, 45, 15);
	r = run_one(s, NULL, &run, "coverage");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

void
qa_provenance_verdicts(void)
{
	static const double thi[] = { 0, 30, 60, 75 };
	struct tr_submission *s = coverage_case(thi, 4, 85, 75, 5);
	struct tr_qa_run run;
	const struct tr_qa_result *r;

	r = run_one(s, NULL, &run, "provenance-complete");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
	tr_qa_run_release(&run);

	free(s->sets[0].prov.method);		/* recommended only */
	s->sets[0].prov.method = NULL;
	r = run_one(s, NULL, &run, "provenance-complete");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "warn");
	CHECK_CONTAINS(r->reason, "'method'");
	tr_qa_run_release(&run);

	free(s->sets[0].prov.lab);
	s->sets[0].prov.lab = tr_strdup("  ");	/* blank counts as missing */
	s->sets[0].prov.illuminated_diameter_mm = -1;
	free(s->curves[0].prov.measured_on);
	s->curves[0].prov.measured_on = tr_strdup("2024-13-01");
	r = run_one(s, NULL, &run, "provenance-complete");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	CHECK_CONTAINS(r->reason, "btdf front (0) lacks 'lab', "
	    "'illuminated_diameter_mm'");
	CHECK_CONTAINS(r->reason, "'measured_on'");
	CHECK_INT(METRIC(r, "n_missing_required"), 3);
	tr_qa_run_release(&run);

	/* A curve's uncertainty column stands in for relative_uncertainty. */
	free(s->curves[0].prov.measured_on);
	s->curves[0].prov.measured_on = tr_strdup("2024-12-01");
	s->curves[0].prov.relative_uncertainty = -1;
	r = run_one(s, NULL, &run, "provenance-complete");
	CHECK_INT(METRIC(r, "n_missing_required"), 2);
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

static struct tr_submission *
brdf_case(const double *thi, bsdf_fn f, struct model *m)
{
	struct tr_submission *s = sub_new();
	struct tr_gonio_set *g = add_set(s, TR_KIND_BRDF, TR_LAYOUT_SECTORS, 4,
	    0.10);
	size_t k;

	for (k = 0; k < 4; k++)
		fill_sectors(&g->inc[k], thi[k], 0, 5, 15, 0, f, m);
	return s;
}

void
qa_reciprocity(void)
{
	/* Off the midpoints between the 2.5 + 5k sector centres, where the
	 * linear interpolant of cos theta is exactly cos theta cos 2.5 and
	 * would keep the interpolated model exactly symmetric. */
	static const double odd[] = { 0, 17, 41, 62 };
	static const double even[] = { 0, 20, 40, 60 };
	struct model m = { .a = 0.05, .b = 0.1 };
	struct tr_qa_profile p;
	struct tr_submission *s = brdf_case(odd, f_symmetric, &m);
	struct tr_qa_run run;
	const struct tr_qa_result *r;

	r = run_one(s, NULL, &run, "reciprocity");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
	CHECK_INT(METRIC(r, "n_pairs"), 6);
	/* Only the bilinear interpolation between sector centres differs. */
	CHECK(METRIC(r, "max_rel_err") > 0);
	CHECK(METRIC(r, "max_rel_err") < 0.01);
	NOTE("reciprocity symmetric: max %g mean %g\n",
	    METRIC(r, "max_rel_err"), METRIC(r, "mean_rel_err"));
	tr_qa_run_release(&run);
	tr_qa_profile_init(&p);
	p.isotropic = 1;			/* every relative azimuth */
	r = run_one(s, &p, &run, "reciprocity");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
	CHECK_INT(METRIC(r, "n_comparisons"), 6 * 24);
	tr_qa_run_release(&run);
	tr_submission_free(s);

	/* f = a (1 + sin^2 theta_i): the pair (0, 60) differs by 0.75/1.75. */
	m.a = 0.1;
	s = brdf_case(even, f_asymmetric, &m);
	r = run_one(s, NULL, &run, "reciprocity");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	CHECK_NEAR(METRIC(r, "max_rel_err"), 0.75 / 1.75, 1e-9);
	CHECK_NEAR(METRIC(r, "tolerance"), 0.2 / 1.1, 1e-12);
	tr_qa_run_release(&run);
	s->sets[0].n_inc = 1;			/* no pairs */
	tr_incidence_release(&s->sets[0].inc[1]);
	tr_incidence_release(&s->sets[0].inc[2]);
	tr_incidence_release(&s->sets[0].inc[3]);
	r = run_one(s, NULL, &run, "reciprocity");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "not-applicable");
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

void
qa_reflectance_split(void)
{
	static const double thi[] = { 0, 30 };
	struct model m = { .b = 0.21, .sigma_deg = 4, .cut_deg = 15 };
	struct tr_submission *s = sub_new();
	struct tr_gonio_set *g = add_set(s, TR_KIND_BRDF, TR_LAYOUT_SECTORS, 2,
	    0.10);
	struct tr_incidence tmp;
	struct tr_qa_run run;
	struct tr_err err = TR_ERR_INIT;
	const struct tr_qa_result *r;
	double integral, lam;
	size_t k, i;

	memset(&tmp, 0, sizeof(tmp));
	for (k = 0; k < 2; k++) {
		double unnorm = 0;

		/* Lobe height so that the sector data hold Rs = 0.08. */
		fill_sectors(&tmp, thi[k], 0, 5, 15, 16, f_lobe_only, &m);
		for (i = 0; i < tmp.n; i++)
			unnorm += tmp.value[i] * lambda_sector(
			    tmp.theta_lo_deg[i], tmp.theta_hi_deg[i], 15);
		tr_incidence_release(&tmp);
		m.lobe = 0.08 / unnorm;
		fill_sectors(&g->inc[k], thi[k], 0, 5, 15, 16, f_lobe, &m);
	}
	s->diffuse_reflectance = 0.21;
	s->specular_reflectance = 0.08;
	r = run_one(s, NULL, &run, "reflectance-split");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "pass");
	for (k = 0; k < 2; k++) {
		NOTE("split theta_in %g: rho %.5f rs %.5f rd %.5f\n", thi[k],
		    tr_qa_table_get(&r->table, k, "rho"),
		    tr_qa_table_get(&r->table, k, "rs"),
		    tr_qa_table_get(&r->table, k, "rd"));
		CHECK_NEAR(tr_qa_table_get(&r->table, k, "rho"), 0.29, 1e-9);
		CHECK_NEAR(tr_qa_table_get(&r->table, k, "rs"), 0.08, 0.002);
		CHECK_NEAR(tr_qa_table_get(&r->table, k, "rd"), 0.21, 0.002);
	}
	CHECK_NEAR(run.derived.rd.value, 0.21, 0.002);
	CHECK_NEAR(run.derived.rs.value, 0.08, 0.002);
	CHECK_STR(tr_qa_source_name(run.derived.rs.source), "gonio");
	tr_qa_run_release(&run);
	s->specular_reflectance = 0.12;		/* declared 50 % too high */
	r = run_one(s, NULL, &run, "reflectance-split");
	CHECK_STR(tr_qa_verdict_name(r->verdict), "fail");
	tr_qa_run_release(&run);

	/* Cone measures of a constant: pi sin^2 15 at the pole (aligned
	 * with the 5-degree bands), pi sin^2 15 cos 30 centred at 30. */
	{
		struct tr_num_quad q;
		struct model c1 = { .a = PI };

		fill_sectors(&tmp, 0, 0, 5, 15, 0, f_lambert, &c1);
		CHECK_INT(tr_num_quad_build(&q, &tmp, TR_LAYOUT_SECTORS, 20,
		    &err), 0);
		CHECK_INT(tr_num_cone_integral(&q, &tmp, 0, 0, -1, 15,
		    &integral, &lam, &err), 0);
		CHECK_NEAR(lam, PI * pow(sin(15 * D2R), 2), 1e-12);
		CHECK_NEAR(integral, lam, 1e-12);
		CHECK_INT(tr_num_cone_integral(&q, &tmp, 30, 180, -1, 15,
		    &integral, &lam, &err), 0);
		NOTE("cone at 30: %.6f vs %.6f\n", lam, PI * pow(sin(15 * D2R),
		    2) * cos(30 * D2R));
		CHECK_NEAR(lam / (PI * pow(sin(15 * D2R), 2) * cos(30 * D2R)),
		    1, 0.005);
		tr_num_quad_release(&q);
		tr_incidence_release(&tmp);
	}
	tr_submission_free(s);
}

void
qa_derived_sources(void)
{
	struct tr_submission *s = gonio_sphere_case(60);
	struct tr_qa_run run;
	struct tr_err err = TR_ERR_INIT;
	double th[16], v[16];
	size_t k;

	s->diffuse_reflectance = 0.2;
	CHECK_INT(tr_qa_run_checks(s, NULL, &run, &err), 0);
	for (k = 0; k < 16; k++) {
		th[k] = 5.0 * k;
		v[k] = 0.24 - 0.002 * th[k];
	}
	CHECK_NEAR(run.derived.t0.value, 0.24, 0);
	CHECK_STR(tr_qa_source_name(run.derived.t0.source), "sphere");
	CHECK_NEAR(run.derived.tdd.value, tr_num_tdd(th, v, 16), 1e-15);
	CHECK_STR(tr_qa_source_name(run.derived.tdd.source), "sphere");
	CHECK_INT(run.derived.tdh_gonio.n, 16);
	CHECK_NEAR(run.derived.tdh_gonio.value[13], 0.75 * v[13], 1e-12);
	CHECK_INT(run.derived.tdh_sphere.n, 16);
	CHECK_NEAR(run.derived.rd.value, 0.2, 0);
	CHECK_STR(tr_qa_source_name(run.derived.rd.source), "declared");
	CHECK_STR(tr_qa_source_name(run.derived.rs.source), "none");
	CHECK(isnan(run.derived.rs.value));
	tr_qa_run_release(&run);
	/* Without the sphere: T(0) and T_dd from the gonio curve. */
	tr_sphere_curve_release(&s->curves[0]);
	s->n_curves = 0;
	CHECK_INT(tr_qa_run_checks(s, NULL, &run, &err), 0);
	CHECK_STR(tr_qa_source_name(run.derived.t0.source), "gonio");
	CHECK_NEAR(run.derived.t0.value, 0.95 * 0.24, 1e-12);
	for (k = 0; k < 16; k++)
		v[k] *= th[k] >= 60 ? 0.75 : 0.95;
	CHECK_NEAR(run.derived.tdd.value, tr_num_tdd(th, v, 16), 1e-12);
	CHECK_STR(tr_qa_source_name(run.derived.tdd.source), "gonio");
	CHECK(tr_qa_run_verdict(&run) != TR_QA_NA);
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

/* The committed example (examples/lumen-sandwich-70/README.md says what
 * its model should show), through the real readers. */
void
qa_example_product(void)
{
	struct tr_submission *s = NULL;
	struct tr_qa_run run;
	struct tr_err err = TR_ERR_INIT;
	char path[1024];
	const struct tr_qa_result *r;
	static const char *const want[][2] = {
		{ "rotational-invariance", "pass" },
		{ "ideal-diffuser", "pass" },
		{ "gonio-sphere-agreement", "warn" },
		{ "energy-conservation", "pass" },
		{ "reciprocity", "pass" },
		{ "noise-floor", "warn" },
		{ "coverage", "warn" },		/* BRDF incidences end at 60 */
		{ "provenance-complete", "pass" },
		{ "reflectance-split", "pass" }
	};
	size_t k;

	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &s, &err), 0);
	if (s == NULL)
		return;
	CHECK_INT(tr_qa_run_checks(s, NULL, &run, &err), 0);
	for (k = 0; k < TR_QA_N_RULES; k++) {
		r = tr_qa_run_result(&run, want[k][0]);
		CHECK(r != NULL);
		if (r != NULL)
			CHECK_STR(tr_qa_verdict_name(r->verdict), want[k][1]);
	}
	r = tr_qa_run_result(&run, "gonio-sphere-agreement");
	CHECK_NEAR(METRIC(r, "first_no_overlap_deg"), 60, 0);
	CHECK_INT(METRIC(r, "n_no_overlap"), 4);	/* 60, 75; 2 planes */
	r = tr_qa_run_result(&run, "noise-floor");
	CHECK_INT(METRIC(r, "n_ripple"), 4);
	CHECK_INT(METRIC(r, "n_ripple_low_signal"), 4);
	/* T_dd of the sphere curve, and the study's 0.1621. */
	CHECK_NEAR(run.derived.tdd.value, 0.1621, 5e-5);
	CHECK_NEAR(run.derived.rd.value, 0.21, 0.01);
	CHECK_NEAR(run.derived.rs.value, 0.08, 0.01);
	NOTE("example: tdd %.6f rd %.4f rs %.4f\n", run.derived.tdd.value,
	    run.derived.rd.value, run.derived.rs.value);
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

/* The nearest sample against an exhaustive scan of the same squared
 * distances; and tr_num_nn_find_near, whatever its guess, returns what
 * tr_num_nn_find returns (among equally near samples, the same one). */
static int
nn_agree(const struct tr_incidence *inc, double max_rad_deg)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_num_nn nn;
	size_t prev = TR_NUM_NONE, i, k, bad = 0, nnone = 0, nties = 0;
	double max_chord = 2 * sin(max_rad_deg * D2R / 2);
	int a, b;

	if (tr_num_nn_build(&nn, inc, &err) < 0)
		return -1;
	for (a = 0; a < 90; a++)
		for (b = 0; b < 360; b++) {
			double v[3], best2 = INFINITY, d2f = INFINITY;
			size_t got, g2, g3, g4, ntie = 0;

			v[0] = sin((a + 0.5) * D2R) * cos((b + 0.5) * D2R);
			v[1] = sin((a + 0.5) * D2R) * sin((b + 0.5) * D2R);
			v[2] = cos((a + 0.5) * D2R);
			for (k = 0; k < inc->n; k++) {
				const double *p = nn.xyz + 3 * k;
				double dx = p[0] - v[0], dy = p[1] - v[1];
				double dz = p[2] - v[2], d2 = dx * dx + dy * dy +
				    dz * dz;

				if (d2 < best2) {
					best2 = d2;
					ntie = 1;
				} else if (d2 == best2)
					ntie++;
			}
			got = tr_num_nn_find(&nn, v, max_rad_deg * D2R, NULL);
			if (got != TR_NUM_NONE) {
				const double *p = nn.xyz + 3 * got;

				d2f = (p[0] - v[0]) * (p[0] - v[0]) + (p[1] -
				    v[1]) * (p[1] - v[1]) + (p[2] - v[2]) *
				    (p[2] - v[2]);
			}
			if (sqrt(best2) > max_chord) {
				nnone++;
				bad += got != TR_NUM_NONE;
			} else
				bad += d2f != best2;
			nties += ntie > 1;
			g2 = tr_num_nn_find_near(&nn, v, max_rad_deg * D2R,
			    TR_NUM_NONE, NULL);
			g3 = tr_num_nn_find_near(&nn, v, max_rad_deg * D2R,
			    prev, NULL);
			g4 = tr_num_nn_find_near(&nn, v, max_rad_deg * D2R,
			    (size_t)(a * 360 + b) % inc->n, NULL);
			bad += (g2 != got) + (g3 != got) + (g4 != got);
			if (got != TR_NUM_NONE)
				prev = got;
		}
	for (i = 0; i < inc->n; i += 7)		/* at the samples */
		bad += tr_num_nn_find(&nn, nn.xyz + 3 * i, PI, NULL) != i;
	tr_num_nn_release(&nn);
	NOTE("nn: %zu cells with ties, %zu beyond the radius, %zu bad\n",
	    nties, nnone, bad);
	return bad == 0 && (max_rad_deg < 90 ? nnone > 0 : 1) ? 0 : 1;
}

void
num_nn_near_same(void)
{
	struct tr_incidence inc;
	struct tr_err err = TR_ERR_INIT;
	size_t k, n = 0;
	int t, p;

	/* A lattice (the example's 5 x 15 degrees): cell centres are often
	 * equally near two samples. */
	memset(&inc, 0, sizeof(inc));
	CHECK_INT(tr_incidence_alloc(&inc, 1 + 17 * 24, 0, &err), 0);
	inc.theta_deg[n] = 0;
	inc.phi_deg[n++] = 0;
	for (t = 5; t <= 85; t += 5)
		for (p = 0; p < 360; p += 15) {
			inc.theta_deg[n] = t;
			inc.phi_deg[n++] = p;
		}
	CHECK_INT(nn_agree(&inc, 180), 0);
	CHECK_INT(nn_agree(&inc, 3), 0);	/* some cells too far */
	tr_incidence_release(&inc);
	/* Scattered: a spiral, and a sparse one. */
	for (n = 3000; n >= 300; n /= 10) {
		memset(&inc, 0, sizeof(inc));
		CHECK_INT(tr_incidence_alloc(&inc, n, 0, &err), 0);
		for (k = 0; k < n; k++) {
			inc.theta_deg[k] = asin(sqrt((k + 0.5) / n)) / D2R;
			inc.phi_deg[k] = fmod(k * 137.50776405003785, 360);
		}
		CHECK_INT(nn_agree(&inc, 180), 0);
		CHECK_INT(nn_agree(&inc, 4), 0);
		tr_incidence_release(&inc);
	}
}

/* tr_qa_run_some: the rules up to the last one asked for, each as in the
 * whole run; the rest unrun (NA, no metrics); need 0 runs nothing. */
void
qa_run_some_prefix(void)
{
	struct model m = { .a = 0.2 };
	struct tr_submission *s = btdf_planes(f_lambert, &m);
	struct tr_err err = TR_ERR_INIT;
	struct tr_qa_run all, some, none;
	const struct tr_qa_result *ra, *rs;
	size_t i;

	CHECK_INT(tr_qa_run_checks(s, NULL, &all, &err), 0);
	CHECK_INT(tr_qa_run_some(s, NULL, 1u << TR_QA_ROTATIONAL_INVARIANCE,
	    &some, &err), 0);
	CHECK_INT(tr_qa_run_some(s, NULL, 0, &none, &err), 0);
	ra = tr_qa_run_result(&all, "rotational-invariance");
	rs = tr_qa_run_result(&some, "rotational-invariance");
	CHECK(ra != NULL && rs != NULL);
	CHECK_INT(rs->verdict, ra->verdict);
	CHECK_INT(rs->verdict, TR_QA_PASS);
	CHECK_NEAR(METRIC(rs, "max_rel_dev"), METRIC(ra, "max_rel_dev"), 0);
	CHECK_NEAR(METRIC(rs, "n_comparisons"), METRIC(ra, "n_comparisons"),
	    0);
	CHECK_INT(some.n_results, TR_QA_N_RULES);
	for (i = 1; i < TR_QA_N_RULES; i++) {
		CHECK_INT(some.results[i].verdict, TR_QA_NA);
		CHECK_STR(some.results[i].name, all.results[i].name);
	}
	CHECK(all.results[TR_QA_IDEAL_DIFFUSER].verdict == TR_QA_PASS);
	for (i = 0; i < TR_QA_N_RULES; i++)
		CHECK_INT(none.results[i].verdict, TR_QA_NA);
	CHECK(isfinite(all.derived.t0.value));
	CHECK(!isfinite(some.derived.t0.value) || some.derived.t0.value == 0);
	tr_qa_run_release(&all);
	tr_qa_run_release(&some);
	tr_qa_run_release(&none);
	tr_submission_free(s);
}

/* tr_num_dirkey_sort gives qsort's order (the comparison is total) on
 * rings in file order, falling rings, a shuffle, ties of theta and phi
 * broken by the index, and signed zeros. */
void
num_dirkey_sort_as_qsort(void)
{
	enum { N = 3000 };
	static struct tr_num_dirkey a[N], b[N];
	unsigned long st = 7;
	size_t i, n;
	int pass;

	for (pass = 0; pass < 5; pass++) {
		n = pass == 4 ? 1 + pass : N;
		for (i = 0; i < n; i++) {
			st = st * 6364136223846793005UL + 1442695040888963407UL;
			switch (pass) {
			case 0:		/* rings, each rising in phi */
				a[i].theta_deg = (double)(i / 60) * 2.5;
				a[i].phi_deg = (double)(i % 60) * 6;
				break;
			case 1:		/* rings falling in theta */
				a[i].theta_deg = 90 - (double)(i / 60) * 2.5;
				a[i].phi_deg = (double)((i + 17) % 60) * 6;
				break;
			case 2:		/* shuffled, with ties */
				a[i].theta_deg = (double)((st >> 33) % 7);
				a[i].phi_deg = (double)((st >> 40) % 5);
				break;
			default:	/* signed zeros, ties, any order */
				a[i].theta_deg = (st >> 35) % 2 ? 0.0 : -0.0;
				a[i].phi_deg = (st >> 37) % 2 ? 0.0 : -0.0;
				break;
			}
			a[i].index = (pass == 2 ? n - 1 - i : i);
		}
		memcpy(b, a, n * sizeof(*a));
		qsort(b, n, sizeof(*b), tr_num_dirkey_cmp);
		CHECK_INT(tr_num_dirkey_sort(a, n), 0);
		for (i = 0; i < n; i++)
			CHECK_INT(a[i].index, b[i].index);
	}
}
