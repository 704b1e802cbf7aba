/* formats_int.h - every export format: TR_EXPORT_FORMAT(name, version,
 * summary, writer) rows, expanded by export.c into tr_export_formats[];
 * the writers are declared above them.  Add a format by adding its
 * writer file, its declaration and one row. */
#ifndef TR_EXPORT_FORMATS_INT_H
#define TR_EXPORT_FORMATS_INT_H
#include "export/export.h"

/* -- declarations -- */
int	tr_export__bsdf_xml(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
int	tr_export__trans_normal(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
int	tr_export__trans_diffuse(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
int	tr_export__transdata(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
int	tr_export__bundle(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
int	tr_export__json(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
int	tr_export__scene(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);

#endif

#ifdef TR_EXPORT_FORMAT
/* -- rows -- */
TR_EXPORT_FORMAT("bsdf-xml", 1, "WINDOW BSDF XML, Klems Full basis, Visible",
    tr_export__bsdf_xml)
TR_EXPORT_FORMAT("trans-normal", 1, "Radiance trans, total "
    "transmittance T(0)", tr_export__trans_normal)
TR_EXPORT_FORMAT("trans-diffuse", 1, "Radiance trans, total "
    "transmittance T_dd (diffuse-diffuse)", tr_export__trans_diffuse)
TR_EXPORT_FORMAT("transdata", 1, "Radiance transdata with .cal and .dat: "
    "the sphere's T(theta) for direct light", tr_export__transdata)
TR_EXPORT_FORMAT("bundle", 1, "tar.gz of every export, the QA report, "
    "the raw files and SHA256SUMS", tr_export__bundle)
TR_EXPORT_FORMAT("json", 1, "JSON record: product, derived quantities, "
    "QA summary, provenance, hashes of the other exports", tr_export__json)
TR_EXPORT_FORMAT("scene", 1, "Radiance reference room: the seed study's "
    "side-lit test room with the product in every exported form",
    tr_export__scene)
#endif
