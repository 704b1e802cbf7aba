/* btdfmap.h - raster maps of one outgoing hemisphere for the report: a
 * false-colour PNG with its colour bar, and a float EXR of the BSDF
 * itself for further analysis (docs/exports.md, "report").
 *
 * Both are TR_BTDFMAP_SIDE pixels square in the equidistant polar
 * projection of the SVG plots: the centre is the normal, the rim 90
 * degrees, phi_out 0 to the right and counter-clockwise (seen from the
 * front face, docs/conventions.md).  A pixel takes the value of the cell
 * (sector, lattice cell) holding the direction of its centre, or of the
 * nearest scattered sample within nn_radius_deg; pixels outside the disk
 * or covered by no cell are NaN in the EXR and grey (outside: white) in
 * the PNG, which also has thin white rings at 30 and 60 degrees.  The
 * PNG is the map alone: its colour bar, with ticks and unit, is an SVG
 * (tr_svg_colour_bar), since a raster has no legible text.  Encoded through common/image.h, so equal input gives equal
 * bytes. */
#ifndef TR_EXPORT_BTDFMAP_H
#define TR_EXPORT_BTDFMAP_H

#include <stddef.h>

#include "common/err.h"
#include "export/svg.h"

#define TR_BTDFMAP_SIDE		256	/* the map, pixels */
#define TR_BTDFMAP_PNG_WIDTH	TR_BTDFMAP_SIDE	/* the map alone */

/* The colour scale of a map, chosen as the SVG plot's: linear from 0 to
 * hi (a round number), or logarithmic over the decades lo..hi when the
 * largest value is over 30 times the median. */
struct tr_btdfmap_scale {
	int	log;
	double	lo, hi;			/* log: decades; linear: values */
};

/* Render the n cells (export/svg.h; dots when th_hi <= th_lo) on the
 * colour scale fitted to shared (e.g. every BTDF value of the product,
 * so that all its maps read alike), or to these cells when shared is
 * NULL.  On success *png and *exr (malloc'ed, free()) hold the two
 * files, *scale the PNG's colour scale.  Returns 0, TR_ENOMEM or the
 * encoder's error. */
int	tr_btdfmap_render(const struct tr_svg_cell *cells, size_t n,
	    double nn_radius_deg, const struct tr_svg_stats *shared,
	    unsigned char **png, size_t *png_len, unsigned char **exr,
	    size_t *exr_len, struct tr_btdfmap_scale *scale,
	    struct tr_err *err);

/* The colour scale tr_btdfmap_render gives the same cells and shared,
 * without rendering or encoding anything.  Returns 0 or TR_ENOMEM. */
int	tr_btdfmap_scale_of(const struct tr_svg_cell *cells, size_t n,
	    const struct tr_svg_stats *shared, struct tr_btdfmap_scale *scale,
	    struct tr_err *err);

#endif
