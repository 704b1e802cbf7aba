/* num_int.h - what the files of num/ share: the fine test grid of the
 * quadrature.  Not installed. */
#ifndef TR_NUM_NUM_INT_H
#define TR_NUM_NUM_INT_H

#define TR_NUM__FINE	1.0		/* degrees: fine cells, test grid */
#define TR_NUM__NTH	90		/* fine cells in theta */
#define TR_NUM__NPH	360		/* fine cells in phi */

#endif
