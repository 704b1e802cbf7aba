/* harmonic.h - azimuthal harmonics of samples scattered over a band of
 * theta, by linear least squares: works on any sampling (regular rings,
 * spirals, arbitrary points), where a ring's discrete Fourier transform
 * needs equally spaced azimuths (docs/qa.md, noise-floor). */
#ifndef TR_NUM_HARMONIC_H
#define TR_NUM_HARMONIC_H

#include <stddef.h>

#include "common/err.h"

#define TR_NUM_HARM_MAX	40		/* highest harmonic that can be fitted */

/* The fit of one band:
 *
 *   f(theta, phi) ~ sum_{m=0..m_max} (a_m + a'_m t) cos(m phi)
 *                                  + (b_m + b'_m t) sin(m phi),
 *   t = (theta - theta_c) / 1 degree, theta_c the samples' mean theta,
 *
 * with b_0 = b'_0 = 0.  The t terms (radial) absorb a change of f across
 * the band, which on a spiral, whose theta grows with phi, would
 * otherwise read as azimuthal structure; they are fitted only when the
 * band has at least twice as many samples as unknowns and the system
 * stays well conditioned, else the fit is constant in theta (so on a
 * single regular ring of n >= 2 m_max + 1 samples it is the ring's
 * discrete Fourier transform).  a[m], b[m] are the coefficients at
 * theta_c; amplitude of harmonic m is hypot(a[m], b[m]). */
struct tr_num_harm {
	int	m_max;
	int	radial;			/* 1 when the t terms were fitted */
	size_t	n;			/* samples used */
	double	theta_c_deg;
	double	max_gap_deg;		/* largest azimuthal gap of the band */
	double	rms;			/* residual root mean square */
	double	a[TR_NUM_HARM_MAX + 1], b[TR_NUM_HARM_MAX + 1];
};

/* Fit harmonics 0..m_max to the n samples idx[k] of (theta_deg, phi_deg,
 * value) (idx NULL: samples 0..n-1) into *out.  Returns 0 when fitted; 1
 * when the samples cannot determine the harmonics: fewer than 2 m_max + 1
 * samples, an azimuthal gap wider than 360 / (2 m_max + 1) degrees (the
 * spacing of the smallest regular ring that resolves m_max), or an
 * ill-conditioned system (a basis column within 1e-9 of the span of the
 * others); TR_ERANGE for m_max outside 0..TR_NUM_HARM_MAX or a
 * non-finite sample; TR_ENOMEM. */
int	tr_num_harm_fit(const double *theta_deg, const double *phi_deg,
	    const double *value, const size_t *idx, size_t n, int m_max,
	    struct tr_num_harm *out, struct tr_err *err);

#endif
