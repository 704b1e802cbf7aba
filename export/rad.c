/* rad.c - Radiance material exports: trans-normal and trans-diffuse (a
 * 'trans' material whose total transmittance is T(0) or T_dd) and
 * transdata (a 'transdata' material with its .cal and .dat files that
 * reproduces the sphere's T(theta) for direct light).
 *
 * One function, build(), turns a version into the reals (and data) that
 * are written; the writers print them and the fidelity table, and
 * tr_rad_fidelity() hands the same numbers to the JSON record.  The model
 * of what Radiance renders is the tr_rad_*_rendered() group below, from
 * radiance-materials.md 1.3, 1.6 and 3 (normal.c, m_brdf.c; the numbers
 * of 1.6 were measured with rtrace).  Derivations: docs/exports.md. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/textw.h"
#include "export/formats_int.h"
#include "export/rad.h"
#include "num/angle.h"
#include "num/curve.h"
#include "num/quad.h"
#include "qa/qa.h"


/* normal.c: #define FRESNE(ci) (exp(-5.85*(ci)) - 0.00287989916) */
#define FRESNEL_A	5.85
#define FRESNEL_C	0.00287989916
/* normal.c's tests: pure specular when A5^2 <= 1e-6; the Fresnel term
 * only when A4 >= 0.018 (radiance-materials.md 1.3). */
#define PURE_MAX_SQ	1e-6
#define FRESNEL_MIN_RS	0.018

/* --- the renderer model ---------------------------------------------- */

double
tr_rad_fresnel(double cos_theta)
{
	return exp(-FRESNEL_A * cos_theta) - FRESNEL_C;
}

double
tr_rad_fresnel_k(void)
{
	double a = FRESNEL_A;

	/* integral_0^1 2 mu (1 + C - exp(-a mu)) d mu */
	return 1 + FRESNEL_C - 2 * (1 - exp(-a) * (1 + a)) / (a * a);
}

int
tr_rad_trans_fresnel(const double a[7])
{
	return a[4] * a[4] <= PURE_MAX_SQ && a[3] >= FRESNEL_MIN_RS;
}

double
tr_rad_trans_rendered(const double a[7], double theta_deg)
{
	double base = a[0] * a[5] * (1 - a[3]);

	if (!tr_rad_trans_fresnel(a))
		return base;
	return base * (1 - tr_rad_fresnel(cos(theta_deg * TR_NUM_D2R))) *
	    (a[6] + (1 - a[6]) * tr_rad_fresnel_k());
}

double
tr_rad_trans_rendered_sky(const double a[7])
{
	double base = a[0] * a[5] * (1 - a[3]);

	return tr_rad_trans_fresnel(a) ? base * tr_rad_fresnel_k() : base;
}

/* Linear interpolation on a strictly increasing axis; NaN outside. */
static double
interp(const double *x, const double *y, size_t n, double t)
{
	size_t k;

	if (n == 0 || !(t >= x[0]) || !(t <= x[n - 1]))
		return NAN;
	for (k = 0; k + 1 < n && t > x[k + 1]; k++)
		;
	if (k + 1 == n)
		return y[n - 1];
	return y[k] + (y[k + 1] - y[k]) * (t - x[k]) / (x[k + 1] - x[k]);
}

double
tr_rad_transdata_rendered(const double r[6], const double *theta_deg,
    const double *value, size_t n, double theta_deg_in)
{
	double f = interp(theta_deg, value, n, theta_deg_in);

	return r[0] * r[4] * (1 - r[3]) * ((1 - r[5]) + r[5] * TR_NUM_PI * f);
}

double
tr_rad_transdata_rendered_sky(const double r[6])
{
	return r[0] * r[4] * (1 - r[3]);
}

double
tr_rad_trans_reflected(const double a[7], double theta_deg)
{
	double d = a[0] * (1 - a[3]) * (1 - a[5]), f;

	if (!tr_rad_trans_fresnel(a))
		return a[3] + d;
	f = tr_rad_fresnel(cos(theta_deg * TR_NUM_D2R));
	return a[3] + f * (1 - a[3]) + d * (1 - f) * tr_rad_fresnel_k();
}

double
tr_rad_trans_reflected_sky(const double a[7])
{
	double d = a[0] * (1 - a[3]) * (1 - a[5]), k = tr_rad_fresnel_k();

	if (!tr_rad_trans_fresnel(a))
		return a[3] + d;
	return a[3] + (1 - a[3]) * (1 - k) + d * k;
}

double
tr_rad_transdata_reflected(const double r[6], const double *theta_deg,
    const double *value, size_t n, double theta_deg_in, double view_f)
{
	double f = isnan(view_f) ? interp(theta_deg, value, n, theta_deg_in) :
	    view_f;

	return r[0] * (1 - r[3]) * (1 - r[4]) + r[3] * TR_NUM_PI * f;
}

double
tr_rad_transdata_reflected_sky(const double r[6])
{
	return r[0] * (1 - r[4] * (1 - r[3]));
}

/* --- numbers ----------------------------------------------------------- */

enum fmt_flags {
	F_TRUNC	= 1 << 0,		/* toward zero, else rounded */
	F_TRIM	= 1 << 1,		/* no trailing zeros (nor '.') */
	F_PLUS	= 1 << 2,		/* "+" on positive values */
	F_PCT	= 1 << 3		/* x 100, with a "%" */
};

struct num {
	char	s[48];
};

/* The integer v * 10^dec, truncated or rounded; -1 when too large. */
static long long
scaled(double v, int dec, int trunc)
{
	double x = fabs(v);
	int i;

	for (i = 0; i < dec; i++)
		x *= 10;
	if (!(x < 1e15))
		return -1;
	/* A guard of 1e-6 of the last digit: 0.08 is 80000e-6 also when
	 * its double is a hair below. */
	return trunc ? (long long)floor(x + 1e-6) : llround(x);
}

/* v with dec decimals, '.' whatever the locale: integers are formatted,
 * never doubles.  "n/a" when v is not finite (or absurdly large). */
static struct num
fmt(double v, int dec, int flags)
{
	struct num n;
	long long q, p10 = 1;
	int i, len, neg;

	if (flags & F_PCT)
		v *= 100;
	if (!isfinite(v) || (q = scaled(v, dec, flags & F_TRUNC)) < 0) {
		snprintf(n.s, sizeof(n.s), "n/a");
		return n;
	}
	for (i = 0; i < dec; i++)
		p10 *= 10;
	neg = v < 0 && q != 0;
	len = snprintf(n.s, sizeof(n.s), "%s%lld", neg ? "-" :
	    (flags & F_PLUS) ? "+" : "", q / p10);
	if (dec > 0)
		len += snprintf(n.s + len, sizeof(n.s) - (size_t)len, ".%0*lld",
		    dec, q % p10);
	if ((flags & F_TRIM) && dec > 0) {
		while (n.s[len - 1] == '0')
			n.s[--len] = '\0';
		if (n.s[len - 1] == '.')
			n.s[--len] = '\0';
	}
	if (flags & F_PCT)
		snprintf(n.s + len, sizeof(n.s) - (size_t)len, "%%");
	return n;
}

