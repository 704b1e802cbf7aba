/* field.c - one incidence's BSDF as a function of outgoing direction:
 * evaluation between samples, the quadrature cells, integrals over cones
 * and annuli, and the largest hole in the covered hemisphere. */
#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "num/angle.h"
#include "num/num_int.h"
#include "num/quad.h"

#define SUB		32		/* most sub-cells per side, cone */
#define SUB_DEG		0.25		/* target sub-cell size, degrees */
#define EPS_DEG		1e-9

int
tr_num_eval_init(struct tr_num_eval *e, const struct tr_num_quad *q,
    const struct tr_incidence *inc, struct tr_err *err)
{
	memset(e, 0, sizeof(*e));
	e->q = q;
	e->inc = inc;
	if (q->method == TR_NUM_QUAD_NEAREST)
		return tr_num_nn_build(&e->nn, inc, err);
	return 0;
}

void
tr_num_eval_release(struct tr_num_eval *e)
{
	if (e == NULL)
		return;
	tr_num_nn_release(&e->nn);
	memset(e, 0, sizeof(*e));
}

/* Ring r at azimuth phi: linear between its two neighbouring samples. */
static double
ring_value(const struct tr_num_eval *e, size_t r, double phi)
{
	const struct tr_num_ring *g = &e->q->ring[r];
	const size_t *o = e->q->order + g->start;
	double x, t;
	size_t j;

	if (g->n == 1)
		return e->inc->value[o[0]];
	x = tr_num_wrap360(phi - g->phi0_deg) / g->dphi_deg;
	j = (size_t)floor(x);
	t = x - (double)j;
	j %= g->n;
	return (1 - t) * e->inc->value[o[j]] + t *
	    e->inc->value[o[(j + 1) % g->n]];
}

static double
ring_mean(const struct tr_num_eval *e, size_t r)
{
	const struct tr_num_ring *g = &e->q->ring[r];
	double s = 0;
	size_t k;

	for (k = 0; k < g->n; k++)
		s += e->inc->value[e->q->order[g->start + k]];
	return s / (double)g->n;
}

static int
eval_lattice(const struct tr_num_eval *e, double th, double ph, double *out)
{
	const struct tr_num_quad *q = e->q;
	const struct tr_num_ring *g0 = &q->ring[0];
	const struct tr_num_ring *gl = &q->ring[q->n_ring - 1];
	size_t lo, hi;
	double t;

	if (th < g0->lo_deg - EPS_DEG || th > gl->hi_deg + EPS_DEG)
		return -1;
	if (th <= g0->theta_deg) {
		double v0 = ring_value(e, 0, ph), m;

		if (g0->n == 1 || g0->lo_deg > EPS_DEG || g0->theta_deg <= 0) {
			*out = v0;
			return 0;
		}
		/* Between the pole and the first ring: towards the ring
		 * mean, which is the only value the pole can have. */
		m = ring_mean(e, 0);
		*out = m + th / g0->theta_deg * (v0 - m);
		return 0;
	}
	if (th >= gl->theta_deg) {
		*out = ring_value(e, q->n_ring - 1, ph);
		return 0;
	}
	lo = 0;
	hi = q->n_ring - 1;
	while (hi - lo > 1) {
		size_t mid = lo + (hi - lo) / 2;

		if (q->ring[mid].theta_deg <= th)
			lo = mid;
		else
			hi = mid;
	}
	t = (th - q->ring[lo].theta_deg) /
	    (q->ring[hi].theta_deg - q->ring[lo].theta_deg);
	*out = (1 - t) * ring_value(e, lo, ph) + t * ring_value(e, hi, ph);
	return 0;
}

int
tr_num_eval(const struct tr_num_eval *e, double theta_deg, double phi_deg,
    double *out)
{
	const struct tr_incidence *inc = e->inc;
	size_t i;

	if (inc->n == 0 || !(theta_deg >= 0 && theta_deg <= 90))
		return -1;
	if (e->q->method == TR_NUM_QUAD_NEAREST) {
		double v[3];

		tr_num_dir(theta_deg, phi_deg, v);
		i = tr_num_nn_find(&e->nn, v, e->q->nn_radius_deg * TR_NUM_D2R,
		    NULL);
		if (i == TR_NUM_NONE)
			return -1;
		*out = inc->value[i];
		return 0;
	}
	if (e->q->lattice)
		return eval_lattice(e, theta_deg, phi_deg, out);
	for (i = 0; i < inc->n; i++) {		/* containing sector */
		if (theta_deg < inc->theta_lo_deg[i] - EPS_DEG ||
		    theta_deg > inc->theta_hi_deg[i] + EPS_DEG)
			continue;
		if (theta_deg > EPS_DEG && tr_num_wrap360(phi_deg -
		    inc->phi_lo_deg[i]) > inc->phi_hi_deg[i] -
		    inc->phi_lo_deg[i] + EPS_DEG)
			continue;
		*out = inc->value[i];
		return 0;
	}
	return -1;
}

size_t
tr_num_n_cells(const struct tr_num_quad *q)
{
	return q->method == TR_NUM_QUAD_NEAREST ?
	    (size_t)TR_NUM__NTH * TR_NUM__NPH : q->n;
}

