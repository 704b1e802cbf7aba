/* test_lumimg.c - luminance-image ingest: images synthesised here from
 * analytic BTDFs (Lambertian, a Gaussian lobe round the straight-through
 * direction) through OpenImageIO in EXR, Radiance HDR and float TIFF,
 * for both fisheye projections, read through a manifest and compared
 * sector by sector with the analytic sector averages (integrated here by
 * midpoint quadrature, not by the code under test), within 1%; the
 * hemispherical transmittance within 0.5%.  Then the bad inputs, each
 * with its message. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/image.h"
#include "ingest/ingest.h"
#include "qa/qa.h"
#include "tests/unit/test.h"

#define PI	3.14159265358979323846
#define RAD	(PI / 180)

/* f = base + peak exp(-gamma^2 / 2 sigma^2), gamma the angle from
 * (th_c, ph_c); sr^-1. */
struct lobe {
	double	base, peak, sigma_deg, th_c, ph_c;
};

static double
lobe_at(const struct lobe *l, double th_deg, double ph_deg)
{
	double c, g;

	if (l->peak == 0)
		return l->base;
	c = sin(th_deg * RAD) * sin(l->th_c * RAD) * cos((ph_deg - l->ph_c) *
	    RAD) + cos(th_deg * RAD) * cos(l->th_c * RAD);
	g = acos(fmax(-1, fmin(1, c))) / RAD;
	return l->base + l->peak * exp(-g * g / (2 * l->sigma_deg *
	    l->sigma_deg));
}

/* The camera: projection, centre, radius, phi0, mirror. */
struct cam {
	int	equisolid;
	double	cx, cy, r, phi0;
	int	mirror;
	size_t	w, h;
};

/* Direction of the centre of pixel (x, y), or -1 beyond the rim.  A
 * pixel whose centre is just past the rim but which reaches into the
 * disk sees the rim, as a lens would show it. */
static double
pixel_dir(const struct cam *c, size_t x, size_t y, double *ph_deg)
{
	double dx = x + 0.5 - c->cx, dy = c->cy - (y + 0.5);
	double r = sqrt(dx * dx + dy * dy) / c->r, a, ph;

	if (r > 1 + 0.75 / c->r)
		return -1;
	r = fmin(r, 1);
	a = atan2(dy, dx) / RAD;
	ph = c->mirror ? c->phi0 - a : a - c->phi0;
	*ph_deg = fmod(fmod(ph, 360) + 360, 360);
	return c->equisolid ? 2 * asin(r / sqrt(2)) / RAD : r * 90;
}

/* L = f E per pixel, nch channels (3: a coloured RGB whose Y is L). */
static float *
synth(const struct cam *c, const struct lobe *l, double e_lux, int nch)
{
	float *p = calloc(c->w * c->h * (size_t)nch, sizeof(float));
	size_t x, y;

	for (y = 0; p != NULL && y < c->h; y++)
		for (x = 0; x < c->w; x++) {
			double ph = 0, th = pixel_dir(c, x, y, &ph);
			double L = th < 0 ? 0 : lobe_at(l, th, ph) * e_lux;
			float *q = &p[(y * c->w + x) * (size_t)nch];

			if (nch == 1) {
				q[0] = (float)L;
			} else {
				q[0] = (float)(0.5 * L);
				q[2] = (float)(2 * L);
				q[1] = (float)((L - 0.2126 * 0.5 * L -
				    0.0722 * 2 * L) / 0.7152);
			}
		}
	return p;
}

/* Average of f over the sector, weighted by solid angle. */
static double
sector_mean(const struct lobe *l, double tl, double th, double pl, double ph)
{
	const int N = 160;
	double s = 0, w = 0;
	int i, j;

	for (i = 0; i < N; i++) {
		double t = tl + (th - tl) * (i + 0.5) / N, st = sin(t * RAD);

		for (j = 0; j < N; j++) {
			double p = pl + (ph - pl) * (j + 0.5) / N;

			s += lobe_at(l, t, p) * st;
			w += st;
		}
	}
	return s / w;
}

