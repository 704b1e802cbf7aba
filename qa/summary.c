/* summary.c - the IGSDB-style summary of a BSDF XML document: front and
 * back T_vis and R_vis at normal incidence, T_dd and R_dd, the direct
 * part, T_sol and R_sol (summary.h).  The numbers come from the blocks
 * as the file had them, nothing averaged between sides.  A product of
 * gonio sets and sphere curves gets the columns its data can give, each
 * side from its own, and says why for the others. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "num/bsdftree.h"
#include "num/curve.h"
#include "num/quad.h"
#include "num/klems.h"
#include "qa/summary.h"

static const struct {
	const char	*name, *label;
	const char	*band, *dir;
	int		 what;		/* 0 normal, 1 hemispherical, 2 direct */
} cols[TR_SUM_N] = {
	{ "t_vis_front", "T_vis front", "Visible", "Transmission Front", 0 },
	{ "t_vis_back", "T_vis back", "Visible", "Transmission Back", 0 },
	{ "r_vis_front", "R_vis front", "Visible", "Reflection Front", 0 },
	{ "r_vis_back", "R_vis back", "Visible", "Reflection Back", 0 },
	{ "tdd_front", "T_dd front", "Visible", "Transmission Front", 1 },
	{ "tdd_back", "T_dd back", "Visible", "Transmission Back", 1 },
	{ "rdd_front", "R_dd front", "Visible", "Reflection Front", 1 },
	{ "rdd_back", "R_dd back", "Visible", "Reflection Back", 1 },
	{ "tdir_front", "T_direct front", "Visible", "Transmission Front", 2 },
	{ "tdir_back", "T_direct back", "Visible", "Transmission Back", 2 },
	{ "t_sol_front", "T_sol front", "Solar", "Transmission Front", 0 },
	{ "t_sol_back", "T_sol back", "Solar", "Transmission Back", 0 },
	{ "r_sol_front", "R_sol front", "Solar", "Reflection Front", 0 },
	{ "r_sol_back", "R_sol back", "Solar", "Reflection Back", 0 },
};

const char *
tr_summary_name(enum tr_summary_col c)
{
	return (unsigned)c < TR_SUM_N ? cols[c].name : "?";
}

const char *
tr_summary_label(enum tr_summary_col c)
{
	return (unsigned)c < TR_SUM_N ? cols[c].label : "?";
}

int
tr_summary_find(const char *name)
{
	int c;

	for (c = 0; name != NULL && c < TR_SUM_N; c++)
		if (strcmp(cols[c].name, name) == 0)
			return c;
	return -1;
}

/* The three figures of one square Klems block m (N x N). */
static void
figures(const struct tr_klems_basis *kb, const double *m, double out[3])
{
	int n = kb->npatches, i, o;
	double hh = 0;

	out[0] = 0;
	for (o = 0; o < n; o++)
		out[0] += m[o * n] * tr_klems_lambda(kb, o);
	for (i = 0; i < n; i++) {
		double s = 0;

		for (o = 0; o < n; o++)
			s += m[o * n + i] * tr_klems_lambda(kb, o);
		hh += tr_klems_lambda(kb, i) * s;
	}
	out[1] = hh / M_PI;
	out[2] = m[0] * tr_klems_lambda(kb, 0);
}

int
tr_summary_of(const struct tr_bsdf_doc *d, struct tr_summary *out,
    struct tr_err *err)
{
	double f[3], *m = NULL;
	int c, rc = 0;

	for (c = 0; c < TR_SUM_N; c++) {
		out->v[c] = NAN;
		out->from[c] = "bsdf-xml";
		out->why[c] = cols[c].band[0] == 'S' ? "the file has no Solar "
		    "block of this direction" : "the file has no Visible "
		    "block of this direction";
	}
	for (c = 0; c < TR_SUM_N && rc == 0; c++) {
		const struct tr_bsdf_block *b = tr_bsdf_doc_find(d,
		    cols[c].band, cols[c].dir);
		const struct tr_klems_basis *kb;

		if (b == NULL)
			continue;
		out->why[c] = "the block is not a square Klems matrix";
		if (b->tree != 0) {
			kb = tr_klems_full();
			free(m);
			if ((m = malloc((size_t)kb->npatches *
			    (size_t)kb->npatches * sizeof(*m))) == NULL) {
				rc = tr_err_set(err, TR_ENOMEM,
				    "out of memory");
				break;
			}
			if ((rc = tr_tree_klems(b, kb, m, err)) < 0)
				break;
			figures(kb, m, f);
		} else {
			kb = tr_klems_find(b->column_basis);
			if (kb == NULL || b->n_rows != (size_t)kb->npatches ||
			    b->n_cols != (size_t)kb->npatches)
				continue;
			figures(kb, b->value, f);
		}
		out->v[c] = f[cols[c].what];
		out->why[c] = NULL;
	}
	free(m);
	return rc;
}

