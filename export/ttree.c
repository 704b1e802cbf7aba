/* ttree.c - the "bsdf-ttree" export: a BSDF XML document (WindowElement,
 * shared/formats/bsdf-xml.md section 7) holding Radiance TensorTree3
 * blocks (isotropic, LBNL/Shirley-Chiu) built from a version's
 * goniophotometer sets, for products whose transmittance changes faster
 * with the angle of incidence than the Klems bands can follow.
 *
 * Coordinates (Radiance's, bsdf-xml.md section 7 and bsdf_t.c): for an
 * incident vector "in" (toward the source), x0 = (0.5 - 1e-6) -
 * 0.5 |in_xy| (normal incidence just below 0.5, grazing near 0; the
 * half x0 >= 0.5 is never looked up and is written { 0 }); the outgoing
 * vector turned about Z so that the incident propagation azimuth is 0,
 * then (x1, x2) = the Shirley-Chiu square point of its (x, y).  In that
 * turned frame the through (or mirror) direction is (sin theta_in, 0):
 * psi = 0.  The registry frame is a half turn about Y from Radiance's
 * (export/bsdfxml.c), which makes registry outgoing azimuth phi_out =
 * phi_in + 180 - psi.
 *
 * Cells.  Every leaf is a cube; a leaf's x0 extent is its outgoing
 * extent.  The base: transmission trees 128 cells per unit in x0 (and
 * in x1, x2) for x0 < 1/32 (theta_in above 69.6 degrees), 64 for x0 <
 * 1/8 (above 48.6) and 32 elsewhere (102400 values); reflection trees 32
 * throughout.  Each x0 cell is one slice of outgoing values; its
 * representative incidence (rep) and target: the angle of the measured
 * curve (the QA transmittance curve: sphere, else gonio) that lies in it
 * (the one nearest its centre when several do) and the curve there, when
 * the curve (what the slices are scaled to, linear between its angles)
 * departs from that by at most TOL (0.9 %) over the cell's incidences to
 * 75 degrees; else the target 2 max min / (max + min) of the curve over
 * them and the angle where the curve is nearest it; beyond 75 degrees
 * and the curve's last angle, the angle in the cell or its centre.
 *
 * Refinement (Transmission Front only).  A cell whose curve departs by
 * more than TOL is split in x0, down to 1/1024: since leaves are cubes,
 * halving a cell in x0 halves its outgoing cells too, and splitting all
 * of them would take some 20 million values.  So only a share of its
 * outgoing cells is split (a branch of eight cubes: two x0 halves of
 * four), the others stay leaves; the split cells are the first in
 * bit-reversed Morton order, spread over the square.  In each half, the
 * unsplit leaves of those children carry the step between the half's
 * target and the cell's: their values are the measured shape at the
 * half's rep times g, g chosen so that T there (the ancestors' leaves
 * plus the half's, as written) is the half's target; the share is sized
 * so that |g - 1| is about COMP_V (0.5), and the split children's own
 * share as if unscaled (their halves make up what remains).  So at every
 * incidence up to 75 degrees T is the target of the finest cell it falls
 * in (within 0.9 % of the curve), and the leaves that carry the steps
 * depart from the measured shape by up to |g - 1| (the header states the
 * largest), spread like a dither: averaged over a neighbourhood of
 * outgoing directions the tree follows the shape scaled to the curve at
 * the incidence itself.  A tree holds at most MAX_CELLS refined cells,
 * spent from normal incidence toward grazing: a curve that would need
 * more is followed to where they run out, and the fidelity table's worst
 * deviation says how far off the tree is beyond.
 *
 * Values.  The outgoing distribution at theta_in is that of the measured
 * incidences at the two bracketing measured theta_in (all incidences of
 * one theta_in averaged, each turned to its own phi_in: rotationally
 * invariant data only), linear in theta_in between them, the nearest
 * beyond; each outgoing direction evaluated by num/quad.h's evaluator
 * (bilinear on lattices, the sector, the nearest sample), a direction
 * outside the covered part by the nearest covered theta_out below it.
 * A block of a side with a sphere curve of its quantity is scaled slice
 * by slice so that the slice's hemispherical sum, pi / N^2 sum v, is its
 * target (the curve at its rep, tr_num_interp, the T_dd model beyond the
 * curve), else to the measured incidences' own hemispherical sums (QA
 * quadrature; linear in theta_in, beyond the last the T_dd model for
 * transmission, the last value for reflection).  A narrow through peak
 * is interpolated between the measured incidences, not moved (bsdf-xml's
 * Klems export moves it).
 *
 * Blocks.  Transmission Front from the front BTDF set (required);
 * Transmission Back from the back BTDF set, else by reciprocity of the
 * front model, TB(theta_i, theta_o, psi) = TF(theta_o, theta_i, -psi)
 * (Radiance does not apply reciprocity to isotropic trees, so both are
 * written).  Reflection Front and Back from a BRDF set of that side; a
 * side without one takes the other side's tree value for value, stated
 * as an assumption (the faces reflect alike); with no BRDF set at all,
 * both from the declared surface reflectances (Rd / pi everywhere, Rs
 * in the mirror cell).  The opening comment says what each block came
 * from and has the fidelity table: per angle of the curve, the T and R
 * the tree renders there (the sums of the leaves at its x0, from the
 * values as written), the worst deviation between the angles (every 0.1
 * degree of 0-75), and the sky. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/xmlw.h"
#include "export/export.h"
#include "export/formats_int.h"
#include "num/angle.h"
#include "num/curve.h"
#include "num/quad.h"
#include "qa/qa.h"

#define TT_FTINY	1e-6		/* Radiance's, in x0 */
#define RES		1024		/* integer positions: 1 / RES, the
					 * finest cells */
#define TOL		0.009		/* a transmission cell is split while
					 * the curve departs more from it */
#define COMP_V		0.5		/* planned |g - 1| of the leaves that
					 * carry a split cell's steps */
#define LIM_DEG		75		/* ... for incidences up to here */
#define MAX_CELLS	2000000		/* refined cells of a tree, at most:
					 * a curve that would need more stops
					 * being followed (the table says so) */
#define REFL_N		32
#define SCALE_STEP	0.5		/* degrees, reciprocity's table */
#define NSCALE		181
#define SCALE_N		32		/* its outgoing grid */
#define MAX_GROUPS	256

enum { TF = 0, TB, RF, RB, NBLK };

static const char *const blk_name[NBLK] = {
	"Transmission Front", "Transmission Back", "Reflection Front",
	"Reflection Back"
};

/* x0 regions of a tree: [lo, hi) with n cells per unit. */
struct region {
	double	lo, hi;
	int	n;
};

static const struct region trans_regions[] = {
	{ 0, 1.0 / 32, 128 }, { 1.0 / 32, 1.0 / 8, 64 }, { 1.0 / 8, 0.5, 32 },
	{ 0, 0, 0 }
};
static const struct region refl_regions[] = {
	{ 0, 0.5, REFL_N }, { 0, 0, 0 }
};

/* The measured incidences of one theta_in. */
struct member {
	double			 phi_in_deg;
	struct tr_num_quad	 q;
	struct tr_num_eval	 e;
	int			 ok;
};

struct group {
	double		 theta_deg;
	size_t		 n;
	struct member	*m;
	double		 tdh;		/* mean of the members' own T_dh */
};

enum mkind { M_DATA, M_RECIP, M_DECLARED };

/* A data model's group values at the cell centres of the square grids
 * n = MEMO_N0 << lv (32 .. RES), each computed once.  The slices of one
 * grid, the two halves of a split slice (the same cells), and each of
 * reciprocity's NSCALE angles (the 32-grid) ask for group_value of the
 * same group at the same cell again and again; what it returns depends
 * on the group and the direction only, so a kept value is the same bits.
 * Grids up to MEMO_DENSE levels are tables of n x n (NaN: not yet made;
 * group_value is never NaN), allocated per group on first use; the finer
 * ones, where only split cells are asked for, one open-addressing table
 * of at most MEMO_MAX entries (beyond: computed each time, as before). */
#define MEMO_N0		32
#define MEMO_LEV	6		/* 32, 64, ..., 1024 = RES */
#define MEMO_DENSE	3		/* 32, 64, 128 */
#define MEMO_MAX	((size_t)1 << 21)	/* sparse entries: 24 MiB */

struct gmemo {
	double		*dense[MEMO_DENSE][MAX_GROUPS];
	uint32_t	*key;		/* 1 + (group << 23 | lv << 20 | cell),
					 * 0: empty */
	double		*val;
	size_t		 cap, n;	/* cap a power of two, or 0 */
	size_t		 max;		/* entries at most: MEMO_MAX (tests:
					 * fewer) */
	int		 full;		/* max reached: no more kept */
};

struct model {
	enum mkind	 kind;
	size_t		 ng;
	struct group	*g;		/* M_DATA */
	const struct tr_sphere_curve *curve;	/* M_DATA: scale to it, else
					 * to the groups' own T_dh */
	double		 gth[MAX_GROUPS], gt[MAX_GROUPS];
	int		 shaped;	/* beyond the groups: the T_dd model
					 * (transmission), else the last */
	const struct model *base;	/* M_RECIP */
	double		 scale[NSCALE];	/* M_DATA used as a base */
	int		 have_scale;
	double		 rd, rs;	/* M_DECLARED */
	struct gmemo	*memo;		/* M_DATA; NULL: none */
};