/* integral of f cos(theta) dOmega over the hemisphere. */
static double
hemi_integral(const struct lobe *l)
{
	const int N = 720;
	double s = 0, dt = 90.0 / N * RAD, dp = 360.0 / N * RAD;
	int i, j;

	for (i = 0; i < N; i++) {
		double t = (i + 0.5) * 90.0 / N;

		for (j = 0; j < N; j++)
			s += lobe_at(l, t, (j + 0.5) * 360.0 / N) *
			    cos(t * RAD) * sin(t * RAD) * dt * dp;
	}
	return s;
}

/* A scratch directory and what was written into it. */
struct scratch {
	char	dir[64];
	char	names[8][32];
	int	n;
};

static void
scratch_init(struct scratch *s)
{
	memset(s, 0, sizeof(*s));
	snprintf(s->dir, sizeof(s->dir), "/tmp/tr-lumimg-XXXXXX");
	CHECK(mkdtemp(s->dir) != NULL);
}

static void
scratch_put(struct scratch *s, const char *name, const void *data,
    size_t len)
{
	char path[128];
	FILE *f;

	snprintf(path, sizeof(path), "%s/%s", s->dir, name);
	CHECK((f = fopen(path, "wb")) != NULL);
	if (f == NULL)
		return;
	CHECK(fwrite(data, 1, len, f) == len);
	CHECK(fclose(f) == 0);
	if (s->n < 8)
		snprintf(s->names[s->n++], sizeof(s->names[0]), "%s", name);
}

static void
scratch_release(struct scratch *s)
{
	char path[128];
	int i;

	for (i = 0; i < s->n; i++) {
		snprintf(path, sizeof(path), "%s/%s", s->dir, s->names[i]);
		unlink(path);
	}
	rmdir(s->dir);
}

static void
put_image(struct scratch *s, const char *name, const char *ext,
    const float *pix, size_t w, size_t h, int nch)
{
	struct tr_err err = TR_ERR_INIT;
	unsigned char *buf = NULL;
	size_t len = 0;

	CHECK_INT(tr_image_encode(ext, pix, w, h, nch, &buf, &len, &err), 0);
	if (buf != NULL)
		scratch_put(s, name, buf, len);
	free(buf);
}

/* One image entry of a manifest. */
static void
image_json(char *out, size_t len, const char *file, const char *mask,
    double th_in, double ph_in, double e_lux, const struct cam *c)
{
	char m[64] = "";

	if (mask != NULL)
		snprintf(m, sizeof(m), "\"mask\": \"%s\", ", mask);
	snprintf(out, len, "{\"file\": \"%s\", %s\"theta_in_deg\": %g, "
	    "\"phi_in_deg\": %g, \"illuminance_lux\": %g, \"projection\": "
	    "{\"type\": \"%s\", \"centre_x_px\": %g, \"centre_y_px\": %g, "
	    "\"radius_px\": %g, \"phi0_deg\": %g, \"mirror\": %s}}", file, m,
	    th_in, ph_in, e_lux, c->equisolid ? "equisolid" : "equidistant",
	    c->cx, c->cy, c->r, c->phi0, c->mirror ? "true" : "false");
}

/* Write the manifest holding images (JSON entries) and ingest it. */
static int
ingest(struct scratch *s, double a, double b, const char *images,
    struct tr_submission **out, struct tr_err *err)
{
	char text[8192], path[128];

	snprintf(text, sizeof(text), "{\"format\": \"transreg-submission/1\", "
	    "\"manufacturer\": {\"slug\": \"cam-lab\", \"name\": \"Cam Lab\"}, "
	    "\"product\": {\"slug\": \"cam-panel\", \"name\": \"Cam panel\", "
	    "\"type\": \"translucent-panel\"}, \"measurements\": [{\"kind\": "
	    "\"btdf\", \"side\": \"front\", \"format\": \"luminance-image\", "
	    "\"sectors\": {\"altitude_step_deg\": %g, \"azimuth_step_deg\": "
	    "%g}, \"provenance\": {\"lab\": \"Cam Lab\"}, \"images\": [%s]}]}",
	    a, b, images);
	scratch_put(s, "manifest.json", text, strlen(text));
	snprintf(path, sizeof(path), "%s/manifest.json", s->dir);
	return tr_ingest_manifest(path, out, err);
}

