/* sphtri_int.h - Delaunay triangulation of directions on the unit sphere
 * (CGAL's Delaunay_triangulation_on_sphere_2), and point location with
 * barycentric weights in it: the scattered-data interpolator of the BSDF
 * XML writer (export/bsdfxml.c).  A C interface to export/sphtri.cc; no
 * C++ exception crosses it.
 *
 * The triangulation is built once with CGAL and then copied into plain
 * arrays (vertices, triangles, neighbours, edge normals), and CGAL's
 * structure is freed: locating walks those arrays, so a built
 * triangulation costs about 100 bytes per triangle and can be searched
 * from several threads at once. */
#ifndef TR_EXPORT_SPHTRI_INT_H
#define TR_EXPORT_SPHTRI_INT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TR_EXPORT__SPHTRI_MAX_POINTS	4000000	/* per triangulation */

struct tr_export__sphtri;			/* opaque */

/* Triangulate the n directions xyz[3 i .. 3 i + 2] (any nonzero length;
 * each is projected onto the unit sphere).  Directions closer than about
 * 1e-7 rad to an earlier one are merged into it: the earlier index is
 * the one locate reports.  The points need not cover the sphere, but a
 * direction outside their spherical convex hull then has no triangle
 * (see tr_export__sphtri_locate).  *out is freed with tr_export__sphtri_free().  Returns
 * 0, or -1 with a message in errbuf (errlen bytes, may be 0): fewer than
 * 3 distinct directions, all on one great circle, a zero or non-finite
 * vector, more than TR_EXPORT__SPHTRI_MAX_POINTS, out of memory, or any failure
 * inside CGAL. */
int	tr_export__sphtri_build(struct tr_export__sphtri **out, const double *xyz, size_t n,
	    char *errbuf, size_t errlen);

/* Locate dir (any nonzero length): idx[] gets the input indices of the
 * corners of the triangle holding it and bary[] their weights, each >= 0,
 * summing to 1: the planar barycentric coordinates of the point where the
 * ray along dir meets the triangle's flat face (so the interpolant is
 * linear along every edge, continuous across edges and exact at the
 * vertices).  Returns 0; or 1 when dir lies outside the triangulated
 * part of the sphere, and then idx[0] is the nearest vertex, with weight
 * 1 (idx[1] = idx[2] = idx[0], weights 0); or -1 for a zero or
 * non-finite dir (nothing is written).
 *
 * tr_export__sphtri_locate_from starts its walk at triangle *hint (any value;
 * out-of-range values start at triangle 0) and leaves the triangle found
 * in *hint: locating a sequence of nearby directions with one hint takes
 * a step or two each. */
int	tr_export__sphtri_locate(const struct tr_export__sphtri *t, const double dir[3],
	    size_t idx[3], double bary[3]);
int	tr_export__sphtri_locate_from(const struct tr_export__sphtri *t, const double dir[3],
	    size_t *hint, size_t idx[3], double bary[3]);

/* Counts: distinct vertices and triangles (ghost triangles, which fill the
 * part of the sphere outside the points' hull, not included). */
size_t	tr_export__sphtri_nvertices(const struct tr_export__sphtri *t);
size_t	tr_export__sphtri_ntriangles(const struct tr_export__sphtri *t);

void	tr_export__sphtri_free(struct tr_export__sphtri *t);	/* NULL is a no-op */

#ifdef __cplusplus
}
#endif

#endif
