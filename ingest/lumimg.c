/* lumimg.c - camera-based goniophotometry (docs/formats.md, "Luminance
 * images"): a fisheye luminance image of one outgoing hemisphere becomes
 * the sector-averaged BSDF of one incidence.
 *
 * Each pixel is a patch of the image plane; the projection maps it to
 * (theta_out, phi_out) and its solid angle is the Jacobian of the
 * projection times its area: for the equidistant lens (theta = r 90
 * degrees) dOmega = sin(theta) (pi / 2R) / rho dA, for the equisolid
 * lens (1 - cos theta = r^2) dOmega = 2 / R^2 dA, rho the distance from
 * the centre and R the radius in pixels.  A pixel whose four corners fall
 * into one sector is taken whole at its centre; one whose corners differ
 * (a sector edge or the rim crosses it) is split into 4 x 4 parts, each
 * with its own sector and weight.  The decoding is common/image.c's; the
 * geometry here is plain C, so that it can be fuzzed without it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/image.h"
#include "common/num.h"
#include "ingest/ingest.h"
#include "ingest/lex_int.h"
#include "num/angle.h"

#ifndef M_PI
#define M_PI		3.14159265358979323846
#endif

#define SPLIT		4		/* parts per side of a mixed pixel */
#define OUTSIDE		(-1L)

/* The geometry of one image, derived once. */
struct geo {
	const struct tr_lumimg_geom *g;
	double	 inv_r;			/* 1 / radius */
	double	 a_deg, b_deg;		/* altitude, azimuth steps */
	long	 n_ring, n_az, n_sec;
	double	 rho2[91];		/* squared pixel radius where ring k
					 * starts, k = 1 .. n_ring - 1; then
					 * of the rim */
};

/* The azimuth sector (0 .. n_az - 1) of the image vector (dx, dy). */
static long
az_sector(const struct geo *o, double dx, double dy)
{
	const struct tr_lumimg_geom *g = o->g;
	double alpha = atan2(dy, dx) / TR_NUM_D2R, phi;
	long k;

	phi = g->mirror ? g->phi0_deg - alpha : alpha - g->phi0_deg;
	phi = fmod(phi, 360);
	if (phi < 0)
		phi += 360;
	k = (long)floor(phi / o->b_deg);
	return k < 0 ? 0 : k >= o->n_az ? o->n_az - 1 : k;
}

/* The sector of a pixel corner (x, y), OUTSIDE beyond the rim: as
 * locate(), with the ring found from the squared radius alone (corners
 * only decide whether a pixel is split). */
static long
corner_sector(const struct geo *o, double x, double y)
{
	double dx = x - o->g->centre_x_px, dy = o->g->centre_y_px - y;
	double q = dx * dx + dy * dy;
	long ring = 0;

	if (q > o->rho2[o->n_ring])
		return OUTSIDE;
	while (ring + 1 < o->n_ring && q >= o->rho2[ring + 1])
		ring++;
	return ring == 0 ? 0 : 1 + (ring - 1) * o->n_az + az_sector(o, dx, dy);
}

/* Direction of the image point (x, y) (pixel units, y down): *sec its
 * sector (OUTSIDE beyond the rim; sec may be NULL), *cos_th, and *jac the
 * solid angle per square pixel. */
static void
locate(const struct geo *o, double x, double y, long *sec, double *cos_th,
    double *jac)
{
	const struct tr_lumimg_geom *g = o->g;
	double dx = x - g->centre_x_px, dy = g->centre_y_px - y;
	double rho = sqrt(dx * dx + dy * dy), r = rho * o->inv_r;
	double th;
	long ring;

	if (r > 1) {
		if (sec != NULL)
			*sec = OUTSIDE;
		*cos_th = 0;
		*jac = 0;
		return;
	}
	if (g->projection == TR_FISHEYE_EQUISOLID) {
		th = 2 * asin(r * M_SQRT1_2);
		*jac = 2 * o->inv_r * o->inv_r;
	} else {
		th = r * M_PI / 2;
		/* sin(th) / rho tends to (pi / 2R) at the centre. */
		*jac = (M_PI / 2) * o->inv_r * (rho > 1e-9 ? sin(th) / rho :
		    (M_PI / 2) * o->inv_r);
	}
	*cos_th = cos(th);
	if (sec == NULL)
		return;
	ring = (long)floor(th / TR_NUM_D2R / o->a_deg);
	if (ring >= o->n_ring)
		ring = o->n_ring - 1;
	*sec = ring <= 0 ? 0 : 1 + (ring - 1) * o->n_az + az_sector(o, dx, dy);
}

/* n with n step == total, or 0. */
static long
divides(double step, double total)
{
	long n = lround(total / step);

	return n > 0 && fabs(n * step - total) < 1e-9 ? n : 0;
}

int
tr_ingest_lumimg_check(const char *name, size_t w, size_t h,
    const struct tr_lumimg_geom *g, const struct tr_lumimg_grid *grid,
    struct tr_err *err)
{
	double a = grid->altitude_step_deg, b = grid->azimuth_step_deg;