/* v truncated to TR_RAD_DECIMALS, as a double: what strtod gives for the
 * written text. */
static double
trunc_dec(double v)
{
	long long q = scaled(v, TR_RAD_DECIMALS, 1), p10 = 1;
	int i;

	for (i = 0; i < TR_RAD_DECIMALS; i++)
		p10 *= 10;
	if (q < 0)
		return v;
	return (v < 0 ? -1.0 : 1.0) * (double)q / (double)p10;
}

/* A written real: truncated, trailing zeros trimmed ("0.08", "0"). */
static struct num
real(double v)
{
	return fmt(v, TR_RAD_DECIMALS, F_TRUNC | F_TRIM);
}

/* A value for the comments: 7 decimals, trimmed. */
static struct num
val(double v)
{
	return fmt(v, 7, F_TRIM);
}

/* --- building a material ------------------------------------------------ */

enum variant {
	V_NORMAL = 0,			/* trans, T = T(0) */
	V_DIFFUSE,			/* trans, T = T_dd */
	V_TRANSDATA
};

static const char *const variant_name[] = {
	"trans-normal", "trans-diffuse", "transdata"
};

struct mat {
	enum variant	 v;
	int		 classic;
	enum tr_side	 side;
	/* inputs */
	double		 rd, rs, t;	/* t: T(0), T_dd (trans); T_dd */
	const char	*rd_src, *rs_src, *t_src;
	double		 cone_deg;	/* of a gonio Rs */
	double		 ts_share;	/* Ts / T, from the gonio data */
	char		 ts_note[320];
	double		 td, ts;	/* T (1 - share), T share */
	/* the inversion */
	const char	*method;
	double		 k;		/* tr_rad_fresnel_k() */
	double		 rd_in, td_in, ts_in;	/* after compensation */
	double		 rough;
	double		 c, a5, a6, a7;	/* exact (a5: transdata's trans) */
	size_t		 n_reals;
	double		 a[7];		/* as written */
	/* the measured curve (a variant's: vc, its values vv) */
	const struct tr_qa_curve *curve;
	struct tr_qa_curve vc;
	double		*vv;
	double		 ft, fr;	/* the variant's factors, 1 nominal */
	const char	*curve_src;
	double		 tdd;		/* T_dd: the sky's measured value */
	/* transdata's data file */
	double		 teff;		/* C A5 (1 - A4), written reals */
	int		 comp;		/* transdata compensated: C' = Rd +
					 * Rs + T_dd, f = C'/pi on the
					 * viewer's side */
	char		 comp_note[320];	/* why not, when not */
	double		 c0, a50;	/* the uncompensated C and A5 */
	double		 view_f;	/* f on the viewer's side as written
					 * (NaN: v, --classic) */
	size_t		 nd;
	double		*dth, *dv;	/* axis and values as written */
};

static void
mat_release(struct mat *m)
{
	free(m->dth);
	free(m->dv);
	free(m->vv);
	m->vv = NULL;
	m->dth = m->dv = NULL;
	m->nd = 0;
}

static int
variant_of(const char *format, enum variant *v)
{
	int i;

	for (i = 0; i < 3; i++)
		if (format != NULL && strcmp(format, variant_name[i]) == 0) {
			*v = (enum variant)i;
			return 0;
		}
	return -1;
}

/* Ts / T from the goniophotometer: 0 for an ideal diffuser; otherwise
 * the through-cone share of the normal-incidence BTDF above the diffuse
 * background, as the reflectance split does for Rs (docs/qa.md). */
static int
spec_share(const struct tr_export_ctx *ctx, struct mat *m,
    struct tr_err *err)
{
	const struct tr_qa_run *qa = ctx->qa;
	const struct tr_qa_profile *p = &qa->profile;
	const struct tr_submission *sub = ctx->sub;
	const struct tr_incidence *inc = NULL;
	const struct tr_gonio_set *set = NULL;
	struct tr_num_quad q;
	enum tr_qa_verdict vd = TR_QA_NA;
	double tau, ic, lc, ia, la, fbg, spec;
	size_t i, j;
	int rc;

	m->ts_share = 0;
	if (qa->n_results > TR_QA_IDEAL_DIFFUSER) {
		const struct tr_qa_result *res =
		    &qa->results[TR_QA_IDEAL_DIFFUSER];

		vd = res->verdict;
		/* Not applicable because of a through peak: certainly not
		 * a diffuser, so its through part is split off as for a
		 * failed check. */
		for (i = 0; vd == TR_QA_NA && i < res->n_metrics; i++)
			if (strcmp(res->metrics[i].name, "n_through_peak") ==
			    0 && res->metrics[i].value > 0)
				vd = TR_QA_FAIL;
	}
	if (vd == TR_QA_NA) {
		snprintf(m->ts_note, sizeof(m->ts_note), "no BTDF to test "
		    "(ideal-diffuser not applicable): taken as an ideal "
		    "diffuser");
		return 0;
	}
	if (vd != TR_QA_FAIL) {
		snprintf(m->ts_note, sizeof(m->ts_note), "ideal-diffuser "
		    "check: %s, an ideal diffuser", tr_qa_verdict_name(vd));
		return 0;
	}
	for (i = 0; i < sub->n_sets && inc == NULL; i++) {
		const struct tr_gonio_set *s = &sub->sets[i];

		if (s->kind != TR_KIND_BTDF || s->side != m->side)
			continue;
		for (j = 0; j < s->n_inc && inc == NULL; j++)
			if (fabs(s->inc[j].theta_in_deg) <=
			    fmax(p->theta_match_deg, 0.0)) {
				inc = &s->inc[j];
				set = s;
			}
	}
	if (inc == NULL) {
		snprintf(m->ts_note, sizeof(m->ts_note), "ideal-diffuser "
		    "check fails, but there is no normal-incidence BTDF to "
		    "split: Ts = 0");
		return 0;
	}
	memset(&q, 0, sizeof(q));
	if ((rc = tr_num_quad_build(&q, inc, set->layout, p->max_hole_deg,
	    err)) < 0)
		return rc;
	tau = tr_num_quad_integrate(&q, inc->value);
	if ((rc = tr_num_cone_integral(&q, inc, 0, 0, -1,
	    p->cone_half_angle_deg, &ic, &lc, err)) < 0 ||
	    (rc = tr_num_cone_integral(&q, inc, 0, 0, p->cone_half_angle_deg,
	    p->cone_half_angle_deg + p->cone_bg_width_deg, &ia, &la,
	    err)) < 0) {
		tr_num_quad_release(&q);
		return rc;
	}
	if (la > 0)
		fbg = ia / la;
	else if (q.covered_sr - lc > 0)
		fbg = (tau - ic) / (q.covered_sr - lc);
	else
		fbg = 0;
	tr_num_quad_release(&q);
	spec = fmax(0.0, ic - fbg * lc);
	m->ts_share = tau > 0 ? fmin(1.0, spec / tau) : 0;
	snprintf(m->ts_note, sizeof(m->ts_note), "ideal-diffuser check "
	    "fails: Ts/T = %s, the share of the normal-incidence BTDF in the "
	    "%s deg through-cone above the diffuse background",
	    fmt(m->ts_share, 4, 0).s, fmt(p->cone_half_angle_deg, 2,
	    F_TRIM).s);
	return 0;
}

