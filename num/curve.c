/* curve.c - the sphere-curve interpolation and the T_dd scheme. */
#include <math.h>

#include "num/angle.h"
#include "num/curve.h"

/* The curve's nodes under the T_dd model: k = 0 .. n-1 measured, then
 * (90, 0) unless the last is at 90; below the first a flat line. */
double
tr_num_interp(const double *theta_deg, const double *value, size_t n,
    double theta, int tdd_model)
{
	size_t lo, hi;
	double t;

	if (n == 0 || !isfinite(theta))
		return NAN;
	if (theta < theta_deg[0])
		return tdd_model ? value[0] : NAN;
	if (theta > theta_deg[n - 1]) {
		double a = theta_deg[n - 1];

		if (!tdd_model || theta > 90)
			return NAN;
		return value[n - 1] * (90 - theta) / (90 - a);
	}
	lo = 0;
	hi = n - 1;
	while (hi - lo > 1) {		/* theta_deg[lo] <= theta <= [hi] */
		size_t mid = lo + (hi - lo) / 2;

		if (theta_deg[mid] <= theta)
			lo = mid;
		else
			hi = mid;
	}
	if (hi == lo)
		return value[lo];
	t = (theta - theta_deg[lo]) / (theta_deg[hi] - theta_deg[lo]);
	return value[lo] + t * (value[hi] - value[lo]);
}

/* integral_a^b T(theta) sin 2 theta, T linear from ta to tb (radians). */
static double
segment(double a, double b, double ta, double tb)
{
	double h = b - a, i0, i1;

	if (h <= 0)
		return 0;
	i0 = (cos(2 * a) - cos(2 * b)) / 2;
	i1 = -h * cos(2 * b) / 2 + (sin(2 * b) - sin(2 * a)) / 4;
	return ta * (i0 - i1 / h) + tb * i1 / h;
}

double
tr_num_tdd(const double *theta_deg, const double *value, size_t n)
{
	double sum = 0;
	size_t k;

	if (n == 0 || theta_deg[0] < 0 || theta_deg[n - 1] > 90)
		return NAN;
	for (k = 0; k < n; k++)
		if (!isfinite(theta_deg[k]) || !isfinite(value[k]) ||
		    (k > 0 && theta_deg[k] <= theta_deg[k - 1]))
			return NAN;
	/* Flat below the first angle: exact integral of a constant. */
	sum += value[0] * (1 - cos(2 * theta_deg[0] * TR_NUM_D2R)) / 2;
	for (k = 0; k + 1 < n; k++)
		sum += segment(theta_deg[k] * TR_NUM_D2R,
		    theta_deg[k + 1] * TR_NUM_D2R, value[k], value[k + 1]);
	if (theta_deg[n - 1] < 90)
		sum += segment(theta_deg[n - 1] * TR_NUM_D2R, TR_NUM_PI / 2,
		    value[n - 1], 0.0);
	return sum;
}
