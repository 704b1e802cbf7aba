/* fuzz_sector.c - libFuzzer target for the sector grid reader. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "ingest/ingest.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_gonio_set set;
	struct tr_err err = TR_ERR_INIT;

	memset(&set, 0, sizeof(set));
	tr_provenance_init(&set.prov);
	(void)tr_ingest_sector_grid("fuzz", data, size, TR_KIND_BTDF, &set,
	    &err);
	tr_gonio_set_release(&set);
	return 0;
}
