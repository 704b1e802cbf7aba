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

/* tr_num_harm_fit with its normal equations made by the plain code (isa
 * 0) or by the best the processor has (isa 1: AVX when it has it, which
 * is what tr_num_harm_fit uses): the same bits either way (test
 * num_harm_fit_isa_same). */
int	tr_num__harm_fit_isa(const double *theta_deg, const double *phi_deg,
	    const double *value, const size_t *idx, size_t n, int m_max,
	    int isa, struct tr_num_harm *out, struct tr_err *err);

#endif
