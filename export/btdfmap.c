/* btdfmap.c - the PNG and EXR maps of btdfmap.h.
 *
 * Cells with an extent are looked up through 1-degree theta bands (each
 * band lists the cells reaching into it), scattered samples through
 * 1-degree bands of their own theta, searched outwards from the pixel's
 * band while a nearer sample is possible. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/image.h"
#include "export/btdfmap.h"
#include "num/angle.h"

#define BANDS		91		/* theta 0..90 in 1-degree bands */
#define S		TR_BTDFMAP_SIDE
#define W		TR_BTDFMAP_PNG_WIDTH

#ifndef M_PI
#define M_PI		3.14159265358979323846
#endif

/* Cells by theta band, as offsets into one index array. */
struct bands {
	size_t	 start[BANDS + 1];
	size_t	*idx;
};

static int
band_of(double th)
{
	int b = (int)floor(th);

	return b < 0 ? 0 : b >= BANDS ? BANDS - 1 : b;
}

/* The band range a cell (or dot) covers. */
static void
cell_bands(const struct tr_svg_cell *c, int *b0, int *b1)
{
	if (c->th_hi > c->th_lo) {
		*b0 = band_of(c->th_lo);
		*b1 = band_of(c->th_hi);
	} else {
		*b0 = *b1 = band_of(c->theta_deg);
	}
}

static int
bands_build(struct bands *bd, const struct tr_svg_cell *cells, size_t n,
    int dots)
{
	size_t i, total = 0, fill[BANDS];
	int b, b0, b1;

	memset(bd, 0, sizeof(*bd));
	for (i = 0; i < n; i++) {
		if ((cells[i].th_hi > cells[i].th_lo) == dots)
			continue;
		cell_bands(&cells[i], &b0, &b1);
		for (b = b0; b <= b1; b++)
			bd->start[b + 1]++;
		total += (size_t)(b1 - b0 + 1);
	}
	for (b = 0; b < BANDS; b++)
		bd->start[b + 1] += bd->start[b];
	if ((bd->idx = malloc((total ? total : 1) * sizeof(size_t))) == NULL)
		return TR_ENOMEM;
	memcpy(fill, bd->start, sizeof(fill));
	for (i = 0; i < n; i++) {
		if ((cells[i].th_hi > cells[i].th_lo) == dots)
			continue;
		cell_bands(&cells[i], &b0, &b1);
		for (b = b0; b <= b1; b++)
			bd->idx[fill[b]++] = i;
	}
	return 0;
}

static int
inside(const struct tr_svg_cell *c, double th, double ph)
{
	double d;

	if (th < c->th_lo || (th >= c->th_hi && !(c->th_hi >= 90 && th <= 90)))
		return 0;
	if (c->ph_hi - c->ph_lo >= 360)
		return 1;
	d = fmod(ph - c->ph_lo, 360);
	if (d < 0)
		d += 360;
	return d < c->ph_hi - c->ph_lo;
}

static double
angle_between(double t1, double p1, double t2, double p2)
{
	double c = sin(t1 * TR_NUM_D2R) * sin(t2 * TR_NUM_D2R) *
	    cos((p1 - p2) * TR_NUM_D2R) +
	    cos(t1 * TR_NUM_D2R) * cos(t2 * TR_NUM_D2R);

	return acos(fmax(-1, fmin(1, c))) / TR_NUM_D2R;
}

/* The value at (th, ph), NaN when no cell covers it. */
static double
lookup(const struct tr_svg_cell *cells, const struct bands *cb,
    const struct bands *db, double nn_radius_deg, double th, double ph)
{
	int b = band_of(th), k, any = 0;
	double best = INFINITY, v = NAN;
	size_t i;

	for (i = cb->start[b]; i < cb->start[b + 1]; i++)
		if (inside(&cells[cb->idx[i]], th, ph))
			return cells[cb->idx[i]].value;
	/* Scattered samples: bands outwards while one may be nearer. */
	for (k = 0; k < BANDS; k++) {
		int lo = b - k, hi = b + k, j;

		if (k > 0 && (double)(k - 1) > fmin(best, nn_radius_deg))
			break;
		for (j = 0; j < 2; j++) {
			int bb = j == 0 ? lo : hi;

			if (bb < 0 || bb >= BANDS || (j == 1 && hi == lo))
				continue;
			for (i = db->start[bb]; i < db->start[bb + 1]; i++) {
				const struct tr_svg_cell *c = &cells[db->idx[i]];
				double a = angle_between(th, ph, c->theta_deg,
				    c->phi_deg);

				if (a < best) {
					best = a;
					v = c->value;
					any = 1;
				}
			}
		}
	}
	return any && best <= nn_radius_deg ? v : NAN;
}

