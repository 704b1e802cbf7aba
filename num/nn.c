/* nn.c - nearest sample direction on the hemisphere: unit vectors in a
 * grid of cubic buckets, searched in growing shells of buckets until no
 * unvisited bucket can hold anything nearer.  Used by the nearest-sample
 * quadrature and evaluation of irregular point sets (docs/qa.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "num/angle.h"
#include "num/num_int.h"
#include "num/quad.h"

#define G_MAX	64			/* buckets per unit of x and y / 2 */

static int
bucket_axis(double x, double lo, double s, int g)
{
	double t = (x - lo) / s;
	int i;

	/* Truncation is floor where it matters: below 0 both clamp to 0. */
	if (!(t > 0))
		return 0;
	if (t >= g)
		return g - 1;
	i = (int)t;
	return i >= g ? g - 1 : i;
}

static size_t
bucket_of(const struct tr_num_nn *nn, const double v[3])
{
	int ix = bucket_axis(v[0], -1.0, nn->s, nn->g);
	int iy = bucket_axis(v[1], -1.0, nn->s, nn->g);
	int iz = bucket_axis(v[2], 0.0, nn->s, nn->gz);

	return ((size_t)iz * (size_t)nn->g + (size_t)iy) * (size_t)nn->g +
	    (size_t)ix;
}

int
tr_num_nn_build(struct tr_num_nn *nn, const struct tr_incidence *inc,
    struct tr_err *err)
{
	size_t i, nb, *fill = NULL;
	double s;
	int g;