static const struct cam cam_default = { 0, 210, 210, 200, 0, 0, 420, 420 };

/* Every sector of inc against the analytic mean of l, within rel. */
static void
check_sectors(const struct tr_incidence *inc, const struct lobe *l,
    double rel, size_t n_expected)
{
	size_t k;
	double worst = 0;

	CHECK_INT(inc->n, n_expected);
	for (k = 0; k < inc->n; k++) {
		double want = sector_mean(l, inc->theta_lo_deg[k],
		    inc->theta_hi_deg[k], inc->phi_lo_deg[k],
		    inc->phi_hi_deg[k]);
		double e = fabs(inc->value[k] / want - 1);

		worst = fmax(worst, e);
		if (e > rel)
			test_fail(__FILE__, __LINE__, "sector %zu (theta "
			    "%g..%g, phi %g..%g): %.6g, analytic %.6g", k,
			    inc->theta_lo_deg[k], inc->theta_hi_deg[k],
			    inc->phi_lo_deg[k], inc->phi_hi_deg[k],
			    inc->value[k], want);
	}
	CHECK(worst <= rel);
}

void
lumimg_lambertian(void)
{
	const double T = 0.42, E = 1000;
	struct lobe l = { T / PI, 0, 1, 0, 0 };
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *sub = NULL;
	struct scratch s;
	struct cam c = cam_default;
	char img[2][1024], all[2200];
	float *pix;
	double tau = 0, t_hemi = 0;
	struct tr_incidence inc;
	int rc, eq;

	scratch_init(&s);
	for (eq = 0; eq < 2; eq++) {
		c.equisolid = eq;
		pix = synth(&c, &l, E, 1);
		put_image(&s, eq ? "lamb-es.exr" : "lamb-ed.exr", "exr", pix,
		    c.w, c.h, 1);
		image_json(img[eq], sizeof(img[eq]), eq ? "lamb-es.exr" :
		    "lamb-ed.exr", NULL, eq ? 30 : 0, 0, E, &c);
		/* The pixel sum, straight from the pixels. */
		memset(&inc, 0, sizeof(inc));
		{
			struct tr_lumimg_grid g = { 15, 20 };
			struct tr_lumimg_geom ge = { eq ? TR_FISHEYE_EQUISOLID :
			    TR_FISHEYE_EQUIDISTANT, c.cx, c.cy, c.r, c.phi0,
			    c.mirror };

			CHECK_INT(tr_ingest_lumimg_average("x", pix, NULL, c.w,
			    c.h, &ge, &g, E, 1, &inc, &t_hemi, &err), 0);
			CHECK_NEAR(t_hemi, T, 0.005 * T);
			tr_incidence_release(&inc);
		}
		free(pix);
	}
	snprintf(all, sizeof(all), "%s, %s", img[0], img[1]);
	rc = ingest(&s, 15, 20, all, &sub, &err);
	CHECK_INT(rc, 0);
	if (rc != 0) {
		fprintf(stderr, "  %s: %s\n", err.where, err.msg);
		scratch_release(&s);
		return;
	}
	CHECK_INT(sub->n_sets, 1);
	CHECK_STR(sub->sets[0].format, "luminance-image");
	CHECK_INT(sub->sets[0].layout, TR_LAYOUT_SECTORS);
	CHECK_INT(sub->sets[0].n_inc, 2);
	CHECK_INT(sub->n_raw, 3);		/* manifest and two images */
	CHECK_STR(sub->sets[0].inc[1].source, "lamb-es.exr");
	CHECK_NEAR(sub->sets[0].inc[1].theta_in_deg, 30, 0);
	for (eq = 0; eq < 2; eq++) {
		const struct tr_incidence *in = &sub->sets[0].inc[eq];

		/* 1 cap + 5 rings x 18 sectors */
		check_sectors(in, &l, 0.01, 91);
		/* The registry's own integral: exact for sectors. */
		CHECK_INT(tr_qa_hemispherical(in, TR_LAYOUT_SECTORS, &tau,
		    NULL, &err), 0);
		CHECK_NEAR(tau, T, 0.005 * T);
	}
	tr_submission_free(sub);
	scratch_release(&s);
}

