/* bsdfxml.c - the "bsdf-xml" export: a WINDOW-style BSDF XML document
 * (WindowElement; shared/formats/bsdf-xml.md) holding LBNL/Klems Full
 * matrices in the Visible band, built from a version's goniophotometer
 * sets.
 *
 * Blocks.  Transmission Front always: from the front BTDF set, else the
 * reciprocal of the back one.  Transmission Back: from the back BTDF set
 * where there is one, else derived from Transmission Front by
 * reciprocity; when both sides were measured, Front becomes the mean of
 * the two estimates, (TF + recip(TB)) / 2, and Back its reciprocal, so
 * that the two are always exact mutual reciprocals
 * (TB[o][i] = TF[rho(i)][rho(o)], bsdf-xml.md section 2: Radiance's
 * renderer reads one, its matrix tools the other).  Reflection Front and
 * Back: only from a BRDF set of that side, each made its own reciprocal,
 * (R + recip(R)) / 2.  The first set of each kind and side is used.
 *
 * Frames.  The registry frame (docs/conventions.md) has +Z out of the
 * front (exterior) face and X right seen from the front; Radiance's has
 * +Z into the room and X right seen from inside: a half turn about Y.
 * Working through bsdf-xml.md section 2 for all four blocks gives one
 * mapping: the column patch of incidence (theta_in, phi_in) is the Klems
 * patch at (theta_in, -phi_in), and the row patch of outgoing direction
 * (theta_out, phi_out) is the one at (theta_out, 180 - phi_out).  The
 * straight-through (or mirror) direction (theta_in, phi_in + 180) then
 * lands on the diagonal, as it must.
 *
 * One column.  Column i is incidence (theta_i, phi_i) = the centre of
 * Klems patch i, in the registry frame.  Its outgoing distribution comes
 * from the measured incidences (the plan, at most 4 of them with
 * weights):
 *  - rotationally invariant sets (the QA rule rotational-invariance
 *    passed, or the profile says isotropic): in each of the two measured
 *    theta_in that bracket theta_i (one if theta_i matches one, or lies
 *    outside the measured range: then the nearest is used), the incidence
 *    nearest in azimuth, rotated by phi_i - phi_in; linear in theta_in
 *    between the two.  Normal incidence is never rotated.
 *  - otherwise: in each bracketing theta_in, linear interpolation in
 *    azimuth between the two measured incidences on either side of phi_i
 *    (cyclically; one if that theta_in has only one), then linear in
 *    theta_in; nothing is rotated.
 * An incidence that is itself at theta_i, phi_i (1e-6 degrees) is used
 * alone and unrotated.
 *
 * One measured incidence, one rotation: the patch means.  Scattered
 * points: a Delaunay triangulation of the outgoing directions on the
 * sphere (export/sphtri.cc, CGAL), built once per measured incidence and
 * used for all its rotations.  The horizon: every sample within 20
 * degrees of the outermost measured theta_out is mirrored below the
 * horizon (z -> -z, same value) and a south-pole point is added, so the
 * triangulation covers the sphere, the triangles near theta = 90 join
 * each outer sample to its own mirror image (short and well shaped), and
 * the interpolant stays at the outermost samples' values out to the
 * horizon.  Each Klems patch's mean in projected solid angle is the mean
 * of the barycentric interpolant over 16 x 16 sub-points uniform in
 * projected solid angle (cos^2 theta and phi uniform over the patch,
 * stratified; goniophotometry.md section 8, bsdf-xml.md section 3.4).
 * Sector grids: each patch's mean is exact, from the projected solid
 * angle of its overlap with each sector (sector values are averages); a
 * grid that is the Klems Full basis itself (an imported BSDF XML file)
 * is copied unchanged when no rotation is needed, so that import ->
 * export keeps every value (%.6g).
 *
 * Through peaks.  Let bg be the median of a measured incidence's values
 * 7.5..12.5 degrees from its straight-through (mirror) direction and
 * fmax its largest value within 7.5 degrees.  When fmax > 3 bg, the
 * energy above the level L = bg max(1, 9 bg / fmax) within 7.5 degrees
 * is its peak: it is taken out (QA quadrature weights, or sector
 * projected solid angles), the values are clipped to L, and the
 * interpolated energy is entered into the column's diagonal patch as
 * E / Lambda_i (goniophotometry.md section 8 step 4).  A peak narrower
 * than a patch thus moves with the incidence instead of being smeared
 * by the triangulation or split in two by the interpolation between
 * incidences.  L falls from fmax at fmax = 3 bg (nothing taken) to bg
 * from fmax = 9 bg on (all of a clear peak taken), so the split is
 * continuous in the data (no threshold to flip between neighbouring
 * incidences), and a diffuser or a broad lobe (whose core never reaches
 * 3 x its 10-degree ring) is left alone.
 *
 * Scaling.  The sphere is the more accurate instrument: each column of a
 * transmission matrix measured on a side with a sphere transmittance
 * curve is scaled so that T_dh(i) = sum_o Lambda_o M[o][i] equals the
 * curve at theta_i (tr_num_interp with the T_dd model beyond the
 * curve).  A reflection matrix with a sphere reflectance curve of its
 * side is scaled as M[o][i] h_i h_rho(o), which keeps it reciprocal,
 * with h found by iteration.  The factors are listed in the document's
 * opening comment.
 *
 * Output: deterministic bytes; every number is printed through a
 * locale-independent formatter (%.6g for matrix values). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/xmlw.h"
#include "export/export.h"
#include "export/formats_int.h"
#include "export/sphtri_int.h"
#include "num/angle.h"
#include "num/curve.h"
#include "num/klems.h"
#include "num/quad.h"
#include "qa/qa.h"

#define NP		145		/* patches of Klems Full */
#define SUB		16		/* sub-points per patch side */
#define NSUB		(SUB * SUB)
#define MIRROR_DEG	20.0		/* outer band mirrored below */
#define PEAK_CONE_DEG	7.5
#define PEAK_BG_DEG	12.5
#define PEAK_RATIO	3.0		/* clip level over the background */
#define EXACT_DEG	1e-6		/* same direction */
#define MAX_JOBS	4		/* per column */
#define SCALE_ITER	200		/* reciprocal scaling iterations */

enum block { TF = 0, TB, RF, RB, NBLOCK };

static const char *const block_name[NBLOCK] = {
	"Transmission Front", "Transmission Back", "Reflection Front",
	"Reflection Back"
};

/* Measured incidence m, weight w, rotated by dphi (degrees). */
struct job {
	size_t	m;
	double	w;
	double	dphi_deg;
};

struct plan {
	int		n;
	struct job	job[MAX_JOBS];
};

/* The basis and its sub-points, computed once per export. */
struct geom {
	const struct tr_klems_basis *b;
	struct tr_klems_patch patch[NP];
	int	rho[NP];		/* same band, half a turn round */
	double	*dir;			/* NP x NSUB unit vectors, registry
					 * outgoing frame, unrotated */
};

struct opts {
	double	theta_match_deg;	/* same theta_in (QA profile) */
	double	max_hole_deg;		/* for QA quadrature weights */
	int	iso;			/* rotationally invariant */
	int	serial;			/* ctx->serial: no second thread */
};

/* One measured incidence, ready for evaluation. */
struct meas {
	const struct tr_incidence *inc;
	enum tr_layout	 layout;
	double		*val;		/* values, peak clipped; points: also
					 * the mirrored ones and the pole */
	struct tr_export__sphtri *tri;		/* points */
	int		 klems[NP];	/* sectors: the sector of each patch
					 * when the grid is Klems Full, else
					 * klems[0] = -1 */
	double		 peak_sr;	/* energy taken out of the peak */
};

/* One matrix, M[o * NP + i], and what its comment says about it. */
struct block_out {
	int		 present;
	int		 derived;	/* reflection not measured: made by
					 * fill_reflection */
	double		*m;
	struct tr_buf	 note;
};

/* --- numbers --------------------------------------------------------- */

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/* --- geometry -------------------------------------------------------- */

