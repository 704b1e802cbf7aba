/* version.c - what a stored version becomes: the context every export
 * is written from, and the QA report, each with the QA run behind it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "app/app.h"
#include "qa/json.h"

static int
export_ctx(const struct tr_version *v, const char *slug, int flags,
    unsigned need, struct tr_qa_run *run, struct tr_export_ctx *ec,
    struct tr_err *err)
{
	int rc;

	if ((rc = tr_qa_run_some(&v->sub, NULL, need, run, err)) < 0)
		return rc;
	memset(ec, 0, sizeof(*ec));
	ec->sub = &v->sub;
	ec->slug = slug;
	ec->version = v->version;
	ec->status = v->status;
	ec->created_at = v->created_at;
	ec->qa = run;
	ec->flags = flags;
	return 0;
}

int
tr_app_export_ctx(const struct tr_version *v, const char *slug, int flags,
    struct tr_qa_run *run, struct tr_export_ctx *ec, struct tr_err *err)
{
	return export_ctx(v, slug, flags, TR_QA_NEED_ALL, run, ec, err);
}

int
tr_app_export_ctx_for(const struct tr_version *v, const char *slug,
    int flags, const struct tr_export_format *const *fmt, size_t n,
    struct tr_qa_run *run, struct tr_export_ctx *ec, struct tr_err *err)
{
	unsigned need = 0;
	size_t i;

	for (i = 0; i < n; i++)
		need |= fmt[i]->qa_need;
	return export_ctx(v, slug, flags, need, run, ec, err);
}

/* 1 when root (a stored run, as tr_db_qa_latest_verdicts_json gives it)
 * is of this build's rule set under the default profile with today's
 * default parameters, else 0. */
static int
default_run_of_this_build(json_t *root)
{
	struct tr_qa_profile def;
	json_t *params;
	char ruleset[64];
	int ok;

	snprintf(ruleset, sizeof(ruleset), "transreg-qa/%d",
	    TR_QA_RULESET_VERSION);
	tr_qa_profile_init(&def);
	params = tr_qa_profile_json(&def);
	ok = json_is_array(json_object_get(root, "results")) &&
	    params != NULL &&
	    json_equal(json_object_get(root, "parameters"), params) &&
	    json_is_string(json_object_get(root, "ruleset")) &&
	    strcmp(json_string_value(json_object_get(root, "ruleset")),
	    ruleset) == 0 &&
	    json_is_string(json_object_get(root, "profile")) &&
	    strcmp(json_string_value(json_object_get(root, "profile")),
	    "default") == 0;
	json_decref(params);
	return ok;
}

/* The verdict called name into *out: 1, or 0 when this build has none
 * of that name (or name is NULL). */
static int
verdict_of(const char *name, enum tr_qa_verdict *out)
{
	int k;

	for (k = 0; name != NULL && k <= TR_QA_NA; k++)
		if (strcmp(name, tr_qa_verdict_name((enum tr_qa_verdict)k)) ==
		    0) {
			*out = (enum tr_qa_verdict)k;
			return 1;
		}
	return 0;
}

/* The verdict of rule in a stored run's results into *out: 1 when the
 * rule's result is there at this build's rule version with a verdict
 * this build knows, else 0. */
static int
stored_result(json_t *results, enum tr_qa_rule rule,
    enum tr_qa_verdict *out)
{
	json_t *r, *rv;
	const char *name;
	size_t i;

	json_array_foreach(results, i, r) {
		name = json_string_value(json_object_get(r, "check"));
		if (name == NULL || strcmp(name, tr_qa_rule_name(rule)) != 0)
			continue;
		rv = json_object_get(r, "rule_version");
		return json_is_integer(rv) && json_integer_value(rv) ==
		    tr_qa_rule_version(rule) && verdict_of(json_string_value(
		    json_object_get(r, "verdict")), out);
	}
	return 0;
}

/* The stored run's verdicts for the rules in need into run (prepared by
 * tr_qa_run_some with need 0): 1 when every one was found and is this
 * build's, else 0. */
static int
stored_verdicts(const char *text, unsigned need, struct tr_qa_run *run)
{
	json_t *root, *results;
	int ok, rule;

	if ((root = json_loads(text, 0, NULL)) == NULL)
		return 0;
	results = json_object_get(root, "results");
	ok = default_run_of_this_build(root);
	for (rule = 0; ok && rule < TR_QA_N_RULES; rule++)
		if (need & (1u << rule))
			ok = stored_result(results, (enum tr_qa_rule)rule,
			    &run->results[rule].verdict);
	json_decref(root);
	return ok;
}

int
tr_app_export_ctx_stored(struct tr_db *db, const struct tr_version *v,
    const char *slug, int flags, const struct tr_export_format *const *fmt,
    size_t n, struct tr_qa_run *run, struct tr_export_ctx *ec,
    struct tr_err *err)
{
	struct tr_err why = TR_ERR_INIT;
	unsigned need = 0;
	char *text = NULL;
	size_t i;
	int rc;

	for (i = 0; i < n; i++)
		need |= fmt[i]->qa_need;
	if ((need & TR_QA_NEED_DERIVED) || tr_db_qa_latest_verdicts_json(db,
	    slug, v->version, &text, &why) < 0 || text == NULL) {
		free(text);
		return export_ctx(v, slug, flags, need, run, ec, err);
	}
	/* An empty run (no check runs, no set is read), then the verdicts. */
	if ((rc = export_ctx(v, slug, flags, 0, run, ec, err)) < 0 ||
	    stored_verdicts(text, need, run)) {
		free(text);
		return rc;
	}
	free(text);
	tr_qa_run_release(run);
	return export_ctx(v, slug, flags, need, run, ec, err);
}

