/* bsdftree.h - Radiance tensor trees (num/bsdftree.c): lookups and
 * their Klems patch means. */
#ifndef TR_INGEST_BSDFTREE_H
#define TR_INGEST_BSDFTREE_H

#include "common/err.h"
#include "num/klems.h"
#include "common/model.h"

#define TR_TREE_MAX_DEPTH	24	/* nesting of braces */

/* An index of block db (tree 3 or 4, its shape and values); NULL with
 * err set when the shape is not a tree.  db must outlive it. */
void	*tr_tree_open(const struct tr_bsdf_block *db, struct tr_err *err);
void	 tr_tree_close(void *t);
/* The BSDF (sr^-1) for incident vector (ix, iy, .) (toward the source)
 * and outgoing (ox, oy, .), Radiance's frame (bsdf-xml.md section 7). */
double	 tr_tree_eval(const void *t, double ix, double iy, double ox,
	    double oy);
/* The integral of the tree over its outgoing coordinates (x1, x2; or
 * x1..x3) at x0, exactly, from its leaves: for TensorTree3, whose
 * outgoing square keeps projected solid angle (area pi), pi times it is
 * the hemispherical sum (T or R) that an incidence at x0 renders. */
double	 tr_tree_slice_integral(const void *t, double x0);
/* m[o * N + i] = the mean of the tree over row patch o of basis kb for
 * the incidence at the centre of column patch i (N = kb->npatches). */
int	 tr_tree_klems(const struct tr_bsdf_block *db,
	    const struct tr_klems_basis *kb, double *m, struct tr_err *err);

#endif
