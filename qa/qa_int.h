/* qa_int.h - what the files of qa/ share: geometry helpers, the nearest-
 * neighbour index, BSDF evaluation between samples, the prepared run
 * context, result building and the check entry points.  Not installed. */
#ifndef TR_QA_QA_INT_H
#define TR_QA_QA_INT_H

#include <stddef.h>
#include <stdint.h>

#include "common/err.h"
#include "common/model.h"
#include "qa/qa.h"

#define TR_QA__PI	3.14159265358979323846
#define TR_QA__D2R	(TR_QA__PI / 180.0)
#define TR_QA__NONE	SIZE_MAX	/* no sample */
#define TR_QA__FINE	1.0		/* degrees: fine cells, test grid */
#define TR_QA__NTH	90		/* fine cells in theta */
#define TR_QA__NPH	360		/* fine cells in phi */

/* --- geometry (field.c) ---------------------------------------------- */

double	tr_qa__wrap360(double phi_deg);		/* into [0, 360) */
double	tr_qa__phi_dist(double a_deg, double b_deg);	/* 0..180 */
void	tr_qa__dir(double theta_deg, double phi_deg, double v[3]);
double	tr_qa__angle(const double a[3], const double b[3]);	/* radians */

/* --- nearest neighbour on the hemisphere (nn.c) ------------------------ */

/* A bucket grid over unit vectors (z >= 0): exact nearest sample within a
 * radius.  Memory is O(n) plus at most 64 x 64 x 32 buckets. */
struct tr_qa__nn {
	size_t	 n;
	double	*xyz;			/* 3n */
	int	 g, gz;			/* buckets in x, y and in z */
	double	 s;			/* bucket side */
	size_t	*start;			/* g * g * gz + 1 */
	size_t	*idx;			/* n */
};

int	tr_qa__nn_build(struct tr_qa__nn *nn, const struct tr_incidence *inc,
	    struct tr_err *err);
void	tr_qa__nn_release(struct tr_qa__nn *nn);
/* The sample nearest to v within max_rad (radians), or TR_QA__NONE; its
 * angle in *ang (may be NULL). */
size_t	tr_qa__nn_find(const struct tr_qa__nn *nn, const double v[3],
	    double max_rad, double *ang);

/* --- evaluation between samples (field.c) ------------------------------ */

/* Evaluates the BSDF of one incidence at any outgoing direction: bilinear
 * in (theta, phi) on a lattice (of samples or sector centres), the
 * containing sector for other sector grids, the nearest sample within
 * q->nn_radius_deg for other points. */
struct tr_qa__eval {
	const struct tr_qa_quad	*q;
	const struct tr_incidence *inc;
	struct tr_qa__nn	 nn;	/* NEAREST only */
};

int	tr_qa__eval_init(struct tr_qa__eval *e, const struct tr_qa_quad *q,
	    const struct tr_incidence *inc, struct tr_err *err);
void	tr_qa__eval_release(struct tr_qa__eval *e);
/* 0 and *out, or -1 when (theta, phi) is outside the covered part. */
int	tr_qa__eval(const struct tr_qa__eval *e, double theta_deg,
	    double phi_deg, double *out);

/* A quadrature cell: the region one sample's value stands for. */
struct tr_qa__cell {
	double	th_lo, th_hi, ph_lo, ph_hi;	/* ph_hi - ph_lo <= 360 */
	size_t	sample;				/* TR_QA__NONE: uncovered */
};

size_t	tr_qa__n_cells(const struct tr_qa_quad *q);
void	tr_qa__get_cell(const struct tr_qa__eval *e, size_t k,
	    struct tr_qa__cell *c);

/* Largest hole: twice the largest angle from an uncovered direction of a
 * 1-degree test grid to the nearest covered one (sectors, lattice) or
 * from any test direction to the nearest sample's test cell (nearest),
 * degrees; 180 when nothing is covered. */
int	tr_qa__max_gap(const struct tr_qa__eval *e, double *gap_deg,
	    struct tr_err *err);

/* --- the prepared run (run.c) ----------------------------------------- */

struct tr_qa__set {
	const struct tr_gonio_set *gs;
	size_t		 index;		/* in sub->sets */
	struct tr_qa_quad *quad;	/* one per incidence */
	double		*tau;		/* hemispherical integral per inc */
	double		 rel_unc;	/* resolved */
	double		 det_limit;	/* resolved, sr^-1 */
	int		 det_default;	/* det_limit is the profile's
					 * default: none was given */
	int		 from_xml;	/* a BSDF XML matrix (processed data,
					 * not raw gonio samples) */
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