/* The stored quantity name of derived ("t_normal", ...) into *v: NaN
 * when it is null (not derived), as tr_app_compare_item gives it; then
 * 1 when v rounds to decimals places as the unrounded value would (the
 * run stores 10 significant digits: app/qa.c), else 0. */
static int
stored_quantity(json_t *derived, const char *name, int decimals, double *v)
{
	json_t *q = json_object_get(json_object_get(derived, name), "value");
	double s, d, p10 = 1;
	int k;

	*v = NAN;
	if (json_is_null(q))
		return 1;
	if (!json_is_number(q))
		return 0;
	s = json_number_value(q);
	if (!isfinite(s) || fabs(s) > 1e6)
		return 0;
	for (k = 0; k < decimals; k++)
		p10 *= 10;
	/* The unrounded value is within half a unit of the 10th digit of
	 * s; twice that, and no rounding boundary inside. */
	d = fabs(s) * 1e-9 + 1e-300;
	if (llround((s - d) * p10) != llround((s + d) * p10))
		return 0;
	*v = s;
	return 1;
}

int
tr_app_page_numbers_stored(struct tr_db *db, const char *slug, int version,
    int decimals, struct tr_app_cmp_item *it)
{
	struct tr_err why = TR_ERR_INIT;
	json_t *root = NULL, *results, *derived;
	enum tr_qa_verdict vd;
	char *text = NULL;
	int ok = 0, rule;

	memset(it, 0, sizeof(*it));
	it->t0 = it->tdd = it->rdh = NAN;
	snprintf(it->label, sizeof(it->label), "%s@%d", slug, version);
	if (tr_db_qa_latest_verdicts_json(db, slug, version, &text, &why) < 0 ||
	    text == NULL || (root = json_loads(text, 0, NULL)) == NULL ||
	    !default_run_of_this_build(root))
		goto done;
	/* Every rule of this build, each at today's version: the run's
	 * verdict is then the one a run now would give. */
	results = json_object_get(root, "results");
	for (rule = 0; rule < TR_QA_N_RULES; rule++)
		if (!stored_result(results, (enum tr_qa_rule)rule, &vd))
			goto done;
	if (!verdict_of(json_string_value(json_object_get(root, "verdict")),
	    &vd))
		goto done;
	it->verdict = tr_qa_verdict_name(vd);
	derived = json_object_get(root, "derived");
	ok = it->verdict != NULL && json_is_object(derived) &&
	    stored_quantity(derived, "t_normal", decimals, &it->t0) &&
	    stored_quantity(derived, "t_dd", decimals, &it->tdd) &&
	    stored_quantity(derived, "r_dh", decimals, &it->rdh);
done:
	if (!ok) {
		it->verdict = NULL;
		it->t0 = it->tdd = it->rdh = NAN;
	}
	json_decref(root);
	free(text);
	return ok;
}

static void
report_info(const struct tr_version *v, const char *slug, const char *label,
    int per_incidence_scale, int no_images, struct tr_report_info *info)
{
	memset(info, 0, sizeof(*info));
	info->per_incidence_scale = per_incidence_scale;
	info->no_images = no_images;
	info->product = slug;
	info->version = v->version;
	info->created_at = v->created_at;
	info->profile = label;
}

/* QA under prof, then the report: written into dir when dir is not NULL,
 * else built into out. */
static int
report(const struct tr_version *v, const char *slug,
    const struct tr_qa_profile *prof, const char *label, int per_inc,
    int no_images, const char *dir,
    void (*wrote)(const char *path, void *arg), void *arg,
    struct tr_export_out *out, struct tr_report_map **maps, size_t *n_maps,
    struct tr_err *err)
{
	struct tr_report_info info;
	struct tr_qa_run run;
	int rc;

	memset(&run, 0, sizeof(run));
	if ((rc = tr_qa_run_checks(&v->sub, prof, &run, err)) == 0) {
		report_info(v, slug, label, per_inc, no_images, &info);
		rc = dir != NULL ? tr_report_write(dir, &v->sub, &run, &info,
		    wrote, arg, err) : tr_report_build_maps(out, maps, n_maps,
		    &v->sub, &run, &info, err);
	}
	tr_qa_run_release(&run);
	return rc;
}

int
tr_app_report_write(const char *dir, const struct tr_version *v,
    const char *slug, const struct tr_qa_profile *prof, const char *label,
    int per_incidence_scale, void (*wrote)(const char *path, void *arg),
    void *arg, struct tr_err *err)
{
	return report(v, slug, prof, label, per_incidence_scale, 0, dir,
	    wrote, arg, NULL, NULL, NULL, err);
}

int
tr_app_report_build(struct tr_export_out *out, struct tr_report_map **maps,
    size_t *n_maps, const struct tr_version *v, const char *slug,
    const struct tr_qa_profile *prof, const char *label,
    int per_incidence_scale, int no_images, struct tr_err *err)
{
	return report(v, slug, prof, label, per_incidence_scale, no_images,
	    NULL, NULL, NULL, out, maps, n_maps, err);
}
