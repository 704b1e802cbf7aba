/* bsdftree.c - Radiance's tensor trees (TensorTree3, TensorTree4;
 * shared/formats/bsdf-xml.md section 7): looking a direction pair up in
 * a tree, and averaging a tree over the patches of a Klems basis.
 *
 * The tree is the block as ingest/bsdfxml.c kept it: its leaves in file
 * order and its shape, one character per token ('{', '}', '#' for a
 * value).  A node is '{' followed either by 2^D nodes or by a leaf grid
 * of (2^L)^D values, then '}'.  Child n of a branch holds the half-cube
 * whose coordinate d is in the upper half when bit d of n is set; a leaf
 * grid is row-major with the last coordinate fastest.  Lookups are
 * nearest-leaf, as Radiance's.
 *
 * Coordinates (Radiance's vectors, pointing away from the surface; "in"
 * toward the source): TensorTree4 (x0, x1) = SC(-in_x, -in_y),
 * (x2, x3) = SC(out_x, out_y); TensorTree3 x0 = (0.5 - 1e-6) - 0.5 |in_xy|
 * (Radiance's FTINY: normal incidence in the lower half), the
 * outgoing vector turned about Z by -atan2(-in_y, -in_x), then
 * (x1, x2) = SC(rot_x, rot_y).  SC is the Shirley-Chiu concentric map
 * of the unit disk onto the unit square.
 *
 * Klems.  A Klems column patch (theta, phi) is light propagating along
 * azimuth phi: the vector toward the source is -(s cos phi, s sin phi, .),
 * so -in_xy = (s cos phi, s sin phi); a row patch is the outgoing vector
 * (s cos phi, s sin phi, .) (bsdf-xml.md section 2).  M[o][i] is the mean
 * of the tree over SUB x SUB points of row patch o uniform in projected
 * solid angle (cos^2 theta and phi stratified), for the incidence at the
 * centre of column patch i. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "num/angle.h"
#include "num/bsdftree.h"

#define SUB	8

struct tnode {
	int	leaf;
	size_t	first;		/* leaf: first value; branch: first child */
	size_t	n;		/* leaf: values */
	int	g;		/* leaf: grid side */
};

struct tree {
	int		 dim;
	struct tnode	*node;
	size_t		 n_node, cap;
	const double	*value;
};

static int
grow(struct tree *t, size_t k)
{
	struct tnode *nn;
	size_t nc;

	if (t->n_node + k <= t->cap)
		return 0;
	nc = (t->n_node + k) * 2;
	if ((nn = realloc(t->node, nc * sizeof(*nn))) == NULL)
		return -1;
	t->node = nn;
	t->cap = nc;
	return 0;
}

static int
grid_side(size_t nv, int dim)
{
	size_t n = 1;
	int g = 1, d;

	for (;;) {
		for (n = 1, d = 0; d < dim; d++)
			n *= (size_t)g;
		if (n == nv)
			return g;
		if (n > nv || g > 1 << 20)
			return -1;
		g *= 2;
	}
}

/* Parse the node at shape[*at] into slot; *v counts values. */
static int
parse_node(struct tree *t, const char *shape, size_t *at, size_t slot,
    size_t *v, int depth)
{
	size_t nv = 0, k, first;
	int nk = 1 << t->dim, g;

	if (depth > TR_TREE_MAX_DEPTH || shape[*at] != '{')
		return -1;
	(*at)++;
	if (shape[*at] == '{') {
		if (grow(t, (size_t)nk) < 0)
			return -1;
		first = t->n_node;
		t->n_node += (size_t)nk;
		t->node[slot].leaf = 0;
		t->node[slot].first = first;
		for (k = 0; k < (size_t)nk; k++)
			if (parse_node(t, shape, at, first + k, v,
			    depth + 1) < 0)
				return -1;
		if (shape[*at] != '}')
			return -1;
		(*at)++;
		return 0;
	}
	t->node[slot].leaf = 1;
	t->node[slot].first = *v;
	while (shape[*at] == '#') {
		nv++;
		(*at)++;
	}
	if (shape[*at] != '}' || (g = grid_side(nv, t->dim)) < 0)
		return -1;
	(*at)++;
	t->node[slot].n = nv;
	t->node[slot].g = g;
	*v += nv;
	return 0;
}

static double
lookup(const struct tree *t, const double *x0)
{
	double x[4], lo[4], hi[4];
	const struct tnode *n = &t->node[0];
	size_t idx;
	int d, k;

	for (d = 0; d < t->dim; d++) {
		x[d] = x0[d] < 0 ? 0 : x0[d] >= 1 ? 1 - 1e-12 : x0[d];
		lo[d] = 0;
		hi[d] = 1;
	}
	while (!n->leaf) {
		for (k = 0, d = 0; d < t->dim; d++) {
			double mid = (lo[d] + hi[d]) / 2;

			if (x[d] >= mid) {
				k |= 1 << d;
				lo[d] = mid;
			} else {
				hi[d] = mid;
			}
		}
		n = &t->node[n->first + (size_t)k];
	}
	for (idx = 0, d = 0; d < t->dim; d++) {
		int j = (int)((x[d] - lo[d]) / (hi[d] - lo[d]) * n->g);

		j = j < 0 ? 0 : j >= n->g ? n->g - 1 : j;
		idx = idx * (size_t)n->g + (size_t)j;
	}
	return t->value[n->first + idx];
}

