/* bench_lumimg.c - luminance-image ingest throughput, as ratios to a bare
 * pass over the same pixels.
 *
 *	bench-lumimg [SIDE [REPS]]
 *
 * Makes a SIDE x SIDE (default 2048) luminance image of a Lambertian
 * diffuser in memory, encodes it once as EXR (the image plugin), then
 * times, REPS times each (default 5), keeping the best:
 *   (a) a bare loop over the floats: each pixel scaled by 1 / E and
 *       summed;
 *   (b) tr_ingest_lumimg_average() into a 5 x 15 degree grid
 *       (equidistant), the fisheye geometry and solid angles included;
 *   (c) tr_ingest_lumimg(): EXR decode through OpenImageIO, then (b).
 * Prints one line per pass with megapixels per second and the ratio to
 * (a), then key=value lines.  Also checks the result: the hemispherical
 * integral must be the diffuser's T. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "common/image.h"
#include "ingest/ingest.h"

#define DEFAULT_SIDE	2048
#define DEFAULT_REPS	5
#define T_DIFFUSE	0.4
#define E_LUX		1000.0

static volatile double sink;

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void
die(const char *what, const struct tr_err *err)
{
	char msg[1024];

	tr_err_format(err, msg, sizeof(msg));
	fprintf(stderr, "bench-lumimg: %s: %s\n", what, msg);
	exit(1);
}

int
main(int argc, char **argv)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_lumimg_grid grid = { 5, 15 };
	struct tr_lumimg_geom g;
	struct tr_lumimg im;
	struct tr_incidence inc;
	unsigned char *exr = NULL;
	size_t side = DEFAULT_SIDE, n, i, exr_len = 0;
	double best[3] = { INFINITY, INFINITY, INFINITY }, t0, s, t_hemi = 0;
	float *lum;
	int reps = DEFAULT_REPS, r, k;

	if (argc > 1 && (side = strtoul(argv[1], NULL, 10)) < 64)
		side = 64;
	if (side > TR_IMAGE_MAX_SIDE)
		side = TR_IMAGE_MAX_SIDE;
	if (argc > 2 && (reps = (int)strtol(argv[2], NULL, 10)) < 1)
		reps = 1;
	n = side * side;
	if ((lum = malloc(n * sizeof(float))) == NULL)
		return 1;
	for (i = 0; i < n; i++)
		lum[i] = (float)(T_DIFFUSE / M_PI * E_LUX);
	memset(&g, 0, sizeof(g));
	g.projection = TR_FISHEYE_EQUIDISTANT;
	g.centre_x_px = g.centre_y_px = side / 2.0;
	g.radius_px = side / 2.0;
	if (tr_image_encode("exr", lum, side, side, 1, &exr, &exr_len,
	    &err) < 0)
		die("encode", &err);
	memset(&im, 0, sizeof(im));
	im.name = "bench.exr";
	im.data = exr;
	im.len = exr_len;
	im.geom = g;
	im.illuminance_lux = E_LUX;
	im.luminance_scale = 1;
	for (r = 0; r < reps; r++) {
		t0 = now();
		for (s = 0, i = 0; i < n; i++)
			s += lum[i] * (1 / E_LUX);
		sink = s;
		best[0] = fmin(best[0], now() - t0);
		t0 = now();
		if (tr_ingest_lumimg_average("bench", lum, NULL, side, side, &g,
		    &grid, E_LUX, 1, &inc, &t_hemi, &err) < 0)
			die("average", &err);
		best[1] = fmin(best[1], now() - t0);
		tr_incidence_release(&inc);
		t0 = now();
		if (tr_ingest_lumimg(&im, &grid, &inc, NULL, &err) < 0)
			die("ingest", &err);
		best[2] = fmin(best[2], now() - t0);
		tr_incidence_release(&inc);
	}
	if (fabs(t_hemi / T_DIFFUSE - 1) > 0.005) {
		fprintf(stderr, "bench-lumimg: hemispherical %g, expected %g\n",
		    t_hemi, T_DIFFUSE);
		return 1;
	}
	for (k = 0; k < 3; k++)
		printf("lumimg %s: %.1f Mpixel/s (%.2fx the bare pass), %zu x "
		    "%zu pixels\n", k == 0 ? "bare pass" : k == 1 ?
		    "average (5 x 15 grid)" : "EXR decode + average",
		    n / best[k] / 1e6, best[0] / best[k], side, side);
	printf("lumimg_bare_mpps=%.3f\n", n / best[0] / 1e6);
	printf("lumimg_average_ratio=%.4f\n", best[0] / best[1]);
	printf("lumimg_ingest_ratio=%.4f\n", best[0] / best[2]);
	free(exr);
	free(lum);
	return 0;
}