/* A Gaussian lobe at incidence (30, 40): straight through is (30, 220).
 * EXR equisolid mirrored with phi0 90, HDR equidistant, float TIFF RGB
 * equidistant, each on its own grid. */
void
lumimg_gaussian_lobe(void)
{
	static const struct {
		const char	*ext;
		int		 nch, equisolid, mirror;
		double		 phi0, a, b;
	} v[] = {
		{ "exr", 1, 1, 1, 90, 15, 20 },
		{ "hdr", 1, 0, 0, 0, 15, 20 },
		{ "tif", 3, 0, 0, 250, 10, 30 },
		{ "exr", 3, 1, 0, 0, 5, 15 },
	};
	const double E = 2500;
	struct lobe l = { 0.04, 0.9, 12, 30, 220 };
	double want_t = hemi_integral(&l);
	size_t i;

	for (i = 0; i < sizeof(v) / sizeof(v[0]); i++) {
		struct tr_err err = TR_ERR_INIT;
		struct tr_submission *sub = NULL;
		struct tr_lumimg_grid g = { v[i].a, v[i].b };
		struct tr_incidence inc;
		struct scratch s;
		struct cam c = cam_default;
		char img[1024], name[32];
		double t_hemi = 0;
		float *pix, *y;
		size_t k;
		int rc;

		c.equisolid = v[i].equisolid;
		c.mirror = v[i].mirror;
		c.phi0 = v[i].phi0;
		scratch_init(&s);
		snprintf(name, sizeof(name), "lobe.%s", v[i].ext);
		pix = synth(&c, &l, E, v[i].nch);
		put_image(&s, name, v[i].ext, pix, c.w, c.h, v[i].nch);
		image_json(img, sizeof(img), name, NULL, 30, 40, E, &c);
		rc = ingest(&s, v[i].a, v[i].b, img, &sub, &err);
		CHECK_INT(rc, 0);
		if (rc == 0)
			check_sectors(&sub->sets[0].inc[0], &l, 0.01,
			    1 + (size_t)lround((90 / v[i].a - 1) *
			    (360 / v[i].b)));
		else
			fprintf(stderr, "  %s: %s\n", err.where, err.msg);
		/* The pixels' own hemispherical integral. */
		if ((y = calloc(c.w * c.h, sizeof(float))) != NULL) {
			struct tr_lumimg_geom ge = { c.equisolid ?
			    TR_FISHEYE_EQUISOLID : TR_FISHEYE_EQUIDISTANT,
			    c.cx, c.cy, c.r, c.phi0, c.mirror };

			for (k = 0; k < c.w * c.h; k++)
				y[k] = v[i].nch == 1 ? pix[k] :
				    (float)(0.2126 * pix[3 * k] + 0.7152 *
				    pix[3 * k + 1] + 0.0722 * pix[3 * k + 2]);
			CHECK_INT(tr_ingest_lumimg_average("x", y, NULL, c.w,
			    c.h, &ge, &g, E, 1, &inc, &t_hemi, &err), 0);
			CHECK_NEAR(t_hemi, want_t, 0.005 * want_t);
			tr_incidence_release(&inc);
		}
		free(y);
		free(pix);
		tr_submission_free(sub);
		scratch_release(&s);
	}
}

/* Masked pixels are left out, whatever they hold: a strut from the
 * centre to the bottom edge is NaN in the image and 0 in the mask. */
