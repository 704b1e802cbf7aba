/* formats_int.h - every export format: TR_EXPORT_FORMAT(name, version,
 * summary, use, writer, qa_need) rows (use: what a practitioner takes it
 * for; qa_need: what the writer reads of the QA run, a tr_qa_run_some
 * mask, TR_QA_NEED_ALL unless the writer reads less), expanded by
 * export.c into tr_export_formats[];
 * the writers are declared above them.  Add a format by adding its
 * writer file, its declaration and one row. */
#ifndef TR_EXPORT_FORMATS_INT_H
#define TR_EXPORT_FORMATS_INT_H
#include "export/export.h"

/* -- declarations -- */
/* The output of format f (another one) from ctx, for a writer that
 * embeds or lists it: taken from ctx->memo when made already, else made
 * now into *tmp (released by the caller with tr_export_out_release) or,
 * with a memo, kept there.  *out points at it (borrowed).  Returns what
 * tr_export_run returned, with why filled in as it filled it. */
int	tr_export__other(const struct tr_export_ctx *ctx,
	    const struct tr_export_format *f, struct tr_export_out *tmp,
	    const struct tr_export_out **out, struct tr_err *why);
int	tr_export__bsdf_xml(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
/* For tests: the tensor-tree writer's model of set (match_deg, max_hole_deg:
 * the QA profile's) asked n_queries times for its measured shape at a
 * cell of a grid, random (seed) grids (32 .. 1024, and 48, which is not
 * kept), cells (half of them asked for again), incidences (the groups'
 * own angles, midpoints, beyond the measured range, and any), once
 * through the kept group values and once computed afresh; *n_diff gets
 * how many differed in any bit, *n_kept how many values were kept.
 * max_sparse > 0 caps the fine grids' table (0: the writer's cap).
 * Returns 0 or a model error (ttree.c). */
struct tr_gonio_set;
int	tr_export__ttree_memo_check(const struct tr_gonio_set *set,
	    double match_deg, double max_hole_deg, size_t max_sparse,
	    unsigned long seed, size_t n_queries, size_t *n_diff,
	    size_t *n_kept, struct tr_err *err);
/* The bsdf-xml export of a product that came as BSDF XML: the document
 * as it came in (export/bsdfdoc.c). */
int	tr_export__bsdf_doc(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
/* Append kb as an <AngleBasis> element, every angle in the fewest digits
 * that read back exactly (bsdfdoc.c). */
struct tr_klems_basis;
int	tr_export__angle_basis(const struct tr_klems_basis *kb,
	    struct tr_buf *b, struct tr_err *err);
/* Append indent<name attrs>text</name> and a newline to b, text escaped:
 * on one line but for the free-text Comments (bsdfxml.c). */
int	tr_export__put_element(struct tr_buf *b, const char *indent,
	    const char *name, const char *attrs, const char *text,
	    struct tr_err *err);
/* Append text to b as an XML comment: escaped, no "--" (bsdfxml.c). */
int	tr_export__xml_comment(struct tr_buf *b, const char *text,
	    struct tr_err *err);
/* The bsdf-ttree export: TensorTree3 from gonio data (ttree.c). */
int	tr_export__bsdf_ttree(const struct tr_export_ctx *ctx,
	    struct tr_export_out *out, struct tr_err *err);
/* WINDOW's DeviceType for a registry product type ("Other" when none
 * fits; bsdfxml.c). */
const char *tr_export__device_type(const char *product_type);
/* The relative standard uncertainties of a version's numbers and the
 * factors of ctx's variant (uncert.c). */
struct tr_export__unc {
	double	t, r;			/* relative, 1 sigma; NaN: no data */
	char	t_why[160], r_why[160];	/* where each came from */
	int	sign;			/* -1 low, +1 high, 0 nominal */
	double	ft, fr;			/* 1 + sign u (1 when NaN) */
};
void	tr_export__uncertainty(const struct tr_export_ctx *ctx,
	    struct tr_export__unc *u);
/* "low", "high" or NULL for flags. */
const char *tr_export__variant_name(int flags);
/* Append the "uncertainty:" and "variant:" lines, each after prefix. */
int	tr_export__uncertainty_lines(const struct tr_export_ctx *ctx,
	    const char *prefix, struct tr_buf *b, struct tr_err *err);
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
TR_EXPORT_FORMAT("bsdf-xml", 2, "WINDOW BSDF XML: an imported file as it "
    "came in (every band and block), else Klems Full, Visible",
    "WINDOW or IGSDB work (thermal and solar too when the file came "
    "with them); Radiance's BSDF material for annual simulations with "
    "complex fenestration",
    tr_export__bsdf_xml,
    (1u << TR_QA_ROTATIONAL_INVARIANCE) | TR_QA_NEED_DERIVED)
TR_EXPORT_FORMAT("bsdf-ttree", 2, "BSDF XML with Radiance tensor trees "
    "(TensorTree3, isotropic) built from the gonio data",
    "Radiance's BSDF material where T(theta) must follow the measured "
    "curve more finely than the Klems bands (within 1 % at every angle "
    "of 0-75 degrees)",
    tr_export__bsdf_ttree,
    (1u << TR_QA_ROTATIONAL_INVARIANCE) | TR_QA_NEED_DERIVED)
TR_EXPORT_FORMAT("trans-normal", 1, "Radiance trans, total "
    "transmittance T(0)",
    "a quick Radiance model for direct sun near normal incidence; "
    "states how far it strays at other angles",
    tr_export__trans_normal, TR_QA_NEED_ALL)
TR_EXPORT_FORMAT("trans-diffuse", 1, "Radiance trans, total "
    "transmittance T_dd (diffuse-diffuse)",
    "a quick Radiance model under a uniform or overcast sky: daylight "
    "factors",
    tr_export__trans_diffuse, TR_QA_NEED_ALL)
TR_EXPORT_FORMAT("transdata", 2, "Radiance transdata with .cal and .dat: "
    "the sphere's T(theta) for direct light",
    "Radiance daylight simulations, annual ones (daylight autonomy) "
    "included, with transmission that follows the angle of incidence",
    tr_export__transdata, TR_QA_NEED_ALL)
TR_EXPORT_FORMAT("bundle", 1, "tar.gz of every export, the QA report, "
    "the raw files and SHA256SUMS",
    "an archive, a review or a tender: everything, with the raw files "
    "and the checksums",
    tr_export__bundle, TR_QA_NEED_ALL)
TR_EXPORT_FORMAT("json", 1, "JSON record: product, derived quantities, "
    "QA summary, provenance, hashes of the other exports",
    "databases and scripts: every number with its provenance and the QA "
    "verdicts",
    tr_export__json, TR_QA_NEED_ALL)
TR_EXPORT_FORMAT("scene", 1, "Radiance reference room: the seed study's "
    "side-lit test room with the product in every exported form",
    "checking the product in the study's reference room with Radiance, "
    "model against model",
    tr_export__scene, TR_QA_NEED_ALL)
#endif
