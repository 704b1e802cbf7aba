/* bsdfplot.h - the report's plots of a product that came as BSDF XML
 * (export/bsdfplot.c): bands.svg, T(theta) and R(theta) per side and
 * band, and matrix-BAND-DIRECTION.svg, a heat map of each Klems block. */
#ifndef TR_EXPORT_BSDFPLOT_H
#define TR_EXPORT_BSDFPLOT_H

#include <stddef.h>

#include "common/model.h"
#include "common/xmlw.h"

/* Nonzero when s has a BSDF XML document with a Klems block to plot. */
int	tr_bsdfplot_has(const struct tr_submission *s);
/* Nonzero when block i of d gets a heat map. */
int	tr_bsdfplot_block_plotted(const struct tr_bsdf_doc *d, size_t i);
/* The heat map's file name of block b: "matrix-visible-transmission-
 * front.svg". */
void	tr_bsdfplot_matrix_name(const struct tr_bsdf_block *b, char *out,
	    size_t len);
/* Write the plots, each handed to emit(arg, w, name); tname is the
 * product's name for the titles.  0 (nothing when there is nothing to
 * plot) or the first error. */
int	tr_bsdfplot_write(const struct tr_submission *s, const char *tname,
	    int (*emit)(void *arg, struct tr_xmlw *w, const char *name),
	    void *arg, struct tr_err *err);

#endif
