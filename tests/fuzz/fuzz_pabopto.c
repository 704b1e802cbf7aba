/* fuzz_pabopto.c - libFuzzer target for the PAB-Opto reader: every kind
 * and side on each input, everything released after each call. */
#include <stddef.h>
#include <stdint.h>

#include "ingest/ingest.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const enum tr_kind kinds[] = { TR_KIND_BTDF, TR_KIND_BRDF };
	static const enum tr_side sides[] = { TR_SIDE_FRONT, TR_SIDE_BACK };
	struct tr_incidence inc;
	struct tr_pab_info info;
	struct tr_err err = TR_ERR_INIT;
	int k, s;

	for (k = 0; k < 2; k++)
		for (s = 0; s < 2; s++) {
			if (tr_ingest_pabopto("fuzz", data, size, kinds[k],
			    sides[s], &inc, &info, &err) == 0)
				tr_incidence_release(&inc);
		}
	return 0;
}
