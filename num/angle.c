/* angle.c - azimuths and directions on the unit sphere. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "num/angle.h"

double
tr_num_wrap360(double phi_deg)
{
	double p;

	if (phi_deg > 0 && phi_deg < 360.0)
		return phi_deg;		/* what fmod would give, faster */
	p = fmod(phi_deg, 360.0);

	if (p < 0)
		p += 360.0;
	if (p >= 360.0 || p == 0)	/* rounding up to 360; -0 */
		p = 0;
	return p;
}

double
tr_num_phi_diff(double a_deg, double b_deg)
{
	double d = fmod(a_deg - b_deg, 360.0);

	if (d <= -180)
		d += 360;
	else if (d > 180)
		d -= 360;
	return d;
}

double
tr_num_phi_dist(double a_deg, double b_deg)
{
	double d = tr_num_wrap360(a_deg - b_deg);

	return d > 180.0 ? 360.0 - d : d;
}

void
tr_num_dir(double theta_deg, double phi_deg, double v[3])
{
	double t = theta_deg * TR_NUM_D2R, p = phi_deg * TR_NUM_D2R;

	v[0] = sin(t) * cos(p);
	v[1] = sin(t) * sin(p);
	v[2] = cos(t);
}

double
tr_num_angle(const double a[3], const double b[3])
{
	double c[3];

	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
	return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
	    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

int
tr_num_dirkey_cmp(const void *pa, const void *pb)
{
	const struct tr_num_dirkey *a = pa, *b = pb;

	if (a->theta_deg != b->theta_deg)
		return a->theta_deg < b->theta_deg ? -1 : 1;
	if (a->phi_deg != b->phi_deg)
		return a->phi_deg < b->phi_deg ? -1 : 1;
	return a->index < b->index ? -1 : a->index > b->index;
}

/* a < b in the order of tr_num_dirkey_cmp */
static int
key_lt(const struct tr_num_dirkey *a, const struct tr_num_dirkey *b)
{
	if (a->theta_deg != b->theta_deg)
		return a->theta_deg < b->theta_deg;
	if (a->phi_deg != b->phi_deg)
		return a->phi_deg < b->phi_deg;
	return a->index < b->index;
}

int
tr_num_dirkey_sort(struct tr_num_dirkey *keys, size_t n)
{
	struct tr_num_dirkey *tmp, *src, *dst, *t;
	size_t *run, nrun = 0, i, j, r;

	if (n < 2)
		return 0;
	tmp = malloc(n * sizeof(*tmp));
	run = malloc((n + 1) * sizeof(*run));
	if (tmp == NULL || run == NULL) {
		free(tmp);
		free(run);
		qsort(keys, n, sizeof(*keys), tr_num_dirkey_cmp);
		return -1;
	}
	/* runs: strictly rising, or strictly falling (then reversed; the
	 * order is total, so no two keys are equal) */
	for (i = 0; i < n; i = j) {
		run[nrun++] = i;
		j = i + 1;
		if (j < n && key_lt(&keys[j], &keys[i])) {
			while (j < n && key_lt(&keys[j], &keys[j - 1]))
				j++;
			for (r = 0; r < (j - i) / 2; r++) {
				struct tr_num_dirkey x = keys[i + r];

				keys[i + r] = keys[j - 1 - r];
				keys[j - 1 - r] = x;
			}
		} else
			while (j < n && key_lt(&keys[j - 1], &keys[j]))
				j++;
	}
	run[nrun] = n;
	src = keys;
	dst = tmp;
	while (nrun > 1) {
		size_t m = 0;

		for (r = 0; r + 1 < nrun; r += 2) {
			size_t a = run[r], am = run[r + 1], b = am;
			size_t bm = run[r + 2], o = a;

			while (a < am && b < bm)
				dst[o++] = key_lt(&src[b], &src[a]) ? src[b++] :
				    src[a++];
			while (a < am)
				dst[o++] = src[a++];
			while (b < bm)
				dst[o++] = src[b++];
			run[m++] = run[r];
		}
		if (r < nrun) {		/* an odd run left: copied over */
			memcpy(dst + run[r], src + run[r],
			    (run[r + 1] - run[r]) * sizeof(*src));
			run[m++] = run[r];
		}
		run[m] = n;
		nrun = m;
		t = src;
		src = dst;
		dst = t;
	}
	if (src != keys)
		memcpy(keys, src, n * sizeof(*keys));
	free(tmp);
	free(run);
	return 0;
}
