/* qa.h - physics QA of a submission: integration over measurement grids,
 * derived quantities (T_dh, T_dd, Rd, Rs) and the named, versioned checks.
 *
 * Plain structs in (common/model.h), plain structs out: qa/ never touches
 * the database, files or JSON.  The caller stores and prints the run.
 * Angles follow docs/conventions.md; BSDF values are in sr^-1.  What every
 * check computes, its parameters and its verdict logic: docs/qa.md. */
#ifndef TR_QA_QA_H
#define TR_QA_QA_H

#include <stddef.h>

#include "common/err.h"
#include "common/model.h"

#define TR_QA_RULESET_VERSION	2	/* bumped when any rule changes */
#define TR_QA_NAME_MAX		48	/* rule, metric and column names */
#define TR_QA_REASON_MAX	256
#define TR_QA_MAX_METRICS	32	/* per result */
#define TR_QA_MAX_COLS		12	/* per table */
#define TR_QA_MAX_ROWS		65536	/* per table; more are counted only */
#define TR_QA_MAX_PAIRS		200000	/* reciprocity incidence pairs */

enum tr_qa_verdict {
	TR_QA_PASS	= 0,
	TR_QA_WARN	= 1,
	TR_QA_FAIL	= 2,
	TR_QA_NA	= 3		/* not applicable: data missing */
};

/* The rules, in the order of tr_qa_run.results[]. */
enum tr_qa_rule {
	TR_QA_ROTATIONAL_INVARIANCE = 0,
	TR_QA_IDEAL_DIFFUSER,
	TR_QA_GONIO_SPHERE,
	TR_QA_ENERGY,
	TR_QA_RECIPROCITY,
	TR_QA_NOISE_FLOOR,
	TR_QA_COVERAGE,
	TR_QA_PROVENANCE,
	TR_QA_REFLECTANCE_SPLIT,
	TR_QA_N_RULES
};

/* Where a derived quantity came from. */
enum tr_qa_source {
	TR_QA_SRC_NONE = 0,		/* not available; value is NaN */
	TR_QA_SRC_SPHERE,		/* integrating-sphere curve */
	TR_QA_SRC_GONIO,		/* integrated goniophotometer data */
	TR_QA_SRC_DECLARED		/* the submission's surface values */
};

/* Parameters of a run.  tr_qa_profile_init() sets the defaults listed
 * here (and in docs/qa.md); a caller overrides single fields.  A negative
 * rel_unc or detection_limit means "take it from each measurement's
 * provenance, else the default_* value". */
struct tr_qa_profile {
	double	rel_unc;		/* -1: provenance's relative unc. */
	double	default_rel_unc;	/* 0.15: gonio set without one */
	double	sphere_default_rel_unc;	/* 0.05: sphere curve without one */
	double	detection_limit;	/* -1: provenance detection_limit */
	double	default_detection_limit; /* 0.015 sr^-1 */
	double	outlier_share;		/* 0.10: share beyond tolerance that
					 * still only warns */
	double	theta_match_deg;	/* 0.5: same theta_in; normal inc. */
	double	phi_match_deg;		/* 1.0: same phi_in */
	int	isotropic;		/* -1 rotational-invariance; 0; 1 */
	double	recip_dphi_deg;		/* 15: azimuth step, isotropic pairs */
	double	max_hole_deg;		/* 20: warn above, fail above 2x; also
					 * twice the nearest-sample radius */
	double	uncovered_warn;		/* 0.02: uncovered share of pi */
	double	uncovered_fail;		/* 0.10 */
	double	inc_theta_min_deg;	/* 60: incidences must reach this */
	double	inc_theta_good_deg;	/* 75: else warn */
	double	inc_step_max_deg;	/* 15: largest theta_in step */
	double	sphere_theta_min_deg;	/* 60 */
	double	sphere_theta_good_deg;	/* 75 */
	double	sphere_step_good_deg;	/* 5 */
	double	sphere_step_max_deg;	/* 10 */
	double	low_signal_factor;	/* 2.5: low signal below this x limit */
	double	below_limit_warn;	/* 0.25: share below limit that warns */
	int	ripple_order;		/* 6: the screen-position artefact */
	double	ripple_min_amp;		/* 0.02 of the ring mean */
	double	ripple_ratio;		/* 3: vs the neighbouring harmonics */
	double	ripple_band_deg;	/* 10: theta_out bands of the fit */
	double	gs_fail_share;		/* 0.5: "most" angles without overlap */
	double	cone_half_angle_deg;	/* 15: specular cone */
	double	cone_bg_width_deg;	/* 5: background annulus outside it */
	double	split_abs_floor;	/* 0.005: absolute slack, Rd/Rs vs
					 * declared */
};

struct tr_qa_metric {
	char	name[TR_QA_NAME_MAX];
	double	value;			/* NaN when not computable */
};

/* A per-angle table: ncols named columns, nrows rows of doubles, row-major
 * in v (NaN = no value).  Rows past TR_QA_MAX_ROWS are counted in
 * dropped, not stored. */
struct tr_qa_table {
	size_t	ncols;
	char	cols[TR_QA_MAX_COLS][TR_QA_NAME_MAX];
	size_t	nrows, cap, dropped;
	double	*v;
};

struct tr_qa_result {
	char		 name[TR_QA_NAME_MAX];	/* "rotational-invariance" */
	int		 version;		/* rule version */
	enum tr_qa_verdict verdict;
	char		 reason[TR_QA_REASON_MAX];	/* one line */
	size_t		 n_metrics;
	struct tr_qa_metric metrics[TR_QA_MAX_METRICS];
	struct tr_qa_table table;
};

