/* cmd_diff.c - transreg diff PRODUCT@A PRODUCT@B [--json]: what changed
 * between two versions: metadata, provenance fields, measurement
 * summaries, T(theta) per sphere angle, derived quantities (T(0), T_dd,
 * Rd, Rs), QA verdicts and raw files.  Exit 0 when nothing differs, 1
 * when something does (as diff(1)). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "cli/cli.h"
#include "qa/json.h"

struct side {
	struct tr_version	*v;
	struct tr_qa_run	 run;
	char			 label[160];
};

struct differ {
	json_t	*changes;		/* array of {what, a, b} */
	int	 json;
	int	 n;
};

static json_t *
jstr(const char *s)
{
	return s ? json_string(s) : json_null();
}

static json_t *
jnum(double v)
{
	return isfinite(v) && v >= 0 ? json_real(v) : json_null();
}

static void
emit(struct differ *d, const char *what, json_t *a, json_t *b)
{
	char *sa, *sb;

	if (json_equal(a, b)) {
		json_decref(a);
		json_decref(b);
		return;
	}
	d->n++;
	if (d->json) {
		json_array_append_new(d->changes, json_pack("{s:s, s:o, s:o}",
		    "what", what, "a", a, "b", b));
		return;
	}
	sa = json_dumps(a, JSON_ENCODE_ANY | JSON_REAL_PRECISION(6));
	sb = json_dumps(b, JSON_ENCODE_ANY | JSON_REAL_PRECISION(6));
	printf("  %-44s %s -> %s\n", what, sa ? sa : "?", sb ? sb : "?");
	free(sa);
	free(sb);
	json_decref(a);
	json_decref(b);
}

static void
diff_str(struct differ *d, const char *what, const char *a, const char *b)
{
	emit(d, what, jstr(a), jstr(b));
}

static void
diff_num(struct differ *d, const char *what, double a, double b)
{
	emit(d, what, jnum(a), jnum(b));
}

static void
diff_prov(struct differ *d, const char *pre, const struct tr_provenance *a,
    const struct tr_provenance *b)
{
	char w[128];

#define S(f, name) snprintf(w, sizeof(w), "%s.%s", pre, name); \
	diff_str(d, w, a->f, b->f)
#define N(f, name) snprintf(w, sizeof(w), "%s.%s", pre, name); \
	diff_num(d, w, a->f, b->f)
	S(lab, "lab");
	S(instrument, "instrument");
	S(method, "method");
	S(operator_name, "operator");
	S(measured_on, "measured_on");
	S(sample_id, "sample_id");
	S(sample_size, "sample_size");
	N(illuminated_diameter_mm, "illuminated_diameter_mm");
	N(detector_solid_angle_sr, "detector_solid_angle_sr");
	N(relative_uncertainty, "relative_uncertainty");
	N(detection_limit, "detection_limit");
	S(orientation, "orientation");
	S(notes, "notes");
#undef S
#undef N
}

static size_t
total_samples(const struct tr_gonio_set *s)
{
	size_t i, n = 0;

	for (i = 0; i < s->n_inc; i++)
		n += s->inc[i].n;
	return n;
}

