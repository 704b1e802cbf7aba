/* bundleparts.h - the bundle export's bundle.json (export/bundle.c writes
 * it), read back for 'transreg export --verify' (docs/exports.md,
 * "bundle").  A reader of untrusted bytes: capped, with a fuzz target
 * (tests/fuzz/fuzz_bundleparts.c). */
#ifndef TR_INGEST_BUNDLEPARTS_H
#define TR_INGEST_BUNDLEPARTS_H

#include <stddef.h>

#include "common/err.h"

/* bundle.json, the bundle's list of its parts: "bundle_parts" (this
 * version), "product", "version", "exports" (the formats held), "report"
 * {"maps": "included" | "missing" | "not-applicable", "polar_plots",
 * "png_maps", "exr_maps", "maps_missing_because" when missing},
 * "raw_files".  The maps are the optional part: they need the image
 * plugin. */
#define TR_BUNDLE_PARTS_VERSION	1
#define TR_BUNDLE_PARTS_MAX	65536	/* bytes of bundle.json read */
struct json_t;
/* Read bundle.json from the bundle (a .tar.gz in memory) into *out
 * (json_decref it).  TR_ENOTFOUND when the bundle has none (made before
 * transreg wrote it), TR_EPARSE when it is not a bundle or the JSON is
 * bad, TR_ETOOBIG. */
int	tr_ingest_bundle_parts(const void *data, size_t len,
	    struct json_t **out, struct tr_err *err);

#endif
