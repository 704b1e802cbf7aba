/* json.c - QA runs and profiles to and from JSON. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "common/buf.h"
#include "qa/json.h"

/* Every profile parameter, with the range a profile file may set. */
static const struct param {
	const char	*name;
	size_t		 off;
	int		 is_int;
	double		 min, max;
} params[] = {
#define D(f, lo, hi) { #f, offsetof(struct tr_qa_profile, f), 0, lo, hi }
#define I(f, lo, hi) { #f, offsetof(struct tr_qa_profile, f), 1, lo, hi }
	D(rel_unc, -1, 1),
	D(default_rel_unc, 0, 1),
	D(sphere_default_rel_unc, 0, 1),
	D(detection_limit, -1, 1e6),
	D(default_detection_limit, 0, 1e6),
	D(outlier_share, 0, 1),
	D(theta_match_deg, 0, 10),
	D(phi_match_deg, 0, 30),
	I(isotropic, -1, 1),
	D(recip_dphi_deg, 1, 90),
	D(max_hole_deg, 1, 90),
	D(uncovered_warn, 0, 1),
	D(uncovered_fail, 0, 1),
	D(inc_theta_min_deg, 0, 89),
	D(inc_theta_good_deg, 0, 89),
	D(inc_step_max_deg, 1, 90),
	D(sphere_theta_min_deg, 0, 90),
	D(sphere_theta_good_deg, 0, 90),
	D(sphere_step_good_deg, 0.1, 90),
	D(sphere_step_max_deg, 0.1, 90),
	D(low_signal_factor, 0, 1000),
	D(below_limit_warn, 0, 1),
	I(ripple_order, 2, 36),
	D(ripple_min_amp, 0, 1),
	D(ripple_ratio, 1, 1000),
	D(ripple_band_deg, 2, 45),
	D(gs_fail_share, 0, 1),
	D(cone_half_angle_deg, 0.1, 45),
	D(cone_bg_width_deg, 0, 30),
	D(split_abs_floor, 0, 1),
#undef D
#undef I
	{ NULL, 0, 0, 0, 0 }
};

static json_t *
jnum(double v)
{
	return isfinite(v) ? json_real(v) : json_null();
}

json_t *
tr_qa_profile_json(const struct tr_qa_profile *p)
{
	const struct param *q;
	json_t *o = json_object();

	for (q = params; o != NULL && q->name != NULL; q++) {
		const char *base = (const char *)p + q->off;

		if (q->is_int)
			json_object_set_new(o, q->name,
			    json_integer(*(const int *)(const void *)base));
		else
			json_object_set_new(o, q->name,
			    jnum(*(const double *)(const void *)base));
	}
	return o;
}

json_t *
tr_qa_result_metrics_json(const struct tr_qa_result *r)
{
	json_t *o = json_object(), *m = json_object();
	size_t i, j;

	for (i = 0; i < r->n_metrics; i++)
		json_object_set_new(m, r->metrics[i].name,
		    jnum(r->metrics[i].value));
	json_object_set_new(o, "metrics", m);
	if (r->table.ncols > 0) {
		json_t *cols = json_array(), *rows = json_array();

		for (j = 0; j < r->table.ncols; j++)
			json_array_append_new(cols,
			    json_string(r->table.cols[j]));
		for (i = 0; i < r->table.nrows; i++) {
			json_t *row = json_array();

			for (j = 0; j < r->table.ncols; j++)
				json_array_append_new(row, jnum(r->table.v[i *
				    r->table.ncols + j]));
			json_array_append_new(rows, row);
		}
		json_object_set_new(o, "table", json_pack("{s:o, s:o, s:I}",
		    "columns", cols, "rows", rows, "dropped",
		    (json_int_t)r->table.dropped));
	}
	return o;
}

static json_t *
curve_json(const struct tr_qa_curve *c)
{
	json_t *a = json_array();
	size_t i;

	for (i = 0; i < c->n; i++)
		json_array_append_new(a, json_pack("[o, o]",
		    jnum(c->theta_deg[i]), jnum(c->value[i])));
	return a;
}

static json_t *
quantity_json(const struct tr_qa_quantity *q)
{
	return json_pack("{s:o, s:s}", "value", q->source == TR_QA_SRC_NONE ?
	    json_null() : jnum(q->value), "source",
	    tr_qa_source_name(q->source));
}

