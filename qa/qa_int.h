/* qa_int.h - what the files of qa/ share: the prepared run context,
 * result building and the check entry points (the geometry, quadrature
 * and evaluation between samples are num/'s).  Not installed. */
#ifndef TR_QA_QA_INT_H
#define TR_QA_QA_INT_H

#include <stddef.h>
#include <stdint.h>

#include "common/err.h"
#include "common/model.h"
#include "num/angle.h"
#include "num/curve.h"
#include "num/quad.h"
#include "qa/qa.h"

/* --- the prepared run (run.c) ----------------------------------------- */

struct tr_qa__set {
	const struct tr_gonio_set *gs;
	size_t		 index;		/* in sub->sets */
	struct tr_num_quad *quad;	/* one per incidence */
	double		*tau;		/* hemispherical integral per inc */
	double		 rel_unc;	/* resolved */
	double		 det_limit;	/* resolved, sr^-1 */
};

struct tr_qa__ctx {
	const struct tr_submission *sub;
	const struct tr_qa_profile *p;
	size_t		 n_sets;
	struct tr_qa__set *sets;
	int		 isotropic;	/* resolved after rotational inv. */
	/* reflectance split of the derived side, for the derived struct */
	int		 have_split;
	double		 rd_mean, rs_mean, rdh_mean;
};

/* Absolute uncertainty of sphere curve cv at theta (where it has the
 * value value): its uncertainty column when every entry is positive,
 * else its provenance relative_uncertainty (else the profile's sphere
 * default) times value. */
double	tr_qa__curve_abs_unc(const struct tr_qa__ctx *c,
	    const struct tr_sphere_curve *cv, double theta_deg, double value);
/* The first sphere curve of quantity q on side, or NULL. */
const struct tr_sphere_curve *tr_qa__curve_for(const struct tr_qa__ctx *c,
	    enum tr_quantity q, enum tr_side side);
/* Do incidences a and b have the same direction (theta within
 * theta_match, phi within phi_match, phi ignored at normal incidence or
 * when any_phi)? */
int	tr_qa__same_inc(const struct tr_qa__ctx *c, double th_a, double ph_a,
	    double th_b, double ph_b, int any_phi);

/* --- results (result.c) ------------------------------------------------ */

void	tr_qa__result_init(struct tr_qa_result *r, enum tr_qa_rule rule);
void	tr_qa__result_release(struct tr_qa_result *r);
void	tr_qa__metric(struct tr_qa_result *r, const char *name, double v);
void	tr_qa__reason(struct tr_qa_result *r, const char *fmt, ...)
	    __attribute__((format(printf, 2, 3)));
/* Name the table's columns (at most TR_QA_MAX_COLS, NULL-terminated). */
void	tr_qa__table_cols(struct tr_qa_result *r, const char *const *cols);
int	tr_qa__table_row(struct tr_qa_result *r, const double *v,
	    struct tr_err *err);
enum tr_qa_verdict tr_qa__worse(enum tr_qa_verdict a, enum tr_qa_verdict b);

/* Append v as "%g" to a comma-separated list for a reason ("60, 75"),
 * once; "..." ends a full list. */
void	tr_qa__list_add(char *buf, size_t len, double v);

/* Deviation statistics: count, max, and sums weighted by w (projected
 * solid angle, or 1). */
struct tr_qa__stat {
	size_t	n;
	double	min, max, sw, swd, swd2, swb;	/* swb: weight beyond tol */
};

void	tr_qa__stat_init(struct tr_qa__stat *s);
void	tr_qa__stat_add(struct tr_qa__stat *s, double d, double w, double tol);
void	tr_qa__stat_merge(struct tr_qa__stat *to, const struct tr_qa__stat *s);
double	tr_qa__stat_rms(const struct tr_qa__stat *s);
double	tr_qa__stat_mean(const struct tr_qa__stat *s);
double	tr_qa__stat_share(const struct tr_qa__stat *s);

/* Verdict from deviation statistics: pass if max <= tol, warn if the
 * weighted share beyond tol is at most outlier_share, else fail. */
enum tr_qa_verdict tr_qa__dev_verdict(double max, double share, double tol,
	    double outlier_share);

/* --- checks (check_*.c) ------------------------------------------------ */

int	tr_qa__check_rotational(struct tr_qa__ctx *c, struct tr_qa_result *r,
	    struct tr_err *err);
int	tr_qa__check_diffuser(struct tr_qa__ctx *c, struct tr_qa_result *r,
	    struct tr_err *err);
int	tr_qa__check_reciprocity(struct tr_qa__ctx *c, struct tr_qa_result *r,
	    struct tr_err *err);
int	tr_qa__check_gonio_sphere(struct tr_qa__ctx *c,
	    struct tr_qa_result *r, struct tr_err *err);
int	tr_qa__check_energy(struct tr_qa__ctx *c, struct tr_qa_result *r,
	    struct tr_err *err);
int	tr_qa__check_split(struct tr_qa__ctx *c, struct tr_qa_result *r,
	    struct tr_err *err);
int	tr_qa__check_noise(struct tr_qa__ctx *c, struct tr_qa_result *r,
	    struct tr_err *err);
int	tr_qa__check_coverage(struct tr_qa__ctx *c, struct tr_qa_result *r,
	    struct tr_err *err);
int	tr_qa__check_provenance(struct tr_qa__ctx *c, struct tr_qa_result *r,
	    struct tr_err *err);

#endif