void
lumimg_mask_excludes(void)
{
	const double T = 0.3, E = 800;
	struct lobe l = { T / PI, 0, 1, 0, 0 };
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *sub = NULL;
	struct scratch s;
	struct cam c = cam_default;
	char img[1024];
	float *pix, *mask;
	size_t x, y;
	int rc;

	scratch_init(&s);
	pix = synth(&c, &l, E, 1);
	mask = malloc(c.w * c.h * sizeof(float));
	CHECK(pix != NULL && mask != NULL);
	if (pix == NULL || mask == NULL)
		goto done;
	for (y = 0; y < c.h; y++)
		for (x = 0; x < c.w; x++) {
			int strut = x >= 205 && x < 215 && y > 215;

			mask[y * c.w + x] = strut ? 0 : 1;
			if (strut)
				pix[y * c.w + x] = NAN;
		}
	put_image(&s, "img.exr", "exr", pix, c.w, c.h, 1);
	put_image(&s, "mask.png", "png", mask, c.w, c.h, 1);
	image_json(img, sizeof(img), "img.exr", "mask.png", 0, 0, E, &c);
	rc = ingest(&s, 15, 20, img, &sub, &err);
	CHECK_INT(rc, 0);
	if (rc == 0) {
		check_sectors(&sub->sets[0].inc[0], &l, 0.01, 91);
		CHECK_INT(sub->n_raw, 3);
		CHECK_STR(sub->raw[2].path, "mask.png");
	} else {
		fprintf(stderr, "  %s: %s\n", err.where, err.msg);
	}
	tr_submission_free(sub);
done:
	free(pix);
	free(mask);
	scratch_release(&s);
}

/* pat with each '@' replaced by dir. */
static void
subst(char *out, size_t len, const char *pat, const char *dir)
{
	size_t o = 0, n = strlen(dir);

	for (; *pat != '\0' && o + n + 1 < len; pat++)
		if (*pat == '@') {
			memcpy(out + o, dir, n);
			o += n;
		} else {
			out[o++] = *pat;
		}
	out[o] = '\0';
}

/* One bad input: the manifest's image entry and what must be said ('@'
 * stands for the scratch directory). */
static void
expect_error(const char *file, const char *ext, const float *pix, size_t w,
    size_t h, int nch, const char *mask_png, const float *mask,
    const char *entry, const char *where, const char *msg)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *sub = NULL;
	struct scratch s;
	char want_where[256], want_msg[512];

	scratch_init(&s);
	if (pix != NULL)
		put_image(&s, file, ext, pix, w, h, nch);
	if (mask_png != NULL)
		put_image(&s, mask_png, "png", mask, w / 2, h / 2, 1);
	CHECK(ingest(&s, 15, 20, entry, &sub, &err) < 0);
	CHECK(sub == NULL);
	subst(want_where, sizeof(want_where), where, s.dir);
	subst(want_msg, sizeof(want_msg), msg, s.dir);
	CHECK_STR(err.where, want_where);
	CHECK_STR(err.msg, want_msg);
	tr_submission_free(sub);
	scratch_release(&s);
}

