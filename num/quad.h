/* quad.h - quadrature over the outgoing hemisphere of one incidence
 * (the exact projected solid angle of sectors, lattice cells, nearest-
 * sample cells), evaluation between samples, integrals over cones and
 * annuli, the largest hole, and the nearest-neighbour index behind them.
 * On the plain structs of common/model.h; docs/qa.md has the methods and
 * their error bounds. */
#ifndef TR_NUM_QUAD_H
#define TR_NUM_QUAD_H

#include <stddef.h>
#include <stdint.h>

#include "common/err.h"
#include "common/model.h"

#define TR_NUM_NONE	SIZE_MAX	/* no sample */

/* Exact projected solid angle (dphi/2)(cos^2 theta1 - cos^2 theta2) and
 * solid angle dphi (cos theta1 - cos theta2), sr, of the sector
 * [theta1, theta2] x dphi (degrees). */
double	tr_num_sector_lambda_sr(double theta1_deg, double theta2_deg,
	    double dphi_deg);
double	tr_num_sector_omega_sr(double theta1_deg, double theta2_deg,
	    double dphi_deg);

enum tr_num_quad_method {
	TR_NUM_QUAD_SECTORS = 0,		/* exact Lambda of each sector */
	TR_NUM_QUAD_LATTICE = 1,		/* rings x regular azimuths: cells
					 * from midpoints, exact Lambda */
	TR_NUM_QUAD_NEAREST = 2		/* irregular points: 1 x 1 degree
					 * cells take the nearest sample */
};

/* Rings: the samples (or sector centres) of one theta, by phi. */
struct tr_num_ring {
	double	theta_deg;
	double	lo_deg, hi_deg;		/* the band its cells cover */
	size_t	start, n;		/* into tr_num_quad.order */
	double	phi0_deg, dphi_deg;	/* regular rings: first phi, step */
	int	regular;		/* equally spaced, or a single
					 * pole / full-circle sample */
};

/* Quadrature weights of one incidence: tau = sum weight_sr[i] value[i].
 * weight_sr[i] is the projected solid angle sample i stands for.  The
 * rings are for the checks and for evaluation between samples (for
 * sectors: of the sector centres, bands from the sector bounds). */
struct tr_num_quad {
	enum tr_num_quad_method method;
	size_t	 n;
	double	*weight_sr;
	double	 covered_sr;		/* sum of weights, <= pi */
	double	 uncovered_frac;	/* 1 - covered / pi, >= 0 */
	int	 lattice;		/* directions form a regular lattice */
	double	 nn_radius_deg;		/* NEAREST: a cell farther than this
					 * from every sample is uncovered */
	size_t	 n_ring;
	struct tr_num_ring *ring;
	size_t	*order;			/* sample indices by ring, phi */
	size_t	*ring_of;		/* ring of each sample */
};

/* Build the quadrature of inc (layout from its set) into *q, which owns
 * its arrays until tr_num_quad_release().  Points on a regular lattice
 * use TR_NUM_QUAD_LATTICE, other points TR_NUM_QUAD_NEAREST with radius
 * max_hole_deg / 2 (docs/qa.md).  Returns 0, TR_ENOMEM, or TR_ERANGE for
 * a non-finite value, theta outside 0..90 or bad sector bounds (then q
 * holds nothing). */
int	tr_num_quad_build(struct tr_num_quad *q, const struct tr_incidence *inc,
	    enum tr_layout layout, double max_hole_deg, struct tr_err *err);
void	tr_num_quad_release(struct tr_num_quad *q);	/* NULL is a no-op */
/* Free the rings of a TR_NUM_QUAD_NEAREST quadrature (ring, order and
 * ring_of; n_ring becomes 0), keeping its weights and totals: for a
 * caller that holds many at once and reads them only through the
 * weights and tr_num_eval (which, for NEAREST, reads no ring).  Other
 * methods are left as they are (their evaluation reads the rings). */
void	tr_num_quad_drop_rings(struct tr_num_quad *q);

/* sum weight_sr[i] value[i] over q->n values. */
double	tr_num_quad_integrate(const struct tr_num_quad *q, const double *value);

/* Integral of f cos(theta) dw over the directions whose angle from
 * (theta_c, phi_c) is in (r_in, r_out] degrees (r_in < 0: the whole cone
 * r_out), inside the covered hemisphere, into *integral, with the
 * projected solid angle of that region in *lambda_sr (may be NULL).
 * Each cell's value is constant over the cell; a cell crossing the
 * boundary is split into equal-Lambda sub-cells of about 0.25 degrees
 * (4 x 4 to 32 x 32).  Returns 0 or TR_ENOMEM. */
int	tr_num_cone_integral(const struct tr_num_quad *q,
	    const struct tr_incidence *inc, double theta_c_deg,
	    double phi_c_deg, double r_in_deg, double r_out_deg,
	    double *integral, double *lambda_sr, struct tr_err *err);
/* The cone (-1, r_cone] and the annulus (r_cone, r_out] around one axis
 * in one pass over the cells: the very numbers of the two
 * tr_num_cone_integral calls, made in about the time of one. */