static int
geom_init(struct geom *g, struct tr_err *err)
{
	int p, j, k, first = 0, band = -1;

	g->b = tr_klems_full();
	g->dir = malloc(sizeof(double) * 3 * NP * NSUB);
	if (g->dir == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (p = 0; p < NP; p++) {
		struct tr_klems_patch *P = &g->patch[p];
		double c2lo, c2hi;
		int n;

		tr_klems_patch(g->b, p, P);
		if (P->band != band) {
			band = P->band;
			first = p;
		}
		n = g->b->band[P->band].nphi;
		g->rho[p] = first + (P->k + n / 2) % n;
		c2lo = cos(P->theta_lo_deg * TR_NUM_D2R);
		c2lo *= c2lo;
		c2hi = cos(P->theta_hi_deg * TR_NUM_D2R);
		c2hi *= c2hi;
		for (j = 0; j < SUB; j++) {
			double c2 = c2lo - (j + 0.5) / SUB * (c2lo - c2hi);
			double ct = sqrt(c2), st = sqrt(1 - c2);

			for (k = 0; k < SUB; k++) {
				double phk = P->phi_lo_deg + (k + 0.5) / SUB *
				    (P->phi_hi_deg - P->phi_lo_deg);
				double phr = (180.0 - phk) * TR_NUM_D2R;
				double *d = &g->dir[3 * ((size_t)p * NSUB +
				    (size_t)j * SUB + (size_t)k)];

				d[0] = st * cos(phr);
				d[1] = st * sin(phr);
				d[2] = ct;
			}
		}
	}
	return 0;
}

/* recip(M)[o][i] = M[rho(i)][rho(o)]. */
static void
reciprocal(const struct geom *g, const double *m, double *out)
{
	int o, i;

	for (o = 0; o < NP; o++)
		for (i = 0; i < NP; i++)
			out[o * NP + i] = m[g->rho[i] * NP + g->rho[o]];
}

static double
column_sum(const struct geom *g, const double *m, int i)
{
	double s = 0;
	int o;

	for (o = 0; o < NP; o++)
		s += g->patch[o].lambda_sr * m[o * NP + i];
	return s;
}

/* --- the plan: which measured incidences make column i --------------- */

struct group {
	double	theta_deg;
	size_t	first, n;		/* into the sorted order */
};

struct sorted {
	const struct tr_gonio_set *set;
	size_t		*ord;		/* incidences by theta, phi */
	size_t		 ngroup;
	struct group	*group;
};

static void
sorted_release(struct sorted *s)
{
	free(s->ord);
	free(s->group);
}

/* Group the incidences of set by theta_in (within theta_match_deg of a
 * group's first); within a group they are in (theta_in, phi_in) order. */
static int
sorted_init(struct sorted *s, const struct tr_gonio_set *set,
    const struct opts *o, struct tr_err *err)
{
	struct tr_num_dirkey *key;
	size_t i;

	memset(s, 0, sizeof(*s));
	s->set = set;
	s->ord = malloc(sizeof(size_t) * (set->n_inc ? set->n_inc : 1));
	s->group = malloc(sizeof(struct group) * (set->n_inc ? set->n_inc :
	    1));
	if (s->ord == NULL || s->group == NULL) {
		sorted_release(s);
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	if ((key = malloc(sizeof(*key) * (set->n_inc ? set->n_inc : 1))) ==
	    NULL) {
		sorted_release(s);
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	for (i = 0; i < set->n_inc; i++) {
		key[i].theta_deg = set->inc[i].theta_in_deg;
		key[i].phi_deg = set->inc[i].phi_in_deg;
		key[i].index = i;
	}
	qsort(key, set->n_inc, sizeof(*key), tr_num_dirkey_cmp);
	for (i = 0; i < set->n_inc; i++)
		s->ord[i] = key[i].index;
	free(key);
	for (i = 0; i < set->n_inc; i++) {
		double th = set->inc[s->ord[i]].theta_in_deg;

		if (s->ngroup == 0 || th - s->group[s->ngroup - 1].theta_deg >
		    o->theta_match_deg) {
			s->group[s->ngroup].theta_deg = th;
			s->group[s->ngroup].first = i;
			s->group[s->ngroup].n = 0;
			s->ngroup++;
		}
		s->group[s->ngroup - 1].n++;
	}
	return 0;
}

static void
plan_add(struct plan *pl, size_t m, double w, double dphi)
{
	int k;

	if (w <= 0)
		return;
	if (fabs(dphi) < EXACT_DEG)
		dphi = 0;
	for (k = 0; k < pl->n; k++)
		if (pl->job[k].m == m && pl->job[k].dphi_deg == dphi) {
			pl->job[k].w += w;
			return;
		}
	if (pl->n < MAX_JOBS) {
		pl->job[pl->n].m = m;
		pl->job[pl->n].w = w;
		pl->job[pl->n].dphi_deg = dphi;
		pl->n++;
	}
}

/* The jobs of group g, weight wg, for target azimuth phi. */
static void
plan_group(struct plan *pl, const struct sorted *s, const struct group *g,
    double wg, double phi, const struct opts *o)
{
	const struct tr_gonio_set *set = s->set;
	size_t k, best, a, b;
	double bd, da, db;

	if (g->theta_deg <= o->theta_match_deg || (g->n == 1 && !o->iso)) {
		plan_add(pl, s->ord[g->first], wg, 0);
		return;
	}
	for (k = 0; k < g->n; k++) {
		size_t m = s->ord[g->first + k];

		if (fabs(tr_num_phi_diff(phi, set->inc[m].phi_in_deg)) < EXACT_DEG) {
			plan_add(pl, m, wg, 0);
			return;
		}
	}
	if (o->iso) {
		best = s->ord[g->first];
		bd = 1e9;
		for (k = 0; k < g->n; k++) {
			size_t m = s->ord[g->first + k];
			double d = fabs(tr_num_phi_diff(phi, set->inc[m].phi_in_deg));

			if (d < bd) {
				bd = d;
				best = m;
			}
		}
		plan_add(pl, best, wg, tr_num_phi_diff(phi, set->inc[best].phi_in_deg));
		return;
	}
	/* a: the nearest member going back from phi, b: going forward
	 * (the earliest of equals; a == b when all share one phi_in). */
	a = b = s->ord[g->first];
	da = db = 1e9;
	for (k = 0; k < g->n; k++) {
		size_t m = s->ord[g->first + k];
		double back = tr_num_wrap360(phi - set->inc[m].phi_in_deg);
		double fwd = tr_num_wrap360(set->inc[m].phi_in_deg - phi);

		if (back < da) {
			da = back;
			a = m;
		}
		if (fwd < db) {
			db = fwd;
			b = m;
		}
	}
	plan_add(pl, a, wg * db / (da + db), 0);
	plan_add(pl, b, wg * da / (da + db), 0);
}

static void
plan_column(struct plan *pl, const struct sorted *s, double theta,
    double phi, const struct opts *o)
{
	size_t k;
	const struct group *g = s->group;
	double t;

	pl->n = 0;
	for (k = 0; k < s->ngroup; k++)
		if (fabs(g[k].theta_deg - theta) <= o->theta_match_deg) {
			plan_group(pl, s, &g[k], 1, phi, o);
			return;
		}
	if (theta <= g[0].theta_deg) {
		plan_group(pl, s, &g[0], 1, phi, o);
		return;
	}
	if (theta >= g[s->ngroup - 1].theta_deg) {
		plan_group(pl, s, &g[s->ngroup - 1], 1, phi, o);
		return;
	}
	for (k = 0; k + 1 < s->ngroup; k++)
		if (theta < g[k + 1].theta_deg)
			break;
	t = (theta - g[k].theta_deg) / (g[k + 1].theta_deg - g[k].theta_deg);
	plan_group(pl, s, &g[k], 1 - t, phi, o);
	plan_group(pl, s, &g[k + 1], t, phi, o);
}

/* --- one measured incidence ------------------------------------------ */

static void
meas_release(struct meas *m)
{
	free(m->val);
	tr_export__sphtri_free(m->tri);
	memset(m, 0, sizeof(*m));
}

/* Find and take out a through peak (see the top of the file): val holds
 * inc's values and is clipped in place; *energy gets what was taken. */
static int
clip_peak(const struct tr_incidence *inc, enum tr_layout layout,
    double *val, const struct opts *o, double *energy, struct tr_err *err)
{
	double d[3], cone = cos(PEAK_CONE_DEG * TR_NUM_D2R), ring = cos(PEAK_BG_DEG *
	    TR_NUM_D2R), fmax = -1, bg, level, e = 0, *tmp;
	size_t i, nring = 0, ncone = 0;
	int rc = 0;

	*energy = 0;
	if (inc->n == 0)
		return 0;
	if ((tmp = malloc(sizeof(double) * inc->n)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	tr_num_dir(inc->theta_in_deg, inc->phi_in_deg + 180, d);
	for (i = 0; i < inc->n; i++) {
		double s[3], c;

		tr_num_dir(inc->theta_deg[i], inc->phi_deg[i], s);
		c = s[0] * d[0] + s[1] * d[1] + s[2] * d[2];
		if (c >= cone) {
			ncone++;
			if (val[i] > fmax)
				fmax = val[i];
		} else if (c >= ring)
			tmp[nring++] = val[i];
	}
	if (nring == 0 || ncone == 0)
		goto done;
	qsort(tmp, nring, sizeof(double), cmp_double);
	/* The clip level: PEAK_RATIO x the background bg when the peak
	 * just reaches that (nothing is taken), falling to bg itself for a
	 * peak of PEAK_RATIO^2 x bg or more. */
	bg = nring % 2 ? tmp[nring / 2] : (tmp[nring / 2 - 1] +
	    tmp[nring / 2]) / 2;
	if (!(fmax > PEAK_RATIO * bg))
		goto done;
	level = bg > 0 ? bg * bg * PEAK_RATIO * PEAK_RATIO / fmax : 0;
	if (level < bg)
		level = bg;
	if (layout == TR_LAYOUT_SECTORS) {
		for (i = 0; i < inc->n; i++)
			tmp[i] = tr_num_sector_lambda_sr(inc->theta_lo_deg[i],
			    inc->theta_hi_deg[i], inc->phi_hi_deg[i] -
			    inc->phi_lo_deg[i]);
	} else {
		struct tr_num_quad q;

		if ((rc = tr_num_quad_build(&q, inc, layout, o->max_hole_deg,
		    err)) < 0)
			goto done;
		memcpy(tmp, q.weight_sr, sizeof(double) * inc->n);
		tr_num_quad_release(&q);
	}
	for (i = 0; i < inc->n; i++) {
		double s[3];

		tr_num_dir(inc->theta_deg[i], inc->phi_deg[i], s);
		if (s[0] * d[0] + s[1] * d[1] + s[2] * d[2] >= cone &&
		    val[i] > level) {
			e += tmp[i] * (val[i] - level);
			val[i] = level;
		}
	}
	*energy = e;
done:
	free(tmp);
	return rc;
}

/* The sector of each Klems patch when inc's sectors are exactly the
 * Klems Full patches (mapped to the registry frame); else map[0] = -1. */
static void
klems_map(const struct geom *g, const struct tr_incidence *inc, int map[NP])
{
	char seen[NP];
	size_t s;

	map[0] = -1;
	if (inc->n != NP)
		return;
	memset(seen, 0, sizeof(seen));
	for (s = 0; s < NP; s++) {
		double tc = (inc->theta_lo_deg[s] + inc->theta_hi_deg[s]) / 2;
		double w = inc->phi_hi_deg[s] - inc->phi_lo_deg[s];
		double pk = 180.0 - (inc->phi_lo_deg[s] + inc->phi_hi_deg[s]) / 2;
		const struct tr_klems_patch *P;
		int p = tr_klems_index(g->b, tc, tr_num_wrap360(pk));

		if (p < 0 || seen[p])
			goto no;
		P = &g->patch[p];
		if (fabs(inc->theta_lo_deg[s] - P->theta_lo_deg) > EXACT_DEG ||
		    fabs(inc->theta_hi_deg[s] - P->theta_hi_deg) > EXACT_DEG ||
		    fabs(w - (P->phi_hi_deg - P->phi_lo_deg)) > EXACT_DEG ||
		    (P->band > 0 && fabs(tr_num_phi_diff(pk, P->phi_deg)) > EXACT_DEG))
			goto no;
		seen[p] = 1;
		map[p] = (int)s;
	}
	return;
no:
	map[0] = -1;
}

static int
meas_prepare(struct meas *mp, const struct geom *g,
    const struct tr_gonio_set *set, size_t m, const struct opts *o,
    struct tr_err *err)
{
	const struct tr_incidence *inc = &set->inc[m];
	double *xyz = NULL, thmax = 0, pole = 0;
	size_t i, n = inc->n, nmir = 0, k;
	char why[256];
	int rc;

	memset(mp, 0, sizeof(*mp));
	mp->inc = inc;
	mp->layout = set->layout;
	mp->klems[0] = -1;
	if (n == 0)
		return tr_err_set(err, TR_ERANGE, "incidence (%g, %g) has no "
		    "samples", inc->theta_in_deg, inc->phi_in_deg);
	for (i = 0; i < n; i++)
		if (inc->theta_deg[i] > thmax)
			thmax = inc->theta_deg[i];
	if (set->layout == TR_LAYOUT_POINTS)
		for (i = 0; i < n; i++)
			if (inc->theta_deg[i] >= thmax - MIRROR_DEG &&
			    inc->theta_deg[i] < 90 - 1e-9)
				nmir++;
	if ((mp->val = malloc(sizeof(double) * (n + nmir + 1))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	memcpy(mp->val, inc->value, sizeof(double) * n);
	if (set->layout == TR_LAYOUT_SECTORS)
		klems_map(g, inc, mp->klems);
	if (mp->klems[0] < 0 && (rc = clip_peak(inc, set->layout, mp->val, o,
	    &mp->peak_sr, err)) < 0)
		goto fail;
	if (set->layout == TR_LAYOUT_SECTORS)
		return 0;

	if ((xyz = malloc(sizeof(double) * 3 * (n + nmir + 1))) == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto fail;
	}
	for (i = 0; i < n; i++)
		tr_num_dir(inc->theta_deg[i], inc->phi_deg[i], &xyz[3 * i]);
	for (i = 0, k = n; i < n; i++)
		if (inc->theta_deg[i] >= thmax - MIRROR_DEG &&
		    inc->theta_deg[i] < 90 - 1e-9) {
			xyz[3 * k] = xyz[3 * i];
			xyz[3 * k + 1] = xyz[3 * i + 1];
			xyz[3 * k + 2] = -xyz[3 * i + 2];
			mp->val[k] = mp->val[i];
			pole += mp->val[i];
			k++;
		}
	xyz[3 * k] = 0;
	xyz[3 * k + 1] = 0;
	xyz[3 * k + 2] = -1;
	mp->val[k] = nmir > 0 ? pole / (double)nmir : 0;
	if (tr_export__sphtri_build(&mp->tri, xyz, n + nmir + 1, why, sizeof(why)) <
	    0) {
		rc = tr_err_set(err, TR_ERANGE, "incidence (%g, %g): %s",
		    inc->theta_in_deg, inc->phi_in_deg, why);
		goto fail;
	}
	free(xyz);
	return 0;
fail:
	free(xyz);
	meas_release(mp);
	return rc;
}

/* Patch means of measured incidence mp rotated by dphi into col[NP]. */
static void
eval_points(const struct meas *mp, const struct geom *g, double dphi,
    double *col)
{
	double c = cos(dphi * TR_NUM_D2R), s = sin(dphi * TR_NUM_D2R);
	size_t hint = 0, idx[3];
	int p, q;

	for (p = 0; p < NP; p++) {
		const double *d = &g->dir[3 * (size_t)p * NSUB];
		double sum = 0, b[3];

		for (q = 0; q < NSUB; q++, d += 3) {
			double v[3];

			v[0] = d[0] * c + d[1] * s;
			v[1] = d[1] * c - d[0] * s;
			v[2] = d[2];
			(void)tr_export__sphtri_locate_from(mp->tri, v, &hint, idx, b);
			sum += b[0] * mp->val[idx[0]] + b[1] * mp->val[idx[1]] +
			    b[2] * mp->val[idx[2]];
		}
		col[p] = sum / NSUB;
	}
}

/* Length of the overlap of [a, a + la] and [c, c + lc] on the circle
 * (a, c in [0, 360), lengths <= 360). */
static double
arc_overlap(double a, double la, double c, double lc)
{
	double s = 0;
	int k;

	for (k = -1; k <= 1; k++) {
		double lo = a > c + 360 * k ? a : c + 360 * k;
		double hi = a + la < c + lc + 360 * k ? a + la : c + lc +
		    360 * k;

		if (hi > lo)
			s += hi - lo;
	}
	return s;
}

static void
eval_sectors(const struct meas *mp, const struct geom *g, double dphi,
    double *col)
{
	const struct tr_incidence *inc = mp->inc;
	int p;

	if (mp->klems[0] >= 0 && dphi == 0) {
		for (p = 0; p < NP; p++)
			col[p] = mp->val[mp->klems[p]];
		return;
	}
	for (p = 0; p < NP; p++) {
		const struct tr_klems_patch *P = &g->patch[p];
		double la = P->phi_hi_deg - P->phi_lo_deg;
		double a = tr_num_wrap360(180.0 - P->phi_hi_deg - dphi);
		double sw = 0, sf = 0, bestd = -2, pc[3];
		size_t s, best = 0;

		for (s = 0; s < inc->n; s++) {
			double t1 = inc->theta_lo_deg[s] > P->theta_lo_deg ?
			    inc->theta_lo_deg[s] : P->theta_lo_deg;
			double t2 = inc->theta_hi_deg[s] < P->theta_hi_deg ?
			    inc->theta_hi_deg[s] : P->theta_hi_deg;
			double ov, lam;

			if (t2 <= t1)
				continue;
			ov = arc_overlap(a, la, tr_num_wrap360(inc->phi_lo_deg[s]),
			    inc->phi_hi_deg[s] - inc->phi_lo_deg[s]);
			if (ov <= 0)
				continue;
			lam = tr_num_sector_lambda_sr(t1, t2, ov);
			sw += lam;
			sf += lam * mp->val[s];
		}
		if (sw > 1e-12 * P->lambda_sr) {
			col[p] = sf / sw;
			continue;
		}
		/* A hole: the sector nearest the patch centre. */
		tr_num_dir(P->theta_deg, 180.0 - P->phi_deg - dphi, pc);
		for (s = 0; s < inc->n; s++) {
			double v[3], dd;

			tr_num_dir(inc->theta_deg[s], inc->phi_deg[s], v);
			dd = v[0] * pc[0] + v[1] * pc[1] + v[2] * pc[2];
			if (dd > bestd) {
				bestd = dd;
				best = s;
			}
		}
		col[p] = mp->val[best];
	}
}

/* --- one block from one set ------------------------------------------ */

struct job_ref {
	int	col;
	int	k;
	double	dphi_deg;
};

static int
cmp_jobref(const void *a, const void *b)
{
	const struct job_ref *x = a, *y = b;

	if (x->dphi_deg != y->dphi_deg)
		return x->dphi_deg < y->dphi_deg ? -1 : 1;
	if (x->col != y->col)
		return x->col < y->col ? -1 : 1;
	return x->k < y->k ? -1 : x->k > y->k;
}

/* One measured incidence's share of a matrix (build_matrix): its patch
 * means at each of its distinct rotations (cols[NP * (col0 + d)], d in
 * the order of its sorted refs) and the energy taken out of its peak. */
struct mwork {
	size_t		 mi;
	size_t		 ref0, nref;	/* its refs[ref0 .. ref0 + nref) */
	size_t		 col0;
	double		 peak_sr;
	int		 rc;		/* 0, or meas_prepare's error */
	struct tr_err	 err;
};

/* The incidences of one matrix, shared by the threads that work on it:
 * each takes the next undone one (next, under lock).  What each gives
 * depends on its incidence alone, so the matrix summed from them in
 * incidence order is the same bits whichever thread made which. */
struct mshare {
	const struct geom	*g;
	const struct tr_gonio_set *set;
	const struct opts	*o;
	const struct job_ref	*refs;
	const struct plan	*pl;
	struct mwork		*w;
	size_t			 nw;
	double			*cols;
	pthread_mutex_t		 lock;
	size_t			 next;
	int			 stop;		/* an incidence failed */
};

static void
mwork_do(struct mshare *sh, struct mwork *w)
{
	struct meas mp;
	size_t r, d = 0;

	if ((w->rc = meas_prepare(&mp, sh->g, sh->set, w->mi, sh->o,
	    &w->err)) < 0)
		return;
	w->peak_sr = mp.peak_sr;
	for (r = w->ref0; r < w->ref0 + w->nref; r++) {
		const struct job_ref *rf = &sh->refs[r];
		const struct job *jb = &sh->pl[rf->col].job[rf->k];
		double *col;

		if (r > w->ref0 && rf->dphi_deg == sh->refs[r - 1].dphi_deg)
			continue;
		col = &sh->cols[NP * (w->col0 + d++)];
		if (sh->set->layout == TR_LAYOUT_SECTORS)
			eval_sectors(&mp, sh->g, jb->dphi_deg, col);
		else
			eval_points(&mp, sh->g, jb->dphi_deg, col);
	}
	meas_release(&mp);
}

static void *
mwork_run(void *arg)
{
	struct mshare *sh = arg;

	for (;;) {
		size_t u;
		int stop;

		pthread_mutex_lock(&sh->lock);
		u = sh->next < sh->nw ? sh->next++ : sh->nw;
		stop = sh->stop;
		pthread_mutex_unlock(&sh->lock);
		if (u == sh->nw || stop)
			return NULL;
		mwork_do(sh, &sh->w[u]);
		if (sh->w[u].rc < 0) {
			pthread_mutex_lock(&sh->lock);
			sh->stop = 1;
			pthread_mutex_unlock(&sh->lock);
		}
	}
}

/* Fill m (NP x NP) from set: plans, patch means, peaks.  note gets a
 * line on how.  The matrix is not yet scaled.  The measured incidences'
 * triangulations and patch means are made on two threads (this one and
 * one more, unless o->serial), then summed here in incidence order. */
static int
build_matrix(const struct geom *g, const struct tr_gonio_set *set,
    const struct opts *o, double *m, struct tr_buf *note,
    struct tr_err *err)
{
	struct sorted s;
	struct plan pl[NP];
	struct job_ref *refs = NULL;
	struct mwork *w = NULL;
	struct mshare sh;
	pthread_t helper;
	double peak[NP], ne = 0;
	size_t mi, nref = 0, r, npeaks = 0, nw = 0, ncol = 0, u;
	int i, k, rc, helped = 0;

	if (set->n_inc == 0)
		return tr_err_set(err, TR_ERANGE, "a measurement set without "
		    "incidences");
	if ((rc = sorted_init(&s, set, o, err)) < 0)
		return rc;
	memset(m, 0, sizeof(double) * NP * NP);
	memset(peak, 0, sizeof(peak));
	memset(&sh, 0, sizeof(sh));
	for (i = 0; i < NP; i++)
		plan_column(&pl[i], &s, g->patch[i].theta_deg,
		    tr_num_wrap360(-g->patch[i].phi_deg), o);
	if ((refs = malloc(sizeof(*refs) * NP * MAX_JOBS)) == NULL ||
	    (w = calloc(set->n_inc < NP * MAX_JOBS ? set->n_inc : NP *
	    MAX_JOBS, sizeof(*w))) == NULL) {	/* each used one has a ref */
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	/* The plan: per measured incidence used, its refs (sorted by
	 * rotation) and a column per distinct rotation. */
	for (mi = 0; mi < set->n_inc; mi++) {
		size_t r0 = nref;

		for (i = 0; i < NP; i++)
			for (k = 0; k < pl[i].n; k++)
				if (pl[i].job[k].m == mi) {
					refs[nref].col = i;
					refs[nref].k = k;
					refs[nref].dphi_deg =
					    pl[i].job[k].dphi_deg;
					nref++;
				}
		if (nref == r0)
			continue;
		qsort(refs + r0, nref - r0, sizeof(*refs), cmp_jobref);
		w[nw].mi = mi;
		w[nw].ref0 = r0;
		w[nw].nref = nref - r0;
		w[nw].col0 = ncol;
		w[nw].err = (struct tr_err)TR_ERR_INIT;
		for (r = r0; r < nref; r++)
			if (r == r0 || refs[r].dphi_deg != refs[r - 1].dphi_deg)
				ncol++;
		nw++;
	}
	if ((sh.cols = malloc(sizeof(double) * NP * (ncol > 0 ? ncol : 1))) ==
	    NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	sh.g = g;
	sh.set = set;
	sh.o = o;
	sh.refs = refs;
	sh.pl = pl;
	sh.w = w;
	sh.nw = nw;
	if (pthread_mutex_init(&sh.lock, NULL) != 0) {
		rc = tr_err_set(err, TR_ERROR, "bsdf-xml: no mutex");
		goto done;
	}
	if (!o->serial && nw >= 2 && pthread_create(&helper, NULL, mwork_run,
	    &sh) == 0)
		helped = 1;
	(void)mwork_run(&sh);
	if (helped)
		pthread_join(helper, NULL);
	pthread_mutex_destroy(&sh.lock);
	/* In incidence order, as one thread would: the first that failed
	 * is the error (those after it may not have been made). */
	for (u = 0; u < nw; u++) {
		size_t d = 0;

		if (w[u].rc < 0) {
			*err = w[u].err;
			rc = w[u].rc;
			goto done;
		}
		if (w[u].peak_sr > 0)
			npeaks++;
		for (r = w[u].ref0; r < w[u].ref0 + w[u].nref; r++) {
			const struct job *jb = &pl[refs[r].col].job[refs[r].k];
			const double *col;
			int o2;

			if (r > w[u].ref0 && refs[r].dphi_deg !=
			    refs[r - 1].dphi_deg)
				d++;
			col = &sh.cols[NP * (w[u].col0 + d)];
			for (o2 = 0; o2 < NP; o2++)
				m[o2 * NP + refs[r].col] += jb->w * col[o2];
			peak[refs[r].col] += jb->w * w[u].peak_sr;
		}
	}
	for (i = 0; i < NP; i++) {
		m[i * NP + i] += peak[i] / g->patch[i].lambda_sr;
		ne += peak[i];
	}
	rc = tr_buf_printf(note, err, "  %zu of %zu incidences used, "
	    "%zu theta_in; ", nw, set->n_inc, s.ngroup);
	if (rc == 0 && npeaks == 0)
		rc = tr_buf_puts(note, "no through peak\n", err);
	else if (rc == 0) {
		char num[TR_XMLW_NUM_MAX];

		tr_xmlw_fixed(num, ne / NP, 5);
		rc = tr_buf_printf(note, err, "through peaks in %zu incidences, "
		    "entered on the diagonal by energy (mean %s per "
		    "column)\n", npeaks, num);
	}
done:
	free(sh.cols);
	free(w);
	free(refs);
	sorted_release(&s);
	return rc;
}

/* --- scaling --------------------------------------------------------- */

static const struct tr_sphere_curve *
find_curve(const struct tr_submission *sub, enum tr_quantity q,
    enum tr_side side)
{
	size_t i;

	for (i = 0; i < sub->n_curves; i++)
		if (sub->curves[i].quantity == q && sub->curves[i].side == side &&
		    sub->curves[i].n > 0)
			return &sub->curves[i];
	return NULL;
}

/* Append the factors f[NP], one line per band, to note. */
static int
note_factors(const struct geom *g, const double *f, struct tr_buf *note,
    struct tr_err *err)
{
	char num[TR_XMLW_NUM_MAX], th[TR_XMLW_NUM_MAX];
	int p, rc = 0;

	for (p = 0; p < NP && rc == 0; p++) {
		if (g->patch[p].k == 0) {
			tr_xmlw_fixed(th, g->patch[p].theta_deg, 1);
			rc = tr_buf_printf(note, err, "    theta %s:", th);
		}
		tr_xmlw_fixed(num, f[p], 4);
		if (rc == 0)
			rc = tr_buf_printf(note, err, " %s", num);
		if (rc == 0 && g->patch[p].k == g->b->band[g->patch[p].band].nphi
		    - 1)
			rc = tr_buf_puts(note, "\n", err);
	}
	return rc;
}

/* Scale each column of m so that T_dh(i) is curve c at theta_i. */
static int
scale_columns(const struct geom *g, double *m, const struct tr_sphere_curve *c,
    struct tr_buf *note, struct tr_err *err)
{
	double f[NP];
	int i, o, rc;

	for (i = 0; i < NP; i++) {
		double t = tr_num_interp(c->theta_deg, c->value, c->n,
		    g->patch[i].theta_deg, 1), s = column_sum(g, m, i);

		f[i] = s > 0 && isfinite(t) ? t / s : 1;
		for (o = 0; o < NP; o++)
			m[o * NP + i] *= f[i];
	}
	if ((rc = tr_buf_printf(note, err, "  scaled to the sphere %s curve "
	    "(%s side), T_dh(theta_i) = curve (T_dd model beyond it); factor "
	    "per column:\n", tr_quantity_name(c->quantity),
	    tr_side_name(c->side))) < 0)
		return rc;
	return note_factors(g, f, note, err);
}

/* Scale the reciprocal m as m[o][i] h_i h_rho(o) so that each column
 * sum is curve c at theta_i; it stays reciprocal. */
static int
scale_reciprocal(const struct geom *g, double *m,
    const struct tr_sphere_curve *c, struct tr_buf *note, struct tr_err *err)
{
	double h[NP], t[NP], res = 0, f[NP];
	char num[TR_XMLW_NUM_MAX];
	int i, o, it, rc;

	for (i = 0; i < NP; i++) {
		t[i] = tr_num_interp(c->theta_deg, c->value, c->n,
		    g->patch[i].theta_deg, 1);
		h[i] = 1;
	}
	for (it = 0; it < SCALE_ITER; it++) {
		res = 0;
		for (i = 0; i < NP; i++) {
			double s = 0;

			if (!(t[i] > 0) || !isfinite(t[i]))
				continue;
			for (o = 0; o < NP; o++)
				s += g->patch[o].lambda_sr * m[o * NP + i] *
				    h[i] * h[g->rho[o]];
			if (s <= 0)
				continue;
			if (fabs(s / t[i] - 1) > res)
				res = fabs(s / t[i] - 1);
			h[i] *= sqrt(t[i] / s);
		}
		if (res < 1e-12)
			break;
	}
	for (o = 0; o < NP; o++)
		for (i = 0; i < NP; i++)
			m[o * NP + i] *= h[i] * h[g->rho[o]];
	res = 0;
	for (i = 0; i < NP; i++) {
		double s = column_sum(g, m, i);

		f[i] = h[i];
		if (t[i] > 0 && isfinite(t[i]) && fabs(s / t[i] - 1) > res)
			res = fabs(s / t[i] - 1);
	}
	tr_xmlw_fixed(num, res, 6);
	if ((rc = tr_buf_printf(note, err, "  scaled to the sphere %s curve "
	    "(%s side) as M[o][i] h_i h_rho(o), which keeps it reciprocal; "
	    "largest column deviation left %s; h per column:\n",
	    tr_quantity_name(c->quantity), tr_side_name(c->side), num)) < 0)
		return rc;
	return note_factors(g, f, note, err);
}

/* --- the document ---------------------------------------------------- */

const char *
tr_export__device_type(const char *product_type)
{
	static const struct {
		const char *type, *device;
	} map[] = {
		{ "fritted-glazing", "Fritted Glass" },
		{ "diffusing-glazing", "Diffusing glass" },
		{ "fabric", "Woven shade" },
		{ NULL, NULL }
	};
	size_t i;

	for (i = 0; product_type != NULL && map[i].type != NULL; i++)
		if (strcmp(product_type, map[i].type) == 0)
			return map[i].device;
	return "Other";
}

/* Append text as the body of an XML comment: escaped (xmlw.c), with a
 * space put between two '-' so that no "--" appears, and not ending in
 * '-'. */
int
tr_export__xml_comment(struct tr_buf *b, const char *text,
    struct tr_err *err)
{
	struct tr_buf esc;
	size_t i;
	int rc;

	tr_buf_init(&esc, TR_EXPORT_MAX_BYTES);
	if ((rc = tr_xmlw_escape(&esc, text, 0, err)) < 0)
		goto done;
	if ((rc = tr_buf_puts(b, "<!--\n", err)) < 0)
		goto done;
	for (i = 0; i < esc.len && rc == 0; i++) {
		if (esc.data[i] == '-' && i > 0 && esc.data[i - 1] == '-')
			rc = tr_buf_puts(b, " ", err);
		if (rc == 0)
			rc = tr_buf_add(b, &esc.data[i], 1, err);
	}
	if (rc == 0 && esc.len > 0 && esc.data[esc.len - 1] == '-')
		rc = tr_buf_puts(b, " ", err);
	if (rc == 0)
		rc = tr_buf_puts(b, "-->\n", err);
done:
	tr_buf_release(&esc);
	return rc;
}

int
tr_export__put_element(struct tr_buf *b, const char *indent,
    const char *name, const char *attrs, const char *text,
    struct tr_err *err)
{
	int rc;

	/* Every element is one line but the free-text Comments. */
	if ((rc = tr_buf_printf(b, err, "%s<%s%s>", indent, name, attrs)) < 0 ||
	    (rc = tr_xmlw_escape(b, text, strcmp(name, "Comments") == 0 ? 0 :
	    TR_XMLW_LINE, err)) < 0)
		return rc;
	return tr_buf_printf(b, err, "</%s>\n", name);
}

static int
put_basis(const struct geom *g, struct tr_buf *b, struct tr_err *err)
{
	int rc;

	if ((rc = tr_buf_puts(b, "\t\t<DataDefinition>\n"
	    "\t\t\t<IncidentDataStructure>Columns</IncidentDataStructure>\n",
	    err)) < 0 || (rc = tr_export__angle_basis(g->b, b, err)) < 0)
		return rc;
	return tr_buf_puts(b, "\t\t</DataDefinition>\n", err);
}

static int
put_block(const struct geom *g, enum block k, const double *m,
    struct tr_buf *b, struct tr_err *err)
{
	char num[TR_XMLW_NUM_MAX];
	int o, i, rc;

	if ((rc = tr_buf_printf(b, err, "\t\t<WavelengthData>\n"
	    "\t\t\t<LayerNumber>System</LayerNumber>\n"
	    "\t\t\t<Wavelength unit=\"Integral\">Visible</Wavelength>\n"
	    "\t\t\t<SourceSpectrum>CIE Illuminant D65 1nm.ssp</SourceSpectrum>\n"
	    "\t\t\t<DetectorSpectrum>ASTM E308 1931 Y.dsp</DetectorSpectrum>\n"
	    "\t\t\t<WavelengthDataBlock>\n"
	    "\t\t\t\t<WavelengthDataDirection>%s</WavelengthDataDirection>\n"
	    "\t\t\t\t<ColumnAngleBasis>%s</ColumnAngleBasis>\n"
	    "\t\t\t\t<RowAngleBasis>%s</RowAngleBasis>\n"
	    "\t\t\t\t<ScatteringDataType>BTDF</ScatteringDataType>\n"
	    "\t\t\t\t<ScatteringData>\n", block_name[k], g->b->name,
	    g->b->name)) < 0)
		return rc;
	/* Reserve the matrix: up to 13 bytes a value. */
	if ((rc = tr_buf_grow(b, (size_t)NP * NP * 13 + 64, err)) < 0)
		return rc;
	for (o = 0; o < NP && rc == 0; o++) {
		for (i = 0; i < NP && rc == 0; i++) {
			tr_xmlw_g(num, m[o * NP + i], 6);
			rc = tr_buf_puts(b, num, err);
			if (rc == 0)
				rc = tr_buf_puts(b, i + 1 < NP ? " " : "\n", err);
		}
	}
	if (rc == 0)
		rc = tr_buf_puts(b, "\t\t\t\t</ScatteringData>\n"
		    "\t\t\t</WavelengthDataBlock>\n"
		    "\t\t</WavelengthData>\n", err);
	return rc;
}

static int
put_document(const struct tr_export_ctx *ctx, const struct geom *g,
    const struct block_out *blk, const char *notes, struct tr_buf *b,
    struct tr_err *err)
{
	const struct tr_submission *s = ctx->sub;
	const struct tr_export_format *fmt = tr_export_format_find("bsdf-xml");
	struct tr_buf head;
	char num[TR_XMLW_NUM_MAX];
	int k, rc;

	tr_buf_init(&head, TR_EXPORT_MAX_BYTES);
	if ((rc = tr_buf_puts(b, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
	    err)) < 0 || (rc = tr_buf_puts(&head, "transreg BSDF XML export\n",
	    err)) < 0 || (rc = tr_export_header(ctx, fmt, "  ", &head,
	    err)) < 0 || (rc = tr_buf_puts(&head, notes, err)) < 0 ||
	    (rc = tr_export__xml_comment(b, (const char *)head.data,
	    err)) < 0)
		goto done;
	if ((rc = tr_buf_puts(b, "<WindowElement xmlns=\"http://windows.lbl.gov\" "
	    "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
	    "xsi:schemaLocation=\"http://windows.lbl.gov BSDF-v1.7.7.xsd\">\n"
	    "\t<WindowElementType>System</WindowElementType>\n"
	    "\t<FileType>BSDF</FileType>\n"
	    "\t<Optical>\n"
	    "\t<Layer>\n"
	    "\t\t<Material>\n", err)) < 0 ||
	    (rc = tr_export__put_element(b, "\t\t\t", "Name", "", s->product_name ?
	    s->product_name : ctx->slug, err)) < 0 ||
	    (s->manufacturer_name != NULL && (rc = tr_export__put_element(b, "\t\t\t",
	    "Manufacturer", "", s->manufacturer_name, err)) < 0))
		goto done;
	if (s->thickness_mm >= 0) {
		tr_xmlw_g(num, s->thickness_mm, 6);
		if ((rc = tr_export__put_element(b, "\t\t\t", "Thickness",
		    " unit=\"Millimeter\"", num, err)) < 0)
			goto done;
	}
	if ((rc = tr_export__put_element(b, "\t\t\t", "DeviceType", "",
	    tr_export__device_type(s->product_type), err)) < 0 ||
	    (s->description != NULL && (rc = tr_export__put_element(b, "\t\t\t",
	    "Comments", "", s->description, err)) < 0) ||
	    (rc = tr_buf_puts(b, "\t\t</Material>\n", err)) < 0 ||
	    (rc = put_basis(g, b, err)) < 0)
		goto done;
	for (k = 0; k < NBLOCK && rc == 0; k++)
		if (blk[k].present)
			rc = put_block(g, (enum block)k, blk[k].m, b, err);
	if (rc == 0)
		rc = tr_buf_puts(b, "\t</Layer>\n\t</Optical>\n</WindowElement>\n",
		    err);
done:
	tr_buf_release(&head);
	return rc;
}

/* --- the writer ------------------------------------------------------ */

static const struct tr_gonio_set *
find_set(const struct tr_submission *sub, enum tr_kind kind,
    enum tr_side side, size_t *index)
{
	size_t i;

	for (i = 0; i < sub->n_sets; i++)
		if (sub->sets[i].kind == kind && sub->sets[i].side == side &&
		    sub->sets[i].n_inc > 0) {
			*index = i;
			return &sub->sets[i];
		}
	return NULL;
}

static int
note_set(struct tr_buf *note, enum block k, const struct tr_gonio_set *set,
    size_t index, struct tr_err *err)
{
	return tr_buf_printf(note, err, "%s: from set %zu (%s %s, %s, %s, "
	    "%zu incidences)\n", block_name[k], index, tr_kind_name(set->kind),
	    tr_side_name(set->side), set->format ? set->format : "?",
	    tr_layout_name(set->layout), set->n_inc);
}

/* Make block k from the first set of its kind and side, if any; scale a
 * transmission block to its side's sphere curve. */
static int
make_block(const struct tr_export_ctx *ctx, const struct geom *g,
    const struct opts *o, enum block k, struct block_out *out,
    struct tr_err *err)
{
	static const enum tr_kind kind[NBLOCK] = {
		TR_KIND_BTDF, TR_KIND_BTDF, TR_KIND_BRDF, TR_KIND_BRDF
	};
	static const enum tr_side side[NBLOCK] = {
		TR_SIDE_FRONT, TR_SIDE_BACK, TR_SIDE_FRONT, TR_SIDE_BACK
	};
	const struct tr_gonio_set *set;
	const struct tr_sphere_curve *c;
	size_t index;
	int rc;

	if ((set = find_set(ctx->sub, kind[k], side[k], &index)) == NULL)
		return 0;
	if ((out->m = malloc(sizeof(double) * NP * NP)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	out->present = 1;
	if ((rc = note_set(&out->note, k, set, index, err)) < 0 ||
	    (rc = build_matrix(g, set, o, out->m, &out->note, err)) < 0)
		return rc;
	if (kind[k] == TR_KIND_BTDF && (c = find_curve(ctx->sub,
	    TR_Q_TRANSMITTANCE, side[k])) != NULL)
		return scale_columns(g, out->m, c, &out->note, err);
	return 0;
}

/* The written block's range of T_dh (R_dh) and its T_dd (R_dd). */
static int
note_sums(const struct geom *g, const struct block_out *blk,
    struct tr_buf *note, struct tr_err *err)
{
	char lo[TR_XMLW_NUM_MAX], hi[TR_XMLW_NUM_MAX], dd[TR_XMLW_NUM_MAX];
	double mn = 1e300, mx = -1e300, sdd = 0;
	int i;

	for (i = 0; i < NP; i++) {
		double s = column_sum(g, blk->m, i);

		mn = s < mn ? s : mn;
		mx = s > mx ? s : mx;
		sdd += g->patch[i].lambda_sr * s;
	}
	tr_xmlw_fixed(lo, mn, 4);
	tr_xmlw_fixed(hi, mx, 4);
	tr_xmlw_fixed(dd, sdd / M_PI, 4);
	return tr_buf_printf(note, err, "  written: directional-hemispherical "
	    "%s..%s, hemispherical-hemispherical %s\n", lo, hi, dd);
}

/* Transmission Front and Back as two exact mutual reciprocals, from
 * whichever sides were measured. */
static int
pair_transmission(const struct geom *g, struct block_out *blk, double *tmp,
    struct tr_err *err)
{
	size_t j;
	int rc;

	if (blk[TF].present && blk[TB].present) {
		reciprocal(g, blk[TB].m, tmp);
		for (j = 0; j < (size_t)NP * NP; j++)
			blk[TF].m[j] = (blk[TF].m[j] + tmp[j]) / 2;
		rc = tr_buf_puts(&blk[TF].note, "  written: the mean of these "
		    "data and the reciprocal of the back data\n", err);
	} else if (blk[TB].present) {
		blk[TF].m = blk[TB].m;
		blk[TF].present = 1;
		if ((blk[TB].m = malloc(sizeof(double) * NP * NP)) == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		reciprocal(g, blk[TF].m, tmp);
		memcpy(blk[TF].m, tmp, sizeof(double) * NP * NP);
		rc = tr_buf_puts(&blk[TF].note, "Transmission Front: the "
		    "reciprocal of the back data\n", err);
	} else {
		if ((blk[TB].m = malloc(sizeof(double) * NP * NP)) == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		blk[TB].present = 1;
		rc = tr_buf_puts(&blk[TB].note, "Transmission Back: not "
		    "measured\n", err);
	}
	if (rc < 0)
		return rc;
	reciprocal(g, blk[TF].m, blk[TB].m);
	return tr_buf_puts(&blk[TB].note, "  written: the reciprocal of "
	    "Transmission Front, TB[o][i] = TF[rho(i)][rho(o)], rho = the "
	    "patch half a turn round\n", err);
}

/* A reflection block of side k from the declared surface reflectances
 * (manifest "surface"): Lambertian diffuse_reflectance / pi in every
 * element plus specular_reflectance / Lambda_i on the diagonal (the
 * mirror patch), so that every column's R_dh is their sum. */
static int
declared_reflection(const struct tr_submission *s, const struct geom *g,
    struct block_out *out, struct tr_err *err)
{
	char rd[TR_XMLW_NUM_MAX], rs[TR_XMLW_NUM_MAX];
	double spec = s->specular_reflectance > 0 ? s->specular_reflectance :
	    0;
	int o, i;

	if ((out->m = malloc(sizeof(double) * NP * NP)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	out->present = out->derived = 1;
	for (o = 0; o < NP; o++)
		for (i = 0; i < NP; i++)
			out->m[o * NP + i] = s->diffuse_reflectance / M_PI +
			    (o == i ? spec / g->patch[i].lambda_sr : 0);
	tr_xmlw_fixed(rd, s->diffuse_reflectance, 4);
	tr_xmlw_fixed(rs, spec, 4);
	return tr_buf_printf(&out->note, err, "  written: from the declared "
	    "surface reflectances (manifest), diffuse %s / pi everywhere plus "
	    "specular %s / Lambda on the mirror patch\n", rd, rs);
}

/* Write both reflection blocks whenever the data allow: a side without a
 * BRDF set takes the other side's block index for index (the
 * assumption, stated in the comment: the two faces reflect alike, i.e.
 * the panel is mirror-symmetric through its mid-plane; in Radiance's
 * frame both blocks use the same (theta, phi) of their own hemisphere),
 * scaled to that side's sphere reflectance curve when there is one; with
 * no BRDF set at all, both from the declared surface reflectances; with
 * neither, none (Radiance then reflects nothing from either side). */
static int
fill_reflection(const struct tr_export_ctx *ctx, const struct geom *g,
    struct block_out *blk, struct tr_err *err)
{
	const struct tr_submission *s = ctx->sub;
	int k, rc;

	if (!blk[RF].present && !blk[RB].present) {
		if (s->diffuse_reflectance < 0)
			return 0;
		for (k = RF; k <= RB; k++) {
			if ((rc = tr_buf_printf(&blk[k].note, err, "%s: no BRDF "
			    "set\n", block_name[k])) < 0 ||
			    (rc = declared_reflection(s, g, &blk[k], err)) < 0)
				return rc;
		}
		return 0;
	}
	for (k = RF; k <= RB; k++) {
		const struct block_out *from = &blk[k == RF ? RB : RF];
		const struct tr_sphere_curve *c;

		if (blk[k].present)
			continue;
		if ((blk[k].m = malloc(sizeof(double) * NP * NP)) == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		memcpy(blk[k].m, from->m, sizeof(double) * NP * NP);
		blk[k].present = blk[k].derived = 1;
		if ((rc = tr_buf_printf(&blk[k].note, err, "%s: no BRDF set; "
		    "ASSUMED equal to %s (the two faces reflect alike: the "
		    "panel mirror-symmetric through its mid-plane), its matrix "
		    "index for index\n", block_name[k],
		    block_name[k == RF ? RB : RF])) < 0)
			return rc;
		c = find_curve(s, TR_Q_REFLECTANCE, k == RF ? TR_SIDE_FRONT :
		    TR_SIDE_BACK);
		if (c != NULL && (rc = scale_reciprocal(g, blk[k].m, c,
		    &blk[k].note, err)) < 0)
			return rc;
	}
	return 0;
}

/* The -1/+1 sigma variant (export/uncert.c): every transmission value
 * times 1 -/+ u_T, every reflection value times 1 -/+ u_R. */
static int
apply_variant(const struct tr_export_ctx *ctx, struct block_out *blk,
    struct tr_err *err)
{
	struct tr_export__unc u;
	char num[TR_XMLW_NUM_MAX];
	size_t j;
	int k, rc;

	tr_export__uncertainty(ctx, &u);
	if (u.sign == 0)
		return 0;
	for (k = 0; k < NBLOCK; k++) {
		double f = k <= TB ? u.ft : u.fr;

		if (!blk[k].present)
			continue;
		for (j = 0; j < (size_t)NP * NP; j++)
			blk[k].m[j] *= f;
		tr_xmlw_fixed(num, f, 4);
		if ((rc = tr_buf_printf(&blk[k].note, err, "  variant %s: "
		    "every value x %s (%s1 sigma of the %s)\n",
		    u.sign < 0 ? "low" : "high", num, u.sign < 0 ? "-" : "+",
		    k <= TB ? "transmittance" : "reflectance")) < 0)
			return rc;
	}
	return 0;
}

/* --- fidelity: what the Klems document renders ---------------------- */

/* The band Radiance's Klems lookup puts theta in: the last whose lower
 * bound is <= theta (fo_getndx in bsdf_m.c). */
static int
band_of(const struct tr_klems_basis *b, double theta_deg)
{
	int k = 0;

	while (k + 1 < b->nbands && b->band[k + 1].lo_deg <= theta_deg)
		k++;
	return k;
}

/* The mean of the column sums of m over band k's patches; the largest
 * relative spread of the band's columns about it in *spread. */
static double
band_sum(const struct geom *g, const double *m, int k, double *spread)
{
	double s = 0, mn = 1e300, mx = -1e300;
	int i, n = 0;

	for (i = 0; i < NP; i++)
		if (g->patch[i].band == k) {
			double c = column_sum(g, m, i);

			s += c;
			mn = c < mn ? c : mn;
			mx = c > mx ? c : mx;
			n++;
		}
	s /= n;
	if (spread != NULL && s > 0 && (mx - s) / s > *spread)
		*spread = (mx - s) / s;
	if (spread != NULL && s > 0 && (s - mn) / s > *spread)
		*spread = (s - mn) / s;
	return s;
}

static double
hemi_sum(const struct geom *g, const double *m)
{
	double s = 0;
	int i;

	for (i = 0; i < NP; i++)
		s += g->patch[i].lambda_sr * column_sum(g, m, i);
	return s / M_PI;
}

/* The fidelity table (docs/exports.md): per angle of the measured curve
 * the band Radiance looks up and the T (Transmission Front) and R
 * (Reflection Front) it renders there, against the curve and Rd + Rs;
 * bands beyond the curve flagged extrapolated; the sky row is the
 * matrices' hemispherical-hemispherical values. */
static int
fidelity_note(const struct tr_export_ctx *ctx, const struct geom *g,
    const struct block_out *blk, struct tr_buf *note, struct tr_err *err)
{
	const struct tr_qa_derived *d;
	const struct tr_qa_curve *cv;
	const char *src;
	char a[TR_XMLW_NUM_MAX], b[TR_XMLW_NUM_MAX], c[TR_XMLW_NUM_MAX],
	    e[TR_XMLW_NUM_MAX], f[TR_XMLW_NUM_MAX], h[2 * TR_XMLW_NUM_MAX +
	    2], lo[TR_XMLW_NUM_MAX], hi[TR_XMLW_NUM_MAX];
	double rm = NAN, spread = 0, last;
	struct tr_export__unc u;
	size_t j;
	int k, rc;

	if (ctx->qa == NULL || !blk[TF].present)
		return 0;
	tr_export__uncertainty(ctx, &u);
	d = &ctx->qa->derived;
	if (d->tdh_sphere.n > 0) {
		cv = &d->tdh_sphere;
		src = "sphere";
	} else {
		cv = &d->tdh_gonio;
		src = "gonio";
	}
	if (cv->n == 0)
		return 0;
	last = cv->theta_deg[cv->n - 1];
	if (isfinite(d->rd.value) && isfinite(d->rs.value))
		rm = (d->rd.value + d->rs.value) * u.fr;
	for (k = 0; k < g->b->nbands; k++)
		(void)band_sum(g, blk[TF].m, k, &spread);
	tr_xmlw_fixed(c, spread * 100, 2);
	snprintf(a, sizeof(a), "%.40s%%", c);
	tr_xmlw_fixed_or_dash(b, rm, 4);
	if ((rc = tr_buf_printf(note, err, "fidelity: what Radiance renders "
	    "from these matrices, against the measured %s curve. An incidence "
	    "renders the column of the Klems patch it falls in, constant "
	    "within the patch: the band is the last whose lower bound is at "
	    "most theta (the lookup of Radiance, fo_getndx; just below a "
	    "bound, the band below: edge gives that value). T = sum_o "
	    "Lambda_o TF[o][i], R = the same of Reflection Front, each the "
	    "mean over the patches of the band (the columns of T differ from "
	    "it by at most %s); deviation = T / measured - "
	    "1; R-dev = R / (Rd + Rs) - 1, Rd + Rs = %s (QA); sky: a uniform "
	    "sky, T_dd (measured) against sum_i Lambda_i T(i) / pi of the "
	    "matrix, R likewise. extrapolated: the centre of the band lies "
	    "beyond the last angle of the curve, its value is not measured "
	    "(the T_dd model beyond the curve)%s\n"
	    "  theta  measured  band      centre         T  deviation       R  "
	    "   R-dev  note\n", src, a, b, u.sign != 0 ? "; variant: measured "
	    "and Rd + Rs are those of the variant (see its line above)" :
	    "")) < 0)
		return rc;
	for (j = 0; j < cv->n; j++) {
		double th = cv->theta_deg[j], t, r = NAN, mv = cv->value[j] *
		    u.ft;
		const struct tr_klems_band *bd;
		char note_txt[160] = "";

		k = band_of(g->b, th);
		bd = &g->b->band[k];
		t = band_sum(g, blk[TF].m, k, NULL);
		if (blk[RF].present)
			r = band_sum(g, blk[RF].m, k, NULL);
		if (k > 0 && th == bd->lo_deg) {
			double tb = band_sum(g, blk[TF].m, k - 1, NULL);

			tr_xmlw_fixed_or_dash(a, tb, 4);
			tr_xmlw_pct(b, mv > 0 ? tb / mv - 1 : NAN);
			snprintf(note_txt, sizeof(note_txt), "edge (below: %s, "
			    "%s)", a, b);
		}
		if (bd->theta_deg > last + 1e-9) {
			tr_xmlw_fixed_trim(a, last, 2);
			snprintf(note_txt + strlen(note_txt), sizeof(note_txt) -
			    strlen(note_txt), "%sextrapolated (beyond %s)",
			    note_txt[0] != '\0' ? "; " : "", a);
		}
		tr_xmlw_fixed_trim(a, th, 2);
		tr_xmlw_fixed_or_dash(b, mv, 4);
		tr_xmlw_fixed_trim(lo, bd->lo_deg, 1);
		tr_xmlw_fixed_trim(hi, bd->hi_deg, 1);
		snprintf(h, sizeof(h), "%s-%s", lo, hi);
		tr_xmlw_fixed_trim(c, bd->theta_deg, 1);
		tr_xmlw_fixed_or_dash(e, t, 4);
		tr_xmlw_pct(f, mv > 0 ? t / mv - 1 : NAN);
		tr_xmlw_fixed_or_dash(lo, r, 4);
		tr_xmlw_pct(hi, rm > 0 ? r / rm - 1 : NAN);
		if ((rc = tr_buf_printf(note, err, "  %5s  %8s  %-8s  %6s  %8s  "
		    "%9s  %6s  %8s  %s\n", a, b, h, c, e, f, lo, hi,
		    note_txt)) < 0)
			return rc;
	}
	{
		double t = hemi_sum(g, blk[TF].m), r = blk[RF].present ?
		    hemi_sum(g, blk[RF].m) : NAN;

		double tdd = d->tdd.value * u.ft;

		tr_xmlw_fixed_or_dash(b, tdd, 4);
		tr_xmlw_fixed_or_dash(e, t, 4);
		tr_xmlw_pct(f, tdd > 0 ? t / tdd - 1 : NAN);
		tr_xmlw_fixed_or_dash(lo, r, 4);
		tr_xmlw_pct(hi, rm > 0 ? r / rm - 1 : NAN);
		rc = tr_buf_printf(note, err, "  %5s  %8s  %-8s  %6s  %8s  "
		    "%9s  %6s  %8s\n", "sky", b, "all", "-", e, f, lo, hi);
	}
	return rc;
}

int
tr_export__bsdf_xml(const struct tr_export_ctx *ctx,
    struct tr_export_out *out, struct tr_err *err)
{
	struct geom g;
	struct opts o;
	struct block_out blk[NBLOCK];
	struct tr_qa_profile defprof;
	const struct tr_qa_profile *prof;
	struct tr_buf note, *file;
	double *tmp = NULL;
	char base[150], name[160];
	int k, i, rc;
	size_t j;

	/* A product that came as BSDF XML goes out as it came in. */
	if (ctx->sub->n_docs > 0)
		return tr_export__bsdf_doc(ctx, out, err);
	memset(&g, 0, sizeof(g));
	memset(blk, 0, sizeof(blk));
	tr_buf_init(&note, TR_EXPORT_MAX_BYTES);
	for (k = 0; k < NBLOCK; k++)
		tr_buf_init(&blk[k].note, TR_EXPORT_MAX_BYTES);
	tr_qa_profile_init(&defprof);
	prof = ctx->qa != NULL ? &ctx->qa->profile : &defprof;
	o.theta_match_deg = prof->theta_match_deg;
	o.max_hole_deg = prof->max_hole_deg;
	o.serial = ctx->serial;
	o.iso = prof->isotropic == 1 || (prof->isotropic < 0 && ctx->qa !=
	    NULL && ctx->qa->n_results > TR_QA_ROTATIONAL_INVARIANCE &&
	    ctx->qa->results[TR_QA_ROTATIONAL_INVARIANCE].verdict ==
	    TR_QA_PASS);

	if (find_set(ctx->sub, TR_KIND_BTDF, TR_SIDE_FRONT, &j) == NULL &&
	    find_set(ctx->sub, TR_KIND_BTDF, TR_SIDE_BACK, &j) == NULL) {
		rc = tr_err_set(err, TR_ENOTFOUND, "no BTDF measurement set "
		    "to make 'Transmission Front' from");
		goto done;
	}
	if ((rc = geom_init(&g, err)) < 0)
		goto done;
	if ((rc = tr_buf_printf(&note, err, "basis: %s, Visible; columns = "
	    "incident, rows = outgoing, BSDF in sr^-1 (%%.6g)\n"
	    "frames: registry (theta, phi) is Klems column (theta, -phi), "
	    "row (theta, 180 - phi)\n"
	    "incidences: %s\n"
	    "outgoing: points by spherical Delaunay triangulation (CGAL), "
	    "samples within %d degrees of the outermost mirrored below the "
	    "horizon plus a south pole; patch means over %d x %d sub-points "
	    "uniform in projected solid angle; sectors by exact overlap\n",
	    g.b->name, o.iso ? "rotationally invariant (QA "
	    "rotational-invariance pass): per bracketing theta_in the nearest "
	    "azimuth, rotated; linear in theta_in" : "not rotationally "
	    "invariant: linear in phi_in between neighbouring incidences of "
	    "each bracketing theta_in, then linear in theta_in",
	    (int)MIRROR_DEG, SUB, SUB)) < 0)
		goto done;
	for (k = 0; k < NBLOCK; k++)
		if ((rc = make_block(ctx, &g, &o, (enum block)k, &blk[k],
		    err)) < 0)
			goto done;
	if ((tmp = malloc(sizeof(double) * NP * NP)) == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	if ((rc = pair_transmission(&g, blk, tmp, err)) < 0)
		goto done;
	/* Reflection: each its own reciprocal. */
	for (k = RF; k <= RB; k++) {
		const struct tr_sphere_curve *c;

		if (!blk[k].present)
			continue;
		reciprocal(&g, blk[k].m, tmp);
		for (j = 0; j < (size_t)NP * NP; j++)
			blk[k].m[j] = (blk[k].m[j] + tmp[j]) / 2;
		if ((rc = tr_buf_puts(&blk[k].note, "  made its own reciprocal, "
		    "(R + recip(R)) / 2\n", err)) < 0)
			goto done;
		c = find_curve(ctx->sub, TR_Q_REFLECTANCE, k == RF ?
		    TR_SIDE_FRONT : TR_SIDE_BACK);
		if (c != NULL && (rc = scale_reciprocal(&g, blk[k].m, c,
		    &blk[k].note, err)) < 0)
			goto done;
	}
	if ((rc = fill_reflection(ctx, &g, blk, err)) < 0 ||
	    (rc = apply_variant(ctx, blk, err)) < 0)
		goto done;
	for (k = 0; k < NBLOCK; k++) {
		if (!blk[k].present) {
			if ((rc = tr_buf_printf(&blk[k].note, err, "%s: not "
			    "measured, not written\n", block_name[k])) < 0)
				goto done;
			continue;
		}
		for (i = 0; i < NP * NP; i++) {
			if (!isfinite(blk[k].m[i]) || blk[k].m[i] > 1e12) {
				rc = tr_err_set(err, TR_ERANGE, "'%s' has a "
				    "non-finite or huge value", block_name[k]);
				goto done;
			}
			if (blk[k].m[i] < 0)
				blk[k].m[i] = 0;
		}
		if ((rc = note_sums(&g, &blk[k], &blk[k].note, err)) < 0)
			goto done;
	}
	for (k = 0; k < NBLOCK; k++)
		if (blk[k].note.len > 0 && (rc = tr_buf_add(&note,
		    blk[k].note.data, blk[k].note.len, err)) < 0)
			goto done;
	if ((rc = fidelity_note(ctx, &g, blk, &note, err)) < 0)
		goto done;

	tr_export_basename(ctx, base, sizeof(base));
	snprintf(name, sizeof(name), "%s.xml", base);
	if ((rc = tr_export_out_add(out, name, "application/xml", &file,
	    err)) < 0)
		goto done;
	rc = put_document(ctx, &g, blk, note.data ? (const char *)note.data :
	    "", file, err);
done:
	for (k = 0; k < NBLOCK; k++) {
		free(blk[k].m);
		tr_buf_release(&blk[k].note);
	}
	free(tmp);
	free(g.dir);
	tr_buf_release(&note);
	return rc;
}
