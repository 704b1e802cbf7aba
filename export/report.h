/* report.h - the QA report of one product version as a directory of
 * files: plots (SVG), maps (PNG, EXR), and the QA table as Markdown and
 * HTML.
 *
 * Plain structs in (the submission and a QA run of it), files out; the
 * database is never touched, so the caller decides where the version and
 * the run come from.  The output depends on nothing but the input: no
 * clock, no locale, no environment (writing twice gives the same bytes). */
#ifndef TR_EXPORT_REPORT_H
#define TR_EXPORT_REPORT_H

#include "common/err.h"
#include "common/model.h"
#include "qa/qa.h"

#define TR_REPORT_PATH_MAX	4096

/* What the report says about where the data came from. */
struct tr_report_info {
	const char	*product;	/* slug; NULL: sub->product_slug */
	int		 version;	/* 0: not a stored version */
	const char	*created_at;	/* the version's; NULL: not shown */
	const char	*profile;	/* label of the QA profile; NULL:
					 * "default" */
	int		 per_incidence_scale;	/* 0: one colour scale for
					 * every polar plot and map of the
					 * product (fitted to all its BTDF
					 * values); 1: each its own */
	int		 no_images;	/* 1: the PNG and EXR maps are
					 * named, with their scales, as a
					 * full build would (when the image
					 * plugin is there), but neither
					 * encoded nor added: for a caller
					 * that shows the report's plan and
					 * builds the images when asked
					 * (the catalog's page).  Every
					 * other file is the same bytes */
};

/* Write the report of sub and its QA run into dir, creating dir and its
 * parents when missing (an existing directory is reused; files of the
 * same names are replaced, other files are left alone):
 *   transmittance.svg       T_dh(theta_in): sphere curve and gonio points
 *                           per phi_in plane, with error bars; the angles
 *                           without overlap marked
 *   btdf-THETA-PHI.svg      per BTDF incidence (front side; a back-side
 *                           set is "btdf-back-THETA-PHI.svg", a further
 *                           set of the same side adds "-sN"): polar plot
 *   btdf-THETA-PHI.png      the same incidence as a false-colour map
 *                           (export/btdfmap.h)
 *   btdf-scale.svg          the maps' colour bar, ticks and unit: one for
 *                           the product, whose plots and maps share one
 *                           scale; with per_incidence_scale, one per map,
 *                           btdf-THETA-PHI-scale.svg
 *   btdf-THETA-PHI.exr      and as a float map of the BSDF, NaN where
 *                           nothing was measured (the two maps are left
 *                           out, and qa.md and index.html say so, when
 *                           the image plugin is missing: common/image.h)
 *   qa.md, index.html       checks, derived quantities, the gonio-sphere
 *                           table, links to (and in HTML, images of) the
 *                           plots
 * Each file is written atomically.  wrote (may be NULL) is called with
 * each path written, in that order.  Returns 0; TR_EIO naming the path
 * (dir exists but is not a directory, cannot be created or written),
 * TR_ENOMEM, TR_ETOOBIG (a file above TR_XMLW_MAX_BYTES). */
int	tr_report_write(const char *dir, const struct tr_submission *sub,
	    const struct tr_qa_run *run, const struct tr_report_info *info,
	    void (*wrote)(const char *path, void *arg), void *arg,
	    struct tr_err *err);

/* The same files in memory, each added to out (export/export.h) under
 * its own name, so that the bundle export can carry the report (in a
 * directory of its own, where the HTML's links hold). */
struct tr_export_out;
int	tr_report_build(struct tr_export_out *out,
	    const struct tr_submission *sub, const struct tr_qa_run *run,
	    const struct tr_report_info *info, struct tr_err *err);

/* One polar BTDF plot of the report and its maps, as index.html and
 * qa.md show them: file names in out (png and exr "" when the maps
 * were left out), the caption and the PNG's colour scale as text. */
struct tr_report_map {
	char	 svg[160], png[160], exr[160];
	char	 bar[160];		/* the map's colour bar (SVG) */
	char	 caption[128];		/* "θ_in 0°, φ_in 0°" (UTF-8) */
	char	 scale[128];		/* "0 to 0.08 sr⁻¹, linear" */
	size_t	 set;			/* index in sub->sets */
};

/* tr_report_build, also telling its plots: *maps (malloc'ed, free();
 * NULL when there are none) gets one entry per polar BTDF plot, in the
 * report's order, *n_maps their number.  Returns as tr_report_build. */
int	tr_report_build_maps(struct tr_export_out *out,
	    struct tr_report_map **maps, size_t *n_maps,
	    const struct tr_submission *sub, const struct tr_qa_run *run,
	    const struct tr_report_info *info, struct tr_err *err);

#endif