/* One slice: the outgoing values of x0 cell j at n cells per unit.  A
 * base slice holds all n x n cells (idx NULL, cell i1 * n + i2 at v[i]);
 * a refined one (a half of a split slice's x0 cell, at 2n) only the
 * children of its parent's split cells (idx[k] = i1 * n + i2, sorted).
 * A split cell is a branch of the tree: its value is not written, its
 * eight children are in child[0] (lower x0 half) and child[1]. */
struct slice {
	int		 n, j;
	double		 theta_deg;	/* representative incidence */
	double		 target;	/* what T is made to be here */
	double		 t;		/* T of an incidence in this cell, as
					 * written (a leaf cell; else its
					 * unsplit leaves' and ancestors') */
	double		 g;		/* its unsplit leaves: value over the
					 * measured shape scaled to target */
	size_t		 nc;		/* cells held */
	unsigned	*idx;
	double		*v;
	unsigned char	*split;		/* NULL: none */
	size_t		 nsplit;
	struct slice	*child[2];
};

struct tree {
	int		 present;
	const struct region *reg;
	size_t		 ns;
	struct slice	*s;
	struct tr_buf	 note;
	int		 refine;	/* follow the curve between angles */
	const double	*ang;		/* the curve's angles */
	size_t		 n_ang;
	size_t		 n_values, n_refined;
	size_t		 n_cells;	/* held, split or not: for MAX_CELLS */
	double		 worst_g;	/* max |g - 1| */
	int		 finest;
};

/* --- numbers --------------------------------------------------------- */

/* The double that tr_xmlw_g(.., 5)'s text reads back as. */
static double
as_written(double v)
{
	return tr_xmlw_g_value(v, 5);
}

/* x0 of incidence theta, and back. */
static double
x0_of(double theta_deg)
{
	return (0.5 - TT_FTINY) - 0.5 * sin(theta_deg * TR_NUM_D2R);
}

static double
theta_of(double x0)
{
	double s = 2 * ((0.5 - TT_FTINY) - x0);

	s = s < 0 ? 0 : s > 1 ? 1 : s;
	return asin(s) / TR_NUM_D2R;
}

/* Shirley-Chiu: the unit square point (u, v) onto the unit disk. */
static void
square2disk(double u, double v, double *x, double *y)
{
	double a = 2 * u - 1, b = 2 * v - 1, r, phi;

	if (a == 0 && b == 0) {
		*x = *y = 0;
		return;
	}
	if (fabs(a) > fabs(b)) {
		r = a;
		phi = TR_NUM_PI / 4 * (b / a);
	} else {
		r = b;
		phi = TR_NUM_PI / 2 - TR_NUM_PI / 4 * (a / b);
	}
	*x = r * cos(phi);
	*y = r * sin(phi);
}

/* --- the model ------------------------------------------------------- */

static void
memo_free(struct gmemo *mm)
{
	size_t i, k;

	if (mm == NULL)
		return;
	for (i = 0; i < MEMO_DENSE; i++)
		for (k = 0; k < MAX_GROUPS; k++)
			free(mm->dense[i][k]);
	free(mm->key);
	free(mm->val);
	free(mm);
}

static void
model_release(struct model *m)
{
	size_t i, k;

	memo_free(m->memo);
	for (i = 0; i < m->ng; i++) {
		for (k = 0; k < m->g[i].n; k++) {
			if (m->g[i].m[k].ok)
				tr_num_eval_release(&m->g[i].m[k].e);
			tr_num_quad_release(&m->g[i].m[k].q);
		}
		free(m->g[i].m);
	}
	free(m->g);
	memset(m, 0, sizeof(*m));
}

static int
cmp_group(const void *a, const void *b)
{
	double x = ((const struct group *)a)->theta_deg;
	double y = ((const struct group *)b)->theta_deg;

	return x < y ? -1 : x > y;
}

/* Group set's incidences by theta_in (within match degrees). */
static int
model_data(struct model *m, const struct tr_gonio_set *set, double match_deg,
    double max_hole_deg, const struct tr_sphere_curve *curve,
    struct tr_err *err)
{
	size_t i, k;
	int rc;