int	tr_num_cone_annulus(const struct tr_num_quad *q,
	    const struct tr_incidence *inc, double theta_c_deg,
	    double phi_c_deg, double r_cone_deg, double r_out_deg,
	    double *cone, double *cone_sr, double *annulus,
	    double *annulus_sr, struct tr_err *err);
/* The same with the cosines and sines of the split cells' sub-cell
 * columns kept in w for further calls (on incidences whose cells have
 * the same bounds: a set's incidences on one lattice); the same numbers.
 * w is made by tr_num_cone_ws_new and freed with tr_num_cone_ws_free
 * (NULL a no-op), one per thread. */
struct tr_num_cone_ws;
int	tr_num_cone_ws_new(struct tr_num_cone_ws **out, struct tr_err *err);
void	tr_num_cone_ws_free(struct tr_num_cone_ws *w);
int	tr_num_cone_annulus_ws(struct tr_num_cone_ws *w,
	    const struct tr_num_quad *q, const struct tr_incidence *inc,
	    double theta_c_deg, double phi_c_deg, double r_cone_deg,
	    double r_out_deg, double *cone, double *cone_sr, double *annulus,
	    double *annulus_sr, struct tr_err *err);

/* --- nearest neighbour on the hemisphere (num/nn.c) ------------------ */

/* A bucket grid over unit vectors (z >= 0): exact nearest sample within a
 * radius.  Memory is O(n) plus at most 64 x 64 x 32 buckets. */
struct tr_num_nn {
	size_t	 n;
	double	*xyz;			/* 3n */
	int	 g, gz;			/* buckets in x, y and in z */
	double	 s;			/* bucket side */
	size_t	*start;			/* g * g * gz + 1 */
	size_t	*idx;			/* n */
};

int	tr_num_nn_build(struct tr_num_nn *nn, const struct tr_incidence *inc,
	    struct tr_err *err);
void	tr_num_nn_release(struct tr_num_nn *nn);
/* The sample nearest to v within max_rad (radians), or TR_NUM_NONE; its
 * angle in *ang (may be NULL). */
size_t	tr_num_nn_find(const struct tr_num_nn *nn, const double v[3],
	    double max_rad, double *ang);
/* The same answer as tr_num_nn_find, found faster when sample guess (an
 * index, or TR_NUM_NONE) is near v: the nearest sample of a neighbouring
 * query, say.  Its distance bounds the search; among samples as near as
 * each other the same one is returned. */
size_t	tr_num_nn_find_near(const struct tr_num_nn *nn, const double v[3],
	    double max_rad, size_t guess, double *ang);

/* --- evaluation between samples (num/field.c) ------------------------ */

/* Evaluates the BSDF of one incidence at any outgoing direction: bilinear
 * in (theta, phi) on a lattice (of samples or sector centres), the
 * containing sector for other sector grids, the nearest sample within
 * q->nn_radius_deg for other points. */
struct tr_num_eval {
	const struct tr_num_quad	*q;
	const struct tr_incidence *inc;
	struct tr_num_nn	 nn;	/* NEAREST only */
};

int	tr_num_eval_init(struct tr_num_eval *e, const struct tr_num_quad *q,
	    const struct tr_incidence *inc, struct tr_err *err);
void	tr_num_eval_release(struct tr_num_eval *e);
/* 0 and *out, or -1 when (theta, phi) is outside the covered part. */
int	tr_num_eval(const struct tr_num_eval *e, double theta_deg,
	    double phi_deg, double *out);

/* A quadrature cell: the region one sample's value stands for. */
struct tr_num_cell {
	double	th_lo, th_hi, ph_lo, ph_hi;	/* ph_hi - ph_lo <= 360 */
	size_t	sample;				/* TR_NUM_NONE: uncovered */
};

size_t	tr_num_n_cells(const struct tr_num_quad *q);
void	tr_num_get_cell(const struct tr_num_eval *e, size_t k,
	    struct tr_num_cell *c);

/* Largest hole: twice the largest angle from an uncovered direction of a
 * 1-degree test grid to the nearest covered one (sectors, lattice) or
 * from any test direction to the nearest sample's test cell (nearest),
 * degrees; 180 when nothing is covered. */
int	tr_num_max_gap(const struct tr_num_eval *e, double *gap_deg,
	    struct tr_err *err);
/* The same search with its tables and scratch made once for many
 * incidences (tr_num_gap_ws_new; freed with tr_num_gap_ws_free, NULL a
 * no-op; one per thread) and without an evaluator: the same answer as
 * tr_num_max_gap on an evaluator of q and inc.  Returns 0. */
struct tr_num_gap_ws;
int	tr_num_gap_ws_new(struct tr_num_gap_ws **out, struct tr_err *err);
void	tr_num_gap_ws_free(struct tr_num_gap_ws *w);
int	tr_num_max_gap_ws(struct tr_num_gap_ws *w, const struct tr_num_quad *q,
	    const struct tr_incidence *inc, double *gap_deg);

#endif