void
lumimg_rejects_bad_input(void)
{
	struct lobe l = { 0.1, 0, 1, 0, 0 };
	struct cam c = cam_default;
	float *pix = synth(&c, &l, 1000, 1), *big;
	char e[1024], e2[1200];
	struct cam off = c;

	CHECK(pix != NULL);
	if (pix == NULL)
		return;
	/* A projection that is not one of the two. */
	image_json(e, sizeof(e), "a.exr", NULL, 0, 0, 1000, &c);
	{
		char *p = strstr(e, "equidistant");

		snprintf(e2, sizeof(e2), "%.*sstereographic%s", (int)(p - e), e,
		    p + strlen("equidistant"));
	}
	expect_error("a.exr", "exr", pix, c.w, c.h, 1, NULL, NULL, e2,
	    "@/manifest.json: measurements[0].images[0].projection.type",
	    "unknown projection 'stereographic' (equidistant, equisolid)");
	/* A NaN inside the disk. */
	pix[100 * c.w + 150] = NAN;
	expect_error("a.exr", "exr", pix, c.w, c.h, 1, NULL, NULL, e,
	    "@/a.exr", "pixel (150, 100) is NaN");
	pix[100 * c.w + 150] = -2;
	expect_error("a.exr", "exr", pix, c.w, c.h, 1, NULL, NULL, e,
	    "@/a.exr", "pixel (150, 100) is negative (-2 cd/m2)");
	pix[100 * c.w + 150] = 100;
	/* A mask of zeros leaves the cap without a pixel. */
	{
		float *zero = calloc(c.w * c.h, sizeof(float));

		image_json(e, sizeof(e), "a.exr", "m.png", 0, 0, 1000, &c);
		if (zero != NULL) {
			struct scratch s;
			struct tr_err err = TR_ERR_INIT;
			struct tr_submission *sub = NULL;
			char w[256];

			scratch_init(&s);
			put_image(&s, "a.exr", "exr", pix, c.w, c.h, 1);
			put_image(&s, "m.png", "png", zero, c.w, c.h, 1);
			CHECK(ingest(&s, 15, 20, e, &sub, &err) < 0);
			snprintf(w, sizeof(w), "%s/a.exr", s.dir);
			CHECK_STR(err.where, w);
			CHECK_STR(err.msg, "sector theta 0..15, phi 0..360 has "
			    "no pixel (masked out)");
			scratch_release(&s);
		}
		free(zero);
	}
	/* A mask of another size. */
	expect_error("a.exr", "exr", pix, c.w, c.h, 1, "m.png", pix, e,
	    "@/m.png", "mask is 210 x 210 pixels, the image "
	    "'@/a.exr' 420 x 420");
	/* Above the size cap: 8200 x 20 pixels. */
	if ((big = calloc(8200 * 20, sizeof(float))) != NULL) {
		struct cam bc = c;

		bc.cx = 4100;
		bc.cy = 10;
		bc.r = 16;
		image_json(e, sizeof(e), "big.exr", NULL, 0, 0, 1000, &bc);
		expect_error("big.exr", "exr", big, 8200, 20, 1, NULL, NULL, e,
		    "@/big.exr", "image is 8200 x 20 pixels, above the cap "
		    "of 8192 x 8192");
		free(big);
	}
	/* Five channels are neither luminance nor RGB(A). */
	if ((big = calloc(c.w * c.h * 5, sizeof(float))) != NULL) {
		image_json(e, sizeof(e), "five.exr", NULL, 0, 0, 1000, &c);
		expect_error("five.exr", "exr", big, c.w, c.h, 5, NULL, NULL, e,
		    "@/five.exr", "image has 5 channels: expected 1 "
		    "(luminance), 2 (with alpha), 3 (RGB) or 4 (RGBA)");
		free(big);
	}
	/* An 8-bit picture is not a luminance image. */
	image_json(e, sizeof(e), "a.png", NULL, 0, 0, 1000, &c);
	expect_error("a.png", "png", pix, c.w, c.h, 1, NULL, NULL, e,
	    "@/a.png", "image has uint8 pixels: a luminance image must be "
	    "floating point (half, float)");
	/* The disk leaves the image. */
	off.cx = 300;
	image_json(e, sizeof(e), "a.exr", NULL, 0, 0, 1000, &off);
	expect_error("a.exr", "exr", pix, c.w, c.h, 1, NULL, NULL, e,
	    "@/a.exr", "the hemisphere (centre 300, 210, radius 200 pixels) "
	    "does not fit in the image (420 x 420 pixels)");
	/* No light. */
	image_json(e, sizeof(e), "a.exr", NULL, 0, 0, 0, &c);
	expect_error("a.exr", "exr", pix, c.w, c.h, 1, NULL, NULL, e,
	    "@/manifest.json: measurements[0].images[0].illuminance_lux",
	    "'illuminance_lux' must be above 0");
	/* Not an image at all, and no file. */
	image_json(e, sizeof(e), "none.exr", NULL, 0, 0, 1000, &c);
	{
		struct scratch s;
		struct tr_err err = TR_ERR_INIT;
		struct tr_submission *sub = NULL;
		char w[256];

		scratch_init(&s);
		CHECK(ingest(&s, 15, 20, e, &sub, &err) < 0);
		CHECK_CONTAINS(err.msg, "(named by measurements[0].images[0]."
		    "file)");
		scratch_put(&s, "none.exr", "not an image", 12);
		CHECK(ingest(&s, 15, 20, e, &sub, &err) < 0);
		snprintf(w, sizeof(w), "%s/none.exr", s.dir);
		CHECK_STR(err.where, w);
		CHECK_CONTAINS(err.msg, "cannot read the image: ");
		/* A grid step that does not divide the circle. */
		scratch_put(&s, "none.exr", "x", 1);
		CHECK(ingest(&s, 15, 25, e, &sub, &err) < 0);
		snprintf(w, sizeof(w), "%s/manifest.json: measurements[0]."
		    "sectors.azimuth_step_deg", s.dir);
		CHECK_STR(err.where, w);
		CHECK_STR(err.msg, "'azimuth_step_deg' 25 does not divide 360");
		scratch_release(&s);
	}
	free(pix);
}

