/* angle.h - degrees and radians, azimuths, directions on the unit
 * sphere (docs/conventions.md: theta from the surface normal, phi
 * counter-clockwise from the x axis, degrees). */
#ifndef TR_NUM_ANGLE_H
#define TR_NUM_ANGLE_H

#include <stddef.h>

#define TR_NUM_PI	3.14159265358979323846
#define TR_NUM_D2R	(TR_NUM_PI / 180.0)	/* radians per degree */

double	tr_num_wrap360(double phi_deg);		/* into [0, 360), -0 as 0 */
double	tr_num_phi_dist(double a_deg, double b_deg);	/* 0..180 */
double	tr_num_phi_diff(double a_deg, double b_deg);	/* a - b in (-180, 180] */
/* The unit vector of direction (theta, phi). */
void	tr_num_dir(double theta_deg, double phi_deg, double v[3]);
double	tr_num_angle(const double a[3], const double b[3]);	/* radians */

/* A direction and the index it came from.  tr_num_dirkey_cmp orders
 * them by theta, then phi, then index (for qsort): into rings of equal
 * theta, each by azimuth. */
struct tr_num_dirkey {
	double	theta_deg, phi_deg;
	size_t	index;
};
int	tr_num_dirkey_cmp(const void *a, const void *b);
/* Sort keys[0..n-1] by tr_num_dirkey_cmp: the one order qsort gives (the
 * comparison is total), found faster when the keys come in runs, as the
 * rings of a measurement file do (each run, rising or falling, found in
 * one pass, then runs merged pairwise).  Returns 0, or -1 when out of
 * memory (keys then sorted by qsort). */
int	tr_num_dirkey_sort(struct tr_num_dirkey *keys, size_t n);

#endif
