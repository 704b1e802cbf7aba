/* summary.h - the figures practitioners compare (the IGSDB columns), from
 * a product's BSDF XML document (qa/summary.c). */
#ifndef TR_QA_SUMMARY_H
#define TR_QA_SUMMARY_H

#include "common/model.h"

/* Every field is NaN when the document has no block for it. */
enum tr_summary_col {
	TR_SUM_T_VIS_FRONT = 0,	/* T_vis at normal incidence, front */
	TR_SUM_T_VIS_BACK,
	TR_SUM_R_VIS_FRONT,	/* R_vis at normal incidence */
	TR_SUM_R_VIS_BACK,
	TR_SUM_TDD_FRONT,	/* T_dd, Visible: diffuse-diffuse */
	TR_SUM_TDD_BACK,
	TR_SUM_RDD_FRONT,	/* R_dd, Visible */
	TR_SUM_RDD_BACK,
	TR_SUM_TDIR_FRONT,	/* the direct (through) part of T_vis at
				 * normal incidence: the normal patch */
	TR_SUM_TDIR_BACK,
	TR_SUM_T_SOL_FRONT,	/* T_sol at normal incidence (Solar band) */
	TR_SUM_T_SOL_BACK,
	TR_SUM_R_SOL_FRONT,
	TR_SUM_R_SOL_BACK,
	TR_SUM_N
};

struct tr_summary {
	double		 v[TR_SUM_N];
	const char	*from[TR_SUM_N];	/* where a value comes from
						 * ("bsdf-xml", "sphere curve",
						 * "gonio"), static text */
	const char	*why[TR_SUM_N];		/* a NaN: why it cannot be
						 * derived, static text */
};

/* The column's name ("t_vis_front": a stored column, an API parameter
 * and a JSON key) and a label for people ("T_vis front"). */
const char	*tr_summary_name(enum tr_summary_col c);
const char	*tr_summary_label(enum tr_summary_col c);
/* The column called name, or -1. */
int		 tr_summary_find(const char *name);

/* The summary of document d: for each Klems block of band Visible (and
 * Solar for the _sol columns), T or R at normal incidence is
 * sum_o M[o][0] Lambda_o, the hemispherical-hemispherical value
 * (1/pi) sum_i Lambda_i sum_o M[o][i] Lambda_o, the direct part
 * M[0][0] Lambda_0; a tensor tree is taken through its Klems Full patch
 * means (num/bsdftree.c).  Returns 0, or a negative TR_E* code with
 * err set (out of memory). */
int	tr_summary_of(const struct tr_bsdf_doc *d, struct tr_summary *out,
	    struct tr_err *err);

/* The same columns from gonio sets and sphere curves (a product without
 * a BSDF XML document), each side from its own data:
 *  - T_vis and R_vis at normal incidence: the sphere curve's value at 0
 *    (its first angle within 2.5 deg), else the hemispherical integral
 *    of the gonio incidences within 2.5 deg of the normal (their mean);
 *  - T_dd and R_dd: the hemispherical average (num/curve.h, tr_num_tdd)
 *    of the sphere curve, else of the gonio T(theta) or R(theta) (the
 *    incidences within 2.5 deg of each other averaged), when it has two
 *    angles or more;
 *  - the direct part: the normal incidence's polar-cap sector (value
 *    times its projected solid angle, as a BSDF matrix's normal patch)
 *    when the gonio data are a sector grid; scattered gonio samples and
 *    sphere curves cannot tell the through beam from light scattered
 *    near it;
 *  - T_sol, R_sol: never (one band).
 * A column that cannot be derived is NaN with why[] saying so.  Returns
 * 0, or TR_ENOMEM / TR_ERANGE (a set the quadrature refuses). */
int	tr_summary_of_data(const struct tr_submission *s,
	    struct tr_summary *out, struct tr_err *err);

/* The summary of a submission: of its first BSDF XML document if it has
 * one, else of its data (tr_summary_of_data). */
int	tr_summary_of_sub(const struct tr_submission *s,
	    struct tr_summary *out, struct tr_err *err);

#endif