	memset(m, 0, sizeof(*m));
	m->kind = M_DATA;
	m->curve = curve;
	m->shaped = set->kind == TR_KIND_BTDF;
	if ((m->g = calloc(MAX_GROUPS, sizeof(*m->g))) == NULL ||
	    (m->memo = calloc(1, sizeof(*m->memo))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	m->memo->max = MEMO_MAX;
	/* Two passes: the members' arrays must not move once an evaluator
	 * points into them. */
	for (i = 0; i < set->n_inc; i++) {
		for (k = 0; k < m->ng; k++)
			if (fabs(m->g[k].theta_deg - set->inc[i].theta_in_deg) <=
			    match_deg)
				break;
		if (k == m->ng) {
			if (m->ng == MAX_GROUPS)
				return tr_err_set(err, TR_ETOOBIG, "more than "
				    "%d incidence angles", MAX_GROUPS);
			m->g[m->ng++].theta_deg = set->inc[i].theta_in_deg;
		}
		m->g[k].n++;
	}
	for (k = 0; k < m->ng; k++) {
		if ((m->g[k].m = calloc(m->g[k].n, sizeof(*m->g[k].m))) ==
		    NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		m->g[k].n = 0;
	}
	for (i = 0; i < set->n_inc; i++) {
		const struct tr_incidence *inc = &set->inc[i];
		struct member *nm;

		for (k = 0; k < m->ng; k++)
			if (fabs(m->g[k].theta_deg - inc->theta_in_deg) <=
			    match_deg)
				break;
		nm = &m->g[k].m[m->g[k].n++];
		nm->phi_in_deg = inc->phi_in_deg;
		if ((rc = tr_num_quad_build(&nm->q, inc, set->layout,
		    max_hole_deg, err)) < 0 ||
		    (rc = tr_num_eval_init(&nm->e, &nm->q, inc, err)) < 0)
			return rc;
		nm->ok = 1;
		m->g[k].tdh += tr_num_quad_integrate(&nm->q, inc->value);
	}
	qsort(m->g, m->ng, sizeof(*m->g), cmp_group);
	for (k = 0; k < m->ng; k++) {
		m->g[k].tdh /= (double)m->g[k].n;
		m->gth[k] = m->g[k].theta_deg;
		m->gt[k] = m->g[k].tdh;
	}
	return 0;
}

/* The mean of group g's incidences at turned outgoing (theta_o, psi). */
static double
group_value(const struct group *g, double theta_o_deg, double psi_deg)
{
	double s = 0;
	size_t k;

	for (k = 0; k < g->n; k++) {
		double v = 0, th, ph = tr_num_wrap360(g->m[k].phi_in_deg +
		    180 - psi_deg);

		for (th = theta_o_deg; th >= 0; th -= 1)
			if (tr_num_eval(&g->m[k].e, th, ph, &v) == 0)
				break;
		s += th >= 0 && v > 0 ? v : 0;
	}
	return g->n > 0 ? s / (double)g->n : 0;
}

static void cell_dir(int n, int i1, int i2, double *theta_o_deg,
    double *psi_deg);

/* The sparse table's slot for key: where it is, or the empty one where it
 * would go. */
static size_t
memo_slot(const struct gmemo *mm, uint32_t key)
{
	size_t i = (size_t)((key * UINT32_C(2654435761)) & (mm->cap - 1));

	while (mm->key[i] != 0 && mm->key[i] != key)
		i = (i + 1) & (mm->cap - 1);
	return i;
}

/* Double the sparse table (from nothing: 4096 slots).  Returns 0, or -1
 * when it may not grow or out of memory (then nothing more is kept). */
static int
memo_grow(struct gmemo *mm)
{
	size_t cap = mm->cap > 0 ? 2 * mm->cap : 4096, i;
	struct gmemo old = *mm;

	if (cap > 2 * mm->max)
		return -1;
	mm->key = calloc(cap, sizeof(*mm->key));
	mm->val = malloc(cap * sizeof(*mm->val));
	if (mm->key == NULL || mm->val == NULL) {
		free(mm->key);
		free(mm->val);
		mm->key = old.key;
		mm->val = old.val;
		return -1;
	}
	mm->cap = cap;
	for (i = 0; i < old.cap; i++)
		if (old.key[i] != 0) {
			size_t j = memo_slot(mm, old.key[i]);

			mm->key[j] = old.key[i];
			mm->val[j] = old.val[i];
		}
	free(old.key);
	free(old.val);
	return 0;
}

/* group_value of data model m's group k at the centre of cell (i1, i2)
 * of n: kept, or computed and kept. */
static double
cell_group_value(const struct model *m, size_t k, int n, int i1, int i2)
{
	struct gmemo *mm = m->memo;
	double to, ps, v, *d;
	int lv = 0;
	uint32_t key;
	size_t i;

	while (lv < MEMO_LEV && (MEMO_N0 << lv) != n)
		lv++;
	if (mm == NULL || lv == MEMO_LEV || k >= MAX_GROUPS || i1 < 0 ||
	    i2 < 0 || i1 >= n || i2 >= n) {
		cell_dir(n, i1, i2, &to, &ps);
		return group_value(&m->g[k], to, ps);
	}
	if (lv < MEMO_DENSE) {
		if ((d = mm->dense[lv][k]) == NULL &&
		    (d = malloc(sizeof(double) * (size_t)n * (size_t)n)) !=
		    NULL) {
			for (i = 0; i < (size_t)n * (size_t)n; i++)
				d[i] = NAN;
			mm->dense[lv][k] = d;
		}
		if (d != NULL && !isnan(d[i1 * n + i2]))
			return d[i1 * n + i2];
		cell_dir(n, i1, i2, &to, &ps);
		v = group_value(&m->g[k], to, ps);
		if (d != NULL)
			d[i1 * n + i2] = v;
		return v;
	}
	key = 1 + ((uint32_t)k << 23 | (uint32_t)lv << 20 | (uint32_t)(i1 *
	    n + i2));
	if (mm->cap > 0) {
		i = memo_slot(mm, key);
		if (mm->key[i] == key)
			return mm->val[i];
	}
	cell_dir(n, i1, i2, &to, &ps);
	v = group_value(&m->g[k], to, ps);
	if (mm->full)
		return v;
	if ((mm->n + 1) * 2 > mm->cap && (mm->n >= mm->max ||
	    memo_grow(mm) < 0)) {
		mm->full = 1;
		return v;
	}
	i = memo_slot(mm, key);
	mm->key[i] = key;
	mm->val[i] = v;
	mm->n++;
	return v;
}

/* shape() at the centre of cell (i1, i2) of n: the same expression, with
 * the group values kept per cell (cell_group_value). */
static double
shape_cell(const struct model *m, double theta_in_deg, int n, int i1,
    int i2)
{
	size_t k;
	double w;

	if (m->ng == 0)
		return 0;
	if (theta_in_deg <= m->g[0].theta_deg || m->ng == 1)
		return cell_group_value(m, 0, n, i1, i2);
	if (theta_in_deg >= m->g[m->ng - 1].theta_deg)
		return cell_group_value(m, m->ng - 1, n, i1, i2);
	for (k = 0; k + 1 < m->ng && m->g[k + 1].theta_deg < theta_in_deg;
	    k++)
		;
	w = (theta_in_deg - m->g[k].theta_deg) / (m->g[k + 1].theta_deg -
	    m->g[k].theta_deg);
	return (1 - w) * cell_group_value(m, k, n, i1, i2) +
	    w * cell_group_value(m, k + 1, n, i1, i2);
}

/* The measured shape at theta_in: linear between the bracketing groups. */
static double
shape(const struct model *m, double theta_in_deg, double theta_o_deg,
    double psi_deg)
{
	size_t k;
	double w;

	if (m->ng == 0)
		return 0;
	if (theta_in_deg <= m->g[0].theta_deg || m->ng == 1)
		return group_value(&m->g[0], theta_o_deg, psi_deg);
	if (theta_in_deg >= m->g[m->ng - 1].theta_deg)
		return group_value(&m->g[m->ng - 1], theta_o_deg, psi_deg);
	for (k = 0; k + 1 < m->ng && m->g[k + 1].theta_deg < theta_in_deg;
	    k++)
		;
	w = (theta_in_deg - m->g[k].theta_deg) / (m->g[k + 1].theta_deg -
	    m->g[k].theta_deg);
	return (1 - w) * group_value(&m->g[k], theta_o_deg, psi_deg) +
	    w * group_value(&m->g[k + 1], theta_o_deg, psi_deg);
}

/* Turned outgoing direction of square cell (i1, i2) of n. */
static void
cell_dir(int n, int i1, int i2, double *theta_o_deg, double *psi_deg)
{
	double x, y, r;

	square2disk((i1 + 0.5) / n, (i2 + 0.5) / n, &x, &y);
	r = sqrt(x * x + y * y);
	*theta_o_deg = asin(r > 1 ? 1 : r) / TR_NUM_D2R;
	*psi_deg = atan2(y, x) / TR_NUM_D2R;
}

/* What a data model's slice at theta is scaled to: its sphere curve,
 * else its measured incidences' own T_dh, linear in theta_in (the T_dd
 * model beyond either). */
static double
target_at(const struct model *m, double theta_deg)
{
	if (m->curve != NULL)
		return tr_num_interp(m->curve->theta_deg, m->curve->value,
		    m->curve->n, theta_deg, 1);
	if (m->ng == 1 || m->gth[m->ng - 1] < m->gth[0] + 1e-9)
		return m->gt[0];
	if (!m->shaped) {
		theta_deg = theta_deg < m->gth[0] ? m->gth[0] : theta_deg;
		theta_deg = theta_deg > m->gth[m->ng - 1] ? m->gth[m->ng - 1] :
		    theta_deg;
	}
	return tr_num_interp(m->gth, m->gt, m->ng, theta_deg, m->shaped);
}

/* A data model's scale factor at theta, for reciprocity: the curve over
 * the shape's hemispherical sum, on a table of SCALE_STEP degrees. */
static int
model_scale(struct model *m)
{
	int k, i1, i2;

	for (k = 0; k < NSCALE; k++) {
		double th = k * SCALE_STEP, s = 0;

		for (i1 = 0; i1 < SCALE_N; i1++)
			for (i2 = 0; i2 < SCALE_N; i2++)
				s += shape_cell(m, th, SCALE_N, i1, i2);
		s *= TR_NUM_PI / (SCALE_N * SCALE_N);
		m->scale[k] = s > 0 ? target_at(m, th) / s : 0;
	}
	m->have_scale = 1;
	return 0;
}

static double
scaled(const struct model *m, double theta_in_deg, double theta_o_deg,
    double psi_deg)
{
	double x = theta_in_deg / SCALE_STEP, w;
	int k = (int)x;

	if (k >= NSCALE - 1) {
		k = NSCALE - 2;
		x = NSCALE - 1;
	}
	w = x - k;
	return ((1 - w) * m->scale[k] + w * m->scale[k + 1]) *
	    shape(m, theta_in_deg, theta_o_deg, psi_deg);
}

/* Fill slice sl (its n, theta set) from model m. */
static void
fill_slice(const struct model *m, struct slice *sl)
{
	int n = sl->n, i1, i2;
	double s = 0, f = 1;

	for (i1 = 0; i1 < n; i1++)
		for (i2 = 0; i2 < n; i2++) {
			double to, ps, v = 0;

			if (m->kind == M_DATA) {
				v = shape_cell(m, sl->theta_deg, n, i1, i2);
			} else if (m->kind == M_RECIP) {
				cell_dir(n, i1, i2, &to, &ps);
				v = scaled(m->base, to, sl->theta_deg, -ps);
			} else
				v = m->rd / TR_NUM_PI;
			sl->v[i1 * n + i2] = v;
			s += v;
		}
	if (m->kind == M_DECLARED && m->rs > 0) {
		/* the mirror direction (sin theta, 0): u = (1 + s) / 2, v =
		 * 1/2, the upper cell at the boundary as the lookup does */
		int u = (int)((1 + sin(sl->theta_deg * TR_NUM_D2R)) / 2 * n);

		u = u >= n ? n - 1 : u;
		sl->v[u * n + n / 2] += m->rs * n * n / TR_NUM_PI;
	}
	s *= TR_NUM_PI / ((double)n * n);
	if (m->kind == M_DATA && s > 0)
		f = sl->target / s;
	for (s = 0, i1 = 0; i1 < n * n; i1++) {
		sl->v[i1] = as_written(sl->v[i1] * f);
		s += sl->v[i1];
	}
	sl->t = s * TR_NUM_PI / ((double)n * n);
	sl->nc = (size_t)n * (size_t)n;
	sl->g = 1;
}

/* --- the trees ------------------------------------------------------- */

static void
slice_release(struct slice *sl)
{
	int k;

	if (sl == NULL)
		return;
	for (k = 0; k < 2; k++)
		if (sl->child[k] != NULL) {
			slice_release(sl->child[k]);
			free(sl->child[k]);
		}
	free(sl->v);
	free(sl->idx);
	free(sl->split);
}

static void
tree_release(struct tree *t)
{
	size_t i;

	for (i = 0; i < t->ns; i++)
		slice_release(&t->s[i]);
	free(t->s);
	t->s = NULL;
	t->ns = 0;
	tr_buf_release(&t->note);
}

/* The representative angle of x0 cell [a, b): the curve angle in it
 * nearest its centre, else the centre. */
static double
rep_theta(const double *ang, size_t n_ang, double a, double b)
{
	double c = (a + b) / 2, best = -1, bd = 1e300;
	size_t k;

	for (k = 0; k < n_ang; k++) {
		double x = x0_of(ang[k]);

		if (x >= a && x < b && fabs(x - c) < bd) {
			bd = fabs(x - c);
			best = ang[k];
		}
	}
	return best >= 0 ? best : theta_of(c);
}

static void
minmax(const struct model *m, double th, double *mx, double *mn)
{
	double v = target_at(m, th);

	*mx = v > *mx ? v : *mx;
	*mn = v < *mn ? v : *mn;
}

/* A data model's x0 cell [a, b): its rep angle and target, and the worst
 * departure of what the slices are scaled to (target_at, linear between
 * its angles) from the target over the cell's incidences up to LIM_DEG
 * and the curve's last angle (0 for a cell beyond).  The rep is the
 * curve's angle in the cell (rep_theta) when the curve departs from its
 * value by TOL at most over the cell, so that the tree renders the curve
 * there; else the angle where the curve is the value of least relative
 * departure, 2 max min / (max + min). */
static double
cell_rep(const struct model *m, const double *ang, size_t n_ang, double a,
    double b, double *theta, double *target)
{
	double lo = theta_of(b), hi = theta_of(a), lim = LIM_DEG, mx, mn, t,
	    e, bd = 1e300, th = theta_of(b);
	const double *kn = m->curve != NULL ? m->curve->theta_deg : m->gth;
	size_t k, nk = m->curve != NULL ? m->curve->n : m->ng;
	int i;

	if (n_ang > 0 && ang[n_ang - 1] < lim)
		lim = ang[n_ang - 1];
	*theta = rep_theta(ang, n_ang, a, b);
	*target = target_at(m, *theta);
	if (lo > lim)
		return 0;
	hi = hi < lim ? hi : lim;
	mx = -1e300;
	mn = 1e300;
	minmax(m, lo, &mx, &mn);
	minmax(m, hi, &mx, &mn);
	for (k = 0; k < nk; k++)
		if (kn[k] > lo && kn[k] < hi)
			minmax(m, kn[k], &mx, &mn);
	for (k = 0; k < n_ang; k++)
		if (ang[k] > lo && ang[k] < hi)
			minmax(m, ang[k], &mx, &mn);
	if (mn <= 0)
		return 0;
	if (fabs(*theta - theta_of((a + b) / 2)) > 1e-12 || n_ang == 0) {
		t = *target;
		e = mx / t - 1 > 1 - mn / t ? mx / t - 1 : 1 - mn / t;
		if (t > 0 && e <= TOL)
			return e;
	}
	t = 2 * mx * mn / (mx + mn);
	for (i = 0; i <= 256; i++) {
		double x = lo + (hi - lo) * i / 256, d = fabs(target_at(m, x) -
		    t);

		if (d < bd) {
			bd = d;
			th = x;
		}
	}
	*theta = th;
	*target = t;
	return (mx - mn) / (mx + mn);
}

/* The share of the outgoing square (of projected solid angle) that x0
 * cell j of n must split: the cells of its halves that carry the step
 * between their targets and its own with |g - 1| about COMP_V, and
 * those the halves split in turn. */
static double
need_area(const struct model *m, const double *ang, size_t n_ang, int j,
    int n)
{
	double th, t, e, req = 0;
	int k;

	e = cell_rep(m, ang, n_ang, (double)j / n, (double)(j + 1) / n, &th,
	    &t);
	if (e <= TOL || 2 * n > RES || t <= 0)
		return 0;
	for (k = 0; k < 2; k++) {
		double th2, t2, r;

		(void)cell_rep(m, ang, n_ang, (double)(2 * j + k) / (2 * n),
		    (double)(2 * j + k + 1) / (2 * n), &th2, &t2);
		r = fabs(t2 / t - 1) / COMP_V + 8.0 / (4.0 * n * n) +
		    need_area(m, ang, n_ang, 2 * j + k, 2 * n);
		req = r > req ? r : req;
	}
	return req < 0.75 ? req : 0.75;
}

/* The order in which a slice's cells are split: bit-reversed Morton
 * order, so that any first k of them are spread over the square. */
static unsigned long
spread_key(unsigned i1, unsigned i2, int n)
{
	unsigned long m = 0, r = 0;
	int b, nb = 0;

	while ((1 << nb) < n)
		nb++;
	for (b = 0; b < nb; b++)
		m |= (unsigned long)((i1 >> b) & 1) << (2 * b + 1) |
		    (unsigned long)((i2 >> b) & 1) << (2 * b);
	for (b = 0; b < 2 * nb; b++)
		r |= ((m >> b) & 1) << (2 * nb - 1 - b);
	return r;
}

struct keyed {
	unsigned long	key;
	size_t		at;
};

static int
cmp_keyed(const void *a, const void *b)
{
	unsigned long x = ((const struct keyed *)a)->key;
	unsigned long y = ((const struct keyed *)b)->key;

	return x < y ? -1 : x > y;
}

static unsigned
cell_code(const struct slice *sl, size_t i)
{
	return sl->idx != NULL ? sl->idx[i] : (unsigned)i;
}

/* Split slice sl where its x0 cell needs it, set its unsplit leaves so
 * that T here is its target with the ancestors' leaves (f_above), and
 * build the halves.  sl->v holds the measured shape at its rep, scaled
 * to its target. */
static int
slice_refine(struct tree *t, const struct model *m, struct slice *sl,
    double f_above, int depth, struct tr_err *err)
{
	double need, ns = 0, nu = 0, g = 1, w = TR_NUM_PI / ((double)sl->n *
	    sl->n), uw = 0;
	size_t i, k = 0;
	int h;

	need = t->refine && m->kind == M_DATA ? need_area(m, t->ang,
	    t->n_ang, sl->j, sl->n) : 0;
	if (need > 0) {
		k = (size_t)ceil(need * sl->n * sl->n);
		k = k >= sl->nc ? sl->nc - 1 : k;
		if (t->n_cells + 8 * k > MAX_CELLS)
			k = 0;
		t->n_cells += 8 * k;
	}
	if (k > 0) {
		struct keyed *ord;

		if ((ord = malloc(sl->nc * sizeof(*ord))) == NULL ||
		    (sl->split = calloc(sl->nc, 1)) == NULL) {
			free(ord);
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		}
		for (i = 0; i < sl->nc; i++) {
			unsigned c = cell_code(sl, i);

			ord[i].key = spread_key(c / (unsigned)sl->n,
			    c % (unsigned)sl->n, sl->n);
			ord[i].at = i;
		}
		qsort(ord, sl->nc, sizeof(*ord), cmp_keyed);
		for (i = 0; i < k; i++)
			sl->split[ord[i].at] = 1;
		free(ord);
		sl->nsplit = k;
	}
	for (i = 0; i < sl->nc; i++)
		if (sl->split != NULL && sl->split[i])
			ns += sl->v[i] * w;
		else
			nu += sl->v[i] * w;
	if (depth > 0 || k > 0)
		g = nu > 0 ? (sl->target - f_above - ns) / nu : 1;
	g = g < 0 ? 0 : g;
	for (i = 0; i < sl->nc; i++)
		if (sl->split == NULL || !sl->split[i]) {
			if (g != 1)
				sl->v[i] = as_written(sl->v[i] * g);
			uw += sl->v[i];
			t->n_values++;
		}
	sl->g = g;
	sl->t = f_above + uw * w;
	if (depth > 0 || k > 0) {
		t->n_refined++;
		if (fabs(g - 1) > t->worst_g)
			t->worst_g = fabs(g - 1);
	}
	if (sl->n > t->finest)
		t->finest = sl->n;
	if (k == 0)
		return 0;
	for (h = 0; h < 2; h++) {
		struct slice *c;
		double hs = 0, f;
		int n2 = 2 * sl->n, a, b, q;
		size_t at = 0;

		if ((c = calloc(1, sizeof(*c))) == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		sl->child[h] = c;
		c->n = n2;
		c->j = 2 * sl->j + h;
		(void)cell_rep(m, t->ang, t->n_ang, (double)c->j / n2,
		    (double)(c->j + 1) / n2, &c->theta_deg, &c->target);
		c->nc = 4 * k;
		if ((c->idx = malloc(c->nc * sizeof(*c->idx))) == NULL ||
		    (c->v = malloc(c->nc * sizeof(*c->v))) == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		/* the children in code order (the parent's cells are):
		 * per row of the parent's, its split cells' lower row of
		 * children, then their upper one */
		for (i = 0; i < sl->nc;) {
			unsigned i1 = cell_code(sl, i) / (unsigned)sl->n;
			size_t r1 = i, r;

			while (r1 < sl->nc && cell_code(sl, r1) /
			    (unsigned)sl->n == i1)
				r1++;
			for (a = 0; a < 2; a++)
				for (r = i; r < r1; r++) {
					unsigned i2 = cell_code(sl, r) %
					    (unsigned)sl->n;

					if (!sl->split[r])
						continue;
					for (b = 0; b < 2; b++)
						c->idx[at++] = (2 * i1 +
						    (unsigned)a) * (unsigned)n2 +
						    2 * i2 + (unsigned)b;
				}
			i = r1;
		}
		if (at != c->nc)
			return tr_err_set(err, TR_EUSAGE, "tensor tree: %zu "
			    "children of %zu split cells", at, k);
		/* the shape at the half's rep, scaled so that the split
		 * cells' share of T goes as the targets: what the halves
		 * must make up is then the step between the targets alone */
		for (i = 0; i < c->nc; i++) {
			q = (int)c->idx[i];
			c->v[i] = shape_cell(m, c->theta_deg, n2, q / n2,
			    q % n2);
			hs += c->v[i];
		}
		hs *= TR_NUM_PI / ((double)n2 * n2);
		f = hs > 0 && sl->target > 0 ? ns * c->target / sl->target /
		    hs : 0;
		for (i = 0; i < c->nc; i++)
			c->v[i] *= f;
		if ((q = slice_refine(t, m, c, sl->t, depth + 1, err)) < 0)
			return q;
	}
	return 0;
}

static int
tree_build(struct tree *t, const struct region *reg, const struct model *m,
    const double *ang, size_t n_ang, int refine, struct tr_err *err)
{
	const struct region *r;
	size_t cap = 0, i;
	int j, rc;

	t->reg = reg;
	t->present = 1;
	t->refine = refine && m->kind == M_DATA;
	t->ang = ang;
	t->n_ang = n_ang;
	for (r = reg; r->n > 0; r++)
		cap += (size_t)((r->hi - r->lo) * r->n + 0.5);
	if ((t->s = calloc(cap, sizeof(*t->s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (r = reg; r->n > 0; r++)
		for (j = (int)(r->lo * r->n + 0.5); j < (int)(r->hi * r->n +
		    0.5); j++) {
			struct slice *sl = &t->s[t->ns++];
			double a = (double)j / r->n, b = (double)(j + 1) / r->n;

			sl->n = r->n;
			sl->j = j;
			if (t->refine) {
				(void)cell_rep(m, ang, n_ang, a, b,
				    &sl->theta_deg, &sl->target);
			} else {
				sl->theta_deg = rep_theta(ang, n_ang, a, b);
				sl->target = m->kind == M_DATA ? target_at(m,
				    sl->theta_deg) : 0;
			}
			if ((sl->v = malloc(sizeof(double) * (size_t)r->n *
			    (size_t)r->n)) == NULL)
				return tr_err_set(err, TR_ENOMEM, "out of "
				    "memory");
			fill_slice(m, sl);
			if (!t->refine) {
				t->n_values += sl->nc;
				if (sl->n > t->finest)
					t->finest = sl->n;
			}
		}
	/* from normal incidence toward grazing, so that a curve that
	 * would take more than MAX_CELLS is followed where it matters most */
	for (i = t->ns; t->refine && i-- > 0;)
		if ((rc = slice_refine(t, m, &t->s[i], 0, 0, err)) < 0)
			return rc;
	return 0;
}

/* A copy of src, which has no split cell. */
static int
tree_copy(struct tree *dst, const struct tree *src, struct tr_err *err)
{
	size_t i;

	dst->reg = src->reg;
	dst->present = 1;
	dst->n_values = src->n_values;
	dst->finest = src->finest;
	if ((dst->s = calloc(src->ns, sizeof(*dst->s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < src->ns; i++) {
		size_t nn = (size_t)src->s[i].n * (size_t)src->s[i].n;

		if (src->s[i].nsplit > 0)
			return tr_err_set(err, TR_EUSAGE, "tensor tree: a "
			    "refined tree is not copied");
		dst->s[i] = src->s[i];
		if ((dst->s[i].v = malloc(sizeof(double) * nn)) == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		memcpy(dst->s[i].v, src->s[i].v, sizeof(double) * nn);
		dst->ns++;
	}
	return 0;
}

/* The cells per unit of x0 over [a, b), or 0 when not uniform. */
static int
region_n(const struct region *reg, double a, double b)
{
	const struct region *r;

	for (r = reg; r->n > 0; r++)
		if (a >= r->lo && b <= r->hi)
			return r->n;
	return 0;
}

static const struct slice *
slice_at(const struct tree *t, int n, int j)
{
	size_t i;

	for (i = 0; i < t->ns; i++)
		if (t->s[i].n == n && t->s[i].j == j)
			return &t->s[i];
	return NULL;
}

/* The finest slice holding incidence theta: the one it renders. */
static const struct slice *
slice_of(const struct tree *t, double theta_deg)
{
	const struct region *r;
	const struct slice *sl = NULL;
	double x = x0_of(theta_deg);

	for (r = t->reg; r->n > 0; r++)
		if (x >= r->lo && x < r->hi)
			sl = slice_at(t, r->n, (int)(x * r->n));
	while (sl != NULL && sl->nsplit > 0)
		sl = sl->child[(int)(x * 2 * sl->n) - 2 * sl->j > 0];
	return sl;
}

/* The cell (i1, i2) of slice sl, or (size_t)-1. */
static size_t
find_cell(const struct slice *sl, unsigned i1, unsigned i2)
{
	unsigned c = i1 * (unsigned)sl->n + i2;
	size_t lo = 0, hi = sl->nc;

	if (sl->idx == NULL)
		return c < sl->nc ? c : (size_t)-1;
	while (lo < hi) {
		size_t mid = (lo + hi) / 2;

		if (sl->idx[mid] < c)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo < sl->nc && sl->idx[lo] == c ? lo : (size_t)-1;
}

/* Whether base slices of n over [x, x + sz) split a cell of the outgoing
 * square (u, v) of side sz (units of 1 / RES). */
static int
any_split(const struct tree *t, int n, int x, int u, int v, int sz)
{
	int j, s = RES / n, i1, i2;

	for (j = x / s; j < (x + sz) / s; j++) {
		const struct slice *sl = slice_at(t, n, j);

		if (sl == NULL || sl->nsplit == 0)
			continue;
		for (i1 = u / s; i1 < (u + sz) / s; i1++)
			for (i2 = v / s; i2 < (v + sz) / s; i2++)
				if (sl->split[i1 * n + i2])
					return 1;
	}
	return 0;
}

/* Indentation of a node: its depth, at most 4 (the deep branches of
 * split cells are many). */
#define IND(depth)	((depth) < 4 ? (depth) : 4)

/* n spaces, then text: what "%*s" + text printed, without the formatter
 * (the document is megabytes of these; bytes unchanged). */
static int
put_ind(struct tr_buf *b, int n, const char *text, struct tr_err *err)
{
	static const char sp[] = "                                ";
	int rc = 0;

	for (; n > 0 && rc == 0; n -= (int)sizeof(sp) - 1)
		rc = tr_buf_add(b, sp, n < (int)sizeof(sp) - 1 ? (size_t)n :
		    sizeof(sp) - 1, err);
	return rc < 0 ? rc : tr_buf_puts(b, text, err);
}

/* sep then num (was "%s%s"). */
static int
put_num(struct tr_buf *b, const char *sep, const char *num,
    struct tr_err *err)
{
	int rc = tr_buf_puts(b, sep, err);

	return rc < 0 ? rc : tr_buf_puts(b, num, err);
}

static int
put_vals(struct tr_buf *b, const double *v, int nv, int depth,
    struct tr_err *err)
{
	char num[TR_XMLW_NUM_MAX];
	int i, rc;

	if ((rc = put_ind(b, IND(depth), "{", err)) < 0)
		return rc;
	for (i = 0; i < nv; i++) {
		tr_xmlw_g(num, v[i], 5);
		if ((rc = put_num(b, i % 16 == 0 && nv > 1 ? "\n" : " ", num,
		    err)) < 0)
			return rc;
	}
	return tr_buf_puts(b, " }\n", err);
}

/* Split cell (i1, i2) of slice sl: a branch of its eight children (x0
 * fastest), or a 2 x 2 x 2 leaf grid when none of them is split. */
static int
put_split(const struct slice *sl, unsigned i1, unsigned i2, struct tr_buf *b,
    int depth, struct tr_err *err)
{
	const struct slice *c;
	size_t ci[8], at0[2] = { (size_t)-1, (size_t)-1 };
	double v[8];
	int k, any = 0, rc;

	for (k = 0; k < 8; k++) {
		unsigned ca = (unsigned)((k >> 1) & 1), cb = (unsigned)((k >>
		    2) & 1), code;
		size_t at;

		c = sl->child[k & 1];
		if (c == NULL)
			return tr_err_set(err, TR_EUSAGE, "tensor tree: a "
			    "split cell without its children");
		/* Both halves hold the same cells, each split cell's four
		 * children as two pairs: (a, b + 1) right after (a, b).  The
		 * cell is searched for where that does not hold. */
		code = (2 * i1 + ca) * (unsigned)c->n + 2 * i2 + cb;
		if (k < 4 && (k & 1) == 0)
			at0[ca] = find_cell(c, 2 * i1 + ca, 2 * i2);
		at = at0[ca];
		ci[k] = at != (size_t)-1 && at + cb < c->nc && c->idx != NULL &&
		    c->idx[at + cb] == code ? at + cb : find_cell(c, 2 * i1 +
		    ca, 2 * i2 + cb);
		if (ci[k] == (size_t)-1)
			return tr_err_set(err, TR_EUSAGE, "tensor tree: a "
			    "split cell without its children");
		any |= c->split != NULL && c->split[ci[k]];
	}
	if (!any) {
		/* grid order: x0 slowest, x2 fastest */
		for (k = 0; k < 8; k++) {
			int i0 = (k >> 2) & 1, a = (k >> 1) & 1, d = k & 1;

			v[k] = sl->child[i0]->v[ci[i0 | a << 1 | d << 2]];
		}
		return put_vals(b, v, 8, depth, err);
	}
	if ((rc = put_ind(b, IND(depth), "{\n", err)) < 0)
		return rc;
	for (k = 0; k < 8; k++) {
		c = sl->child[k & 1];
		if (c->split != NULL && c->split[ci[k]])
			rc = put_split(c, 2 * i1 + (unsigned)((k >> 1) & 1),
			    2 * i2 + (unsigned)((k >> 2) & 1), b, depth + 1,
			    err);
		else
			rc = put_vals(b, &c->v[ci[k]], 1, depth + 1, err);
		if (rc < 0)
			return rc;
	}
	return put_ind(b, IND(depth), "}\n", err);
}

/* The node at integer position (x, u, v) of side sz (units of 1/RES). */
static int
put_node(const struct tree *t, int x, int u, int v, int sz, struct tr_buf *b,
    int depth, struct tr_err *err)
{
	char num[TR_XMLW_NUM_MAX];
	int n, g, i0, i1, i2, k, rc, col = 0;

	if (2 * x >= RES) {
		if ((rc = put_ind(b, depth, "{", err)) < 0)
			return rc;
		return tr_buf_puts(b, " 0 }\n", err);
	}
	n = region_n(t->reg, (double)x / RES, (double)(x + sz) / RES);
	if (n > 0 && sz * n == RES && any_split(t, n, x, u, v, sz))
		return put_split(slice_at(t, n, x / sz), (unsigned)(u / sz),
		    (unsigned)(v / sz), b, depth, err);
	if (n == 0 || sz * n < RES || any_split(t, n, x, u, v, sz)) {
		if ((rc = put_ind(b, depth, "{\n", err)) < 0)
			return rc;
		for (k = 0; k < 8; k++)
			if ((rc = put_node(t, x + (k & 1 ? sz / 2 : 0),
			    u + (k & 2 ? sz / 2 : 0), v + (k & 4 ? sz / 2 : 0),
			    sz / 2, b, depth + 1, err)) < 0)
				return rc;
		return put_ind(b, depth, "}\n", err);
	}
	if ((rc = put_ind(b, depth, "{", err)) < 0)
		return rc;
	g = sz * n / RES;
	for (i0 = 0; i0 < g; i0++) {
		const struct slice *sl = slice_at(t, n, x * n / RES + i0);

		if (sl == NULL)
			return tr_err_set(err, TR_EUSAGE, "tensor tree: no "
			    "slice %d of %d", x * n / RES + i0, n);
		for (i1 = 0; i1 < g; i1++)
			for (i2 = 0; i2 < g; i2++) {
				tr_xmlw_g(num, sl->v[(u * n / RES + i1) * n +
				    v * n / RES + i2], 5);
				if ((rc = put_num(b, col == 0 ? "\n" : " ",
				    num, err)) < 0)
					return rc;
				col = (col + 1) % 16;
			}
	}
	return tr_buf_puts(b, " }\n", err);
}

/* --- the document ---------------------------------------------------- */

static int
put_tree_block(const struct tree *t, int k, struct tr_buf *b,
    struct tr_err *err)
{
	int rc;

	if ((rc = tr_buf_printf(b, err, "\t\t<WavelengthData>\n"
	    "\t\t\t<LayerNumber>System</LayerNumber>\n"
	    "\t\t\t<Wavelength unit=\"Integral\">Visible</Wavelength>\n"
	    "\t\t\t<SourceSpectrum>CIE Illuminant D65 1nm.ssp"
	    "</SourceSpectrum>\n"
	    "\t\t\t<DetectorSpectrum>ASTM E308 1931 Y.dsp</DetectorSpectrum>\n"
	    "\t\t\t<WavelengthDataBlock>\n"
	    "\t\t\t\t<WavelengthDataDirection>%s</WavelengthDataDirection>\n"
	    "\t\t\t\t<AngleBasis>LBNL/Shirley-Chiu</AngleBasis>\n"
	    "\t\t\t\t<ScatteringDataType>BTDF</ScatteringDataType>\n"
	    "\t\t\t\t<ScatteringData>\n", blk_name[k])) < 0 ||
	    (rc = put_node(t, 0, 0, 0, RES, b, 0, err)) < 0)
		return rc;
	return tr_buf_puts(b, "\t\t\t\t</ScatteringData>\n"
	    "\t\t\t</WavelengthDataBlock>\n"
	    "\t\t</WavelengthData>\n", err);
}

/* The sum over the leaf x0 cells under sl of T (sin^2 hi - sin^2 lo). */
static double
sky_sum(const struct slice *sl)
{
	double s1, s2;

	if (sl->nsplit > 0)
		return sky_sum(sl->child[0]) + sky_sum(sl->child[1]);
	s1 = sin(theta_of((double)sl->j / sl->n) * TR_NUM_D2R);
	s2 = sin(theta_of((double)(sl->j + 1) / sl->n) * TR_NUM_D2R);
	return sl->t * (s1 * s1 - s2 * s2);
}

/* The -1/+1 sigma variant (export/uncert.c): every value of slice sl
 * and its children times f, as written; T (the sum of the values times
 * their projected solid angles) times f with them (within the rounding
 * of %.5g, 5e-6 relative). */
static void
slice_scale(struct slice *sl, double f)
{
	size_t i;
	int k;

	for (i = 0; i < sl->nc; i++)
		sl->v[i] = as_written(sl->v[i] * f);
	sl->t *= f;
	sl->target *= f;
	for (k = 0; k < 2; k++)
		if (sl->child[k] != NULL)
			slice_scale(sl->child[k], f);
}

/* Every transmission tree's values times u_T's factor, every reflection
 * tree's times u_R's, each block's note saying so; nothing for the
 * nominal export. */
static int
apply_variant(const struct tr_export_ctx *ctx, struct tree *tr,
    struct tr_err *err)
{
	struct tr_export__unc u;
	char num[TR_XMLW_NUM_MAX];
	size_t j;
	int k, rc;

	tr_export__uncertainty(ctx, &u);
	if (u.sign == 0)
		return 0;
	for (k = 0; k < NBLK; k++) {
		double f = k == TF || k == TB ? u.ft : u.fr;

		if (!tr[k].present)
			continue;
		for (j = 0; j < tr[k].ns; j++)
			slice_scale(&tr[k].s[j], f);
		tr_xmlw_fixed(num, f, 4);
		if ((rc = tr_buf_printf(&tr[k].note, err, "%s: variant %s: "
		    "every value x %s (%s1 sigma of the %s)\n", blk_name[k],
		    u.sign < 0 ? "low" : "high", num, u.sign < 0 ? "-" : "+",
		    k == TF || k == TB ? "transmittance" : "reflectance")) < 0)
			return rc;
	}
	return 0;
}

/* The fidelity table. */
static int
fidelity_note(const struct tr_export_ctx *ctx, const struct tree *tr,
    struct tr_buf *note, struct tr_err *err)
{
	const struct tr_qa_derived *d = &ctx->qa->derived;
	const struct tr_qa_curve *cv = d->tdh_sphere.n > 0 ? &d->tdh_sphere :
	    &d->tdh_gonio;
	const char *src = d->tdh_sphere.n > 0 ? "sphere" : "gonio";
	char a[TR_XMLW_NUM_MAX], b[TR_XMLW_NUM_MAX], c[TR_XMLW_NUM_MAX],
	    e[TR_XMLW_NUM_MAX], f[TR_XMLW_NUM_MAX], g[TR_XMLW_NUM_MAX],
	    h[TR_XMLW_NUM_MAX], lo[TR_XMLW_NUM_MAX], hi[TR_XMLW_NUM_MAX];
	double rm = NAN, last, worst = 0, worst_th = 0, tdd = 0, rdd = 0, th;
	struct tr_export__unc u;
	size_t j;
	int rc;

	if (cv->n == 0)
		return 0;
	tr_export__uncertainty(ctx, &u);
	last = cv->theta_deg[cv->n - 1];
	if (isfinite(d->rd.value) && isfinite(d->rs.value))
		rm = (d->rd.value + d->rs.value) * u.fr;
	/* Between the angles: every 0.1 degree of 0..min(75, last). */
	for (th = 0; th <= (last < 75 ? last : 75) + 1e-9; th += 0.1) {
		const struct slice *sl = slice_of(&tr[TF], th);
		double want = tr_num_interp(cv->theta_deg, cv->value, cv->n, th,
		    1) * u.ft;

		if (sl != NULL && want > 0 && fabs(sl->t / want - 1) > worst) {
			worst = fabs(sl->t / want - 1);
			worst_th = th;
		}
	}
	/* The sky: T_dd = sum over slices of T (sin^2 hi - sin^2 lo). */
	for (j = 0; j < tr[TF].ns; j++)
		tdd += sky_sum(&tr[TF].s[j]);
	for (j = 0; tr[RF].present && j < tr[RF].ns; j++)
		rdd += sky_sum(&tr[RF].s[j]);
	if (!tr[RF].present)
		rdd = NAN;
	tr_xmlw_fixed_or_dash(b, rm, 4);
	tr_xmlw_pct(a, worst);
	tr_xmlw_fixed_trim(c, worst_th, 1);
	tr_xmlw_fixed_trim(e, last < 75 ? last : 75, 2);
	if ((rc = tr_buf_printf(note, err, "fidelity: what Radiance renders "
	    "from these trees (nearest leaf, no interpolation), against the "
	    "measured %s curve. An incidence renders the leaves at its x0: "
	    "those of the finest x0 cell it falls in (incidences cell theta "
	    "lo-hi, computed at rep) and of the cells it was split from; T = "
	    "the sum of their values times their projected solid angles, of "
	    "Transmission Front as written, R the same of Reflection Front; "
	    "deviation = T "
	    "/ measured - 1; R-dev = R / (Rd + Rs) - 1, Rd + Rs = %s (QA); "
	    "sky: a uniform sky, T_dd (measured) against the integral of the "
	    "step function T over sin^2 theta (finest cells), R likewise; "
	    "extrapolated: rep "
	    "beyond the last angle of the curve. Between the angles of the "
	    "curve (every 0.1 degree of 0-%s, against the curve linear "
	    "between its angles) the worst deviation is %s, at %s degrees%s\n"
	    "  theta  measured  cell          rep         T  deviation       R  "
	    "   R-dev  note\n", src, b, e, a, c, u.sign != 0 ? "; variant: "
	    "measured and Rd + Rs are those of the variant (the measured "
	    "values times its factors, see the block lines above)" : "")) < 0)
		return rc;
	for (j = 0; j < cv->n; j++) {
		const struct slice *sl = slice_of(&tr[TF], cv->theta_deg[j]);
		const struct slice *sr = tr[RF].present ? slice_of(&tr[RF],
		    cv->theta_deg[j]) : NULL;
		char cell[2 * TR_XMLW_NUM_MAX + 2];

		if (sl == NULL)
			continue;
		tr_xmlw_fixed_trim(a, cv->theta_deg[j], 2);
		tr_xmlw_fixed_or_dash(b, cv->value[j] * u.ft, 4);
		tr_xmlw_fixed(lo, theta_of((double)(sl->j + 1) / sl->n), 2);
		tr_xmlw_fixed(hi, theta_of((double)sl->j / sl->n), 2);
		snprintf(cell, sizeof(cell), "%s-%s", lo, hi);
		tr_xmlw_fixed(c, sl->theta_deg, 2);
		tr_xmlw_fixed_or_dash(e, sl->t, 4);
		tr_xmlw_pct(f, cv->value[j] > 0 ? sl->t / (cv->value[j] *
		    u.ft) - 1 : NAN);
		tr_xmlw_fixed_or_dash(g, sr != NULL ? sr->t : NAN, 4);
		tr_xmlw_pct(h, sr != NULL && rm > 0 ? sr->t / rm - 1 : NAN);
		if ((rc = tr_buf_printf(note, err, "  %5s  %8s  %-12s  %5s  "
		    "%8s  %9s  %6s  %8s  %s\n", a, b, cell, c, e, f, g, h,
		    sl->theta_deg > last + 1e-9 ? "extrapolated" : "")) < 0)
			return rc;
	}
	tr_xmlw_fixed_or_dash(b, d->tdd.value * u.ft, 4);
	tr_xmlw_fixed_or_dash(e, tdd, 4);
	tr_xmlw_pct(f, d->tdd.value > 0 ? tdd / (d->tdd.value * u.ft) - 1 :
	    NAN);
	tr_xmlw_fixed_or_dash(g, rdd, 4);
	tr_xmlw_pct(h, rm > 0 ? rdd / rm - 1 : NAN);
	return tr_buf_printf(note, err, "  %5s  %8s  %-12s  %5s  %8s  %9s  "
	    "%6s  %8s\n", "sky", b, "all", "-", e, f, g, h);
}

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

static const struct tr_sphere_curve *
find_curve(const struct tr_submission *sub, enum tr_quantity q,
    enum tr_side side)
{
	size_t i;

	for (i = 0; i < sub->n_curves; i++)
		if (sub->curves[i].quantity == q && sub->curves[i].side ==
		    side && sub->curves[i].n > 0)
			return &sub->curves[i];
	return NULL;
}

static int
note_from(struct tr_buf *note, int k, const struct tr_gonio_set *set,
    size_t index, const struct tr_sphere_curve *c, struct tr_err *err)
{
	return tr_buf_printf(note, err, "%s: from set %zu (%s %s, %s, %s, "
	    "%zu incidences)%s%s%s\n", blk_name[k], index,
	    tr_kind_name(set->kind), tr_side_name(set->side),
	    set->format ? set->format : "?", tr_layout_name(set->layout),
	    set->n_inc, c != NULL ? "; each slice scaled to the sphere " :
	    "; each slice scaled to the hemispherical sums of the incidences "
	    "themselves (QA quadrature), linear in theta_in", c != NULL ?
	    tr_quantity_name(c->quantity) : "", c != NULL ?
	    " curve of its side at its rep angle" : "");
}

int
tr_export__bsdf_ttree(const struct tr_export_ctx *ctx,
    struct tr_export_out *out, struct tr_err *err)
{
	const struct tr_submission *s = ctx->sub;
	const struct tr_export_format *fmt = tr_export_format_find(
	    "bsdf-ttree");
	struct tr_qa_profile defprof;
	const struct tr_qa_profile *prof;
	struct model mt[2], mr[2];
	struct tree tr[NBLK];
	struct tr_buf head, body, *file;
	const struct tr_gonio_set *set;
	const struct tr_qa_curve *cv;
	char base[150], name[160], num[TR_XMLW_NUM_MAX];
	size_t index;
	int k, iso, rc;

	memset(mt, 0, sizeof(mt));
	memset(mr, 0, sizeof(mr));
	memset(tr, 0, sizeof(tr));
	tr_buf_init(&head, TR_EXPORT_MAX_BYTES);
	tr_buf_init(&body, TR_EXPORT_MAX_BYTES);
	for (k = 0; k < NBLK; k++)
		tr_buf_init(&tr[k].note, TR_EXPORT_MAX_BYTES);
	tr_qa_profile_init(&defprof);
	prof = ctx->qa != NULL ? &ctx->qa->profile : &defprof;
	iso = prof->isotropic == 1 || (prof->isotropic < 0 && ctx->qa !=
	    NULL && ctx->qa->n_results > TR_QA_ROTATIONAL_INVARIANCE &&
	    ctx->qa->results[TR_QA_ROTATIONAL_INVARIANCE].verdict ==
	    TR_QA_PASS);
	if ((set = find_set(s, TR_KIND_BTDF, TR_SIDE_FRONT, &index)) == NULL) {
		rc = tr_err_set(err, TR_ENOTFOUND, "no front BTDF measurement "
		    "set to make the tensor tree's 'Transmission Front' from");
		goto done;
	}
	if (ctx->qa == NULL) {
		rc = tr_err_set(err, TR_ENOTFOUND, "bsdf-ttree needs the QA "
		    "run's transmittance curve");
		goto done;
	}
	if (!iso) {
		rc = tr_err_set(err, TR_ENOTFOUND, "bsdf-ttree writes "
		    "TensorTree3, for rotationally invariant data only: QA "
		    "rotational-invariance did not pass and the profile does "
		    "not declare the product isotropic (TensorTree4 is not "
		    "written)");
		goto done;
	}
	cv = ctx->qa->derived.tdh_sphere.n > 0 ? &ctx->qa->derived.tdh_sphere :
	    &ctx->qa->derived.tdh_gonio;

	/* Transmission. */
	if ((rc = model_data(&mt[0], set, prof->theta_match_deg,
	    prof->max_hole_deg, find_curve(s, TR_Q_TRANSMITTANCE,
	    TR_SIDE_FRONT), err)) < 0 ||
	    (rc = note_from(&tr[TF].note, TF, set, index, mt[0].curve,
	    err)) < 0 ||
	    (rc = tree_build(&tr[TF], trans_regions, &mt[0], cv->theta_deg,
	    cv->n, 1, err)) < 0)
		goto done;
	if ((set = find_set(s, TR_KIND_BTDF, TR_SIDE_BACK, &index)) != NULL) {
		if ((rc = model_data(&mt[1], set, prof->theta_match_deg,
		    prof->max_hole_deg, find_curve(s, TR_Q_TRANSMITTANCE,
		    TR_SIDE_BACK), err)) < 0 ||
		    (rc = note_from(&tr[TB].note, TB, set, index, mt[1].curve,
		    err)) < 0)
			goto done;
	} else {
		if ((rc = model_scale(&mt[0])) < 0 ||
		    (rc = tr_buf_puts(&tr[TB].note, "Transmission Back: no "
		    "back BTDF set; by reciprocity of the front model, "
		    "TB(theta_i, theta_o, psi) = TF(theta_o, theta_i, -psi), "
		    "TF scaled to its curve on a 0.5-degree table\n",
		    err)) < 0)
			goto done;
		mt[1].kind = M_RECIP;
		mt[1].base = &mt[0];
	}
	if ((rc = tree_build(&tr[TB], trans_regions, &mt[1], cv->theta_deg,
	    cv->n, 0, err)) < 0)
		goto done;

	/* Reflection. */
	for (k = RF; k <= RB; k++) {
		enum tr_side side = k == RF ? TR_SIDE_FRONT : TR_SIDE_BACK;

		if ((set = find_set(s, TR_KIND_BRDF, side, &index)) == NULL)
			continue;
		if ((rc = model_data(&mr[k - RF], set, prof->theta_match_deg,
		    prof->max_hole_deg, find_curve(s, TR_Q_REFLECTANCE, side),
		    err)) < 0 ||
		    (rc = note_from(&tr[k].note, k, set, index,
		    mr[k - RF].curve, err)) < 0 ||
		    (rc = tree_build(&tr[k], refl_regions, &mr[k - RF],
		    cv->theta_deg, cv->n, 0, err)) < 0)
			goto done;
	}
	for (k = RF; k <= RB; k++) {
		int o = k == RF ? RB : RF;

		if (tr[k].present || !tr[o].present)
			continue;
		if ((rc = tree_copy(&tr[k], &tr[o], err)) < 0 ||
		    (rc = tr_buf_printf(&tr[k].note, err, "%s: no BRDF set; "
		    "ASSUMED equal to %s (the two faces reflect alike), value "
		    "for value\n", blk_name[k], blk_name[o])) < 0)
			goto done;
	}
	if (!tr[RF].present && s->diffuse_reflectance >= 0) {
		mr[0].kind = M_DECLARED;
		mr[0].rd = s->diffuse_reflectance;
		mr[0].rs = s->specular_reflectance > 0 ?
		    s->specular_reflectance : 0;
		for (k = RF; k <= RB; k++)
			if ((rc = tree_build(&tr[k], refl_regions, &mr[0],
			    cv->theta_deg, cv->n, 0, err)) < 0 ||
			    (rc = tr_buf_printf(&tr[k].note, err, "%s: no BRDF "
			    "set; from the declared surface reflectances "
			    "(manifest), Rd / pi everywhere, Rs in the mirror "
			    "cell\n", blk_name[k])) < 0)
				goto done;
	}
	for (k = RF; k <= RB; k++)
		if (!tr[k].present && (rc = tr_buf_printf(&tr[k].note, err,
		    "%s: not measured, not written\n", blk_name[k])) < 0)
			goto done;
	if ((rc = apply_variant(ctx, tr, err)) < 0)
		goto done;

	/* The document. */
	if ((rc = tr_buf_puts(&head, "transreg BSDF XML export, tensor "
	    "trees\n", err)) < 0 ||
	    (rc = tr_export_header(ctx, fmt, "  ", &head, err)) < 0 ||
	    (rc = tr_buf_printf(&head, err, "structure: TensorTree3 "
	    "(isotropic; the data are rotationally invariant), Visible, "
	    "BSDF in sr^-1 (%%.5g); Radiance reads it, WINDOW and the "
	    "BSDF-v1.7.7 schema do not\n"
	    "cells: x0 = (0.5 - 1e-6) - 0.5 sin theta_in; leaves are cubes; "
	    "base: transmission 128 cells per unit below x0 1/32 (theta_in "
	    "above 69.6), 64 below 1/8 (above 48.6), 32 elsewhere; reflection "
	    "32; a slice per x0 cell, computed at its rep angle and scaled to "
	    "its target (the curve at an angle of the curve in the cell when "
	    "the curve departs from that by 0.9 %% at most over the cell, else "
	    "the value of least relative departure)\n"
	    "refined: Transmission Front, where the curve departs from the "
	    "target of a cell by more than 0.9 %% at 0-75 degrees, is split in "
	    "x0 down to 1/%d; a split cell splits a share of its outgoing "
	    "cells (spread over the square; splitting all would need some 20 "
	    "million values), whose unsplit children carry the step in T "
	    "between the halves: the measured shape times g, g making T of "
	    "the half its target; %zu cells split, %zu values, finest 1/%d, "
	    "|g - 1| at most %.2f (those leaves depart from the measured "
	    "shape by that, spread like a dither)\n"
	    "outgoing: the measured incidences of the two bracketing "
	    "theta_in (those of one theta_in averaged, each turned to its "
	    "phi_in), linear in theta_in; between samples the evaluator "
	    "of num/quad.h\n", RES, tr[TF].n_refined, tr[TF].n_values,
	    tr[TF].finest, tr[TF].worst_g)) < 0)
		goto done;
	for (k = 0; k < NBLK; k++)
		if ((rc = tr_buf_add(&head, tr[k].note.data, tr[k].note.len,
		    err)) < 0)
			goto done;
	if ((rc = fidelity_note(ctx, tr, &head, err)) < 0 ||
	    (rc = tr_buf_add(&head, "", 1, err)) < 0)
		goto done;
	if ((rc = tr_buf_puts(&body, "<WindowElement xmlns=\"http://windows."
	    "lbl.gov\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
	    "xsi:schemaLocation=\"http://windows.lbl.gov BSDF-v1.7.7.xsd\">\n"
	    "\t<WindowElementType>System</WindowElementType>\n"
	    "\t<FileType>BSDF</FileType>\n"
	    "\t<Optical>\n"
	    "\t<Layer>\n"
	    "\t\t<Material>\n", err)) < 0 ||
	    (rc = tr_export__put_element(&body, "\t\t\t", "Name", "", s->product_name ?
	    s->product_name : ctx->slug, err)) < 0 ||
	    (s->manufacturer_name != NULL && (rc = tr_export__put_element(&body, "\t\t\t",
	    "Manufacturer", "", s->manufacturer_name, err)) < 0))
		goto done;
	if (s->thickness_mm >= 0) {
		tr_xmlw_fixed_trim(num, s->thickness_mm, 6);
		if ((rc = tr_export__put_element(&body, "\t\t\t", "Thickness",
		    " unit=\"Millimeter\"", num, err)) < 0)
			goto done;
	}
	if ((rc = tr_export__put_element(&body, "\t\t\t", "DeviceType", "",
	    tr_export__device_type(s->product_type), err)) < 0 ||
	    (rc = tr_buf_puts(&body, "\t\t</Material>\n"
	    "\t\t<DataDefinition>\n"
	    "\t\t\t<IncidentDataStructure>TensorTree3</IncidentDataStructure>\n"
	    "\t\t</DataDefinition>\n", err)) < 0)
		goto done;
	for (k = 0; k < NBLK; k++)
		if (tr[k].present && (rc = put_tree_block(&tr[k], k, &body,
		    err)) < 0)
			goto done;
	if ((rc = tr_buf_puts(&body, "\t</Layer>\n\t</Optical>\n"
	    "</WindowElement>\n", err)) < 0)
		goto done;
	tr_export_basename(ctx, base, sizeof(base));
	snprintf(name, sizeof(name), "%s-ttree.xml", base);
	if ((rc = tr_export_out_add(out, name, "application/xml", &file,
	    err)) < 0 ||
	    (rc = tr_buf_puts(file, "<?xml version=\"1.0\" "
	    "encoding=\"UTF-8\"?>\n", err)) < 0 ||
	    (rc = tr_export__xml_comment(file, (const char *)head.data,
	    err)) < 0)
		goto done;
	rc = tr_buf_add(file, body.data, body.len, err);
done:
	for (k = 0; k < NBLK; k++)
		tree_release(&tr[k]);
	for (k = 0; k < 2; k++) {
		if (mt[k].kind == M_DATA)
			model_release(&mt[k]);
		if (mr[k].kind == M_DATA)
			model_release(&mr[k]);
	}
	tr_buf_release(&head);
	tr_buf_release(&body);
	return rc;
}

/* --- for tests ------------------------------------------------------- */

static uint64_t
xorshift(uint64_t *st)
{
	*st ^= *st << 13;
	*st ^= *st >> 7;
	*st ^= *st << 17;
	return *st;
}

int
tr_export__ttree_memo_check(const struct tr_gonio_set *set, double match_deg,
    double max_hole_deg, size_t max_sparse, unsigned long seed,
    size_t n_queries, size_t *n_diff, size_t *n_kept, struct tr_err *err)
{
	struct model m;
	uint64_t st = seed * UINT64_C(0x9E3779B97F4A7C15) + 1;
	int pi1 = 0, pi2 = 0, pn = MEMO_N0;
	size_t q;
	int rc;

	*n_diff = *n_kept = 0;
	if ((rc = model_data(&m, set, match_deg, max_hole_deg, NULL,
	    err)) < 0)
		goto done;
	if (max_sparse > 0)
		m.memo->max = max_sparse;
	for (q = 0; q < n_queries; q++) {
		uint64_t r = xorshift(&st);
		int n, i1, i2, how = (int)(r % 8);
		double th, to, ps, a, b;

		/* the grids, and one the memo does not hold */
		n = (r >> 3) % 7 == 6 ? 48 : MEMO_N0 << (int)((r >> 3) % 7);
		i1 = (int)((r >> 8) % (uint64_t)n);
		i2 = (int)((r >> 20) % (uint64_t)n);
		if ((r >> 32) % 2 == 0) {
			/* again a cell asked for before: kept */
			n = pn;
			i1 = pi1;
			i2 = pi2;
		}
		r = xorshift(&st);
		if (how == 0 && m.ng > 0)	/* a group's own angle */
			th = m.g[r % m.ng].theta_deg;
		else if (how == 1 && m.ng > 1) {	/* between two */
			size_t k = r % (m.ng - 1);

			th = (m.g[k].theta_deg + m.g[k + 1].theta_deg) / 2;
		} else if (how == 2)	/* beyond the measured */
			th = (r % 2 ? -1 : 1) * 100.0 * (double)(r % 1000) /
			    999.0;
		else
			th = 90.0 * (double)(r >> 11) / 9007199254740992.0;
		a = shape_cell(&m, th, n, i1, i2);
		cell_dir(n, i1, i2, &to, &ps);
		b = shape(&m, th, to, ps);
		if (memcmp(&a, &b, sizeof(a)) != 0)
			++*n_diff;
		pn = n;
		pi1 = i1;
		pi2 = i2;
	}
	*n_kept = m.memo->n;
	for (q = 0; q < MEMO_DENSE; q++) {
		size_t k;

		for (k = 0; k < MAX_GROUPS; k++)
			if (m.memo->dense[q][k] != NULL) {
				size_t i, nn = (size_t)(MEMO_N0 << q) *
				    (size_t)(MEMO_N0 << q);

				for (i = 0; i < nn; i++)
					*n_kept += !isnan(m.memo->dense[q][k][i]);
			}
	}
done:
	model_release(&m);
	return rc;
}