static void
diff_sets(struct differ *d, const struct tr_submission *a,
    const struct tr_submission *b)
{
	size_t i, n = a->n_sets > b->n_sets ? a->n_sets : b->n_sets;
	char w[128];

	for (i = 0; i < n; i++) {
		const struct tr_gonio_set *x = i < a->n_sets ? &a->sets[i] :
		    NULL, *y = i < b->n_sets ? &b->sets[i] : NULL;

		snprintf(w, sizeof(w), "measurements[%zu]", i);
		if (x == NULL || y == NULL) {
			const struct tr_gonio_set *z = x ? x : y;
			json_t *j = json_pack("s++", tr_kind_name(z->kind), " ",
			    tr_side_name(z->side));

			/* j goes to exactly one side; emit takes both. */
			emit(d, w, x ? j : json_null(), y ? j : json_null());
			continue;
		}
		snprintf(w, sizeof(w), "measurements[%zu].kind", i);
		diff_str(d, w, tr_kind_name(x->kind), tr_kind_name(y->kind));
		snprintf(w, sizeof(w), "measurements[%zu].side", i);
		diff_str(d, w, tr_side_name(x->side), tr_side_name(y->side));
		snprintf(w, sizeof(w), "measurements[%zu].format", i);
		diff_str(d, w, x->format, y->format);
		snprintf(w, sizeof(w), "measurements[%zu].incidences", i);
		emit(d, w, json_integer((json_int_t)x->n_inc),
		    json_integer((json_int_t)y->n_inc));
		snprintf(w, sizeof(w), "measurements[%zu].samples", i);
		emit(d, w, json_integer((json_int_t)total_samples(x)),
		    json_integer((json_int_t)total_samples(y)));
		snprintf(w, sizeof(w), "measurements[%zu].provenance", i);
		diff_prov(d, w, &x->prov, &y->prov);
	}
}

/* T(theta) per angle over the union of both curves' angles. */
static void
diff_curves(struct differ *d, const struct tr_submission *a,
    const struct tr_submission *b)
{
	size_t c, n = a->n_curves > b->n_curves ? a->n_curves : b->n_curves;
	char w[128];

	for (c = 0; c < n; c++) {
		const struct tr_sphere_curve *x = c < a->n_curves ?
		    &a->curves[c] : NULL, *y = c < b->n_curves ?
		    &b->curves[c] : NULL;
		size_t i = 0, j = 0;

		snprintf(w, sizeof(w), "sphere[%zu].provenance", c);
		if (x != NULL && y != NULL)
			diff_prov(d, w, &x->prov, &y->prov);
		while ((x && i < x->n) || (y && j < y->n)) {
			double tx = x && i < x->n ? x->theta_deg[i] : HUGE_VAL;
			double ty = y && j < y->n ? y->theta_deg[j] : HUGE_VAL;
			double t = tx < ty ? tx : ty;

			snprintf(w, sizeof(w), "sphere[%zu] %s(%g)", c,
			    (x ? x->quantity : y->quantity) ==
			    TR_Q_TRANSMITTANCE ? "T" : "R", t);
			emit(d, w, tx == t ? json_real(x->value[i]) :
			    json_null(), ty == t ? json_real(y->value[j]) :
			    json_null());
			if (tx == t)
				i++;
			if (ty == t)
				j++;
		}
	}
}

static json_t *
quantity(const struct tr_qa_quantity *q)
{
	return q->source == TR_QA_SRC_NONE || !isfinite(q->value) ?
	    json_null() : json_real(q->value);
}

static void
diff_derived(struct differ *d, const struct tr_qa_run *a,
    const struct tr_qa_run *b)
{
	size_t i;
	char w[128];

	emit(d, "derived.T(0)", quantity(&a->derived.t0),
	    quantity(&b->derived.t0));
	emit(d, "derived.T_dd", quantity(&a->derived.tdd),
	    quantity(&b->derived.tdd));
	emit(d, "derived.R_diffuse", quantity(&a->derived.rd),
	    quantity(&b->derived.rd));
	emit(d, "derived.R_specular", quantity(&a->derived.rs),
	    quantity(&b->derived.rs));
	for (i = 0; i < a->n_results && i < b->n_results; i++) {
		snprintf(w, sizeof(w), "qa.%s", a->results[i].name);
		diff_str(d, w, tr_qa_verdict_name(a->results[i].verdict),
		    tr_qa_verdict_name(b->results[i].verdict));
	}
}

