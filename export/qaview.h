/* qaview.h - the QA table as people read it: the run's ruleset, profile
 * and verdict, one row per check (name, rule version, verdict, reason)
 * and the derived quantities (value, source).  One model, built from a
 * run in memory (the report) or from a stored run's JSON (the catalog,
 * tr_db_qa_latest_json), that the report's qa.md and index.html and the
 * catalog's version page render from (export/report.c, server/html.c).
 * The model borrows its strings from the run or the JSON; it holds the
 * JSON until tr_qa_view_release. */
#ifndef TR_EXPORT_QAVIEW_H
#define TR_EXPORT_QAVIEW_H

#include <stddef.h>

#include "qa/qa.h"

#define TR_QA_VIEW_MAX_CHECKS	64	/* rows kept; more are counted */

/* The derived quantities, in the order the tables show them. */
enum tr_qa_view_quantity {
	TR_QA_VIEW_T0 = 0,	/* "t_normal" */
	TR_QA_VIEW_TDD,		/* "t_dd" */
	TR_QA_VIEW_RDH,		/* "r_dh" */
	TR_QA_VIEW_RD,		/* "r_diffuse" */
	TR_QA_VIEW_RS,		/* "r_specular" */
	TR_QA_VIEW_NQ
};

struct tr_qa_view_check {
	const char	*name;		/* "rotational-invariance" */
	int		 version;	/* rule version */
	const char	*verdict;	/* "pass", ... */
	const char	*reason;
};

struct tr_qa_view_value {
	double		 value;		/* NaN: none */
	const char	*source;	/* "sphere", "none", ...; NULL: the
					 * stored run does not say */
};

struct tr_qa_view {
	const char	*ruleset;	/* "transreg-qa/1" */
	const char	*profile;
	const char	*verdict;	/* the run's */
	const char	*at;		/* when it was stored; NULL: not */
	const char	*side;		/* of the derived quantities */
	double		 cone_half_angle_deg;	/* of r_specular */
	size_t		 n_checks, dropped;
	struct tr_qa_view_check check[TR_QA_VIEW_MAX_CHECKS];
	struct tr_qa_view_value q[TR_QA_VIEW_NQ];
	char		 ruleset_buf[64];
	void		*json;		/* the stored run, held */
};

/* The view of run under the profile labelled profile.  Cannot fail. */
void	tr_qa_view_from_run(struct tr_qa_view *v, const struct tr_qa_run *run,
	    const char *profile);
/* The view of a stored run's JSON text (NULL: none).  Returns 0, or -1
 * when text is NULL or not a JSON object (then v holds nothing). */
int	tr_qa_view_from_json(struct tr_qa_view *v, const char *text);
void	tr_qa_view_release(struct tr_qa_view *v);	/* NULL is a no-op */

/* The JSON key of quantity k ("t_normal"), its label as plain text
 * ("T_dd, diffuse-diffuse transmittance") and as HTML ("T<sub>dd</sub>,
 * diffuse-diffuse transmittance"; NULL: the catalog does not show it). */
const char	*tr_qa_view_key(enum tr_qa_view_quantity k);
const char	*tr_qa_view_label(enum tr_qa_view_quantity k);
const char	*tr_qa_view_label_html(enum tr_qa_view_quantity k);

#endif