/* Bounds of cell k; for NEAREST the sample is looked up only if resolve. */
static void
cell_get(const struct tr_num_eval *e, size_t k, struct tr_num_cell *c,
    int resolve)
{
	const struct tr_num_quad *q = e->q;
	const struct tr_incidence *inc = e->inc;

	if (q->method == TR_NUM_QUAD_SECTORS) {
		c->th_lo = inc->theta_lo_deg[k];
		c->th_hi = inc->theta_hi_deg[k];
		c->ph_lo = inc->phi_lo_deg[k];
		c->ph_hi = inc->phi_hi_deg[k];
		c->sample = k;
	} else if (q->method == TR_NUM_QUAD_LATTICE) {
		const struct tr_num_ring *g = &q->ring[q->ring_of[k]];

		c->th_lo = g->lo_deg;
		c->th_hi = g->hi_deg;
		if (g->n == 1) {
			c->ph_lo = 0;
			c->ph_hi = 360;
		} else {
			c->ph_lo = inc->phi_deg[k] - g->dphi_deg / 2;
			c->ph_hi = inc->phi_deg[k] + g->dphi_deg / 2;
		}
		c->sample = k;
	} else {
		double v[3];

		c->th_lo = (double)(k / TR_NUM__NPH) * TR_NUM__FINE;
		c->th_hi = c->th_lo + TR_NUM__FINE;
		c->ph_lo = (double)(k % TR_NUM__NPH) * TR_NUM__FINE;
		c->ph_hi = c->ph_lo + TR_NUM__FINE;
		c->sample = TR_NUM_NONE;
		if (resolve) {
			tr_num_dir((c->th_lo + c->th_hi) / 2,
			    (c->ph_lo + c->ph_hi) / 2, v);
			c->sample = tr_num_nn_find(&e->nn, v,
			    q->nn_radius_deg * TR_NUM_D2R, NULL);
		}
	}
}

void
tr_num_get_cell(const struct tr_num_eval *e, size_t k, struct tr_num_cell *c)
{
	cell_get(e, k, c, 1);
}

/* A direction at the middle of cell c and an angle (radians) that no
 * point of the cell is farther from it: along the meridian at most half
 * the theta span, then along the parallel at most sin(theta_hi) times
 * half the phi span; the great circle is no longer than that path. */
static void
cell_centre(const struct tr_num_cell *c, double v[3], double *radius)
{
	double span = c->ph_hi - c->ph_lo;

	if (c->th_lo <= EPS_DEG && span >= 360 - EPS_DEG) {
		tr_num_dir(0, 0, v);
		*radius = c->th_hi * TR_NUM_D2R + 1e-9;
		return;
	}
	tr_num_dir((c->th_lo + c->th_hi) / 2, (c->ph_lo + c->ph_hi) / 2, v);
	*radius = ((c->th_hi - c->th_lo) / 2 + sin(c->th_hi * TR_NUM_D2R) *
	    span / 2) * TR_NUM_D2R + 1e-9;
}

/* Sub-cells per side for a cell crossing a cone boundary: about
 * SUB_DEG degrees each, between 4 and SUB. */
static int
sub_count(const struct tr_num_cell *c)
{
	double w = fmax(c->th_hi - c->th_lo, (c->ph_hi - c->ph_lo) *
	    sin(c->th_hi * TR_NUM_D2R));
	int m = (int)ceil(w / SUB_DEG);

	return m < 4 ? 4 : m > SUB ? SUB : m;
}

/* Sort the m <= SUB values of x ascending (insertion). */
static void
sort_small(double *x, int m)
{
	int i, j;

	for (i = 1; i < m; i++) {
		double t = x[i];

		for (j = i; j > 0 && x[j - 1] > t; j--)
			x[j] = x[j - 1];
		x[j] = t;
	}
}

/* How many b have st * cp[b] + ct >= c, cp ascending, st >= 0: the
 * computed dot is monotone in cp[b] (a product by st >= 0 and a sum,
 * each rounded, keep the order), so those b are a suffix of cp, found by
 * bisection with the dot worked out exactly as a loop over every b
 * would; hence (count at cos r_out) - (count at cos r_in) is the number
 * of sub-cells with cos r_out <= dot < cos r_in. */
static int
n_at_least(const double *cp, int m, double st, double ct, double c)
{
	int lo = 0, hi = m;	/* the first b at or above c is in lo..hi */

	while (lo < hi) {
		int mid = lo + (hi - lo) / 2;

		if (st * cp[mid] + ct >= c)
			hi = mid;
		else
			lo = mid + 1;
	}
	return m - lo;
}

/* The same count as n_at_least, found from a guess h (0..m) of the first
 * b at or above c: a monotone predicate has one boundary, so a gallop
 * from h that brackets it and the bisection of the bracket find the same
 * b as a bisection of all of 0..m, each test the same expression.  The
 * boundary of one sub-cell row is mostly within a step of the last
 * row's, so this tests about 2 instead of log2(m) + 1. */
static int
first_at_least(const double *cp, int m, double st, double ct, double c,
    int h)
{
	int lo, hi, step = 1;

	if (h >= m || st * cp[h] + ct >= c) {
		hi = h >= m ? m : h;	/* the boundary is at or below hi */
		for (;;) {
			lo = hi - step;
			if (lo < 0) {
				lo = 0;
				break;
			}
			if (!(st * cp[lo] + ct >= c)) {
				lo++;
				break;
			}
			hi = lo;
			step *= 2;
		}
	} else {
		lo = h + 1;		/* the boundary is above h */
		for (;;) {
			hi = lo + step - 1;
			if (hi >= m) {
				hi = m;
				break;
			}
			if (st * cp[hi] + ct >= c)
				break;
			lo = hi + 1;
			step *= 2;
		}
	}
	while (lo < hi) {
		int mid = lo + (hi - lo) / 2;

		if (st * cp[mid] + ct >= c)
			hi = mid;
		else
			lo = mid + 1;
	}
	return lo;
}