/* A curve of (theta, value) pairs, theta increasing; arrays malloc'ed. */
struct tr_qa_curve {
	size_t	 n;
	double	*theta_deg;
	double	*value;
};

struct tr_qa_quantity {
	double		 value;		/* NaN when source is NONE */
	enum tr_qa_source source;
};

/* Derived quantities of one side (front when it has any data). */
struct tr_qa_derived {
	enum tr_side	 side;
	struct tr_qa_curve tdh_gonio;	/* T_dh(theta_in), gonio, averaged
					 * over phi_in planes */
	struct tr_qa_curve tdh_sphere;	/* T_dh(theta_in), sphere curve */
	struct tr_qa_quantity t0;	/* T_dh at normal incidence */
	struct tr_qa_quantity tdd;	/* diffuse-diffuse transmittance */
	struct tr_qa_quantity rdh;	/* mean directional-hemispherical
					 * reflectance of the BRDF incidences */
	struct tr_qa_quantity rd;	/* diffuse reflectance */
	struct tr_qa_quantity rs;	/* specular reflectance in the cone */
	double		 cone_half_angle_deg;	/* the cone of rs */
};

/* One QA run.  results[k] is rule k (enum tr_qa_rule).  Released with
 * tr_qa_run_release(). */
struct tr_qa_run {
	int		 ruleset_version;
	struct tr_qa_profile profile;	/* as used */
	size_t		 n_results;
	struct tr_qa_result results[TR_QA_N_RULES];
	struct tr_qa_derived derived;
};

/* --- runs ------------------------------------------------------------ */

/* Fill p with the defaults above. */
void	tr_qa_profile_init(struct tr_qa_profile *p);

/* Run every check on sub with profile prof (NULL: defaults) into *out,
 * which the caller owns and releases with tr_qa_run_release() whatever
 * the return value.  A check whose data are missing is TR_QA_NA, not an
 * error.  Returns 0, or with err filled in (where = "set N (kind side)")
 * TR_ENOMEM, TR_ETOOBIG (above the model's caps), or TR_ERANGE (a
 * non-finite value, bad sector bounds); then the results are
 * incomplete. */
int	tr_qa_run_checks(const struct tr_submission *sub,
	    const struct tr_qa_profile *prof, struct tr_qa_run *out,
	    struct tr_err *err);

/* As tr_qa_run_checks, on threads (2 at most): with 2, the noise check
 * runs on a second thread beside the other checks (qa/run.c says why
 * that is safe); the run is the same, bit for bit, and so is the error
 * (the first check in rule order that failed).  For a caller with a
 * core to spare (submit); 1 is tr_qa_run_checks. */
int	tr_qa_run_checks_threads(const struct tr_submission *sub,
	    const struct tr_qa_profile *prof, int threads,
	    struct tr_qa_run *out, struct tr_err *err);

/* What a caller reads of a run, for tr_qa_run_some: 1 << rule for a
 * rule's result, TR_QA_NEED_DERIVED for the derived quantities. */
#define TR_QA_NEED_DERIVED	(1u << TR_QA_N_RULES)
#define TR_QA_NEED_ALL		((1u << (TR_QA_N_RULES + 1)) - 1)

/* As tr_qa_run_checks, for a caller that reads only the parts in need:
 * the rules in rule order up to the last one in need (each as in the
 * whole run, since a rule may use what an earlier one decided:
 * rotational invariance decides isotropy), and the derived quantities
 * only with TR_QA_NEED_DERIVED.  The rules not run keep the name,
 * version and verdict TR_QA_NA of an unrun rule, with no metrics; a run
 * made so is for that caller only, never stored or shown.  need ==
 * TR_QA_NEED_ALL is tr_qa_run_checks. */
int	tr_qa_run_some(const struct tr_submission *sub,
	    const struct tr_qa_profile *prof, unsigned need,
	    struct tr_qa_run *out, struct tr_err *err);

/* Free the tables and curves of run and reset it.  NULL is a no-op. */
void	tr_qa_run_release(struct tr_qa_run *run);

/* The result named name (borrowed from run), or NULL. */
const struct tr_qa_result *tr_qa_run_result(const struct tr_qa_run *run,
	    const char *name);

/* Worst verdict of the run: FAIL > WARN > PASS; NA results are ignored
 * (NA when every result is NA). */
enum tr_qa_verdict tr_qa_run_verdict(const struct tr_qa_run *run);

/* The value of metric name in r, or NaN when r has no such metric. */
double	tr_qa_result_metric(const struct tr_qa_result *r, const char *name);

/* Column col of table row row, or NaN when out of range. */
double	tr_qa_table_get(const struct tr_qa_table *t, size_t row,
	    const char *col);

/* Static names: "pass", "warn", "fail", "not-applicable"; the rule's
 * name and version; "none", "sphere", "gonio", "declared". */
const char	*tr_qa_verdict_name(enum tr_qa_verdict v);
const char	*tr_qa_rule_name(enum tr_qa_rule r);
int		 tr_qa_rule_version(enum tr_qa_rule r);
const char	*tr_qa_source_name(enum tr_qa_source s);

/* --- integration (qa/integrate.c) ------------------------------------ */

/* Directional-hemispherical integral of inc (tau or rho) and the covered
 * share of the hemisphere (covered_sr / pi); either pointer may be NULL.
 * Nothing is extrapolated into the uncovered part.  Uses the default
 * max_hole_deg; returns as tr_num_quad_build(). */
int	tr_qa_hemispherical(const struct tr_incidence *inc,
	    enum tr_layout layout, double *integral, double *covered_frac,
	    struct tr_err *err);

#endif
