/* qaview.c - the QA table model (qaview.h), from a run or its JSON. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "export/qaview.h"
#include "qa/json.h"

static const struct {
	const char *key, *label, *html;
} quantities[TR_QA_VIEW_NQ] = {
	{ "t_normal", "T(0), normal-hemispherical transmittance",
	    "T(0), normal-hemispherical transmittance" },
	{ "t_dd", "T_dd, diffuse-diffuse transmittance",
	    "T<sub>dd</sub>, diffuse-diffuse transmittance" },
	{ "r_dh", "R_dh, directional-hemispherical reflectance (mean)",
	    NULL },
	{ "r_diffuse", "R_diffuse, diffuse reflectance",
	    "R<sub>d</sub>, diffuse reflectance" },
	{ "r_specular", "R_specular, specular reflectance in the cone",
	    "R<sub>s</sub>, specular reflectance" },
};

const char *
tr_qa_view_key(enum tr_qa_view_quantity k)
{
	return k < TR_QA_VIEW_NQ ? quantities[k].key : NULL;
}

const char *
tr_qa_view_label(enum tr_qa_view_quantity k)
{
	return k < TR_QA_VIEW_NQ ? quantities[k].label : NULL;
}

const char *
tr_qa_view_label_html(enum tr_qa_view_quantity k)
{
	return k < TR_QA_VIEW_NQ ? quantities[k].html : NULL;
}

static void
quantity(struct tr_qa_view_value *out, const struct tr_qa_quantity *q)
{
	out->value = q->value;
	out->source = tr_qa_source_name(q->source);
}

void
tr_qa_view_from_run(struct tr_qa_view *v, const struct tr_qa_run *run,
    const char *profile)
{
	const struct tr_qa_derived *d = &run->derived;
	size_t i;

	memset(v, 0, sizeof(*v));
	snprintf(v->ruleset_buf, sizeof(v->ruleset_buf), "%s/%d",
	    TR_QA_RULESET_NAME, run->ruleset_version);
	v->ruleset = v->ruleset_buf;
	v->profile = profile;
	v->verdict = tr_qa_verdict_name(tr_qa_run_verdict(run));
	v->side = tr_side_name(d->side);
	v->cone_half_angle_deg = d->cone_half_angle_deg;
	for (i = 0; i < run->n_results; i++) {
		const struct tr_qa_result *r = &run->results[i];

		if (v->n_checks == TR_QA_VIEW_MAX_CHECKS) {
			v->dropped++;
			continue;
		}
		v->check[v->n_checks].name = r->name;
		v->check[v->n_checks].version = r->version;
		v->check[v->n_checks].verdict = tr_qa_verdict_name(r->verdict);
		v->check[v->n_checks].reason = r->reason;
		v->n_checks++;
	}
	quantity(&v->q[TR_QA_VIEW_T0], &d->t0);
	quantity(&v->q[TR_QA_VIEW_TDD], &d->tdd);
	quantity(&v->q[TR_QA_VIEW_RDH], &d->rdh);
	quantity(&v->q[TR_QA_VIEW_RD], &d->rd);
	quantity(&v->q[TR_QA_VIEW_RS], &d->rs);
}

static const char *
str(json_t *o, const char *key)
{
	return json_string_value(json_object_get(o, key));
}

int
tr_qa_view_from_json(struct tr_qa_view *v, const char *text)
{
	json_t *qa = text ? json_loads(text, 0, NULL) : NULL;
	json_t *derived, *item, *cone;
	size_t i;
	int k;

	memset(v, 0, sizeof(*v));
	if (!json_is_object(qa)) {
		json_decref(qa);
		return -1;
	}
	v->json = qa;
	v->ruleset = str(qa, "ruleset");
	v->profile = str(qa, "profile");
	v->at = str(qa, "at");
	v->verdict = str(qa, "verdict");
	derived = json_object_get(qa, "derived");
	v->side = str(derived, "side");
	cone = json_object_get(derived, "cone_half_angle_deg");
	v->cone_half_angle_deg = json_is_number(cone) ?
	    json_number_value(cone) : NAN;
	for (k = 0; k < TR_QA_VIEW_NQ; k++) {
		json_t *q = json_object_get(derived, quantities[k].key);
		json_t *val = json_object_get(q, "value");

		v->q[k].value = json_is_number(val) ? json_number_value(val) :
		    NAN;
		v->q[k].source = str(q, "source");
	}
	json_array_foreach(json_object_get(qa, "results"), i, item) {
		struct tr_qa_view_check *c;

		if (v->n_checks == TR_QA_VIEW_MAX_CHECKS) {
			v->dropped++;
			continue;
		}
		c = &v->check[v->n_checks];
		c->name = str(item, "check");
		c->version = (int)json_integer_value(json_object_get(item,
		    "rule_version"));
		c->verdict = str(item, "verdict");
		c->reason = str(item, "reason");
		v->n_checks++;
	}
	return 0;
}

void
tr_qa_view_release(struct tr_qa_view *v)
{
	if (v == NULL)
		return;
	json_decref(v->json);
	memset(v, 0, sizeof(*v));
}
