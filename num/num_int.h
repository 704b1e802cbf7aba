/* num_int.h - what the files of num/ share: the fine test grid of the
 * quadrature.  Not installed. */
#ifndef TR_NUM_NUM_INT_H
#define TR_NUM_NUM_INT_H

#define TR_NUM__FINE	1.0		/* degrees: fine cells, test grid */
#define TR_NUM__NTH	90		/* fine cells in theta */
#define TR_NUM__NPH	360		/* fine cells in phi */

#include <stddef.h>

struct tr_err;
struct tr_num_harm;
struct tr_num_quad;
struct tr_num_gap_ws;
struct tr_num_cone_ws;
struct tr_incidence;

/* tr_num_harm_fit made the plain way (isa 0: the normal equations in
 * SSE2 code, each sample's basis row made again for the residuals) or
 * with TR_NUM__HARM_AVX (the AVX build of the same code when the
 * processor has it) and TR_NUM__HARM_KEEP (the rows kept from the sums
 * for the residuals), which is what tr_num_harm_fit does: the same bits
 * every way (test num_harm_fit_isa_same). */
enum {
	TR_NUM__HARM_AVX = 1 << 0,
	TR_NUM__HARM_KEEP = 1 << 1
};
int	tr_num__harm_fit_isa(const double *theta_deg, const double *phi_deg,
	    const double *value, const size_t *idx, size_t n, int m_max,
	    int isa, struct tr_num_harm *out, struct tr_err *err);

/* tr_num_cone_annulus made the plain way (way 0: each split cell's
 * sub-cell columns made again, each count a bisection of all columns; w
 * unused) or as tr_num_cone_annulus_ws does (way 1: the columns of one
 * pass kept by their cell's bounds, their cos and sin kept in w when it
 * is not NULL, each count started from the last sub-cell row's): the
 * same bits (test num_cones_way_same). */
int	tr_num__cone_annulus_way(struct tr_num_cone_ws *w,
	    const struct tr_num_quad *q, const struct tr_incidence *inc,
	    double theta_c_deg, double phi_c_deg, double r_cone_deg,
	    double r_out_deg, double *cone, double *cone_sr, double *annulus,
	    double *annulus_sr, int way, struct tr_err *err);

/* tr_num_max_gap_ws searched the plain way (way 0: every uncovered test
 * direction in order) or as tr_num_max_gap_ws does (way 1: only those
 * whose own row's nearest covered columns bound them below the largest
 * gap so far, the lowest bound first): the same bits (test
 * num_max_gap_way_same). */
int	tr_num__max_gap_way(struct tr_num_gap_ws *w,
	    const struct tr_num_quad *q, const struct tr_incidence *inc,
	    int way, double *gap_deg);

#endif