	if (!(a >= 1 && a <= 90) || divides(a, 90) == 0)
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "altitude step "
		    "%g is not a whole part of 90 degrees (1..90)", a);
	if (!(b >= 1 && b <= 360) || divides(b, 360) == 0)
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "azimuth step %g "
		    "is not a whole part of 360 degrees (1..360)", b);
	if (g->projection != TR_FISHEYE_EQUIDISTANT &&
	    g->projection != TR_FISHEYE_EQUISOLID)
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "unknown "
		    "projection %d", (int)g->projection);
	if (!tr_isfinite(g->phi0_deg) || fabs(g->phi0_deg) > 360)
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "phi0 %g is "
		    "outside -360..360 degrees", g->phi0_deg);
	if (!tr_isfinite(g->radius_px) || g->radius_px < TR_LUMIMG_MIN_RADIUS_PX)
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "radius %g pixels "
		    "is below %d", g->radius_px, TR_LUMIMG_MIN_RADIUS_PX);
	if (!tr_isfinite(g->centre_x_px) || !tr_isfinite(g->centre_y_px) ||
	    g->centre_x_px - g->radius_px < -1e-9 ||
	    g->centre_x_px + g->radius_px > (double)w + 1e-9 ||
	    g->centre_y_px - g->radius_px < -1e-9 ||
	    g->centre_y_px + g->radius_px > (double)h + 1e-9)
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "the hemisphere "
		    "(centre %g, %g, radius %g pixels) does not fit in the "
		    "image (%zu x %zu pixels)", g->centre_x_px, g->centre_y_px,
		    g->radius_px, w, h);
	return 0;
}

/* Sector k's bounds. */
static void
bounds(const struct geo *o, long k, double *tl, double *th, double *pl,
    double *ph)
{
	long ring = k == 0 ? 0 : 1 + (k - 1) / o->n_az;
	long j = k == 0 ? 0 : (k - 1) % o->n_az;

	*tl = ring * o->a_deg;
	*th = (ring + 1) * o->a_deg;
	*pl = k == 0 ? 0 : j * o->b_deg;
	*ph = k == 0 ? 360 : (j + 1) * o->b_deg;
}

/* The value of pixel (x, y), checked. */
static int
pixel(const char *name, const float *lum, size_t w, size_t x, size_t y,
    double scale, double e_lux, double *bsdf, struct tr_err *err)
{
	double v = (double)lum[y * w + x] * scale;

	if (isnan(v))
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "pixel (%zu, %zu) "
		    "is NaN", x, y);
	if (!tr_isfinite(v))
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "pixel (%zu, %zu) "
		    "is infinite", x, y);
	if (v < 0)
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "pixel (%zu, %zu) "
		    "is negative (%g cd/m2)", x, y, v);
	*bsdf = v / e_lux;
	if (*bsdf > TR_LUMIMG_MAX_VALUE)
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "pixel (%zu, %zu) "
		    "gives a BSDF of %g, above %g sr^-1", x, y, *bsdf,
		    TR_LUMIMG_MAX_VALUE);
	return 0;
}

int
tr_ingest_lumimg_average(const char *name, const float *lum,
    const float *mask, size_t w, size_t h, const struct tr_lumimg_geom *g,
    const struct tr_lumimg_grid *grid, double illuminance_lux, double scale,
    struct tr_incidence *out, double *t_hemi, struct tr_err *err)
{
	struct geo o;
	double *sw = NULL, *sv = NULL, t = 0, c, jac;
	long *row0 = NULL, *row1 = NULL, *tmp, k;
	size_t x, y, i;
	int rc;