/* Shirley-Chiu: the unit disk onto the unit square. */
static void
sc(double x, double y, double *u, double *v)
{
	double r = sqrt(x * x + y * y), psi = atan2(y, x), a, b, q = TR_NUM_PI / 4;

	if (r > 1)
		r = 1;
	if (psi < -q)
		psi += 2 * TR_NUM_PI;
	if (psi < q) {
		a = r;
		b = psi * a / q;
	} else if (psi < 3 * q) {
		b = r;
		a = -(psi - TR_NUM_PI / 2) * b / q;
	} else if (psi < 5 * q) {
		a = -r;
		b = (psi - TR_NUM_PI) * a / q;
	} else {
		b = -r;
		a = -(psi - 3 * TR_NUM_PI / 2) * b / q;
	}
	*u = (a + 1) / 2;
	*v = (b + 1) / 2;
}

double
tr_tree_eval(const void *tp, double ix, double iy, double ox, double oy)
{
	const struct tree *t = tp;
	double x[4];

	if (t->dim == 4) {
		sc(-ix, -iy, &x[0], &x[1]);
		sc(ox, oy, &x[2], &x[3]);
	} else {
		double a = -atan2(-iy, -ix), c = cos(a), s = sin(a);

		if (ix == 0 && iy == 0)
			c = 1, s = 0;
		/* Radiance's bsdf_t.c: (.5 - FTINY), FTINY = 1e-6, so that
		 * normal incidence looks up the lower half, x0 < 0.5 */
		x[0] = (0.5 - 1e-6) - 0.5 * sqrt(ix * ix + iy * iy);
		sc(c * ox - s * oy, s * ox + c * oy, &x[1], &x[2]);
	}
	return lookup(t, x);
}

/* The integral over x1..x(dim-1) of node n (the cube [lo, lo + s) in
 * x0) at x0. */
static double
node_integral(const struct tree *t, const struct tnode *n, double lo,
    double s, double x0)
{
	double sum = 0, h;
	size_t i, per, k;
	int j, d;

	if (!n->leaf) {
		int up = x0 >= lo + s / 2;

		for (k = 0; k < (size_t)1 << t->dim; k++)
			if ((int)(k & 1) == up)
				sum += node_integral(t, &t->node[n->first + k],
				    lo + (up ? s / 2 : 0), s / 2, x0);
		return sum;
	}
	j = (int)((x0 - lo) / s * n->g);
	j = j < 0 ? 0 : j >= n->g ? n->g - 1 : j;
	for (per = 1, d = 1; d < t->dim; d++)
		per *= (size_t)n->g;
	for (i = 0; i < per; i++)
		sum += t->value[n->first + (size_t)j * per + i];
	h = s / n->g;
	for (d = 1; d < t->dim; d++)
		sum *= h;
	return sum;
}

double
tr_tree_slice_integral(const void *tp, double x0)
{
	const struct tree *t = tp;

	x0 = x0 < 0 ? 0 : x0 >= 1 ? 1 - 1e-12 : x0;
	return node_integral(t, &t->node[0], 0, 1, x0);
}

void *
tr_tree_open(const struct tr_bsdf_block *db, struct tr_err *err)
{
	struct tree *t;
	size_t at = 0, v = 0;

	if ((t = calloc(1, sizeof(*t))) == NULL) {
		tr_err_set(err, TR_ENOMEM, "out of memory");
		return NULL;
	}
	t->dim = db->tree;
	t->value = db->value;
	if (db->tree_shape == NULL || (t->dim != 3 && t->dim != 4) ||
	    grow(t, 1) < 0) {
		tr_tree_close(t);
		tr_err_set(err, TR_EPARSE, "not a tensor tree");
		return NULL;
	}
	t->n_node = 1;
	if (parse_node(t, db->tree_shape, &at, 0, &v, 0) < 0 ||
	    db->tree_shape[at] != '\0' || v != db->n) {
		tr_tree_close(t);
		tr_err_set(err, TR_EPARSE, "the tensor tree's shape does not "
		    "hold its %zu values", db->n);
		return NULL;
	}
	return t;
}

void
tr_tree_close(void *tp)
{
	struct tree *t = tp;

	if (t == NULL)
		return;
	free(t->node);
	free(t);
}

int
tr_tree_klems(const struct tr_bsdf_block *db, const struct tr_klems_basis *kb,
    double *m, struct tr_err *err)
{
	struct tr_klems_patch pi, po;
	void *t;
	int n = kb->npatches, i, o, a, c;

	if ((t = tr_tree_open(db, err)) == NULL)
		return err->code;
	for (i = 0; i < n; i++) {
		double si, ix, iy;

		tr_klems_patch(kb, i, &pi);
		si = sin(pi.theta_deg * TR_NUM_D2R);
		ix = -si * cos(pi.phi_deg * TR_NUM_D2R);
		iy = -si * sin(pi.phi_deg * TR_NUM_D2R);
		for (o = 0; o < n; o++) {
			double c2lo, c2hi, sum = 0;

			tr_klems_patch(kb, o, &po);
			c2lo = cos(po.theta_hi_deg * TR_NUM_D2R);
			c2hi = cos(po.theta_lo_deg * TR_NUM_D2R);
			c2lo *= c2lo;
			c2hi *= c2hi;
			for (a = 0; a < SUB; a++) {
				double c2 = c2lo + (c2hi - c2lo) * (a + 0.5) /
				    SUB, so = sqrt(1 - c2);

				for (c = 0; c < SUB; c++) {
					double ph = (po.phi_lo_deg +
					    (po.phi_hi_deg - po.phi_lo_deg) *
					    (c + 0.5) / SUB) * TR_NUM_D2R;

					sum += tr_tree_eval(t, ix, iy,
					    so * cos(ph), so * sin(ph));
				}
			}
			m[(size_t)o * (size_t)n + (size_t)i] = sum /
			    (SUB * SUB);
		}
	}
	tr_tree_close(t);
	return 0;
}