static void
diff_raw(struct differ *d, const struct tr_submission *a,
    const struct tr_submission *b)
{
	size_t i, j;
	char w[300];

	for (i = 0; i < a->n_raw; i++) {
		for (j = 0; j < b->n_raw; j++)
			if (strcmp(a->raw[i].path, b->raw[j].path) == 0)
				break;
		snprintf(w, sizeof(w), "raw %s", a->raw[i].path);
		emit(d, w, json_string(a->raw[i].sha256), j < b->n_raw ?
		    json_string(b->raw[j].sha256) : json_null());
	}
	for (j = 0; j < b->n_raw; j++) {
		for (i = 0; i < a->n_raw; i++)
			if (strcmp(a->raw[i].path, b->raw[j].path) == 0)
				break;
		if (i == a->n_raw) {
			snprintf(w, sizeof(w), "raw %s", b->raw[j].path);
			emit(d, w, json_null(), json_string(b->raw[j].sha256));
		}
	}
}

static int
load_side(struct cli_ctx *ctx, const char *ref, struct side *s,
    struct tr_err *err)
{
	char slug[128];
	int version;

	if (cli_parse_ref(ref, slug, sizeof(slug), &version) < 0)
		return tr_err_set(err, TR_EUSAGE, "'%s' is not "
		    "PRODUCT[@VERSION]", ref);
	if (tr_db_load_version(ctx->db, slug, version, 0, &s->v, err) < 0)
		return err->code;
	snprintf(s->label, sizeof(s->label), "%s@%d", slug, s->v->version);
	return tr_qa_run_checks(&s->v->sub, NULL, &s->run, err);
}

int
cmd_diff(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' }, { NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct side a, b;
	struct differ d;
	const struct tr_submission *x, *y;
	int c, rc = CLI_EXIT_OK;

	memset(&d, 0, sizeof(d));
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("diff", "bad option");
		d.json = 1;
	}
	if (optind + 2 != argc)
		return cli_usage_error("diff", "give two PRODUCT@VERSION");
	memset(&a, 0, sizeof(a));
	memset(&b, 0, sizeof(b));
	if (load_side(ctx, argv[optind], &a, &err) < 0 ||
	    load_side(ctx, argv[optind + 1], &b, &err) < 0) {
		rc = err.code == TR_EUSAGE ? cli_usage_error("diff", "%s",
		    err.msg) : cli_fail(&err);
		goto done;
	}
	x = &a.v->sub;
	y = &b.v->sub;
	d.changes = json_array();
	if (!d.json)
		printf("%s -> %s\n", a.label, b.label);
	diff_str(&d, "status", a.v->status, b.v->status);
	diff_str(&d, "name", x->product_name, y->product_name);
	diff_str(&d, "type", x->product_type, y->product_type);
	diff_num(&d, "thickness_mm", x->thickness_mm, y->thickness_mm);
	diff_str(&d, "description", x->description, y->description);
	diff_str(&d, "note", x->note, y->note);
	diff_num(&d, "surface.diffuse_reflectance", x->diffuse_reflectance,
	    y->diffuse_reflectance);
	diff_num(&d, "surface.specular_reflectance", x->specular_reflectance,
	    y->specular_reflectance);
	diff_str(&d, "content_sha256", x->content_sha256, y->content_sha256);
	diff_sets(&d, x, y);
	diff_curves(&d, x, y);
	diff_derived(&d, &a.run, &b.run);
	diff_raw(&d, x, y);
	if (d.json) {
		json_t *j = json_pack("{s:s, s:s, s:i, s:O}", "a", a.label, "b",
		    b.label, "differences", d.n, "changes", d.changes);

		cli_print_json(j);
		json_decref(j);
	} else if (d.n == 0)
		printf("  no differences\n");
	rc = d.n ? CLI_EXIT_FAIL : CLI_EXIT_OK;
done:
	json_decref(d.changes);
	tr_qa_run_release(&a.run);
	tr_qa_run_release(&b.run);
	tr_version_free(a.v);
	tr_version_free(b.v);
	return rc;
}
