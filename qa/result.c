/* result.c - the rule catalogue, the default profile, and building,
 * querying and releasing results. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qa/qa_int.h"

static const struct {
	const char	*name;
	int		 version;
} rules[TR_QA_N_RULES] = {
	{ "rotational-invariance",	1 },
	{ "ideal-diffuser",		1 },
	{ "gonio-sphere-agreement",	1 },
	{ "energy-conservation",	1 },
	{ "reciprocity",		1 },
	{ "noise-floor",		2 },
	{ "coverage",			1 },
	{ "provenance-complete",	1 },
	{ "reflectance-split",		1 }
};

static const char *verdict_names[] = {
	"pass", "warn", "fail", "not-applicable"
};

static const char *source_names[] = { "none", "sphere", "gonio", "declared" };

const char *
tr_qa_verdict_name(enum tr_qa_verdict v)
{
	return (unsigned)v < 4 ? verdict_names[v] : "?";
}

const char *
tr_qa_rule_name(enum tr_qa_rule r)
{
	return (unsigned)r < TR_QA_N_RULES ? rules[r].name : "?";
}

int
tr_qa_rule_version(enum tr_qa_rule r)
{
	return (unsigned)r < TR_QA_N_RULES ? rules[r].version : 0;
}

const char *
tr_qa_source_name(enum tr_qa_source s)
{
	return (unsigned)s < 4 ? source_names[s] : "?";
}

void
tr_qa_profile_init(struct tr_qa_profile *p)
{
	memset(p, 0, sizeof(*p));
	p->rel_unc = -1;
	p->default_rel_unc = 0.15;
	p->sphere_default_rel_unc = 0.05;
	p->detection_limit = -1;
	p->default_detection_limit = 0.015;
	p->outlier_share = 0.10;
	p->theta_match_deg = 0.5;
	p->phi_match_deg = 1.0;
	p->isotropic = -1;
	p->recip_dphi_deg = 15;
	p->max_hole_deg = 20;
	p->uncovered_warn = 0.02;
	p->uncovered_fail = 0.10;
	p->inc_theta_min_deg = 60;
	p->inc_theta_good_deg = 75;
	p->inc_step_max_deg = 15;
	p->sphere_theta_min_deg = 60;
	p->sphere_theta_good_deg = 75;
	p->sphere_step_good_deg = 5;
	p->sphere_step_max_deg = 10;
	p->low_signal_factor = 2.5;
	p->below_limit_warn = 0.25;
	p->ripple_order = 6;
	p->ripple_min_amp = 0.02;
	p->ripple_ratio = 3;
	p->ripple_band_deg = 10;
	p->gs_fail_share = 0.5;
	p->cone_half_angle_deg = 15;
	p->cone_bg_width_deg = 5;
	p->split_abs_floor = 0.005;
}

void
tr_qa__result_init(struct tr_qa_result *r, enum tr_qa_rule rule)
{
	memset(r, 0, sizeof(*r));
	snprintf(r->name, sizeof(r->name), "%s", tr_qa_rule_name(rule));
	r->version = tr_qa_rule_version(rule);
	r->verdict = TR_QA_NA;
}

void
tr_qa__result_release(struct tr_qa_result *r)
{
	if (r == NULL)
		return;
	free(r->table.v);
	memset(&r->table, 0, sizeof(r->table));
}

void
tr_qa__metric(struct tr_qa_result *r, const char *name, double v)
{
	struct tr_qa_metric *m;
	size_t i;

	for (i = 0; i < r->n_metrics; i++)
		if (strcmp(r->metrics[i].name, name) == 0) {
			r->metrics[i].value = v;
			return;
		}
	if (r->n_metrics >= TR_QA_MAX_METRICS)
		return;			/* rules stay below the cap */
	m = &r->metrics[r->n_metrics++];
	snprintf(m->name, sizeof(m->name), "%s", name);
	m->value = v;
}

void
tr_qa__reason(struct tr_qa_result *r, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(r->reason, sizeof(r->reason), fmt, ap);	/* truncates */
	va_end(ap);
}

void
tr_qa__table_cols(struct tr_qa_result *r, const char *const *cols)
{
	size_t i;

	for (i = 0; cols[i] != NULL && i < TR_QA_MAX_COLS; i++)
		snprintf(r->table.cols[i], TR_QA_NAME_MAX, "%s", cols[i]);
	r->table.ncols = i;
}

