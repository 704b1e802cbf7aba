/* fuzz_bundleparts.c - libFuzzer target for the reader of a bundle's
 * bundle.json (ingest/bundleparts.c): any bytes, as a .tar.gz or not;
 * the reader must return a code, and an object only on success. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <jansson.h>

#include "ingest/bundleparts.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_err err = TR_ERR_INIT;
	json_t *j = NULL;
	int rc;

	rc = tr_ingest_bundle_parts(data, size, &j, &err);
	if ((rc == 0) != (j != NULL) || (rc == 0 && !json_is_object(j)))
		abort();
	if (rc < 0 && err.msg[0] == '\0')
		abort();
	json_decref(j);
	return 0;
}
