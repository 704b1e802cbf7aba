/* fuzz_sphere.c - libFuzzer target for the sphere-curve CSV reader, with
 * and without a default relative uncertainty. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "ingest/ingest.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const double rel[] = { -1, 0.05 };
	struct tr_sphere_curve c;
	struct tr_err err = TR_ERR_INIT;
	int i;

	for (i = 0; i < 2; i++) {
		memset(&c, 0, sizeof(c));
		tr_provenance_init(&c.prov);
		(void)tr_ingest_sphere_csv("fuzz", data, size, rel[i], &c,
		    &err);
		tr_sphere_curve_release(&c);
	}
	return 0;
}