/* --- from gonio sets and sphere curves ---------------------------------- */

#define NORMAL_DEG	2.5		/* "at normal incidence": the QA
					 * profile's default theta_match */
#define MAX_CURVE	4096

struct tv {
	double	th, v;
};

static int
tv_cmp(const void *pa, const void *pb)
{
	const struct tv *a = pa, *b = pb;

	return a->th < b->th ? -1 : a->th > b->th;
}

/* The hemispherical integral of incidence k of set gs into *v. */
static int
integral(const struct tr_gonio_set *gs, size_t k, double *v,
    struct tr_err *err)
{
	struct tr_num_quad q;
	int rc;

	memset(&q, 0, sizeof(q));
	if ((rc = tr_num_quad_build(&q, &gs->inc[k], gs->layout, 90, err)) < 0)
		return rc;
	*v = tr_num_quad_integrate(&q, gs->inc[k].value);
	tr_num_quad_release(&q);
	return 0;
}

/* T(theta) or R(theta) of the gonio sets of kind and side: incidences
 * within NORMAL_DEG of each other averaged.  *n 0: none. */
static int
gonio_curve(const struct tr_submission *s, enum tr_kind kind,
    enum tr_side side, double *th, double *val, size_t *n,
    struct tr_err *err)
{
	struct tv *a;
	size_t m = 0, i, k, j;
	int rc = 0;

	*n = 0;
	if ((a = malloc(MAX_CURVE * sizeof(*a))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < s->n_sets && rc == 0; i++) {
		const struct tr_gonio_set *gs = &s->sets[i];

		if (gs->kind != kind || gs->side != side)
			continue;
		for (k = 0; k < gs->n_inc && m < MAX_CURVE && rc == 0; k++)
			if ((rc = integral(gs, k, &a[m].v, err)) == 0)
				a[m++].th = gs->inc[k].theta_in_deg;
	}
	if (rc < 0) {
		free(a);
		return rc;
	}
	qsort(a, m, sizeof(*a), tv_cmp);
	for (i = 0; i < m; i = k) {
		double st = 0, sv = 0;

		for (k = i; k < m && a[k].th - a[i].th <= NORMAL_DEG; k++) {
			st += a[k].th;
			sv += a[k].v;
		}
		j = k - i;
		th[*n] = st / (double)j;
		val[(*n)++] = sv / (double)j;
	}
	free(a);
	return 0;
}

/* The normal incidence's polar-cap sector: value times its projected
 * solid angle, or NaN. */
static double
cap_part(const struct tr_submission *s, enum tr_side side)
{
	size_t i, k, o;

	for (i = 0; i < s->n_sets; i++) {
		const struct tr_gonio_set *gs = &s->sets[i];

		if (gs->kind != TR_KIND_BTDF || gs->side != side ||
		    gs->layout != TR_LAYOUT_SECTORS)
			continue;
		for (k = 0; k < gs->n_inc; k++) {
			const struct tr_incidence *in = &gs->inc[k];

			if (in->theta_in_deg > NORMAL_DEG ||
			    in->theta_lo_deg == NULL)
				continue;
			for (o = 0; o < in->n; o++) {
				double c = cos(in->theta_hi_deg[o] * M_PI / 180);

				if (in->theta_lo_deg[o] == 0 &&
				    in->phi_hi_deg[o] - in->phi_lo_deg[o] >= 360)
					return in->value[o] * M_PI * (1 - c * c);
			}
		}
	}
	return NAN;
}

/* The sphere curve of quantity q on side, or NULL. */
static const struct tr_sphere_curve *
curve_for(const struct tr_submission *s, enum tr_quantity q,
    enum tr_side side)
{
	size_t i;

	for (i = 0; i < s->n_curves; i++)
		if (s->curves[i].quantity == q && s->curves[i].side == side &&
		    s->curves[i].n > 0)
			return &s->curves[i];
	return NULL;
}

/* One side's figures of one quantity: at normal incidence into col_n,
 * hemispherical into col_h; the sphere curve first, then the gonio
 * data. */
static int
side_figures(const struct tr_submission *s, enum tr_quantity q,
    enum tr_side side, int col_n, int col_h, struct tr_summary *out,
    struct tr_err *err)
{
	const struct tr_sphere_curve *cv = curve_for(s, q, side);
	enum tr_kind kind = q == TR_Q_TRANSMITTANCE ? TR_KIND_BTDF :
	    TR_KIND_BRDF;
	double *th, *val, h;
	size_t n = 0;
	int rc;

