/* fuzz_lumimg.c - libFuzzer target for the fisheye geometry and sector
 * averaging of luminance images (ingest/lumimg.c), on fuzzed geometry and
 * pixels: the first 48 bytes give the image size, the projection, the
 * grid and the illuminance, the rest the pixels (float, repeated to fill
 * the image) and, with every ninth byte, the mask. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static double
take(const uint8_t *d, size_t k)
{
	double v;

	memcpy(&v, d + 8 * k, sizeof(v));
	return v;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_lumimg_geom g;
	struct tr_lumimg_grid grid;
	struct tr_incidence inc;
	float *lum, *mask;
	size_t w, h, i, npx, rest;
	double t;

	if (size < 52)
		return 0;
	w = 1 + data[0] % 96;
	h = 1 + data[1] % 96;
	g.projection = (enum tr_fisheye)(data[2] % 3);
	g.mirror = data[3] & 1;
	g.centre_x_px = take(data + 4, 0);
	g.centre_y_px = take(data + 4, 1);
	g.radius_px = take(data + 4, 2);
	g.phi0_deg = take(data + 4, 3);
	grid.altitude_step_deg = take(data + 4, 4);
	grid.azimuth_step_deg = data[44] ? (double)data[44] : take(data + 4, 3);
	t = data[45] ? data[45] * 10.0 : take(data + 4, 0);
	npx = w * h;
	rest = size - 48;
	lum = malloc(npx * sizeof(float));
	mask = malloc(npx * sizeof(float));
	if (lum == NULL || mask == NULL)
		goto done;
	for (i = 0; i < npx; i++) {
		size_t o = 48 + (4 * i) % (rest - rest % 4 ? rest - rest % 4 : 4);

		if (o + 4 <= size)
			memcpy(&lum[i], data + o, 4);
		else
			lum[i] = 1;
		mask[i] = data[48 + (9 * i) % rest] & 1;
	}
	if (tr_ingest_lumimg_average("fuzz.exr", lum, data[46] & 1 ? mask :
	    NULL, w, h, &g, &grid, t, 1, &inc, NULL, &err) == 0)
		tr_incidence_release(&inc);
done:
	free(lum);
	free(mask);
	return 0;
}
