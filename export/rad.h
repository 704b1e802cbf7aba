/* rad.h - Radiance material exports (trans-normal, trans-diffuse,
 * transdata) and the model of what Radiance renders from them.
 *
 * The writers themselves are declared in export/formats_int.h.  This header
 * gives the "fidelity" of those exports: the directional-hemispherical
 * transmittance Radiance will actually render for the written arguments,
 * at every angle of the measured curve and under a uniform sky, next to
 * the measured values.  The writers print it in their header comment; the
 * JSON record writer calls tr_rad_fidelity() for the same numbers.
 *
 * The model of the renderer lives in this module only (rad.c), after
 * /work/shared/formats/radiance-materials.md sections 1.3, 1.6 and 3:
 * Radiance's normal.c (trans) and m_brdf.c (transdata), with the numbers
 * of section 1.6 measured with rtrace.  How the exports are derived and
 * why: docs/exports.md. */
#ifndef TR_EXPORT_RAD_H
#define TR_EXPORT_RAD_H

#include <stddef.h>

#include "common/err.h"
#include "export/export.h"

/* The roughness (A5) the default trans exports use to leave the Fresnel
 * branch of trans (A5 = 0 and A4 >= 0.018) when the product has no
 * specular transmission; see docs/exports.md. */
#define TR_RAD_ROUGHNESS	0.01

/* Written material reals are truncated (not rounded) to this many
 * decimals, as Reinhart & Andersen (2006) printed 0.435635. */
#define TR_RAD_DECIMALS		6

/* --- the renderer model ---------------------------------------------- */

/* Radiance's Fresnel approximation F(c) = exp(-5.85 c) - 0.00287989916
 * (normal.c), c the cosine of the angle from the normal. */
double	tr_rad_fresnel(double cos_theta);

/* K = integral_0^1 2 mu (1 - F(mu)) d mu = 0.945592..., the exit-side
 * loss of trans's Fresnel branch averaged over the hemisphere (closed
 * form). */
double	tr_rad_fresnel_k(void);

/* Nonzero when Radiance takes trans's Fresnel branch for the seven reals
 * a[0..6] (A1..A7): roughness A5 with A5^2 <= 1e-6 and A4 >= 0.018. */
int	tr_rad_trans_fresnel(const double a[7]);

/* The directional-hemispherical transmittance Radiance renders for a
 * trans material with reals a[0..6], grey (A1 is used), for light
 * incident at theta_deg (0..90), per radiance-materials.md 1.6:
 *   Fresnel branch:  C A6 (1 - A4) (1 - F(cos theta)) [A7 + (1 - A7) K]
 *   otherwise:       C A6 (1 - A4)
 * (C = A1).  Measured with rtrace for 7 0.40446 0.40446 0.40446 0.08 0
 * 0.435635 0: 0.1533 at 0 degrees, 0.1513 at 45, 0.1455 at 60, 0.1200 at
 * 75; with A5 = 0.05, 0.1621 at every angle. */
double	tr_rad_trans_rendered(const double a[7], double theta_deg);

/* The same under a uniform diffuse sky: C A6 (1 - A4) K in the Fresnel
 * branch, C A6 (1 - A4) otherwise. */
double	tr_rad_trans_rendered_sky(const double a[7]);

/* The transmittance Radiance renders for a transdata material with reals
 * r[0..5] (A1..A6), a one-dimensional data file (axis theta_deg[0..n-1],
 * strictly increasing, values value[]) indexed by the incidence angle,
 * and a function that returns the data value on the transmission side:
 * direct light at theta_deg gets C A5 (1 - A4) [(1 - A6) + A6 pi f],
 * f the data linearly interpolated at theta_deg (radiance-materials.md
 * 1.6 and 3.2; no Fresnel term).  NaN outside the axis. */
double	tr_rad_transdata_rendered(const double r[6], const double *theta_deg,
	    const double *value, size_t n, double theta_deg_in);

/* Indirect (ambient, sky) light through transdata: C A5 (1 - A4). */
double	tr_rad_transdata_rendered_sky(const double r[6]);

/* The directional-hemispherical reflectance Radiance renders for a trans
 * material (reals a[0..6]) for direct light incident at theta_deg, by
 * the reasoning of radiance-materials.md 1.1, 1.3 and 1.6 applied to
 * rspec and rdiff = (1 - rspec)(1 - A6):
 *   Fresnel branch:  A4 + F(cos theta)(1 - A4)
 *                    + C (1 - A4)(1 - A6)(1 - F(cos theta)) K
 *   otherwise:       A4 + C (1 - A4)(1 - A6)   (= Rs + Rd of 1.1)
 * the mirror part rspec at the incidence angle, the diffuse part with
 * the source side's 1 - F and the exit side's K, as for T. */
double	tr_rad_trans_reflected(const double a[7], double theta_deg);