	if (cv != NULL && cv->theta_deg[0] <= NORMAL_DEG) {
		out->v[col_n] = cv->value[0];
		out->from[col_n] = "sphere curve";
	}
	if (cv != NULL && cv->n >= 2 &&
	    isfinite(h = tr_num_tdd(cv->theta_deg, cv->value, cv->n))) {
		out->v[col_h] = h;
		out->from[col_h] = "sphere curve";
	}
	if (!isnan(out->v[col_n]) && !isnan(out->v[col_h]))
		return 0;
	th = malloc(MAX_CURVE * sizeof(*th));
	val = malloc(MAX_CURVE * sizeof(*val));
	if (th == NULL || val == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	if ((rc = gonio_curve(s, kind, side, th, val, &n, err)) < 0)
		goto done;
	if (isnan(out->v[col_n]) && n > 0 && th[0] <= NORMAL_DEG) {
		out->v[col_n] = val[0];
		out->from[col_n] = "gonio";
	}
	if (isnan(out->v[col_h]) && n >= 2 &&
	    isfinite(h = tr_num_tdd(th, val, n))) {
		out->v[col_h] = h;
		out->from[col_h] = "gonio";
	}
	if (isnan(out->v[col_n]))
		out->why[col_n] = n > 0 || cv != NULL ? "nothing measured at "
		    "normal incidence on this side (within 2.5 deg)" :
		    q == TR_Q_TRANSMITTANCE ? "no transmittance measured on "
		    "this side" : "no reflectance measured on this side";
	if (isnan(out->v[col_h]))
		out->why[col_h] = n > 0 || cv != NULL ? "the curve over the "
		    "angle of incidence has fewer than two angles" :
		    q == TR_Q_TRANSMITTANCE ? "no transmittance measured on "
		    "this side" : "no reflectance measured on this side";
done:
	free(th);
	free(val);
	return rc;
}

int
tr_summary_of_data(const struct tr_submission *s, struct tr_summary *out,
    struct tr_err *err)
{
	static const struct {
		enum tr_side	 side;
		int		 t, r, tdd, rdd, dir;
	} sd[2] = {
		{ TR_SIDE_FRONT, TR_SUM_T_VIS_FRONT, TR_SUM_R_VIS_FRONT,
		  TR_SUM_TDD_FRONT, TR_SUM_RDD_FRONT, TR_SUM_TDIR_FRONT },
		{ TR_SIDE_BACK, TR_SUM_T_VIS_BACK, TR_SUM_R_VIS_BACK,
		  TR_SUM_TDD_BACK, TR_SUM_RDD_BACK, TR_SUM_TDIR_BACK },
	};
	int c, k, rc;

	for (c = 0; c < TR_SUM_N; c++) {
		out->v[c] = NAN;
		out->from[c] = NULL;
		out->why[c] = NULL;
	}
	for (k = 0; k < 2; k++) {
		if ((rc = side_figures(s, TR_Q_TRANSMITTANCE, sd[k].side,
		    sd[k].t, sd[k].tdd, out, err)) < 0 ||
		    (rc = side_figures(s, TR_Q_REFLECTANCE, sd[k].side,
		    sd[k].r, sd[k].rdd, out, err)) < 0)
			return rc;
		out->v[sd[k].dir] = cap_part(s, sd[k].side);
		if (!isnan(out->v[sd[k].dir]))
			out->from[sd[k].dir] = "gonio (the polar-cap sector "
			    "of the normal incidence)";
		else
			out->why[sd[k].dir] = "the direct part cannot be told: "
			    "no sector grid at normal incidence on this side "
			    "(scattered gonio samples and sphere curves do not "
			    "separate the through beam from light scattered "
			    "near it)";
	}
	for (c = TR_SUM_T_SOL_FRONT; c <= TR_SUM_R_SOL_BACK; c++)
		out->why[c] = "no Solar band: gonio and sphere data are of "
		    "one band";
	return 0;
}

int
tr_summary_of_sub(const struct tr_submission *s, struct tr_summary *out,
    struct tr_err *err)
{
	if (s->n_docs > 0)
		return tr_summary_of(&s->docs[0], out, err);
	return tr_summary_of_data(s, out, err);
}
