/* formats.h - every export format: TR_EXPORT_FORMAT(name, version,
 * summary, writer) rows, expanded by export.c into tr_export_formats[];
 * the writers are declared above them.  Add a format by adding its
 * writer file, its declaration and one row. */
#ifndef TR_EXPORT_FORMATS_H
#define TR_EXPORT_FORMATS_H
#include "export/export.h"

/* -- declarations -- */
int	tr_export__bundle(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
int	tr_export__json(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);

#endif

#ifdef TR_EXPORT_FORMAT
/* -- rows -- */
TR_EXPORT_FORMAT("bundle", 1, "tar.gz of every export, the QA report, "
    "the raw files and SHA256SUMS", tr_export__bundle)
TR_EXPORT_FORMAT("json", 1, "JSON record: product, derived quantities, "
    "QA summary, provenance, hashes of the other exports", tr_export__json)
#endif