/* The same under a uniform diffuse sky (ambient): the mirror ray sees
 * rspec at the view angle, the diffuse part rdiff, both averaged with
 * 2 mu d mu: A4 + (1 - A4)(1 - K) + C (1 - A4)(1 - A6) K in the Fresnel
 * branch, A4 + C (1 - A4)(1 - A6) otherwise. */
double	tr_rad_trans_reflected_sky(const double a[7]);

/* The reflectance Radiance renders for a transdata material (reals
 * r[0..5], data as for tr_rad_transdata_rendered) for direct light on
 * the viewer's side at theta_deg (radiance-materials.md 3.2):
 * C (1 - A4)(1 - A5) + A4 pi f, f the function's value on the viewer's
 * side: view_f, or when view_f is NaN the data value at theta_deg (the
 * function returns v on both sides, --classic).  The default export
 * writes view_f = C/pi (compensated: R = C - T_dd = Rd + Rs), or 1/pi
 * when it cannot compensate (R = Rd + Rs with the classic reals).  NaN
 * outside the axis when view_f is NaN. */
double	tr_rad_transdata_reflected(const double r[6], const double *theta_deg,
	    const double *value, size_t n, double theta_deg_in, double view_f);

/* Indirect (ambient, sky) light reflected by transdata, lumped diffuse
 * (3.3): C (1 - A5 (1 - A4)) = C rdiff + C rspec = C - C A5 (1 - A4):
 * Rd + C Rs with the classic reals (C = (Rd + T_dd) / (1 - Rs)), Rd + Rs
 * with the default compensated ones (C = Rd + Rs + T_dd). */
double	tr_rad_transdata_reflected_sky(const double r[6]);

/* --- fidelity of an export ------------------------------------------- */

/* One angle of the measured curve. */
struct tr_rad_fidelity_row {
	double	theta_deg;
	double	measured;		/* T_dh(theta) of the curve */
	double	target;			/* what the export aims at: T(0) or
					 * T_dd for trans, T(theta) for
					 * transdata */
	double	rendered;		/* what Radiance renders (model above,
					 * from the reals as written) */
	double	deviation;		/* rendered / measured - 1; NaN when
					 * measured <= 0 */
	double	vs_target;		/* rendered / target - 1; NaN when
					 * target <= 0 */
	double	r_rendered;		/* reflectance rendered for direct
					 * light at theta (model above) */
	double	r_deviation;		/* r_rendered / (Rd + Rs) - 1 */
};

struct tr_rad_fidelity {
	const char	*format;	/* "trans-normal", ... (static) */
	int		 classic;	/* TR_EXPORT_CLASSIC was given */
	const char	*method;	/* static: "classic" (the textbook
					 * inversion), "no-fresnel" (the
					 * inversion is outside the Fresnel
					 * branch anyway), "roughness" (A5 set
					 * to TR_RAD_ROUGHNESS),
					 * "compensated" (trans: arguments
					 * divided by K; transdata: C = Rd + Rs
					 * + T_dd), "transdata" (--classic, or
					 * the default when it cannot be
					 * compensated) */
	int		 fresnel;	/* the written trans is in the
					 * Fresnel branch */
	const char	*material;	/* "trans" or "transdata" */
	size_t		 n_reals;	/* 7 or 6 */
	double		 reals[7];	/* as written */
	const char	*curve_source;	/* "sphere" or "gonio" */
	size_t		 n;
	struct tr_rad_fidelity_row *row;	/* malloc'ed, n rows */
	double		 sky_measured;	/* T_dd of the curve (NaN: none) */
	double		 sky_target;
	double		 sky_rendered;
	double		 sky_deviation;	/* rendered / measured - 1 */
	double		 max_abs_deviation;	/* over the rows, NaN if none */
	double		 r_measured;	/* Rd + Rs, the inputs */
	double		 sky_r_rendered;	/* reflectance for indirect
					 * light (a uniform sky) */
	double		 sky_r_deviation;	/* / (Rd + Rs) - 1 */
	double		 r_max_abs_deviation;	/* over rows and sky */
};

/* Compute the fidelity of export format (one of "trans-normal",
 * "trans-diffuse", "transdata") of ctx with flags (TR_EXPORT_CLASSIC or
 * 0, used instead of ctx->flags) into *out, which the caller releases
 * with tr_rad_fidelity_release() whatever the return value.  The reals
 * are exactly those the writer writes.  Returns 0; TR_EUSAGE for another
 * format; TR_ENOTFOUND naming what is missing (as the writer would);
 * TR_ERANGE for unusable values (Rs >= 1); TR_ENOMEM. */
int	tr_rad_fidelity(const struct tr_export_ctx *ctx, int flags,
	    const char *format, struct tr_rad_fidelity *out,
	    struct tr_err *err);
void	tr_rad_fidelity_release(struct tr_rad_fidelity *f);	/* NULL ok */

#endif
