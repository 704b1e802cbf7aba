/* angle.c - azimuths and directions on the unit sphere. */
#include <math.h>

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