json_t *
tr_qa_derived_json(const struct tr_qa_derived *d)
{
	return json_pack("{s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o}",
	    "side", tr_side_name(d->side), "t_dh_gonio",
	    curve_json(&d->tdh_gonio), "t_dh_sphere",
	    curve_json(&d->tdh_sphere), "t_normal", quantity_json(&d->t0),
	    "t_dd", quantity_json(&d->tdd), "r_dh", quantity_json(&d->rdh),
	    "r_diffuse", quantity_json(&d->rd), "r_specular",
	    quantity_json(&d->rs), "cone_half_angle_deg",
	    jnum(d->cone_half_angle_deg));
}

json_t *
tr_qa_run_json(const struct tr_qa_run *run)
{
	json_t *root, *results = json_array();
	char ruleset[64];
	size_t i;

	for (i = 0; i < run->n_results; i++) {
		const struct tr_qa_result *r = &run->results[i];
		json_t *o = tr_qa_result_metrics_json(r);

		json_object_set_new(o, "check", json_string(r->name));
		json_object_set_new(o, "rule_version", json_integer(r->version));
		json_object_set_new(o, "verdict",
		    json_string(tr_qa_verdict_name(r->verdict)));
		json_object_set_new(o, "reason", json_string(r->reason));
		json_array_append_new(results, o);
	}
	snprintf(ruleset, sizeof(ruleset), "%s/%d", TR_QA_RULESET_NAME,
	    run->ruleset_version);
	root = json_pack("{s:s, s:s, s:o, s:o, s:o}", "ruleset", ruleset,
	    "verdict", tr_qa_verdict_name(tr_qa_run_verdict(run)),
	    "parameters", tr_qa_profile_json(&run->profile), "results",
	    results, "derived", tr_qa_derived_json(&run->derived));
	return root;
}

static int
set_param(const char *file, const char *key, json_t *v,
    struct tr_qa_profile *p, struct tr_err *err)
{
	const struct param *q;
	char field[128];
	double x;

	snprintf(field, sizeof(field), "parameters.%s", key);
	for (q = params; q->name != NULL; q++)
		if (strcmp(q->name, key) == 0)
			break;
	if (q->name == NULL)
		return tr_err_field(err, TR_EPARSE, file, field,
		    "unknown parameter '%s'", key);
	if (!json_is_number(v) || (q->is_int && !json_is_integer(v)))
		return tr_err_field(err, TR_EPARSE, file, field, "'%s' must be "
		    "%s", key, q->is_int ? "an integer" : "a number");
	x = json_number_value(v);
	if (!isfinite(x) || x < q->min || x > q->max)
		return tr_err_field(err, TR_ERANGE, file, field, "'%s' is %g, "
		    "outside %g..%g", key, x, q->min, q->max);
	if (q->is_int)
		*(int *)(void *)((char *)p + q->off) = (int)x;
	else
		*(double *)(void *)((char *)p + q->off) = x;
	return 0;
}

int
tr_qa_profile_load(const char *name, struct tr_qa_profile *p, char *label,
    size_t len, struct tr_err *err)
{
	struct tr_buf b = TR_BUF_INIT;
	json_error_t je;
	json_t *root = NULL, *pars, *lab, *v;
	const char *key;
	int rc;

	tr_qa_profile_init(p);
	if (strcmp(name, "default") == 0) {
		snprintf(label, len, "default");
		return 0;
	}
	if ((rc = tr_file_read(name, 1 << 20, &b, err)) < 0)
		return rc;
	root = json_loadb((const char *)b.data, b.len, JSON_REJECT_DUPLICATES,
	    &je);
	tr_buf_release(&b);
	if (root == NULL)
		return tr_err_at(err, TR_EPARSE, name, je.line, je.column,
		    "invalid JSON: %s", je.text);
	rc = 0;
	lab = json_object_get(root, "profile");
	pars = json_object_get(root, "parameters");
	if (!json_is_object(root) || !json_is_string(lab) ||
	    json_string_length(lab) == 0 || json_string_length(lab) > 64) {
		rc = tr_err_field(err, TR_EPARSE, name, "profile", "a profile "
		    "needs a 'profile' label (1..64 characters)");
		goto done;
	}
	if (!json_is_object(pars)) {
		rc = tr_err_field(err, TR_EPARSE, name, "parameters", "a "
		    "profile needs a 'parameters' object");
		goto done;
	}
	json_object_foreach(root, key, v)
		if (strcmp(key, "profile") != 0 && strcmp(key, "parameters")
		    != 0) {
			rc = tr_err_field(err, TR_EPARSE, name, key,
			    "unknown key '%s'", key);
			goto done;
		}
	json_object_foreach(pars, key, v)
		if ((rc = set_param(name, key, v, p, err)) < 0)
			goto done;
	snprintf(label, len, "%s", json_string_value(lab));
done:
	json_decref(root);
	return rc;
}