static int
need(double v, const char *fmtname, const char *what, struct tr_err *err)
{
	if (isfinite(v))
		return 0;
	return tr_err_set(err, TR_ENOTFOUND, "%s needs %s", fmtname, what);
}

/* The reals of a trans variant. */
static void
invert_trans(struct mat *m)
{
	double sum, t;

	m->k = tr_rad_fresnel_k();
	m->rd_in = m->rd;
	m->td_in = m->td;
	m->ts_in = m->ts;
	m->rough = 0;
	if (m->classic)
		m->method = "classic";
	else if (trunc_dec(m->rs) < FRESNEL_MIN_RS)
		m->method = "no-fresnel";
	else if (m->ts <= 0) {
		m->method = "roughness";
		m->rough = TR_RAD_ROUGHNESS;
	} else {
		/* Keep A5 = 0 (a rough lobe would stop the regular part
		 * reaching the room by shadow rays) and divide what the exit
		 * side's Fresnel loss averages to K: T(0) exact for
		 * trans-normal, the uniform sky exact for trans-diffuse. */
		m->method = "compensated";
		m->rd_in = m->rd / m->k;
		m->td_in = m->td / m->k;
		if (m->v == V_DIFFUSE)
			m->ts_in = m->ts / m->k;
	}
	sum = m->rd_in + m->td_in + m->ts_in;
	t = m->td_in + m->ts_in;
	m->c = sum / (1 - m->rs);
	m->a6 = sum > 0 ? t / sum : 0;
	m->a7 = t > 0 ? m->ts_in / t : 0;
	m->n_reals = 7;
	m->a[0] = m->a[1] = m->a[2] = trunc_dec(m->c);
	m->a[3] = trunc_dec(m->rs);
	m->a[4] = trunc_dec(m->rough);
	m->a[5] = trunc_dec(m->a6);
	m->a[6] = trunc_dec(m->a7);
}

/* Whether the compensated transdata (C' = Rd + Rs + T_dd, A5' = T_dd /
 * (C' (1 - Rs))) is a valid material: 0 < C' <= 1 and rdiff' = 1 -
 * A5' (1 - Rs) - Rs >= 0, for the exact and for the written (truncated)
 * reals.  Else 0 with the reason in m->comp_note.  (C' <= 1 implies
 * rdiff' >= 0 for the exact values: (Rd + Rs)(1 - Rs) - T_dd Rs >= Rd
 * when T_dd <= 1 - Rd - Rs; truncation can still tip it at the edge.) */
static int
compensable(struct mat *m, double c, double a5)
{
	double wc = trunc_dec(c), wa5 = trunc_dec(a5), wrs = trunc_dec(m->rs);

	if (!(c > 0) || !(wc > 0)) {
		snprintf(m->comp_note, sizeof(m->comp_note), "Rd + Rs + T_dd "
		    "= %s is not positive", val(c).s);
		return 0;
	}
	if (c > 1 || wc > 1) {
		snprintf(m->comp_note, sizeof(m->comp_note), "C' = Rd + Rs + "
		    "T_dd = %s > 1 (the data create light)", val(c).s);
		return 0;
	}
	if (1 - a5 * (1 - m->rs) - m->rs < 0 ||
	    1 - wa5 * (1 - wrs) - wrs < 0) {
		snprintf(m->comp_note, sizeof(m->comp_note), "rdiff' = 1 - "
		    "A5' (1 - Rs) - Rs = %s < 0 (T_dd Rs > (Rd + Rs)(1 - Rs))",
		    val(1 - a5 * (1 - m->rs) - m->rs).s);
		return 0;
	}
	return 1;
}

/* The reals and data of transdata: all transmission is shaped by f
 * (A6 = 1), f = T(theta) / (pi C A5 (1 - A4)) so that direct light gets
 * C A5 (1 - A4) pi f = T(theta) and indirect light C A5 (1 - A4) = T_dd.
 * --classic (Reinhart & Andersen 2006): C = (Rd + T_dd) / (1 - Rs), A5 =
 * T_dd / (Rd + T_dd), f = v on both sides.  Default, compensated
 * (radiance-materials.md 3.1-3.3): C' = Rd + Rs + T_dd, A5' = T_dd /
 * (C' (1 - Rs)), so that C' A5' (1 - Rs) is T_dd as before, indirect
 * light is reflected with C' (1 - trans') = Rd + Rs, and f = C'/pi on
 * the viewer's side makes direct light's C' rdiff' + rspec C' = Rd + Rs;
 * when that material is not valid (compensable()), the classic reals
 * with f = 1/pi on the viewer's side. */