/* The same pixels encode to the same bytes, and decode back. */
void
image_encode_is_deterministic(void)
{
	static const char *const ext[] = { "exr", "png", "tif", "hdr" };
	struct tr_err err = TR_ERR_INIT;
	float pix[3 * 40 * 30];
	size_t i, k;

	for (i = 0; i < sizeof(pix) / sizeof(pix[0]); i++)
		pix[i] = (float)((i * 37 % 101) / 100.0);
	for (k = 0; k < 4; k++) {
		unsigned char *a = NULL, *b = NULL;
		size_t na = 0, nb = 0;
		struct tr_image im;
		char name[16];

		CHECK_INT(tr_image_encode(ext[k], pix, 40, 30, 3, &a, &na,
		    &err), 0);
		CHECK_INT(tr_image_encode(ext[k], pix, 40, 30, 3, &b, &nb,
		    &err), 0);
		CHECK(na > 0 && na == nb && memcmp(a, b, na) == 0);
		snprintf(name, sizeof(name), "x.%s", ext[k]);
		CHECK_INT(tr_image_decode(name, a, na, 0, 0, &im, &err), 0);
		CHECK_INT(im.width, 40);
		CHECK_INT(im.height, 30);
		if (im.pix != NULL) {
			/* Pixel (7, 3): Y of its RGB; 8-bit PNG and RGBE
			 * round. */
			const float *p = &pix[3 * (3 * 40 + 7)];
			double y = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 *
			    p[2];

			CHECK_NEAR(im.pix[3 * 40 + 7], y, k == 0 || k == 2 ?
			    1e-6 : 0.01);
		}
		tr_image_release(&im);
		free(a);
		free(b);
	}
	/* OpenImageIO stamps an EXR with the time unless told not to: the
	 * capDate attribute must be there empty, or absent. */
	{
		static const char cap[] = "capDate\0string\0\0\0\0";
		unsigned char *a = NULL;
		size_t na = 0, i0, found = 0, named = 0;

		CHECK_INT(tr_image_encode("exr", pix, 40, 30, 1, &a, &na, &err),
		    0);
		for (i0 = 0; a != NULL && i0 + sizeof(cap) <= na; i0++) {
			if (memcmp(a + i0, "capDate", 8) == 0)
				named = 1;
			if (memcmp(a + i0, cap, sizeof(cap)) == 0)
				found = 1;
		}
		CHECK(!named || found);
		free(a);
	}
	CHECK_INT(tr_image_encode("bmp", pix, 4, 4, 1, &(unsigned char *){0},
	    &(size_t){0}, &err), TR_EUSAGE);
}