int
tr_qa__table_row(struct tr_qa_result *r, const double *v, struct tr_err *err)
{
	struct tr_qa_table *t = &r->table;
	double *nv;
	size_t ncap;

	if (t->nrows >= TR_QA_MAX_ROWS) {
		t->dropped++;
		return 0;
	}
	if (t->nrows == t->cap) {
		ncap = t->cap ? 2 * t->cap : 16;
		if (ncap > TR_QA_MAX_ROWS)
			ncap = TR_QA_MAX_ROWS;
		nv = realloc(t->v, ncap * t->ncols * sizeof(double));
		if (nv == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		t->v = nv;
		t->cap = ncap;
	}
	memcpy(t->v + t->nrows * t->ncols, v, t->ncols * sizeof(double));
	t->nrows++;
	return 0;
}

enum tr_qa_verdict
tr_qa__worse(enum tr_qa_verdict a, enum tr_qa_verdict b)
{
	if (a == TR_QA_NA)
		return b;
	if (b == TR_QA_NA)
		return a;
	return a > b ? a : b;
}

enum tr_qa_verdict
tr_qa__dev_verdict(double max, double share, double tol, double outlier_share)
{
	if (!(max > tol))
		return TR_QA_PASS;
	return share <= outlier_share ? TR_QA_WARN : TR_QA_FAIL;
}

void
tr_qa__list_add(char *buf, size_t len, double v)
{
	size_t n = strlen(buf);
	char item[40];
	int k;

	const char *t;

	if (n >= 3 && strcmp(buf + n - 3, "...") == 0)
		return;			/* already full */
	snprintf(item, sizeof(item), "%g", v);
	for (t = buf; (t = strstr(t, item)) != NULL; t++)
		if ((t == buf || t[-1] == ' ') && (t[strlen(item)] == ',' ||
		    t[strlen(item)] == '\0'))
			return;		/* listed already */
	k = snprintf(item, sizeof(item), "%s%g", n ? ", " : "", v);
	if (k < 0 || n + (size_t)k + 6 >= len) {
		if (n + 6 < len)
			snprintf(buf + n, len - n, "%s...", n ? ", " : "");
		return;
	}
	snprintf(buf + n, len - n, "%s", item);
}

void
tr_qa_run_release(struct tr_qa_run *run)
{
	size_t i;

	if (run == NULL)
		return;
	for (i = 0; i < TR_QA_N_RULES; i++)
		tr_qa__result_release(&run->results[i]);
	free(run->derived.tdh_gonio.theta_deg);
	free(run->derived.tdh_gonio.value);
	free(run->derived.tdh_sphere.theta_deg);
	free(run->derived.tdh_sphere.value);
	memset(run, 0, sizeof(*run));
}

const struct tr_qa_result *
tr_qa_run_result(const struct tr_qa_run *run, const char *name)
{
	size_t i;

	for (i = 0; i < run->n_results; i++)
		if (strcmp(run->results[i].name, name) == 0)
			return &run->results[i];
	return NULL;
}

enum tr_qa_verdict
tr_qa_run_verdict(const struct tr_qa_run *run)
{
	enum tr_qa_verdict v = TR_QA_NA;
	size_t i;

	for (i = 0; i < run->n_results; i++)
		v = tr_qa__worse(v, run->results[i].verdict);
	return v;
}

double
tr_qa_result_metric(const struct tr_qa_result *r, const char *name)
{
	size_t i;

	for (i = 0; r != NULL && i < r->n_metrics; i++)
		if (strcmp(r->metrics[i].name, name) == 0)
			return r->metrics[i].value;
	return NAN;
}

double
tr_qa_table_get(const struct tr_qa_table *t, size_t row, const char *col)
{
	size_t c;

	if (t == NULL || row >= t->nrows)
		return NAN;
	for (c = 0; c < t->ncols; c++)
		if (strcmp(t->cols[c], col) == 0)
			return t->v[row * t->ncols + c];
	return NAN;
}

void
tr_qa__stat_init(struct tr_qa__stat *s)
{
	memset(s, 0, sizeof(*s));
	s->min = INFINITY;
	s->max = -INFINITY;
}

void
tr_qa__stat_add(struct tr_qa__stat *s, double d, double w, double tol)
{
	s->n++;
	s->min = fmin(s->min, d);
	s->max = fmax(s->max, d);
	s->sw += w;
	s->swd += w * d;
	s->swd2 += w * d * d;
	if (d > tol)
		s->swb += w;
}

void
tr_qa__stat_merge(struct tr_qa__stat *to, const struct tr_qa__stat *s)
{
	if (s->n == 0)
		return;
	to->n += s->n;
	to->min = fmin(to->min, s->min);
	to->max = fmax(to->max, s->max);
	to->sw += s->sw;
	to->swd += s->swd;
	to->swd2 += s->swd2;
	to->swb += s->swb;
}

double
tr_qa__stat_rms(const struct tr_qa__stat *s)
{
	return s->sw > 0 ? sqrt(s->swd2 / s->sw) : NAN;
}

double
tr_qa__stat_mean(const struct tr_qa__stat *s)
{
	return s->sw > 0 ? s->swd / s->sw : NAN;
}

double
tr_qa__stat_share(const struct tr_qa__stat *s)
{
	return s->sw > 0 ? s->swb / s->sw : NAN;
}