static int
invert_transdata(struct mat *m, struct tr_err *err)
{
	const struct tr_qa_curve *cv = m->curve;
	double sum = m->rd + m->t, cc, ca5;
	size_t i, k = 0;

	m->k = tr_rad_fresnel_k();
	m->method = "transdata";
	m->rd_in = m->rd;
	m->td_in = m->t;
	m->ts_in = 0;
	m->c0 = m->c = sum / (1 - m->rs);
	m->a50 = m->a5 = sum > 0 ? m->t / sum : 0;
	m->a6 = 1;
	m->view_f = m->classic ? NAN : 1 / TR_NUM_PI;
	if (!m->classic) {
		cc = m->rd + m->rs + m->t;
		ca5 = cc > 0 ? m->t / (cc * (1 - m->rs)) : 0;
		if (compensable(m, cc, ca5)) {
			m->comp = 1;
			m->method = "compensated";
			m->c = cc;
			m->a5 = ca5;
		}
	}
	m->n_reals = 6;
	m->a[0] = m->a[1] = m->a[2] = trunc_dec(m->c);
	m->a[3] = trunc_dec(m->rs);
	m->a[4] = trunc_dec(m->a5);
	m->a[5] = 1;
	m->a[6] = 0;
	if (m->comp)
		m->view_f = m->a[0] / TR_NUM_PI;
	m->teff = m->a[0] * m->a[4] * (1 - m->a[3]);
	m->dth = malloc((cv->n + 2) * sizeof(double));
	m->dv = malloc((cv->n + 2) * sizeof(double));
	if (m->dth == NULL || m->dv == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	/* Cover 0..90: flat below the first angle, linear to 0 at 90 after
	 * the last (the T_dd model of tr_num_interp). */
	if (cv->theta_deg[0] > 0) {
		m->dth[k] = 0;
		m->dv[k++] = cv->value[0];
	}
	for (i = 0; i < cv->n; i++) {
		m->dth[k] = cv->theta_deg[i];
		m->dv[k++] = cv->value[i];
	}
	if (cv->theta_deg[cv->n - 1] < 90) {
		m->dth[k] = 90;
		m->dv[k++] = 0;
	}
	m->nd = k;
	for (i = 0; i < k; i++)
		m->dv[i] = m->teff > 0 ? trunc_dec(m->dv[i] / (TR_NUM_PI * m->teff))
		    : 0;
	return 0;
}

/* The -1/+1 sigma variant of flags (export/uncert.c): T, T_dd and the
 * curve times 1 -/+ u_T, Rd and Rs times 1 -/+ u_R. */
static int
apply_variant(const struct tr_export_ctx *ctx, int flags, struct mat *m,
    struct tr_err *err)
{
	struct tr_export__unc u;
	int sign = (flags & TR_EXPORT_LOW) ? -1 : (flags & TR_EXPORT_HIGH) ?
	    1 : 0;
	size_t i;

	m->ft = m->fr = 1;
	if (sign == 0 || m->curve == NULL)
		return 0;
	tr_export__uncertainty(ctx, &u);
	m->ft = isfinite(u.t) ? 1 + sign * u.t : 1;
	m->fr = isfinite(u.r) ? 1 + sign * u.r : 1;
	if (m->curve->n > 0 && (m->vv = malloc(sizeof(double) *
	    m->curve->n)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < m->curve->n; i++)
		m->vv[i] = m->curve->value[i] * m->ft;
	m->vc.n = m->curve->n;
	m->vc.theta_deg = m->curve->theta_deg;
	m->vc.value = m->vv;
	m->curve = &m->vc;
	m->t *= m->ft;
	m->tdd *= m->ft;
	m->rd *= m->fr;
	m->rs *= m->fr;
	return 0;
}

static int
build(const struct tr_export_ctx *ctx, int flags, enum variant v,
    struct mat *m, struct tr_err *err)
{
	const struct tr_qa_derived *d;
	const char *name = variant_name[v];
	size_t i;
	int rc;

	memset(m, 0, sizeof(*m));
	if (ctx->qa == NULL || ctx->sub == NULL)
		return tr_err_set(err, TR_EUSAGE, "%s: no QA run or submission "
		    "given", name);
	if (ctx->slug == NULL || ctx->slug[0] == '\0' ||
	    strspn(ctx->slug, "abcdefghijklmnopqrstuvwxyz0123456789-") !=
	    strlen(ctx->slug))
		return tr_err_set(err, TR_EUSAGE, "%s: '%s' is not a slug, nor "
		    "a Radiance identifier", name, ctx->slug ? ctx->slug : "");
	d = &ctx->qa->derived;
	m->cone_deg = d->cone_half_angle_deg;
	m->v = v;
	m->classic = (flags & TR_EXPORT_CLASSIC) != 0;
	m->side = d->side;
	m->rd = d->rd.value;
	m->rs = d->rs.value;
	m->rd_src = tr_qa_source_name(d->rd.source);
	m->rs_src = tr_qa_source_name(d->rs.source);
	if (v == V_TRANSDATA) {
		/* T(theta): the sphere's where there is one, else the gonio
		 * (or BSDF XML) data's T_dh(theta_in), averaged over the
		 * phi_in planes by QA; the header says which. */
		if (d->tdh_sphere.n > 0) {
			m->curve = &d->tdh_sphere;
			m->curve_src = "sphere";
		} else if (d->tdh_gonio.n >= 2) {
			m->curve = &d->tdh_gonio;
			m->curve_src = "gonio";
		} else {
			return tr_err_set(err, TR_ENOTFOUND, "transdata needs a "
			    "transmittance curve T(theta): no sphere curve, and "
			    "no BTDF data at two or more incidence angles");
		}
		m->t = tr_num_tdd(m->curve->theta_deg, m->curve->value,
		    m->curve->n);
		m->t_src = m->curve_src;
		if ((rc = need(m->t, name, "a transmittance curve with "
		    "strictly increasing angles in 0..90", err)) < 0)
			return rc;
		m->tdd = m->t;
	} else {
		if (v == V_NORMAL) {
			m->t = d->t0.value;
			m->t_src = tr_qa_source_name(d->t0.source);
			rc = need(m->t, name, "the normal-incidence "
			    "transmittance T(0): no sphere curve or BTDF "
			    "incidence at 0 degrees", err);
		} else {
			m->t = d->tdd.value;
			m->t_src = tr_qa_source_name(d->tdd.source);
			rc = need(m->t, name, "the diffuse-diffuse "
			    "transmittance T_dd: no transmittance curve over "
			    "0..90 degrees", err);
		}
		if (rc < 0)
			return rc;
		m->tdd = d->tdd.value;
		if (d->tdh_sphere.n > 0) {
			m->curve = &d->tdh_sphere;
			m->curve_src = "sphere";
		} else {
			m->curve = &d->tdh_gonio;
			m->curve_src = "gonio";
		}
	}
	if ((rc = apply_variant(ctx, flags, m, err)) < 0)
		return rc;
	if ((rc = need(m->rd, name, "the diffuse reflectance Rd: no BRDF and "
	    "no declared 'diffuse_reflectance'", err)) < 0 ||
	    (rc = need(m->rs, name, "the specular reflectance Rs: no BRDF "
	    "and no declared 'specular_reflectance'", err)) < 0)
		return rc;
	if (m->rs < 0 || m->rs >= 1)
		return tr_err_set(err, TR_ERANGE, "%s needs a specular "
		    "reflectance Rs in [0, 1), got %s", name, val(m->rs).s);
	if (m->rd < 0 || m->t < 0)
		return tr_err_set(err, TR_ERANGE, "%s needs Rd and T >= 0, got "
		    "Rd %s, T %s", name, val(m->rd).s, val(m->t).s);
	for (i = 0; i < m->curve->n; i++)
		if (!isfinite(m->curve->value[i]) ||
		    !isfinite(m->curve->theta_deg[i]))
			return tr_err_set(err, TR_ERANGE, "%s: non-finite value "
			    ""
			    "in the %s curve", name, m->curve_src);
	if (v == V_TRANSDATA)
		return invert_transdata(m, err);
	if ((rc = spec_share(ctx, m, err)) < 0)
		return rc;
	m->ts = m->t * m->ts_share;
	m->td = m->t - m->ts;
	invert_trans(m);
	return 0;
}

static double
ratio_dev(double a, double b)
{
	return b > 0 && isfinite(a) ? a / b - 1 : NAN;
}

static int
fidelity_of(const struct mat *m, struct tr_rad_fidelity *f,
    struct tr_err *err)
{
	const struct tr_qa_curve *cv = m->curve;
	size_t i;

	memset(f, 0, sizeof(*f));
	f->format = variant_name[m->v];
	f->classic = m->classic;
	f->method = m->method;
	f->material = m->v == V_TRANSDATA ? "transdata" : "trans";
	f->n_reals = m->n_reals;
	memcpy(f->reals, m->a, sizeof(f->reals));
	f->fresnel = m->v != V_TRANSDATA && tr_rad_trans_fresnel(m->a);
	f->curve_source = m->curve_src;
	f->max_abs_deviation = NAN;
	f->r_max_abs_deviation = NAN;
	f->r_measured = m->rd + m->rs;
	if (cv->n > 0 && (f->row = calloc(cv->n, sizeof(*f->row))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	f->n = cv->n;
	for (i = 0; i < cv->n; i++) {
		struct tr_rad_fidelity_row *r = &f->row[i];

		r->theta_deg = cv->theta_deg[i];
		r->measured = cv->value[i];
		if (m->v == V_TRANSDATA) {
			r->target = cv->value[i];
			r->rendered = tr_rad_transdata_rendered(m->a, m->dth,
			    m->dv, m->nd, r->theta_deg);
		} else {
			r->target = m->t;
			r->rendered = tr_rad_trans_rendered(m->a, r->theta_deg);
		}
		r->deviation = ratio_dev(r->rendered, r->measured);
		r->vs_target = ratio_dev(r->rendered, r->target);
		r->r_rendered = m->v == V_TRANSDATA ?
		    tr_rad_transdata_reflected(m->a, m->dth, m->dv, m->nd,
		    r->theta_deg, m->view_f) :
		    tr_rad_trans_reflected(m->a, r->theta_deg);
		r->r_deviation = ratio_dev(r->r_rendered, f->r_measured);
		if (isfinite(r->r_deviation) && !(fabs(r->r_deviation) <=
		    f->r_max_abs_deviation))
			f->r_max_abs_deviation = fabs(r->r_deviation);
		if (isfinite(r->deviation) && !(fabs(r->deviation) <=
		    f->max_abs_deviation))
			f->max_abs_deviation = fabs(r->deviation);
	}
	f->sky_measured = m->tdd;
	if (m->v == V_TRANSDATA) {
		f->sky_target = m->tdd;
		f->sky_rendered = tr_rad_transdata_rendered_sky(m->a);
	} else {
		f->sky_target = m->t;
		f->sky_rendered = tr_rad_trans_rendered_sky(m->a);
	}
	f->sky_deviation = ratio_dev(f->sky_rendered, f->sky_measured);
	f->sky_r_rendered = m->v == V_TRANSDATA ?
	    tr_rad_transdata_reflected_sky(m->a) :
	    tr_rad_trans_reflected_sky(m->a);
	f->sky_r_deviation = ratio_dev(f->sky_r_rendered, f->r_measured);
	if (isfinite(f->sky_r_deviation) && !(fabs(f->sky_r_deviation) <=
	    f->r_max_abs_deviation))
		f->r_max_abs_deviation = fabs(f->sky_r_deviation);
	return 0;
}

int
tr_rad_fidelity(const struct tr_export_ctx *ctx, int flags,
    const char *format, struct tr_rad_fidelity *out, struct tr_err *err)
{
	struct mat m;
	enum variant v;
	int rc;

	memset(out, 0, sizeof(*out));
	if (variant_of(format, &v) < 0)
		return tr_err_set(err, TR_EUSAGE, "'%s' is not a Radiance "
		    "material export", format ? format : "");
	if ((rc = build(ctx, flags, v, &m, err)) == 0)
		rc = fidelity_of(&m, out, err);
	mat_release(&m);
	return rc;
}

void
tr_rad_fidelity_release(struct tr_rad_fidelity *f)
{
	if (f == NULL)
		return;
	free(f->row);
	f->row = NULL;
	f->n = 0;
}


/* --- the files ------------------------------------------------------------ */

static const char *
side_word(enum tr_side s)
{
	return s == TR_SIDE_BACK ? "back" : "front";
}

/* The identification block; in a .cal file inside { } with the braces of
 * the text itself made harmless. */
static void
header(const struct tr_export_ctx *ctx, const struct tr_export_format *fmt,
    struct tr_textw *w, int cal)
{
	struct tr_buf h = TR_BUF_INIT;
	size_t i;

	if (w->rc < 0)
		return;
	if (!cal) {
		w->rc = tr_export_header(ctx, fmt, "# ", w->b, w->err);
		return;
	}
	if ((w->rc = tr_export_header(ctx, fmt, "  ", &h, w->err)) == 0) {
		for (i = 0; i < h.len; i++)
			if (h.data[i] == '{')
				h.data[i] = '(';
			else if (h.data[i] == '}')
				h.data[i] = ')';
		tr_textw_printf(w, "{\n%s}\n",
		    h.data ? (const char *)h.data : "");
	}
	tr_buf_release(&h);
}

static void
fidelity_table(struct tr_textw *w, const struct mat *m,
    const struct tr_rad_fidelity *f)
{
	size_t i;

	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "fidelity: the directional-hemispherical "
	    "transmittance "
	    "that Radiance renders from the reals as written (model: "
	    "radiance-materials.md %s), against the measured %s curve:\n"
	    "  deviation = rendered / measured - 1\n"
	    "  vs-target = rendered / target - 1\n"
	    "  sky = a uniform diffuse sky (measured: T_dd)",
	    m->v == V_TRANSDATA ? "1.6 and 3.2, no Fresnel term" :
	    "1.6, measured with rtrace", m->curve_src);
	tr_textw_para(w, "# ", "and the reflectance it renders on the same "
	    "side (%s; docs/exports.md), against Rd + Rs = %s:\n"
	    "  R = rendered: direct light at theta; sky: indirect light\n"
	    "  R-dev = R / (Rd + Rs) - 1",
	    m->v == V_TRANSDATA ? "3.2 direct, 3.3 indirect" : "1.1, 1.3",
	    fmt(f->r_measured, 4, 0).s);
	tr_textw_printf(w, "#   theta  measured    target  rendered  deviation  "
	    ""
	    "vs-target       R     R-dev\n");
	for (i = 0; i < f->n; i++) {
		const struct tr_rad_fidelity_row *r = &f->row[i];

		tr_textw_printf(w, "#  %6s  %8s  %8s  %8s  %9s  %9s  %6s  "
		    "%8s\n",
		    fmt(r->theta_deg, 2, F_TRIM).s, fmt(r->measured, 4, 0).s,
		    fmt(r->target, 4, 0).s, fmt(r->rendered, 4, 0).s,
		    fmt(r->deviation, 2, F_PCT | F_PLUS).s,
		    fmt(r->vs_target, 2, F_PCT | F_PLUS).s,
		    fmt(r->r_rendered, 4, 0).s,
		    fmt(r->r_deviation, 2, F_PCT | F_PLUS).s);
	}
	tr_textw_printf(w, "#  %6s  %8s  %8s  %8s  %9s  %9s  %6s  %8s\n",
	    "sky",
	    fmt(f->sky_measured, 4, 0).s, fmt(f->sky_target, 4, 0).s,
	    fmt(f->sky_rendered, 4, 0).s,
	    fmt(f->sky_deviation, 2, F_PCT | F_PLUS).s,
	    fmt(ratio_dev(f->sky_rendered, f->sky_target), 2,
	    F_PCT | F_PLUS).s, fmt(f->sky_r_rendered, 4, 0).s,
	    fmt(f->sky_r_deviation, 2, F_PCT | F_PLUS).s);
}

static void
inputs(struct tr_textw *w, const struct mat *m, const char *tname)
{
	tr_textw_printf(w, "#\n# inputs (%s side; the QA run's derived "
	    "quantities):\n",
	    side_word(m->side));
	tr_textw_printf(w, "#   Rd = %s  diffuse reflectance (%s)\n",
	    val(m->rd).s,
	    strcmp(m->rd_src, "gonio") == 0 ? "gonio, BRDF split" :
	    m->rd_src);
	if (strcmp(m->rs_src, "gonio") == 0)
		tr_textw_printf(w, "#   Rs = %s  specular reflectance (gonio, "
		    "%s deg "
		    "cone)\n", val(m->rs).s, fmt(m->cone_deg, 2, F_TRIM).s);
	else
		tr_textw_printf(w, "#   Rs = %s  specular reflectance (%s)\n",
		    val(m->rs).s,
		    m->rs_src);
	tr_textw_printf(w, "#   T  = %s  %s (%s)\n", val(m->t).s, tname,
	    m->t_src);
}

static void
method_text(struct tr_textw *w, const struct mat *m)
{
	if (strcmp(m->method, "classic") == 0)
		tr_textw_para(w, "# ", "variant: classic (--classic), the "
		    "textbook "
		    "inversion with roughness 0.%s", tr_rad_trans_fresnel(m->a)
		    ? "  A5~=~0 and A4~>=~0.018 put trans in its Fresnel "
		    "branch, so it renders less than T: see the fidelity "
		    "table." : "");
	else if (strcmp(m->method, "no-fresnel") == 0)
		tr_textw_para(w, "# ", "variant: default.  Rs < 0.018 keeps "
		    "trans out "
		    "of its Fresnel branch, so the textbook inversion "
		    "(roughness 0) renders T as it is; --classic is the "
		    "same.");
	else if (strcmp(m->method, "roughness") == 0)
		tr_textw_para(w, "# ", "variant: default.  Roughness A5~=~%s "
		    "(not "
		    "measured) takes trans out of its Fresnel branch (A5~=~0 "
		    "and A4~>=~0.018), which would render %s%% less than T at "
		    "normal incidence and more off-normal; with Ts~=~0 the "
		    "roughness only blurs the mirror reflection.  --classic "
		    "writes A5~=~0.", real(m->rough).s,
		    fmt((1 - m->k) * 100, 1, 0).s);
	else
		tr_textw_para(w, "# ", "variant: default, compensated.  "
		    "Roughness stays "
		    "0 (a rough lobe would stop the regular transmission on "
		    "shadow rays), and the parts that the exit side's Fresnel "
		    "term reduces by K~=~%s are divided by K:\n  Rd' = Rd / K "
		    "= %s\n  Td' = Td / K = %s\n  Ts' = %s = %s\nso that "
		    "Radiance renders T %s.  --classic omits this.",
		    val(m->k).s,
		    val(m->rd_in).s, val(m->td_in).s, m->v == V_DIFFUSE ?
		    "Ts / K" : "Ts", val(m->ts_in).s, m->v == V_DIFFUSE ?
		    "under a uniform sky" : "at normal incidence");
}

static int
write_trans(const struct tr_export_ctx *ctx, enum variant v,
    struct tr_export_out *out, struct tr_err *err)
{
	const struct tr_export_format *fmtp = tr_export_format_find(
	    variant_name[v]);
	struct tr_rad_fidelity f;
	struct mat m;
	struct tr_textw w;
	struct tr_buf *b;
	char base[128], name[160];
	int rc, comp;

	memset(&f, 0, sizeof(f));
	if (fmtp == NULL)
		return tr_err_set(err, TR_EUSAGE, "format '%s' is not in the "
		    "table", variant_name[v]);
	if ((rc = build(ctx, ctx->flags, v, &m, err)) < 0 ||
	    (rc = fidelity_of(&m, &f, err)) < 0)
		goto done;
	comp = strcmp(m.method, "compensated") == 0;
	tr_export_basename(ctx, base, sizeof(base));
	snprintf(name, sizeof(name), "%s-%s.rad", base, variant_name[v]);
	if ((rc = tr_export_out_add(out, name, "text/plain", &b, err)) < 0)
		goto done;
	tr_textw_init(&w, b, err);
	header(ctx, fmtp, &w, 0);
	tr_textw_printf(&w, "#\n");
	tr_textw_para(&w, "# ", "Radiance 'trans' material, grey: an infinitely "
	    "thin "
	    "translucent surface whose total transmittance is %s.  The "
	    "identifier is the product slug in every transreg Radiance "
	    "export, so that variants can be swapped; the material applies "
	    "to the surfaces that follow it.", v == V_NORMAL ? "T(0), the "
	    "directional-hemispherical transmittance at normal incidence" :
	    "T_dd, the diffuse-diffuse transmittance (the integral of "
	    "T(theta) sin 2theta over 0..90 degrees: right for a uniform "
	    "sky)");
	inputs(&w, &m, v == V_NORMAL ? "total transmittance T(0)" :
	    "total transmittance T_dd");
	tr_textw_printf(&w, "#   Ts = T x %s = %s  specular transmittance\n",
	    fmt(m.ts_share, 4, F_TRIM).s, val(m.ts).s);
	tr_textw_para(&w, "#        ", "(%s)", m.ts_note);
	tr_textw_printf(&w, "#   Td = T - Ts = %s  diffuse transmittance\n",
	    val(m.td).s);
	tr_textw_printf(&w, "#   roughness: not measured, 0 (see variant)\n");
	method_text(&w, &m);
	tr_textw_printf(&w, "#\n# formulas (radiance-materials.md 1.2%s):\n",
	    comp ?
	    "; Rd, Td, Ts: the compensated Rd', Td', Ts'" : "");
	tr_textw_printf(&w, "#   A1 = A2 = A3 = C = (Rd + Td + Ts) / (1 - Rs)\n"
	    "#      = (%s + %s + %s) / (1 - %s)\n#      = %s -> %s\n",
	    val(m.rd_in).s, val(m.td_in).s, val(m.ts_in).s, val(m.rs).s,
	    val(m.c).s, real(m.a[0]).s);
	tr_textw_printf(&w, "#   A4 = Rs = %s -> %s\n", val(m.rs).s,
	    real(m.a[3]).s);
	tr_textw_printf(&w, "#   A5 = roughness = %s\n", real(m.a[4]).s);
	tr_textw_printf(&w, "#   A6 = (Td + Ts) / (Rd + Td + Ts) = %s -> %s\n",
	    val(m.a6).s,
	    real(m.a[5]).s);
	tr_textw_printf(&w, "#   A7 = Ts / (Td + Ts) = %s -> %s  (0 when Td + "
	    "Ts = 0)\n",
	    val(m.a7).s, real(m.a[6]).s);
	tr_textw_para(&w, "# ", "the reals are truncated to %d decimals; back "
	    "from "
	    "them:\n  Rd = C (1 - A4)(1 - A6) = %s\n  Td = C (1 - A4) A6 "
	    "(1 - A7) = %s\n  Ts = C (1 - A4) A6 A7 = %s%s", TR_RAD_DECIMALS,
	    val(m.a[0] * (1 - m.a[3]) * (1 - m.a[5])).s,
	    val(m.a[0] * (1 - m.a[3]) * m.a[5] * (1 - m.a[6])).s,
	    val(m.a[0] * (1 - m.a[3]) * m.a[5] * m.a[6]).s,
	    comp ? " (compensated values)" : "");
	if (m.c > 1)
		tr_textw_para(&w, "# ", "warning: C = %s > 1%s.", val(m.c).s,
		    comp ?
		    " from the compensation; the rendered totals stay below 1"
		    : ": Rd + Td + Ts + Rs > 1, the material creates light");
	fidelity_table(&w, &m, &f);
	tr_textw_printf(&w, "#\n");
	tr_textw_para(&w, "# ", "use (shadow rays pass only Ts, "
	    "radiance-materials.md "
	    "1.4: the diffuse part needs -ab 1 or more):");
	tr_textw_printf(&w, "#   oconv %s scene.rad > scene.oct\n"
	    "#   rtrace -h -I -ab 2 scene.oct < points.txt\n", name);
	tr_textw_printf(&w, "void trans %s\n0\n0\n7 %s %s %s %s %s %s %s\n",
	    ctx->slug,
	    real(m.a[0]).s, real(m.a[1]).s, real(m.a[2]).s, real(m.a[3]).s,
	    real(m.a[4]).s, real(m.a[5]).s, real(m.a[6]).s);
	rc = w.rc;
done:
	tr_rad_fidelity_release(&f);
	mat_release(&m);
	return rc;
}

int
tr_export__trans_normal(const struct tr_export_ctx *ctx,
    struct tr_export_out *out, struct tr_err *err)
{
	return write_trans(ctx, V_NORMAL, out, err);
}

int
tr_export__trans_diffuse(const struct tr_export_ctx *ctx,
    struct tr_export_out *out, struct tr_err *err)
{
	return write_trans(ctx, V_DIFFUSE, out, err);
}

/* The names of transdata's three files. */
struct td_names {
	char	rad[160], cal[160], dat[160];
};

static void
td_rad(struct tr_textw *w, const struct tr_export_ctx *ctx,
    const struct tr_export_format *fmtp, const struct mat *m,
    const struct tr_rad_fidelity *f, const struct td_names *nm)
{
	int gonio = strcmp(m->curve_src, "gonio") == 0;

	header(ctx, fmtp, w, 0);
	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "Radiance 'transdata' material, grey, with its "
	    "function "
	    "file and data file\n  %s\n  %s\nDirect light incident at theta "
	    "is transmitted with the %s T(theta), diffuse (ambient, "
	    "sky) light with T_dd.  Radiance looks for both files along "
	    "RAYPATH, whose default starts with the current directory: keep "
	    "them next to this file and run oconv and rtrace there, or add "
	    "their directory to RAYPATH.  The identifier is the product "
	    "slug.", nm->cal, nm->dat, gonio ? "measured BSDF's (gonio)" :
	    "sphere's");
	inputs(w, m, "diffuse-diffuse transmittance T_dd");
	if (gonio)
		tr_textw_printf(w, "#   T(theta): the gonio curve (no sphere curve), %zu "
		    "angles (the data file):\n#     T_dh(theta_in) integrated "
		    "from the BTDF data, the mean over phi_in\n", m->curve->n);
	else
		tr_textw_printf(w, "#   T(theta): the sphere curve, %zu angles (the data "
		    "file)\n", m->curve->n);
	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "formulas (radiance-materials.md 3.1 to 3.3; "
	    "transdata has 6 base reals, no roughness, no Fresnel term)%s:",
	    m->comp ? ", compensated so that direct and indirect light are "
	    "both reflected with Rd + Rs" : "");
	if (m->comp)
		tr_textw_printf(w, "#   A1 = A2 = A3 = C = Rd + Rs + T_dd\n"
		    "#      = %s + %s + %s\n#      = %s -> %s\n", val(m->rd).s,
		    val(m->rs).s, val(m->t).s, val(m->c).s, real(m->a[0]).s);
	else
		tr_textw_printf(w, "#   A1 = A2 = A3 = C = (Rd + T_dd) / (1 - "
		    "Rs)\n#      = (%s + %s) / (1 - %s)\n#      = %s -> %s\n",
		    val(m->rd).s, val(m->t).s, val(m->rs).s, val(m->c).s,
		    real(m->a[0]).s);
	tr_textw_printf(w, "#   A4 = Rs = %s -> %s  (rspec)\n", val(m->rs).s,
	    real(m->a[3]).s);
	if (m->comp)
		tr_textw_printf(w, "#   A5 = T_dd / (C (1 - Rs)) = %s -> %s\n",
		    val(m->a5).s, real(m->a[4]).s);
	else
		tr_textw_printf(w, "#   A5 = T_dd / (Rd + T_dd) = %s -> %s\n",
		    val(m->a5).s, real(m->a[4]).s);
	tr_textw_printf(w, "#   A6 = 1  (tspec = trans = A5 (1 - A4): all of it "
	    "shaped by "
	    "f)\n");
	tr_textw_para(w, "# ", "  direct light at theta: T = C A5 (1 - A4) pi "
	    "f(theta), "
	    "f in 1/sr and the same for every outgoing direction "
	    "(Lambertian out)\n  so f(theta) = T(theta) / (pi C A5 (1 - "
	    "A4)), with C~A5~(1~-~A4)~=~%s from the written reals\n  "
	    "indirect light: C A5 (1 - A4) = %s = T_dd", val(m->teff).s,
	    val(m->teff).s);
	if (m->comp)
		tr_textw_para(w, "# ", "  reflection, indirect light (3.3): "
		    "C (1 - A5 (1 - A4)) = C - T_dd = Rd + Rs = %s\n  "
		    "reflection, direct light (3.2): C rdiff + rspec pi f, "
		    "rdiff = 1 - A5 (1 - A4) - A4, with f = C/pi = %s/PI on "
		    "the viewer's side (the .cal): C (1 - A4)(1 - A5) + A4 C "
		    "= C - T_dd = Rd + Rs = %s\n  (from the written reals)",
		    val(tr_rad_transdata_reflected_sky(m->a)).s,
		    real(m->a[0]).s,
		    val(m->a[0] * (1 - m->a[3]) * (1 - m->a[4]) + m->a[3] *
		    m->a[0]).s);
	if (m->classic)
		tr_textw_para(w, "# ", "variant: classic (--classic): f~=~v on "
		    "both "
		    "sides, as Reinhart & Andersen (2006).  The non-diffuse "
		    "reflection of direct light is then A4~pi~v, up to %s "
		    "instead of Rs; indirect light is reflected with Rd + C Rs "
		    "= %s, not Rd + Rs.", val(m->a[3] * TR_NUM_PI * m->dv[0]).s,
		    val(tr_rad_transdata_reflected_sky(m->a)).s);
	else if (m->comp)
		tr_textw_para(w, "# ", "variant: default, compensated: direct "
		    "and indirect light are reflected with Rd + Rs, and every "
		    "transmitted number (direct, indirect, the data file) is "
		    "that of the uncompensated reals C = (Rd + T_dd) / (1 - Rs) "
		    "= %s, A5 = T_dd / (Rd + T_dd) = %s, which would reflect "
		    "indirect light with Rd + C Rs = %s.  --classic writes "
		    "those, with f~=~v on both sides, as Reinhart & Andersen "
		    "(2006).", val(m->c0).s, val(m->a50).s,
		    val(m->c0 * (1 - m->a50 * (1 - m->rs))).s);
	else
		tr_textw_para(w, "# ", "variant: default, not compensated: "
		    "%s, so C = Rd + Rs + T_dd is not a valid material.  On "
		    "the reflection side f~=~1/pi, so that direct light is "
		    "reflected with Rd + Rs (the non-diffuse part spread "
		    "diffusely); indirect light is reflected with Rd + C Rs "
		    "(the fidelity table's sky row).  --classic uses f~=~v on "
		    "both sides, as Reinhart & Andersen (2006).", m->comp_note);
	tr_textw_para(w, "# ", "limits (radiance-materials.md 3.3): only light "
	    "sources "
	    "see f; shadow rays are blocked, so light reaches the room "
	    "behind through the ambient calculation: use -ab 1 or more.");
	fidelity_table(w, m, f);
	tr_textw_printf(w, "#\n# use (with the .cal and .dat in the current "
	    "directory):\n"
	    "#   oconv %s scene.rad > scene.oct\n"
	    "#   rtrace -h -I -ab 2 scene.oct < points.txt\n", nm->rad);
	tr_textw_printf(w, "void transdata %s\n4 tshape %s %s inc_deg\n0\n6 %s "
	    "%s %s %s %s "
	    "%s\n", ctx->slug, nm->dat, nm->cal, real(m->a[0]).s,
	    real(m->a[1]).s, real(m->a[2]).s, real(m->a[3]).s,
	    real(m->a[4]).s, real(m->a[5]).s);
}

static void
td_cal(struct tr_textw *w, const struct tr_export_ctx *ctx,
    const struct tr_export_format *fmtp, const struct mat *m,
    const struct td_names *nm)
{
	header(ctx, fmtp, w, 1);
	tr_textw_printf(w, "{\n");
	tr_textw_para(w, "  ", "Function file of the Radiance 'transdata' "
	    "material "
	    "in\n  %s\nwith the data file\n  %s\nRadiance calls both "
	    "functions with (dx, dy, dz) the unit vector toward the light "
	    "and NxP, NyP, NzP the normal turned toward the viewer.",
	    nm->rad, nm->dat);
	tr_textw_printf(w, "}\n\n{ The incidence angle of the light in degrees, "
	    "from "
	    "either side: the\n  coordinate of the data file. }\n"
	    "inc_deg(dx, dy, dz, om) = Acos(abs(dx*NxP + dy*NyP + dz*NzP)) "
	    "/ DEGREE;\n\n");
	if (m->classic)
		tr_textw_printf(w, "{ The function value f (1/sr) is the data "
		    "value v on "
		    "both sides\n  (Reinhart & Andersen 2006: classic). }\n"
		    "tshape(v, dx, dy, dz, om) = v;\n");
	else if (m->comp)
		tr_textw_printf(w, "{ The function value f (1/sr): the data "
		    "value v when the light is behind\n  the surface "
		    "(transmission), C/PI (C = A1 = %s) when it is on the\n"
		    "  viewer's side, so that direct light is reflected with "
		    "C rdiff + A4 C\n  = Rd + Rs, as indirect light is. }\n"
		    "tshape(v, dx, dy, dz, om) = if(dx*NxP + dy*NyP + dz*NzP, "
		    "%s/PI, v);\n", real(m->a[0]).s, real(m->a[0]).s);
	else
		tr_textw_printf(w, "{ The function value f (1/sr): the data "
		    "value v when "
		    "the light is behind\n  the surface (transmission), 1/PI "
		    "when it is on the viewer's side, so\n  that the "
		    "non-diffuse reflection of direct light is A4, not A4 PI "
		    "v. }\ntshape(v, dx, dy, dz, om) = if(dx*NxP + dy*NyP + "
		    "dz*NzP, 1/PI, v);\n");
}

static void
td_dat(struct tr_textw *w, const struct tr_export_ctx *ctx,
    const struct tr_export_format *fmtp, const struct mat *m,
    const struct td_names *nm)
{
	const struct tr_qa_curve *cv = m->curve;
	size_t i;

	header(ctx, fmtp, w, 0);
	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "Data file of the Radiance 'transdata' material "
	    "in\n  "
	    "%s\nwith the function file\n  %s\nOne dimension: the incidence "
	    "angle of the light in degrees from either side (inc_deg); "
	    "irregular axis: the %s curve's angles%s%s.  Value v = "
	    "T(theta) / (pi C A5 (1 - A4)) with C A5 (1 - A4) = %s, truncated "
	    "to %d decimals.", nm->rad, nm->cal, m->curve_src,
	    cv->theta_deg[0] > 0 ?
	    ", 0 (flat below the first)" : "", cv->theta_deg[cv->n - 1] < 90 ?
	    " and 90 (T = 0)" : "", val(m->teff).s, TR_RAD_DECIMALS);
	tr_textw_printf(w, "1\n0 0 %zu\n", m->nd);
	for (i = 0; i < m->nd; i++)
		tr_textw_printf(w, "%s%s", real(m->dth[i]).s,
		    (i + 1) % 10 == 0 ||
		    i + 1 == m->nd ? "\n" : " ");
	for (i = 0; i < m->nd; i++)
		tr_textw_printf(w, "%s\t# theta %s: T %s\n", real(m->dv[i]).s,
		    fmt(m->dth[i], 2, F_TRIM).s,
		    fmt(m->dv[i] * TR_NUM_PI * m->teff, 4, 0).s);
}

