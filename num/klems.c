/* klems.c - the Klems bases. */
#include <math.h>
#include <strings.h>

#include "num/angle.h"
#include "num/klems.h"


static const struct tr_klems_basis full = {
	"LBNL/Klems Full", 9, 145, {
		{ 0, 0, 5, 1 }, { 10, 5, 15, 8 }, { 20, 15, 25, 16 },
		{ 30, 25, 35, 20 }, { 40, 35, 45, 24 }, { 50, 45, 55, 24 },
		{ 60, 55, 65, 24 }, { 70, 65, 75, 16 }, { 82.5, 75, 90, 12 }
	}
};

static const struct tr_klems_basis half = {
	"LBNL/Klems Half", 7, 77, {
		{ 0, 0, 6.5, 1 }, { 13, 6.5, 19.5, 8 }, { 26, 19.5, 32.5, 12 },
		{ 39, 32.5, 45.5, 16 }, { 52, 45.5, 58.5, 20 },
		{ 65, 58.5, 71.5, 12 }, { 80.75, 71.5, 90, 8 }
	}
};

static const struct tr_klems_basis quarter = {
	"LBNL/Klems Quarter", 5, 41, {
		{ 0, 0, 9, 1 }, { 18, 9, 27, 8 }, { 36, 27, 45, 12 },
		{ 54, 45, 63, 12 }, { 76.5, 63, 90, 8 }
	}
};

const struct tr_klems_basis *
tr_klems_full(void)
{
	return &full;
}

const struct tr_klems_basis *
tr_klems_half(void)
{
	return &half;
}

const struct tr_klems_basis *
tr_klems_quarter(void)
{
	return &quarter;
}

const struct tr_klems_basis *
tr_klems_find(const char *name)
{
	if (strcasecmp(name, full.name) == 0)
		return &full;
	if (strcasecmp(name, half.name) == 0)
		return &half;
	if (strcasecmp(name, quarter.name) == 0)
		return &quarter;
	return NULL;
}

int
tr_klems_patch(const struct tr_klems_basis *b, int p,
    struct tr_klems_patch *out)
{
	int i, first = 0;

	if (p < 0 || p >= b->npatches)
		return -1;
	for (i = 0; i < b->nbands; i++) {
		const struct tr_klems_band *bd = &b->band[i];

		if (p < first + bd->nphi) {
			double dphi = 360.0 / bd->nphi;
			double c1 = cos(bd->lo_deg * TR_NUM_D2R);
			double c2 = cos(bd->hi_deg * TR_NUM_D2R);

			out->band = i;
			out->k = p - first;
			out->theta_lo_deg = bd->lo_deg;
			out->theta_hi_deg = bd->hi_deg;
			out->theta_deg = bd->theta_deg;
			out->phi_deg = out->k * dphi;
			out->phi_lo_deg = out->phi_deg - dphi / 2;
			out->phi_hi_deg = out->phi_deg + dphi / 2;
			if (bd->nphi == 1) {
				out->phi_lo_deg = 0;
				out->phi_hi_deg = 360;
			}
			out->lambda_sr = M_PI * (c1 * c1 - c2 * c2) / bd->nphi;
			return 0;
		}
		first += bd->nphi;
	}
	return -1;
}

int
tr_klems_index(const struct tr_klems_basis *b, double theta_deg,
    double phi_deg)
{
	int i, first = 0, k;

	if (!(theta_deg >= 0 && theta_deg <= 90))
		return -1;
	for (i = 0; i < b->nbands; i++) {
		const struct tr_klems_band *bd = &b->band[i];

		if (theta_deg < bd->hi_deg || i == b->nbands - 1) {
			double ph = fmod(phi_deg, 360.0);

			if (ph < 0)
				ph += 360.0;
			k = (int)floor(ph * bd->nphi / 360.0 + 0.5);
			if (k >= bd->nphi)
				k = 0;
			return first + k;
		}
		first += bd->nphi;
	}
	return -1;
}

double
tr_klems_lambda(const struct tr_klems_basis *b, int p)
{
	struct tr_klems_patch pt;

	return tr_klems_patch(b, p, &pt) == 0 ? pt.lambda_sr : 0;
}
