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
	int i = (int)floor((x - lo) / s);

	return i < 0 ? 0 : i >= g ? g - 1 : i;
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

size_t
tr_num_nn_find(const struct tr_num_nn *nn, const double v[3],
    double max_rad, double *ang)
{
	double max_chord, best2 = INFINITY;
	size_t best = TR_NUM_NONE;
	int cx, cy, cz, r, rmax, x, y, z;

	if (nn->n == 0)
		return TR_NUM_NONE;
	max_chord = max_rad >= TR_NUM_PI ? 2.0 : 2.0 * sin(max_rad / 2.0);
	cx = bucket_axis(v[0], -1.0, nn->s, nn->g);
	cy = bucket_axis(v[1], -1.0, nn->s, nn->g);
	cz = bucket_axis(v[2], 0.0, nn->s, nn->gz);
	rmax = nn->g;
	for (r = 0; r <= rmax; r++) {
		for (z = cz - r; z <= cz + r; z++) {
			if (z < 0 || z >= nn->gz)
				continue;
			for (y = cy - r; y <= cy + r; y++) {
				if (y < 0 || y >= nn->g)
					continue;
				for (x = cx - r; x <= cx + r; x++) {
					if (x < 0 || x >= nn->g)
						continue;
					if (abs(x - cx) < r &&
					    abs(y - cy) < r && abs(z - cz) < r)
						continue;	/* inside */
					scan_bucket(nn, ((size_t)z *
					    (size_t)nn->g + (size_t)y) *
					    (size_t)nn->g + (size_t)x, v,
					    &best2, &best);
				}
			}
		}
		/* Buckets of shell r + 1 are at least r * s away. */
		if (best != TR_NUM_NONE && sqrt(best2) <= r * nn->s)
			break;
		if (r * nn->s > max_chord)
			break;
	}
	if (best == TR_NUM_NONE || sqrt(best2) > max_chord)
		return TR_NUM_NONE;
	if (ang != NULL)
		*ang = 2.0 * asin(fmin(1.0, sqrt(best2) / 2.0));
	return best;
}
