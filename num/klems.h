/* klems.h - the Klems angle bases (LBNL/Klems Full, Half, Quarter):
 * patch geometry, numbering and projected solid angles, as WINDOW and
 * Radiance define them (shared/formats/bsdf-xml.md section 3).  Used by
 * the BSDF XML reader and writer. */
#ifndef TR_NUM_KLEMS_H
#define TR_NUM_KLEMS_H

#include <stddef.h>

#define TR_KLEMS_MAX_BANDS	9

struct tr_klems_band {
	double	theta_deg;		/* centre (0 for the polar cap) */
	double	lo_deg, hi_deg;
	int	nphi;
};

struct tr_klems_basis {
	const char	*name;		/* "LBNL/Klems Full" */
	int		 nbands;
	int		 npatches;
	struct tr_klems_band band[TR_KLEMS_MAX_BANDS];
};

/* The basis called name (case-insensitive), or NULL. */
const struct tr_klems_basis *tr_klems_find(const char *name);
/* The three standard bases. */
const struct tr_klems_basis *tr_klems_full(void);
const struct tr_klems_basis *tr_klems_half(void);
const struct tr_klems_basis *tr_klems_quarter(void);

/* Patch geometry of global index p (0 <= p < npatches): band bounds and
 * the patch's azimuth range [phi_lo, phi_hi), with phi_lo negative for
 * patch 0 of a band (it straddles phi = 0), and its centre.  Returns 0,
 * or -1 when p is out of range. */
struct tr_klems_patch {
	int	band, k;
	double	theta_lo_deg, theta_hi_deg;
	double	phi_lo_deg, phi_hi_deg;
	double	theta_deg, phi_deg;	/* centre */
	double	lambda_sr;		/* projected solid angle */
};
int	tr_klems_patch(const struct tr_klems_basis *b, int p,
	    struct tr_klems_patch *out);

/* Index of the patch holding direction (theta, phi), degrees, or -1 for
 * theta outside [0, 90]. */
int	tr_klems_index(const struct tr_klems_basis *b, double theta_deg,
	    double phi_deg);

/* Projected solid angle of patch p, sr (0 when out of range). */
double	tr_klems_lambda(const struct tr_klems_basis *b, int p);

#endif
