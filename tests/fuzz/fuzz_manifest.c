/* fuzz_manifest.c - libFuzzer target for the manifest reader.  The base
 * directory does not exist, so every file reference fails cleanly; what
 * is exercised is the JSON checking. */
#include <stddef.h>
#include <stdint.h>

#include "ingest/ingest.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *sub = NULL;

	if (tr_ingest_manifest_mem("manifest.json", "/nonexistent/fuzz",
	    data, size, &sub, &err) == 0)
		tr_submission_free(sub);
	return 0;
}