	memset(nn, 0, sizeof(*nn));
	nn->n = inc->n;
	/* About four samples per occupied bucket: the hemisphere has area
	 * 2 pi, crossed by about 2 pi / s^2 buckets. */
	s = inc->n > 0 ? sqrt(8.0 * TR_NUM_PI / (double)inc->n) : 2.0;
	g = (int)ceil(2.0 / s);
	if (g < 2)
		g = 2;
	if (g > G_MAX)
		g = G_MAX;
	g += g & 1;
	nn->g = g;
	nn->gz = g / 2;
	nn->s = 2.0 / g;
	nb = (size_t)g * (size_t)g * (size_t)nn->gz;
	nn->xyz = malloc(3 * (inc->n ? inc->n : 1) * sizeof(double));
	nn->idx = malloc((inc->n ? inc->n : 1) * sizeof(size_t));
	nn->start = calloc(nb + 1, sizeof(size_t));
	fill = calloc(nb, sizeof(size_t));
	if (nn->xyz == NULL || nn->idx == NULL || nn->start == NULL ||
	    fill == NULL) {
		free(fill);
		tr_num_nn_release(nn);
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	for (i = 0; i < inc->n; i++) {
		tr_num_dir(inc->theta_deg[i], inc->phi_deg[i], nn->xyz + 3 * i);
		nn->start[bucket_of(nn, nn->xyz + 3 * i) + 1]++;
	}
	for (i = 0; i < nb; i++)
		nn->start[i + 1] += nn->start[i];
	for (i = 0; i < inc->n; i++) {
		size_t b = bucket_of(nn, nn->xyz + 3 * i);

		nn->idx[nn->start[b] + fill[b]++] = i;
	}
	free(fill);
	return 0;
}

void
tr_num_nn_release(struct tr_num_nn *nn)
{
	if (nn == NULL)
		return;
	free(nn->xyz);
	free(nn->idx);
	free(nn->start);
	memset(nn, 0, sizeof(*nn));
}

static void
scan_bucket(const struct tr_num_nn *nn, size_t b, const double v[3],
    double *best2, size_t *best)
{
	size_t k;

	for (k = nn->start[b]; k < nn->start[b + 1]; k++) {
		const double *p = nn->xyz + 3 * nn->idx[k];
		double dx = p[0] - v[0], dy = p[1] - v[1], dz = p[2] - v[2];
		double d2 = dx * dx + dy * dy + dz * dz;

		if (d2 < *best2) {
			*best2 = d2;
			*best = nn->idx[k];
		}
	}
}

/* Lower bound of the distance along one axis from x to bucket k of g
 * (buckets of side s from lo; the first and last reach to infinity, as
 * bucket_axis clamps into them). */
static double
axis_gap(double x, double lo, double s, int k, int g)
{
	double a = lo + k * s, b = a + s;

	if (k > 0 && x < a)
		return a - x;
	if (k < g - 1 && x > b)
		return x - b;
	return 0;
}

/* Distance along one axis from x to the outside of buckets c - r .. c + r
 * of g, or INFINITY on a side where the block reaches the last bucket. */
static double
axis_reach(double x, double lo, double s, int c, int r, int g)
{
	double d = INFINITY;

	if (c - r > 0)
		d = x - (lo + (c - r) * s);
	if (c + r < g - 1 && lo + (c + r + 1) * s - x < d)
		d = lo + (c + r + 1) * s - x;
	return d;
}

/* The nearest sample: the smallest squared distance, the first found in
 * the order of the shells (then z, y, x, then bucket order) among equal
 * ones.  Two shortcuts leave that answer unchanged: a bucket that cannot
 * hold a sample as near as the best so far is not scanned (none of its
 * samples could replace the best, nor tie with it), and the search stops
 * as soon as nothing outside the buckets searched can be as near.  The
 * margins (NEAR_SLACK) absorb the rounding of the bounds. */
#define NEAR_SLACK	1e-9

/* ub2: no sample is nearer than sqrt(ub2) (INFINITY when unknown). */
static size_t
find(const struct tr_num_nn *nn, const double v[3], double max_rad,
    double ub2, double *ang)
{
	double max_chord, best2 = INFINITY, cut;
	size_t best = TR_NUM_NONE;
	int cx, cy, cz, r, rmax, x, y, z;

	if (nn->n == 0)
		return TR_NUM_NONE;
	max_chord = max_rad >= TR_NUM_PI ? 2.0 : 2.0 * sin(max_rad / 2.0);
	cx = bucket_axis(v[0], -1.0, nn->s, nn->g);
	cy = bucket_axis(v[1], -1.0, nn->s, nn->g);
	cz = bucket_axis(v[2], 0.0, nn->s, nn->gz);
	rmax = nn->g;
	/* Shells 0 and 1 (where nearly every search ends), with the axis
	 * gaps of the three rows, columns and layers worked out once. */
	{
		double g3x[3], g3y[3], g3z[3], reach;
		int k;

		for (k = 0; k < 3; k++) {
			g3x[k] = axis_gap(v[0], -1.0, nn->s, cx + k - 1, nn->g);
			g3y[k] = axis_gap(v[1], -1.0, nn->s, cy + k - 1, nn->g);
			g3z[k] = axis_gap(v[2], 0.0, nn->s, cz + k - 1, nn->gz);
			g3x[k] *= g3x[k];
			g3y[k] *= g3y[k];
			g3z[k] *= g3z[k];
		}
		scan_bucket(nn, ((size_t)cz * (size_t)nn->g + (size_t)cy) *
		    (size_t)nn->g + (size_t)cx, v, &best2, &best);
		r = 0;
		if (!(best != TR_NUM_NONE && sqrt(best2) <= 0) &&
		    !(0 > max_chord)) {
			reach = axis_reach(v[0], -1.0, nn->s, cx, 0, nn->g);
			if (axis_reach(v[1], -1.0, nn->s, cy, 0, nn->g) < reach)
				reach = axis_reach(v[1], -1.0, nn->s, cy, 0,
				    nn->g);
			if (axis_reach(v[2], 0.0, nn->s, cz, 0, nn->gz) < reach)
				reach = axis_reach(v[2], 0.0, nn->s, cz, 0,
				    nn->gz);
			if (!(best != TR_NUM_NONE && reach > sqrt(best2 < ub2 ?
			    best2 : ub2) + NEAR_SLACK))
				r = 1;
		}
		if (r == 1) {
			for (z = cz - 1; z <= cz + 1; z++) {
				if (z < 0 || z >= nn->gz)
					continue;
				cut = (best2 < ub2 ? best2 : ub2) *
				    (1 + NEAR_SLACK);
				if (g3z[z - cz + 1] > cut)
					continue;
				for (y = cy - 1; y <= cy + 1; y++) {
					double dy;

					if (y < 0 || y >= nn->g)
						continue;
					dy = g3z[z - cz + 1] + g3y[y - cy + 1];
					if (dy > cut)
						continue;
					for (x = cx - 1; x <= cx + 1; x++) {
						size_t b;

						if (x < 0 || x >= nn->g ||
						    (x == cx && y == cy &&
						    z == cz))
							continue;
						b = ((size_t)z * (size_t)nn->g +
						    (size_t)y) * (size_t)nn->g +
						    (size_t)x;
						if (nn->start[b] ==
						    nn->start[b + 1] ||
						    dy + g3x[x - cx + 1] > cut)
							continue;
						scan_bucket(nn, b, v, &best2,
						    &best);
						if (best2 * (1 + NEAR_SLACK) <
						    cut)
							cut = best2 *
							    (1 + NEAR_SLACK);
					}
				}
			}
			r = 2;
			if ((best != TR_NUM_NONE && sqrt(best2) <= nn->s) ||
			    nn->s > max_chord)
				r = rmax + 1;
			else {
				reach = axis_reach(v[0], -1.0, nn->s, cx, 1,
				    nn->g);
				if (axis_reach(v[1], -1.0, nn->s, cy, 1, nn->g) <
				    reach)
					reach = axis_reach(v[1], -1.0, nn->s,
					    cy, 1, nn->g);
				if (axis_reach(v[2], 0.0, nn->s, cz, 1, nn->gz) <
				    reach)
					reach = axis_reach(v[2], 0.0, nn->s,
					    cz, 1, nn->gz);
				if (best != TR_NUM_NONE && reach > sqrt(best2 <
				    ub2 ? best2 : ub2) + NEAR_SLACK)
					r = rmax + 1;
			}
		} else
			r = rmax + 1;
	}
	for (; r <= rmax; r++) {
		double reach;

		for (z = cz - r; z <= cz + r; z++) {
			double dz;

			if (z < 0 || z >= nn->gz)
				continue;
			dz = axis_gap(v[2], 0.0, nn->s, z, nn->gz);
			dz *= dz;
			cut = (best2 < ub2 ? best2 : ub2) * (1 + NEAR_SLACK);
			if (dz > cut)
				continue;
			for (y = cy - r; y <= cy + r; y++) {
				double dy;
				int step;

				if (y < 0 || y >= nn->g)
					continue;
				dy = axis_gap(v[1], -1.0, nn->s, y, nn->g);
				dy = dz + dy * dy;
				if (dy > cut)
					continue;
				/* Inside the shell only its two ends. */
				step = r > 0 && abs(y - cy) < r &&
				    abs(z - cz) < r ? 2 * r : 1;
				for (x = cx - r; x <= cx + r; x += step) {
					double dx;
					size_t b;

					if (x < 0 || x >= nn->g)
						continue;
					b = ((size_t)z * (size_t)nn->g +
					    (size_t)y) * (size_t)nn->g +
					    (size_t)x;
					if (nn->start[b] == nn->start[b + 1])
						continue;
					dx = axis_gap(v[0], -1.0, nn->s, x,
					    nn->g);
					if (dy + dx * dx > cut)
						continue;
					scan_bucket(nn, b, v, &best2, &best);
					if (best2 * (1 + NEAR_SLACK) < cut)
						cut = best2 * (1 + NEAR_SLACK);
				}
			}
		}
		/* Buckets of shell r + 1 are at least r * s away. */
		if (best != TR_NUM_NONE && sqrt(best2) <= r * nn->s)
			break;
		if (r * nn->s > max_chord)
			break;
		/* Nothing beyond the block searched is as near as best. */
		reach = axis_reach(v[0], -1.0, nn->s, cx, r, nn->g);
		if (axis_reach(v[1], -1.0, nn->s, cy, r, nn->g) < reach)
			reach = axis_reach(v[1], -1.0, nn->s, cy, r, nn->g);
		if (axis_reach(v[2], 0.0, nn->s, cz, r, nn->gz) < reach)
			reach = axis_reach(v[2], 0.0, nn->s, cz, r, nn->gz);
		if (best != TR_NUM_NONE && reach > sqrt(best2 < ub2 ? best2 :
		    ub2) + NEAR_SLACK)
			break;
	}
	if (best == TR_NUM_NONE || sqrt(best2) > max_chord)
		return TR_NUM_NONE;
	if (ang != NULL)
		*ang = 2.0 * asin(fmin(1.0, sqrt(best2) / 2.0));
	return best;
}

size_t
tr_num_nn_find(const struct tr_num_nn *nn, const double v[3],
    double max_rad, double *ang)
{
	return find(nn, v, max_rad, INFINITY, ang);
}

size_t
tr_num_nn_find_near(const struct tr_num_nn *nn, const double v[3],
    double max_rad, size_t guess, double *ang)
{
	double ub2 = INFINITY;

	if (guess < nn->n) {
		const double *p = nn->xyz + 3 * guess;
		double dx = p[0] - v[0], dy = p[1] - v[1], dz = p[2] - v[2];

		ub2 = dx * dx + dy * dy + dz * dz;
	}
	return find(nn, v, max_rad, ub2, ang);
}