int
tr_export__transdata(const struct tr_export_ctx *ctx,
    struct tr_export_out *out, struct tr_err *err)
{
	const struct tr_export_format *fmtp = tr_export_format_find(
	    "transdata");
	struct tr_rad_fidelity f;
	struct td_names nm;
	struct mat m;
	struct tr_textw w;
	char base[128];
	int rc;

	memset(&f, 0, sizeof(f));
	if (fmtp == NULL)
		return tr_err_set(err, TR_EUSAGE, "format 'transdata' is not "
		    "in the table");
	if ((rc = build(ctx, ctx->flags, V_TRANSDATA, &m, err)) < 0 ||
	    (rc = fidelity_of(&m, &f, err)) < 0)
		goto done;
	tr_export_basename(ctx, base, sizeof(base));
	snprintf(nm.rad, sizeof(nm.rad), "%s-transdata.rad", base);
	snprintf(nm.cal, sizeof(nm.cal), "%s-transdata.cal", base);
	snprintf(nm.dat, sizeof(nm.dat), "%s-transdata.dat", base);
	tr_textw_init(&w, w.b, err);
	if ((rc = tr_export_out_add(out, nm.rad, "text/plain", &w.b,
	    err)) < 0)
		goto done;
	td_rad(&w, ctx, fmtp, &m, &f, &nm);
	if ((rc = w.rc) < 0 || (rc = tr_export_out_add(out, nm.cal,
	    "text/plain", &w.b, err)) < 0)
		goto done;
	td_cal(&w, ctx, fmtp, &m, &nm);
	if ((rc = w.rc) < 0 || (rc = tr_export_out_add(out, nm.dat,
	    "text/plain", &w.b, err)) < 0)
		goto done;
	td_dat(&w, ctx, fmtp, &m, &nm);
	rc = w.rc;
done:
	tr_rad_fidelity_release(&f);
	mat_release(&m);
	return rc;
}
