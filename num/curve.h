/* curve.h - a curve of (theta, value) points: interpolation under the
 * T_dd model and its sin(2 theta) integral (docs/qa.md;
 * goniophotometry.md section 4). */
#ifndef TR_NUM_CURVE_H
#define TR_NUM_CURVE_H

#include <stddef.h>

/* Piecewise-linear interpolation of the curve (theta_deg[k], value[k]),
 * theta strictly increasing, at theta.  Outside [theta_0, theta_n-1] the
 * result is NaN, unless tdd_model is nonzero: then the curve is flat below
 * its first angle and falls linearly to 0 at 90 degrees after its last
 * (a measured 90-degree point wins).  NaN for n == 0. */
double	tr_num_interp(const double *theta_deg, const double *value, size_t n,
	    double theta, int tdd_model);

/* T_dd = integral_0^90 T(theta) sin(2 theta) dtheta of the curve under the
 * T_dd model of tr_num_interp, integrated exactly segment by segment
 * (docs/qa.md; goniophotometry.md section 4).  NaN when n == 0 or theta
 * is not strictly increasing within 0..90. */
double	tr_num_tdd(const double *theta_deg, const double *value, size_t n);

#endif