/* The sorted column cosines of the split cells met so far in one pass
 * (the same cell columns, (ph_lo, span, m) bit for bit, give the same
 * arguments and so the same cosines), an open-addressed table. */
#define COLS_BITS	8
#define COLS_SLOTS	(1 << COLS_BITS)
struct cols {
	uint64_t	key_lo[COLS_SLOTS], key_span[COLS_SLOTS];
	int		m[COLS_SLOTS];	/* 0: empty */
	int		used;
	double		cp[COLS_SLOTS][SUB];
};

static uint64_t
dbits(double x)
{
	uint64_t u;

	memcpy(&u, &x, sizeof(u));
	return u;
}

#define NR_MAX	2

/* The cosines and sines of the sub-cell columns' azimuths of the split
 * cells met so far (quad.h), by their cell's ph_lo, span and m bit for
 * bit (the same arguments, so the same values), open-addressed. */
#define WS_BITS		10
#define WS_SLOTS	(1 << WS_BITS)
struct tr_num_cone_ws {
	uint64_t	key_lo[WS_SLOTS], key_span[WS_SLOTS];
	int		m[WS_SLOTS];	/* 0: empty */
	int		used;
	double		cs[WS_SLOTS][2][SUB];
};

int
tr_num_cone_ws_new(struct tr_num_cone_ws **out, struct tr_err *err)
{
	if ((*out = malloc(sizeof(**out))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	memset((*out)->m, 0, sizeof((*out)->m));
	(*out)->used = 0;
	return 0;
}

void
tr_num_cone_ws_free(struct tr_num_cone_ws *w)
{
	free(w);
}

/* Slot of key (klo, ksp, m) in a table of 2^bits slots, fewer than half
 * of them used: the one holding it, else the empty one where it goes. */
static size_t
slot_of(const uint64_t *key_lo, const uint64_t *key_span, const int *ms,
    unsigned bits, uint64_t klo, uint64_t ksp, int m)
{
	uint64_t h = (klo * 0x9e3779b97f4a7c15u) ^ (ksp * 0xc2b2ae3d27d4eb4fu) ^
	    (uint64_t)m;
	size_t mask = ((size_t)1 << bits) - 1, i = (size_t)(h >> 40) & mask;

	for (;; i = (i + 1) & mask)
		if (ms[i] == 0 || (ms[i] == m && key_lo[i] == klo &&
		    key_span[i] == ksp))
			return i;
}

/* Cell c's m sub-cell column cosines about axis, sorted ascending; the
 * columns' cos and sin kept in w when it has them or room for them (the
 * same calls on the same arguments, so the same values). */
static void
cols_make(const struct tr_num_cell *c, const double *axis, int m,
    double *cp, struct tr_num_cone_ws *w)
{
	double span = c->ph_hi - c->ph_lo;
	int b;

	if (w != NULL) {
		uint64_t klo = dbits(c->ph_lo), ksp = dbits(span);
		size_t i = slot_of(w->key_lo, w->key_span, w->m, WS_BITS, klo,
		    ksp, m);

		if (w->m[i] == 0 && w->used < WS_SLOTS / 2) {
			for (b = 0; b < m; b++) {
				double ph = (c->ph_lo + (b + 0.5) * span / m) *
				    TR_NUM_D2R;

				w->cs[i][0][b] = cos(ph);
				w->cs[i][1][b] = sin(ph);
			}
			w->m[i] = m;
			w->key_lo[i] = klo;
			w->key_span[i] = ksp;
			w->used++;
		}
		if (w->m[i] != 0) {
			for (b = 0; b < m; b++)
				cp[b] = axis[0] * w->cs[i][0][b] + axis[1] *
				    w->cs[i][1][b];
			sort_small(cp, m);
			return;
		}
	}
	for (b = 0; b < m; b++) {
		double ph = (c->ph_lo + (b + 0.5) * span / m) * TR_NUM_D2R;

		cp[b] = axis[0] * cos(ph) + axis[1] * sin(ph);
	}
	sort_small(cp, m);
}

/* cols_make's values for cell c from the table t (made once for the
 * same ph_lo, span and m) or made now and kept while there is room. */
static const double *
cols_get(struct cols *t, const struct tr_num_cell *c, const double *axis,
    int m, double *scratch, struct tr_num_cone_ws *w)
{
	uint64_t klo = dbits(c->ph_lo), ksp = dbits(c->ph_hi - c->ph_lo);
	size_t i = slot_of(t->key_lo, t->key_span, t->m, COLS_BITS, klo, ksp,
	    m);

	if (t->m[i] != 0)
		return t->cp[i];
	if (t->used >= COLS_SLOTS / 2) {	/* full: make, do not keep */
		cols_make(c, axis, m, scratch, w);
		return scratch;
	}
	t->used++;
	t->m[i] = m;
	t->key_lo[i] = klo;
	t->key_span[i] = ksp;
	cols_make(c, axis, m, t->cp[i], w);
	return t->cp[i];
}

/* The integrals of nr regions around one axis, region i the directions
 * at (r_in[i], r_out[i]] degrees from it, in one pass over the cells:
 * each region's sum is the same, term by term and in the same order, as
 * a pass of its own would make, and a cell crossing the boundaries of
 * several regions is split into sub-cells once.  way 0 is the plain
 * code (each split cell's columns made, each count a bisection of all
 * columns); way 1 (what the library uses) keeps the columns of a pass in
 * a table and starts each row's counts from the last row's: the same
 * bits (test num_cones_way_same). */
static int
cones(const struct tr_num_quad *q, const struct tr_incidence *inc,
    double theta_c_deg, double phi_c_deg, const double *r_in_deg,
    const double *r_out_deg, int nr, double *integral, double *lambda_sr,
    int way, struct tr_num_cone_ws *w, struct tr_err *err)
{
	struct tr_num_eval e;
	struct tr_num_cell c;
	struct cols *tab = NULL;
	double axis[3], v[3], rin[NR_MAX], rout[NR_MAX], cout[NR_MAX];
	double cin[NR_MAX], sum[NR_MAX], lam[NR_MAX];
	size_t k, nc;
	int rc, a, i;

	assert(nr >= 1 && nr <= NR_MAX);
	if ((rc = tr_num_eval_init(&e, q, inc, err)) < 0)
		return rc;
	tr_num_dir(theta_c_deg, phi_c_deg, axis);
	for (i = 0; i < nr; i++) {
		rin[i] = r_in_deg[i] * TR_NUM_D2R;
		rout[i] = r_out_deg[i] * TR_NUM_D2R;
		cout[i] = cos(fmin(rout[i], TR_NUM_PI));
		cin[i] = rin[i] < 0 ? 2.0 : cos(rin[i]);
		sum[i] = lam[i] = 0;
	}
	nc = tr_num_n_cells(q);
	for (k = 0; k < nc; k++) {
		double d, rad, lcell, frac[NR_MAX], cpb[SUB];
		const double *cp = cpb;
		int use[NR_MAX], any = 0, split = 0, resolved = 0;
		int inside[NR_MAX] = { 0 }, m = 0;

		cell_get(&e, k, &c, 0);
		/* Angles from the axis are at least the theta difference. */
		for (i = 0; i < nr; i++) {
			use[i] = !(c.th_lo - theta_c_deg > r_out_deg[i] + 1e-6 ||
			    theta_c_deg - c.th_hi > r_out_deg[i] + 1e-6);
			any |= use[i];
		}
		if (!any)
			continue;
		cell_centre(&c, v, &rad);
		d = tr_num_angle(axis, v);
		for (i = 0; i < nr; i++) {
			if (!use[i])
				continue;
			if (d - rad > rout[i] || d + rad <= rin[i]) {
				use[i] = 0;
				continue;
			}
			if (q->method == TR_NUM_QUAD_NEAREST && !resolved) {
				cell_get(&e, k, &c, 1);
				resolved = 1;
			}
			if (c.sample == TR_NUM_NONE) {
				use[i] = 0;
				continue;
			}
			if (d + rad <= rout[i] && d - rad > rin[i])
				frac[i] = 1;
			else {
				frac[i] = -1;	/* split below */
				split = 1;
			}
		}
		if (split) {
			double u0 = pow(sin(c.th_lo * TR_NUM_D2R), 2);
			double u1 = pow(sin(c.th_hi * TR_NUM_D2R), 2);
			int hout[NR_MAX], hin[NR_MAX];

			m = sub_count(&c);
			/* Equal-Lambda sub-cells: uniform in sin^2 theta and
			 * phi; inside when cos(r_out) <= dot < cos(r_in). */
			if (way == 0)
				cols_make(&c, axis, m, cpb, NULL);
			else {
				if (tab == NULL) {
					if ((tab = malloc(sizeof(*tab))) ==
					    NULL) {
						tr_num_eval_release(&e);
						return tr_err_set(err,
						    TR_ENOMEM,
						    "out of memory");
					}
					memset(tab->m, 0, sizeof(tab->m));
					tab->used = 0;
				}
				cp = cols_get(tab, &c, axis, m, cpb, w);
			}
			for (i = 0; i < nr; i++)
				hout[i] = hin[i] = m;
			for (a = 0; a < m; a++) {
				double u = u0 + (a + 0.5) * (u1 - u0) / m;
				double st = sqrt(u), ct = sqrt(1 - u) * axis[2];

				for (i = 0; i < nr; i++) {
					int in;

					if (!use[i] || frac[i] >= 0)
						continue;
					if (way == 0)
						in = n_at_least(cp, m, st, ct,
						    cout[i]) - n_at_least(cp, m,
						    st, ct, cin[i]);
					else {
						hout[i] = first_at_least(cp, m,
						    st, ct, cout[i], hout[i]);
						hin[i] = first_at_least(cp, m,
						    st, ct, cin[i], hin[i]);
						in = hin[i] - hout[i];
					}
					inside[i] += in > 0 ? in : 0;
				}
			}
		}
		for (i = 0; i < nr; i++) {
			if (!use[i])
				continue;
			lcell = tr_num_sector_lambda_sr(c.th_lo, c.th_hi,
			    c.ph_hi - c.ph_lo);
			if (frac[i] < 0)
				frac[i] = (double)inside[i] / (double)(m * m);
			sum[i] += inc->value[c.sample] * lcell * frac[i];
			lam[i] += lcell * frac[i];
		}
	}
	free(tab);
	tr_num_eval_release(&e);
	for (i = 0; i < nr; i++) {
		integral[i] = sum[i];
		if (lambda_sr != NULL)
			lambda_sr[i] = lam[i];
	}
	return 0;
}

int
tr_num_cone_integral(const struct tr_num_quad *q,
    const struct tr_incidence *inc, double theta_c_deg, double phi_c_deg,
    double r_in_deg, double r_out_deg, double *integral, double *lambda_sr,
    struct tr_err *err)
{
	return cones(q, inc, theta_c_deg, phi_c_deg, &r_in_deg, &r_out_deg,
	    1, integral, lambda_sr, 1, NULL, err);
}

int
tr_num__cone_annulus_way(struct tr_num_cone_ws *w,
    const struct tr_num_quad *q, const struct tr_incidence *inc,
    double theta_c_deg, double phi_c_deg, double r_cone_deg,
    double r_out_deg, double *cone, double *cone_sr, double *annulus,
    double *annulus_sr, int way, struct tr_err *err)
{
	double r_in[2] = { -1, r_cone_deg }, r_out[2] = { r_cone_deg, r_out_deg };
	double in[2], sr[2];
	int rc;

	if ((rc = cones(q, inc, theta_c_deg, phi_c_deg, r_in, r_out, 2, in,
	    sr, way, way ? w : NULL, err)) < 0)
		return rc;
	*cone = in[0];
	*cone_sr = sr[0];
	*annulus = in[1];
	*annulus_sr = sr[1];
	return 0;
}

int
tr_num_cone_annulus_ws(struct tr_num_cone_ws *w,
    const struct tr_num_quad *q, const struct tr_incidence *inc,
    double theta_c_deg, double phi_c_deg, double r_cone_deg,
    double r_out_deg, double *cone, double *cone_sr, double *annulus,
    double *annulus_sr, struct tr_err *err)
{
	return tr_num__cone_annulus_way(w, q, inc, theta_c_deg, phi_c_deg,
	    r_cone_deg, r_out_deg, cone, cone_sr, annulus, annulus_sr, 1, err);
}

int
tr_num_cone_annulus(const struct tr_num_quad *q,
    const struct tr_incidence *inc, double theta_c_deg, double phi_c_deg,
    double r_cone_deg, double r_out_deg, double *cone, double *cone_sr,
    double *annulus, double *annulus_sr, struct tr_err *err)
{
	return tr_num__cone_annulus_way(NULL, q, inc, theta_c_deg, phi_c_deg,
	    r_cone_deg, r_out_deg, cone, cone_sr, annulus, annulus_sr, 1, err);
}

/* Set p[0..len) to 1 (len >= 1): a cell's run of columns is a few bytes,
 * for which memset's string instruction costs more than the stores. */
static void
set_ones(unsigned char *p, size_t len)
{
	const uint64_t o8 = 0x0101010101010101u;
	const uint32_t o4 = 0x01010101u;
	size_t k;

	if (len >= 8) {
		for (k = 0; k + 8 <= len; k += 8)
			memcpy(p + k, &o8, 8);
		memcpy(p + len - 8, &o8, 8);	/* the tail, overlapping */
	} else if (len >= 4) {
		memcpy(p, &o4, 4);
		memcpy(p + len - 4, &o4, 4);
	} else {
		p[0] = 1;
		p[len / 2] = 1;
		p[len - 1] = 1;
	}
}

/* (int)ceil(x) and (int)floor(x) by truncation: the same integers for
 * |x| < 2^30 (the truncation is exact there, and is the ceiling or the
 * floor or one off it by the sign of x - t); beyond, the libm calls. */
static int
iceil(double x)
{
	int t;

	if (!(x > -1073741824.0 && x < 1073741824.0))
		return (int)ceil(x);
	t = (int)x;
	return (double)t < x ? t + 1 : t;
}

static int
ifloor(double x)
{
	int t;

	if (!(x > -1073741824.0 && x < 1073741824.0))
		return (int)floor(x);
	t = (int)x;
	return (double)t > x ? t - 1 : t;
}

/* Columns j0..j1 of row (tr_num_wrap360 of each, at most a circle): one
 * run, or two when they pass 360. */
static void
mark_cols(unsigned char *row, int j0, int j1)
{
	int j, len, first;

	if (j1 - j0 >= TR_NUM__NPH)
		j1 = j0 + TR_NUM__NPH - 1;
	if (j1 < j0)
		return;
	j = j0 % TR_NUM__NPH;
	if (j < 0)
		j += TR_NUM__NPH;
	len = j1 - j0 + 1;
	first = TR_NUM__NPH - j;
	if (len <= first)
		set_ones(row + j, (size_t)len);
	else {
		set_ones(row + j, (size_t)first);
		set_ones(row, (size_t)(len - first));
	}
}

/* Mark the test directions (centres of 1-degree cells) inside cell c. */
static void
mark_cell(unsigned char *cov, const struct tr_num_cell *c)
{
	int i, i0, i1, j0, j1;

	i0 = (int)ceil(c->th_lo - 0.5 - EPS_DEG);
	i1 = (int)floor(c->th_hi - 0.5 + EPS_DEG);
	j0 = (int)ceil(c->ph_lo - 0.5 - EPS_DEG);
	j1 = (int)floor(c->ph_hi - 0.5 + EPS_DEG);
	if (i0 < 0)
		i0 = 0;
	if (i1 > TR_NUM__NTH - 1)
		i1 = TR_NUM__NTH - 1;
	for (i = i0; i <= i1; i++)
		mark_cols(cov + i * TR_NUM__NPH, j0, j1);
}

/* Or row one into rows i0..i1 of cov (a copy into a row still zero). */
static void
or_rows(unsigned char *cov, unsigned char *touched, const unsigned char *one,
    int i0, int i1)
{
	int i;

	for (i = i0; i <= i1; i++) {
		unsigned char *row = cov + i * TR_NUM__NPH;
		size_t j;

		if (!touched[i]) {
			memcpy(row, one, TR_NUM__NPH);
			touched[i] = 1;
			continue;
		}
		for (j = 0; j < TR_NUM__NPH; j += 8) {
			uint64_t a, b;

			memcpy(&a, row + j, 8);
			memcpy(&b, one + j, 8);
			a |= b;
			memcpy(row + j, &a, 8);
		}
	}
}

/* What mark_cell marks for every cell of q (a lattice or sectors), with
 * the bounds rounded by iceil and ifloor (the same integers), into the
 * rows of cov it sets touched for (copied into a row not yet touched,
 * or-ed into one that is); cells one
 * after the other with the same rows (a lattice ring's, a band of
 * sectors) have their columns marked in one row, which is then or-ed
 * into each of those rows: the same union. */
static void
mark_runs(unsigned char *cov, unsigned char *touched,
    const struct tr_num_quad *q, const struct tr_incidence *inc)
{
	unsigned char one[TR_NUM__NPH];
	struct tr_num_eval e;
	struct tr_num_cell c;
	size_t k, r;
	int i0, i1, r0 = 0, r1 = -1;	/* rows of the run in one */

	memset(one, 0, sizeof(one));
	if (q->method != TR_NUM_QUAD_LATTICE) {
		memset(&e, 0, sizeof(e));	/* no nearest-sample grid */
		e.q = q;
		e.inc = inc;
		for (k = 0; k < q->n; k++) {
			cell_get(&e, k, &c, 1);
			i0 = iceil(c.th_lo - 0.5 - EPS_DEG);
			i1 = ifloor(c.th_hi - 0.5 + EPS_DEG);
			if (i0 < 0)
				i0 = 0;
			if (i1 > TR_NUM__NTH - 1)
				i1 = TR_NUM__NTH - 1;
			if (i1 < i0)
				continue;
			if (i0 != r0 || i1 != r1) {
				or_rows(cov, touched, one, r0, r1);
				memset(one, 0, sizeof(one));
				r0 = i0;
				r1 = i1;
			}
			mark_cols(one, iceil(c.ph_lo - 0.5 - EPS_DEG),
			    ifloor(c.ph_hi - 0.5 + EPS_DEG));
		}
		or_rows(cov, touched, one, r0, r1);
		return;
	}
	for (r = 0; r < q->n_ring; r++) {
		const struct tr_num_ring *g = &q->ring[r];

		i0 = iceil(g->lo_deg - 0.5 - EPS_DEG);
		i1 = ifloor(g->hi_deg - 0.5 + EPS_DEG);
		if (i0 < 0)
			i0 = 0;
		if (i1 > TR_NUM__NTH - 1)
			i1 = TR_NUM__NTH - 1;
		if (i1 < i0)
			continue;
		memset(one, 0, sizeof(one));
		for (k = g->start; k < g->start + g->n; k++) {
			double lo = 0, hi = 360;	/* cell_get's bounds */
			size_t sk = q->order[k];

			if (g->n != 1) {
				lo = inc->phi_deg[sk] - g->dphi_deg / 2;
				hi = inc->phi_deg[sk] + g->dphi_deg / 2;
			}
			mark_cols(one, iceil(lo - 0.5 - EPS_DEG),
			    ifloor(hi - 0.5 + EPS_DEG));
		}
		or_rows(cov, touched, one, i0, i1);
	}
}

/* What mark_cell marks for every cell of q (a lattice or sectors) into
 * cov, whatever cov held: the rows mark_runs copies into or ors into,
 * the others zeroed (each byte written once or twice instead of zeroed
 * first). */
static void
mark_cells_fast(unsigned char *cov, const struct tr_num_quad *q,
    const struct tr_incidence *inc)
{
	unsigned char touched[TR_NUM__NTH];
	int i;

	memset(touched, 0, sizeof(touched));
	mark_runs(cov, touched, q, inc);
	for (i = 0; i < TR_NUM__NTH; i++)	/* the rows marked nowhere */
		if (!touched[i])
			memset(cov + i * TR_NUM__NPH, 0, TR_NUM__NPH);
}

/* Row i of prv and nxt: the nearest covered column on either side of
 * each column, around the circle (or -1 when the row has none). */
static void
nearest_covered(const unsigned char *cov, short *prv, short *nxt, int i)
{
	const unsigned char *row = cov + i * TR_NUM__NPH;
	short *pr = prv + i * TR_NUM__NPH, *nx = nxt + i * TR_NUM__NPH;
	int last = -1, pass, j;

	for (pass = 0; pass < 2; pass++)
		for (j = 0; j < TR_NUM__NPH; j++) {
			if (row[j])
				last = j;
			pr[j] = (short)last;
		}
	last = -1;
	for (pass = 0; pass < 2; pass++)
		for (j = TR_NUM__NPH - 1; j >= 0; j--) {
			if (row[j])
				last = j;
			nx[j] = (short)last;
		}
}

/* The largest-gap search's tables and scratch (quad.h). */
struct tr_num_gap_ws {
	double		st[TR_NUM__NTH], ct[TR_NUM__NTH];  /* of row centres */
	double		cp[TR_NUM__NPH];	/* cos(j degrees) */
	unsigned char	cov[TR_NUM__NTH * TR_NUM__NPH];
	short		prv[TR_NUM__NTH * TR_NUM__NPH];
	short		nxt[TR_NUM__NTH * TR_NUM__NPH];
};

int
tr_num_gap_ws_new(struct tr_num_gap_ws **out, struct tr_err *err)
{
	struct tr_num_gap_ws *w;
	int i, j;

	if ((*out = w = malloc(sizeof(*w))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < TR_NUM__NTH; i++) {
		w->st[i] = sin((i + 0.5) * TR_NUM_D2R);
		w->ct[i] = cos((i + 0.5) * TR_NUM_D2R);
	}
	for (j = 0; j < TR_NUM__NPH; j++)
		w->cp[j] = cos(j * TR_NUM_D2R);
	return 0;
}

void
tr_num_gap_ws_free(struct tr_num_gap_ws *w)
{
	free(w);
}

/* Covered test directions in cov (bytes 0 or 1): their number. */
static size_t
count_covered(const unsigned char *cov, size_t n)
{
	size_t k, sum = 0;
	uint64_t x;

	for (k = 0; k + 8 <= n; k += 8) {
		memcpy(&x, cov + k, 8);
		sum += (size_t)((x * 0x0101010101010101u) >> 56);
	}
	for (; k < n; k++)
		sum += cov[k];
	return sum;
}

/* The cosine of the angle from uncovered test direction (iq, jq) to the
 * nearest covered one, row by row outwards, given up once best reaches
 * worst (then the direction cannot lower worst) or no farther row can be
 * nearer; the rows' nearest covered columns are made on first use. */
static double
cell_nearest(struct tr_num_gap_ws *w, unsigned char *row_done, int iq,
    int jq, double worst)
{
	const unsigned char *cov = w->cov;
	short *prv = w->prv, *nxt = w->nxt;
	const double *st = w->st, *ct = w->ct, *cp = w->cp;
	const double *cd = w->cp;	/* cos(d degrees), d < 90 */
	double best = -2;	/* cosine of the nearest angle */
	int d;

	for (d = 0; d < TR_NUM__NTH; d++) {
		int side, ir;

		if (best >= cd[d])
			break;	/* rows this far cannot be nearer */
		if (best >= worst)
			break;	/* this cell cannot lower worst */
		for (side = 0; side < (d ? 2 : 1); side++) {
			short cand[2];
			int c;

			ir = side ? iq - d : iq + d;
			if (ir < 0 || ir >= TR_NUM__NTH)
				continue;
			if (!row_done[ir]) {
				nearest_covered(cov, prv, nxt, ir);
				row_done[ir] = 1;
			}
			cand[0] = prv[ir * TR_NUM__NPH + jq];
			cand[1] = nxt[ir * TR_NUM__NPH + jq];
			for (c = 0; c < 2; c++) {
				double cs;
				int dj;

				if (cand[c] < 0)
					continue;
				dj = abs(cand[c] - jq);
				cs = ct[iq] * ct[ir] + st[iq] * st[ir] *
				    cp[dj];
				if (cs > best)
					best = cs;
			}
		}
	}
	return best;
}

/* The cosine to the nearest covered direction of row iq itself (-2 when
 * the row has none): the first row cell_nearest always searches, by the
 * same expression, so a lower bound of its answer. */
static double
row_bound(const struct tr_num_gap_ws *w, int iq, int jq)
{
	const short *pr = w->prv + iq * TR_NUM__NPH;
	const short *nx = w->nxt + iq * TR_NUM__NPH;
	const double *st = w->st, *ct = w->ct, *cp = w->cp;
	double best = -2, cs;

	if (pr[jq] >= 0) {
		cs = ct[iq] * ct[iq] + st[iq] * st[iq] * cp[abs(pr[jq] - jq)];
		if (cs > best)
			best = cs;
	}
	if (nx[jq] >= 0) {
		cs = ct[iq] * ct[iq] + st[iq] * st[iq] * cp[abs(nx[jq] - jq)];
		if (cs > best)
			best = cs;
	}
	return best;
}

/* The cosine of the angle from row iq's test directions to those of row
 * ir straight above or below them: cell_nearest's term of a column dj =
 * 0 away, by the same expression. */
static double
row_cos(const struct tr_num_gap_ws *w, int iq, int ir)
{
	return w->ct[iq] * w->ct[ir] + w->st[iq] * w->st[ir] * w->cp[0];
}

/* The smallest cell_nearest cosine over the uncovered test directions
 * (some covered and some not), searching only the directions that a
 * lower bound of their cosine does not put at or above the smallest so
 * far (the others' searches would end at or above it and leave it as it
 * is; the minimum does not depend on the order).  The bounds are terms
 * cell_nearest is sure to take: its own row's nearest covered columns
 * (row d = 0 is always searched; when they are within cos(1 degree) they
 * are the answer); when they are not, the rows next to it that are
 * covered all along (d = 1 is then searched, and such a row's nearest
 * covered column is the same column); for a row covered nowhere, the
 * first rows outwards with any coverage (the nearer ones, empty, leave
 * best at -2, so the search goes on to them), when one of them is covered
 * all along.  The direction of the lowest bound is searched first. */
static double
gap_bounded(struct tr_num_gap_ws *w, unsigned char *row_done)
{
	const unsigned char *cov = w->cov;
	const double cd1 = w->cp[1];	/* cos(1 degree) */
	unsigned char full[TR_NUM__NTH], empty[TR_NUM__NTH];
	double f1[TR_NUM__NTH], fe[TR_NUM__NTH], worst = 1, lo = 3;
	int i, j, d, ilo = 0, jlo = 0;

	for (i = 0; i < TR_NUM__NTH; i++) {
		const unsigned char *row = cov + i * TR_NUM__NPH;

		full[i] = memchr(row, 0, TR_NUM__NPH) == NULL;
		empty[i] = memchr(row, 1, TR_NUM__NPH) == NULL;
	}
	for (i = 0; i < TR_NUM__NTH; i++) {
		f1[i] = fe[i] = -2;
		if (full[i])
			continue;
		if (i > 0 && full[i - 1])
			f1[i] = fmax(f1[i], row_cos(w, i, i - 1));
		if (i + 1 < TR_NUM__NTH && full[i + 1])
			f1[i] = fmax(f1[i], row_cos(w, i, i + 1));
		if (!empty[i])
			continue;
		for (d = 1; d < TR_NUM__NTH; d++) {
			int a = i - d, b = i + d, hit = 0;

			if (a < 0 && b >= TR_NUM__NTH)
				break;
			if (a >= 0 && !empty[a]) {
				hit = 1;
				if (full[a])
					fe[i] = fmax(fe[i], row_cos(w, i, a));
			}
			if (b < TR_NUM__NTH && !empty[b]) {
				hit = 1;
				if (full[b])
					fe[i] = fmax(fe[i], row_cos(w, i, b));
			}
			if (hit)
				break;
		}
	}
	/* The lowest bound first. */
	for (i = 0; i < TR_NUM__NTH; i++) {
		if (full[i])
			continue;
		if (empty[i]) {
			if (fe[i] < lo) {
				lo = fe[i];
				ilo = i;
				jlo = 0;
			}
			continue;
		}
		nearest_covered(cov, w->prv, w->nxt, i);
		row_done[i] = 1;
		for (j = 0; j < TR_NUM__NPH; j++) {
			double b;

			if (cov[i * TR_NUM__NPH + j])
				continue;
			b = row_bound(w, i, j);
			if (b < cd1)
				b = fmax(b, f1[i]);
			if (b < lo) {
				lo = b;
				ilo = i;
				jlo = j;
			}
		}
	}
	worst = cell_nearest(w, row_done, ilo, jlo, worst);
	for (i = 0; i < TR_NUM__NTH; i++) {
		if (full[i] || (empty[i] && fe[i] >= worst))
			continue;
		for (j = 0; j < TR_NUM__NPH; j++) {
			double best;

			if (cov[i * TR_NUM__NPH + j])
				continue;
			if (!empty[i]) {
				double b = row_bound(w, i, j);

				if (b < cd1)
					b = fmax(b, f1[i]);
				if (b >= worst)
					continue;
			}
			best = cell_nearest(w, row_done, i, j, worst);
			if (best < worst)
				worst = best;
		}
	}
	return worst;
}

/* The largest gap: worst, the smallest over the uncovered test
 * directions of cell_nearest's cosine.  way 0 is the plain search (the
 * directions in order, each searched); way 1 (what the library uses)
 * takes the same minimum in fewer steps (gap_bounded), and marks cells
 * and finds the first covered and uncovered directions without the libm
 * roundings and the count.  The same bits (test num_max_gap_way_same). */
int
tr_num__max_gap_way(struct tr_num_gap_ws *w, const struct tr_num_quad *q,
    const struct tr_incidence *inc, int way, double *gap_deg)
{
	unsigned char *cov = w->cov, *u;
	double worst = 1;
	unsigned char row_done[TR_NUM__NTH];	/* prv, nxt filled */
	size_t k, ncov, ntest = (size_t)TR_NUM__NTH * TR_NUM__NPH;
	int i, j;

	if (way == 0 || q->method == TR_NUM_QUAD_NEAREST)
		memset(cov, 0, ntest);
	if (q->method == TR_NUM_QUAD_NEAREST) {
		for (k = 0; k < inc->n; k++) {
			i = (int)floor(inc->theta_deg[k]);
			j = (int)floor(tr_num_wrap360(inc->phi_deg[k]));
			cov[(i > TR_NUM__NTH - 1 ? TR_NUM__NTH - 1 : i) *
			    TR_NUM__NPH + j] = 1;
		}
	} else {
		struct tr_num_eval e;
		struct tr_num_cell c;

		if (way == 0) {
			memset(&e, 0, sizeof(e));  /* no nearest-sample grid */
			e.q = q;
			e.inc = inc;
			for (k = 0; k < q->n; k++) {
				cell_get(&e, k, &c, 1);
				mark_cell(cov, &c);
			}
		} else
			mark_cells_fast(cov, q, inc);
	}
	memset(row_done, 0, sizeof(row_done));
	if (way == 0) {
		ncov = count_covered(cov, ntest);
		if (ncov == 0)
			worst = -1;		/* 180 degrees */
		for (k = 0; ncov > 0 && ncov < ntest && k < ntest; k++) {
			double best;

			/* the next uncovered test direction */
			if ((u = memchr(cov + k, 0, ntest - k)) == NULL)
				break;
			k = (size_t)(u - cov);
			best = cell_nearest(w, row_done, (int)(k / TR_NUM__NPH),
			    (int)(k % TR_NUM__NPH), worst);
			if (best < worst)
				worst = best;
		}
	} else if (memchr(cov, 1, ntest) == NULL)
		worst = -1;			/* 180 degrees */
	else if (memchr(cov, 0, ntest) != NULL)
		worst = gap_bounded(w, row_done);
	*gap_deg = 2 * acos(fmax(-1.0, fmin(1.0, worst))) / TR_NUM_D2R;
	if (*gap_deg > 180)
		*gap_deg = 180;
	return 0;
}

int
tr_num_max_gap_ws(struct tr_num_gap_ws *w, const struct tr_num_quad *q,
    const struct tr_incidence *inc, double *gap_deg)
{
	return tr_num__max_gap_way(w, q, inc, 1, gap_deg);
}

int
tr_num_max_gap(const struct tr_num_eval *e, double *gap_deg,
    struct tr_err *err)
{
	struct tr_num_gap_ws *w;
	int rc;

	if ((rc = tr_num_gap_ws_new(&w, err)) < 0)
		return rc;
	rc = tr_num_max_gap_ws(w, e->q, e->inc, gap_deg);
	tr_num_gap_ws_free(w);
	return rc;
}