	memset(out, 0, sizeof(*out));
	if (w == 0 || h == 0 || w > TR_IMAGE_MAX_SIDE || h > TR_IMAGE_MAX_SIDE)
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "image of %zu x "
		    "%zu pixels: outside 1..%d", w, h, TR_IMAGE_MAX_SIDE);
	if (!(illuminance_lux > 0) || !tr_isfinite(illuminance_lux))
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "illuminance %g "
		    "lx must be above 0", illuminance_lux);
	if (!(scale > 0) || !tr_isfinite(scale))
		return tr_err_at(err, TR_ERANGE, name, 0, 0, "luminance scale "
		    "%g must be above 0", scale);
	if ((rc = tr_ingest_lumimg_check(name, w, h, g, grid, err)) < 0)
		return rc;
	o.g = g;
	o.inv_r = 1 / g->radius_px;
	o.a_deg = grid->altitude_step_deg;
	o.b_deg = grid->azimuth_step_deg;
	o.n_ring = divides(o.a_deg, 90);
	o.n_az = divides(o.b_deg, 360);
	o.n_sec = 1 + (o.n_ring - 1) * o.n_az;
	for (k = 1; k <= o.n_ring; k++) {
		double th = k * o.a_deg * TR_NUM_D2R, r;

		r = g->projection == TR_FISHEYE_EQUISOLID ?
		    sin(th / 2) / M_SQRT1_2 : th / (M_PI / 2);
		o.rho2[k] = k == o.n_ring ? g->radius_px * g->radius_px :
		    r * g->radius_px * r * g->radius_px;
	}
	if ((sw = calloc((size_t)o.n_sec, sizeof(*sw))) == NULL ||
	    (sv = calloc((size_t)o.n_sec, sizeof(*sv))) == NULL ||
	    (row0 = calloc(w + 1, sizeof(*row0))) == NULL ||
	    (row1 = calloc(w + 1, sizeof(*row1))) == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	/* Sectors of the pixel corners, two rows at a time. */
	for (x = 0; x <= w; x++)
		row1[x] = corner_sector(&o, (double)x, 0);
	for (y = 0; y < h; y++) {
		tmp = row0, row0 = row1, row1 = tmp;
		for (x = 0; x <= w; x++)
			row1[x] = corner_sector(&o, (double)x, (double)y + 1);
		for (x = 0; x < w; x++) {
			long s0 = row0[x];
			double f = 0;

			if (mask != NULL && !(mask[y * w + x] > 0))
				continue;
			if (s0 == OUTSIDE && row0[x + 1] == OUTSIDE &&
			    row1[x] == OUTSIDE && row1[x + 1] == OUTSIDE)
				continue;
			if ((rc = pixel(name, lum, w, x, y, scale,
			    illuminance_lux, &f, err)) < 0)
				goto done;
			if (s0 == row0[x + 1] && s0 == row1[x] &&
			    s0 == row1[x + 1]) {
				locate(&o, x + 0.5, y + 0.5, NULL, &c, &jac);
				sw[s0] += jac;
				sv[s0] += f * jac;
				t += f * c * jac;
				continue;
			}
			for (i = 0; i < SPLIT * SPLIT; i++) {
				double px = x + (i % SPLIT + 0.5) / SPLIT;
				double py = y + (i / SPLIT + 0.5) / SPLIT;

				locate(&o, px, py, &k, &c, &jac);
				if (k == OUTSIDE)
					continue;
				jac /= SPLIT * SPLIT;
				sw[k] += jac;
				sv[k] += f * jac;
				t += f * c * jac;
			}
		}
	}
	if ((rc = tr_incidence_alloc(out, (size_t)o.n_sec, 1, err)) < 0)
		goto done;
	for (k = 0; k < o.n_sec; k++) {
		double tl, th, pl, ph;

		bounds(&o, k, &tl, &th, &pl, &ph);
		if (!(sw[k] > 0)) {
			rc = tr_err_at(err, TR_ERANGE, name, 0, 0, "sector theta "
			    "%g..%g, phi %g..%g has no pixel (masked out)", tl,
			    th, pl, ph);
			tr_incidence_release(out);
			memset(out, 0, sizeof(*out));
			goto done;
		}
		out->theta_lo_deg[k] = tl;
		out->theta_hi_deg[k] = th;
		out->phi_lo_deg[k] = pl;
		out->phi_hi_deg[k] = ph;
		out->theta_deg[k] = (tl + th) / 2;
		out->phi_deg[k] = tr_num_wrap360((pl + ph) / 2);
		out->value[k] = sv[k] / sw[k];
	}
	if (t_hemi != NULL)
		*t_hemi = t;
	rc = 0;
done:
	free(sw);
	free(sv);
	free(row0);
	free(row1);
	return rc;
}

int
tr_ingest_lumimg(const struct tr_lumimg *im, const struct tr_lumimg_grid *grid,
    struct tr_incidence *out, double *t_hemi, struct tr_err *err)
{
	struct tr_image lum, mask;
	int rc;

	memset(out, 0, sizeof(*out));
	memset(&mask, 0, sizeof(mask));
	if ((rc = tr_image_decode(im->name, im->data, im->len,
	    TR_IMAGE_MAX_SIDE, TR_IMAGE_FLOAT, &lum, err)) < 0)
		return rc;
	if (im->mask_name != NULL) {
		if ((rc = tr_image_decode(im->mask_name, im->mask,
		    im->mask_len, TR_IMAGE_MAX_SIDE, 0, &mask, err)) < 0)
			goto done;
		if (mask.width != lum.width || mask.height != lum.height) {
			rc = tr_err_at(err, TR_EPARSE, im->mask_name, 0, 0,
			    "mask is %zu x %zu pixels, the image '%s' %zu x %zu",
			    mask.width, mask.height, im->name, lum.width,
			    lum.height);
			goto done;
		}
	}
	if ((rc = tr_ingest_lumimg_average(im->name, lum.pix, mask.pix,
	    lum.width, lum.height, &im->geom, grid, im->illuminance_lux,
	    im->luminance_scale, out, t_hemi, err)) < 0)
		goto done;
	out->theta_in_deg = im->theta_in_deg;
	out->phi_in_deg = im->theta_in_deg == 0 ? 0 : im->phi_in_deg;
done:
	tr_image_release(&lum);
	tr_image_release(&mask);
	return rc;
}