/* The polar plots' colour scale (export/svg.h), so that a map and its
 * plot read alike. */
static void
pick_scale(struct tr_btdfmap_scale *s, const struct tr_svg_stats *st,
    struct tr_svg_scale *fit)
{
	tr_svg_scale_fit(st, fit);
	memset(s, 0, sizeof(*s));
	s->log = fit->log;
	s->lo = fit->lo;
	s->hi = fit->hi;
}

static double
scale_t(const struct tr_svg_scale *s, double v)
{
	return fmax(0, fmin(1, tr_svg_scale_t(s, v)));
}

static void
put(float *rgb, int x, int y, double r, double g, double b)
{
	float *p = &rgb[3 * ((size_t)y * W + (size_t)x)];

	p[0] = (float)r;
	p[1] = (float)g;
	p[2] = (float)b;
}

static void
put_ramp(float *rgb, int x, int y, double t)
{
	struct tr_svg_rgb c = tr_svg_ramp(t);

	put(rgb, x, y, c.r / 255.0, c.g / 255.0, c.b / 255.0);
}

int
tr_btdfmap_scale_of(const struct tr_svg_cell *cells, size_t n,
    const struct tr_svg_stats *shared, struct tr_btdfmap_scale *scale,
    struct tr_err *err)
{
	struct tr_svg_stats st;
	struct tr_svg_scale fit;
	double *v;
	size_t i;
	int rc;

	if (shared != NULL) {
		pick_scale(scale, shared, &fit);
		return 0;
	}
	if ((v = malloc((n ? n : 1) * sizeof(double))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < n; i++)
		v[i] = cells[i].value;
	rc = tr_svg_value_stats(v, n, &st);
	free(v);
	if (rc < 0)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	pick_scale(scale, &st, &fit);
	return 0;
}

int
tr_btdfmap_render(const struct tr_svg_cell *cells, size_t n,
    double nn_radius_deg, const struct tr_svg_stats *shared,
    unsigned char **png, size_t *png_len, unsigned char **exr,
    size_t *exr_len, struct tr_btdfmap_scale *scale, struct tr_err *err)
{
	struct bands cb, db;
	struct tr_svg_stats st;
	struct tr_svg_scale fit;
	float *map = NULL, *rgb = NULL;
	double *v = NULL;
	size_t i;
	int x, y, rc;

	*png = *exr = NULL;
	*png_len = *exr_len = 0;
	memset(&cb, 0, sizeof(cb));
	memset(&db, 0, sizeof(db));
	if ((v = malloc((n ? n : 1) * sizeof(double))) == NULL ||
	    (map = malloc((size_t)S * S * sizeof(float))) == NULL ||
	    (rgb = malloc((size_t)W * S * 3 * sizeof(float))) == NULL ||
	    bands_build(&cb, cells, n, 0) < 0 ||
	    bands_build(&db, cells, n, 1) < 0) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	for (i = 0; i < n; i++)
		v[i] = cells[i].value;
	if (tr_svg_value_stats(v, n, &st) < 0) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	pick_scale(scale, shared != NULL ? shared : &st, &fit);
	for (i = 0; i < (size_t)W * S * 3; i++)
		rgb[i] = 1;
	for (y = 0; y < S; y++)
		for (x = 0; x < S; x++) {
			double dx = x + 0.5 - S / 2.0, dy = S / 2.0 - (y + 0.5);
			double r = sqrt(dx * dx + dy * dy) / (S / 2.0), th, ph;
			float *m = &map[(size_t)y * S + (size_t)x];

			if (r > 1) {
				*m = NAN;
				continue;
			}
			th = 90 * r;
			ph = atan2(dy, dx) / TR_NUM_D2R;
			if (ph < 0)
				ph += 360;
			*m = (float)lookup(cells, &cb, &db, nn_radius_deg, th,
			    ph);
			if (isnan(*m))
				put(rgb, x, y, 0.8, 0.8, 0.8);
			else
				put_ramp(rgb, x, y, scale_t(&fit, *m));
			/* Rings at 30 and 60 degrees, as on the SVG plot (the
			 * PNG only; the EXR is data). */
			if (fabs(th - 30) < 0.25 || fabs(th - 60) < 0.25)
				put(rgb, x, y, 1, 1, 1);
		}
	if ((rc = tr_image_encode("png", rgb, W, S, 3, png, png_len,
	    err)) < 0 ||
	    (rc = tr_image_encode("exr", map, S, S, 1, exr, exr_len,
	    err)) < 0) {
		free(*png);
		*png = NULL;
		*png_len = 0;
		goto done;
	}
	rc = 0;
done:
	free(cb.idx);
	free(db.idx);
	free(v);
	free(map);
	free(rgb);
	return rc;
}
