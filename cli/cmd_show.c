/* cmd_show.c - transreg show PRODUCT[@VERSION] [--full] [--json]: a
 * summary first (what it is, T(0), T_dd, the reflectances and the
 * verdict of the latest stored QA run, what was measured), the status
 * history (review events); with --full also the provenance and every
 * incidence with its sample count and angle ranges. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <jansson.h>

#include "cli/cli.h"
#include "common/textw.h"
#include "export/record.h"
#include "qa/summary.h"

struct range {
	double	lo, hi;
};

static struct range
range_of(const double *v, size_t n)
{
	struct range r;

	tr_record_range(v, n, &r.lo, &r.hi);
	return r;
}

static json_t *
version_json(const struct tr_version *v)
{
	const struct tr_submission *s = &v->sub;
	json_t *root, *arr;
	size_t i;

	root = json_pack("{s:s, s:i, s:s, s:s, s:o, s:o, s:s, s:{s:s, s:s, "
	    "s:o}, s:s, s:s, s:o, s:o}", "product", s->product_slug,
	    "version", v->version, "status", v->status, "created_at",
	    v->created_at, "submitter", tr_record_str(s->submitter), "note",
	    tr_record_str(s->note), "content_sha256", s->content_sha256,
	    "manufacturer", "slug", s->manufacturer_slug, "name",
	    s->manufacturer_name, "contact", tr_record_str(s->manufacturer_contact),
	    "name", s->product_name, "type", s->product_type, "thickness_mm",
	    tr_record_num(s->thickness_mm), "description", tr_record_str(s->description));
	if (s->diffuse_reflectance >= 0 || s->specular_reflectance >= 0)
		json_object_set_new(root, "surface", json_pack("{s:o, s:o}",
		    "diffuse_reflectance", tr_record_num(s->diffuse_reflectance),
		    "specular_reflectance", tr_record_num(s->specular_reflectance)));
	else
		json_object_set_new(root, "surface", json_null());
	tr_record_add_data(root, s);
	arr = json_array();
	for (i = 0; i < v->n_versions; i++)
		json_array_append_new(arr, json_pack("{s:i, s:s, s:s, s:o, "
		    "s:o, s:s}", "version", v->versions[i].version, "status",
		    v->versions[i].status, "created_at",
		    v->versions[i].created_at, "submitter",
		    tr_record_str(v->versions[i].submitter), "note",
		    tr_record_str(v->versions[i].note), "content_sha256",
		    v->versions[i].content_sha256));
	json_object_set_new(root, "versions", arr);
	return root;
}

/* The version's status history (review events), for both outputs. */
static int
event_json(const struct tr_review_event *ev, void *arg)
{
	json_array_append_new(arg, json_pack("{s:s?, s:s, s:s, s:s?, s:s?, "
	    "s:o, s:s, s:s}", "from", ev->from, "to", ev->to, "reason",
	    ev->reason, "override_reason", ev->override_reason, "qa_verdict",
	    ev->qa_verdict, "superseded_by", ev->superseded_by ?
	    json_integer(ev->superseded_by) : json_null(), "actor", ev->actor,
	    "at", ev->at));
	return 0;
}

static int
event_text(const struct tr_review_event *ev, void *arg)
{
	(void)arg;
	printf("    %s  %s -> %s by %s: %s", ev->at, ev->from ? ev->from : "?",
	    ev->to, ev->actor, ev->reason ? ev->reason : "");
	if (ev->override_reason != NULL)
		printf(" (QA %s overridden: %s)", ev->qa_verdict ?
		    ev->qa_verdict : "not run", ev->override_reason);
	if (ev->superseded_by != 0)
		printf(" (superseded by version %d)", ev->superseded_by);
	putchar('\n');
	return 0;
}

static void
print_prov(const struct tr_provenance *p)
{
	if (p->lab)
		printf("      lab:         %s\n", p->lab);
	if (p->instrument)
		printf("      instrument:  %s\n", p->instrument);
	if (p->method)
		printf("      method:      %s\n", p->method);
	if (p->measured_on)
		printf("      measured on: %s\n", p->measured_on);
	if (p->sample_id)
		printf("      sample:      %s%s%s\n", p->sample_id,
		    p->sample_size ? ", " : "", p->sample_size ? p->sample_size :
		    "");
	if (p->illuminated_diameter_mm >= 0)
		printf("      illuminated: %g mm diameter\n",
		    p->illuminated_diameter_mm);
	if (p->relative_uncertainty >= 0)
		printf("      uncertainty: %g %%\n", 100 * p->relative_uncertainty);
	if (p->orientation)
		printf("      orientation: %s\n", p->orientation);
}

/* A derived quantity of the stored run: "0.2400 (sphere)". */
static void
print_q(const char *label, json_t *q, const char *extra)
{
	json_t *v = json_object_get(q, "value");

	if (!json_is_number(v))
		printf("  %-13s -\n", label);
	else
		printf("  %-13s %.4f (%s%s)\n", label, json_number_value(v),
		    json_string_value(json_object_get(q, "source")) ?
		    json_string_value(json_object_get(q, "source")) : "?",
		    extra);
}

/* The summary a practitioner reads first: the derived quantities and
 * the verdict of the version's latest stored QA run. */
static int
print_summary(struct cli_ctx *ctx, const struct tr_version *v,
    struct tr_err *err)
{
	json_t *run, *d, *res, *r;
	char *text = NULL, extra[64];
	size_t i, nbad = 0;
	int rc;

	if ((rc = tr_db_qa_latest_json(ctx->db, v->sub.product_slug,
	    v->version, &text, err)) < 0)
		return rc;
	if (text == NULL || (run = json_loads(text, 0, NULL)) == NULL) {
		free(text);
		printf("  QA:           not checked yet ('transreg check "
		    "%s@%d')\n", v->sub.product_slug, v->version);
		return 0;
	}
	free(text);
	d = json_object_get(run, "derived");
	snprintf(extra, sizeof(extra), ", %s side",
	    json_string_value(json_object_get(d, "side")) ?
	    json_string_value(json_object_get(d, "side")) : "?");
	print_q("T(0):", json_object_get(d, "t_normal"), extra);
	print_q("T_dd:", json_object_get(d, "t_dd"), "");
	print_q("R_dh:", json_object_get(d, "r_dh"), "");
	print_q("R_diffuse:", json_object_get(d, "r_diffuse"), "");
	print_q("R_specular:", json_object_get(d, "r_specular"), "");
	printf("  QA:           %s", json_string_value(json_object_get(run,
	    "verdict")));
	res = json_object_get(run, "results");
	json_array_foreach(res, i, r) {
		const char *vd = json_string_value(json_object_get(r,
		    "verdict"));

		if (vd != NULL && (strcmp(vd, "fail") == 0 ||
		    strcmp(vd, "warn") == 0))
			printf("%s %s %s", nbad++ ? "," : ":",
			    json_string_value(json_object_get(r, "check")), vd);
	}
	printf(" (%s, profile %s, %s)\n", json_string_value(json_object_get(
	    run, "ruleset")), json_string_value(json_object_get(run,
	    "profile")), json_string_value(json_object_get(run, "at")));
	json_decref(run);
	return 0;
}

/* One line for what was measured. */
static void
print_data(const struct tr_submission *s)
{
	size_t i;

	printf("  data:        ");
	for (i = 0; i < s->n_sets; i++)
		printf(" %s %s %s (%zu incidences),", s->sets[i].kind ==
		    TR_KIND_BTDF ? "btdf" : "brdf",
		    tr_side_name(s->sets[i].side), s->sets[i].format,
		    s->sets[i].n_inc);
	for (i = 0; i < s->n_curves; i++)
		printf(" sphere %s %s (%zu angles),",
		    tr_quantity_name(s->curves[i].quantity),
		    tr_side_name(s->curves[i].side), s->curves[i].n);
	printf(" %zu raw files\n", s->n_raw);
}

static int
print_text(struct cli_ctx *ctx, const struct tr_version *v, int full,
    struct tr_err *err)
{
	const struct tr_submission *s = &v->sub;
	char name[512], maker[512];
	size_t i, j;
	int rc;

	/* a terminal is line-oriented too: registry text on one line */
	printf("%s@%d  %s\n", s->product_slug, v->version,
	    tr_text_line_str(name, sizeof(name), s->product_name));
	printf("  status:       %s\n", v->status);
	printf("  manufacturer: %s (%s)\n", tr_text_line_str(maker,
	    sizeof(maker), s->manufacturer_name), s->manufacturer_slug);
	printf("  type:         %s", s->product_type);
	if (s->thickness_mm >= 0)
		printf(", %g mm", s->thickness_mm);
	putchar('\n');
	if ((rc = print_summary(ctx, v, err)) < 0)
		return rc;
	if (s->n_docs > 0) {
		struct tr_err serr = TR_ERR_INIT;
		struct tr_summary sm;
		int c;

		/* the IGSDB columns of a BSDF XML file, from its blocks */
		if (tr_summary_of(&s->docs[0], &sm, &serr) == 0) {
			printf("  summary:     ");
			for (c = 0; c < TR_SUM_N; c++)
				if (!isnan(sm.v[c]))
					printf(" %s %.4f", tr_summary_label(c),
					    sm.v[c]);
			putchar('\n');
		}
	}
	printf("  submitted:    %s by %s\n", v->created_at,
	    s->submitter ? tr_text_line_str(name, sizeof(name),
	    s->submitter) : "?");
	if (s->note)
		printf("  note:         %s\n", tr_text_line_str(name,
		    sizeof(name), s->note));
	print_data(s);
	printf("  versions:    ");
	for (i = 0; i < v->n_versions; i++)
		printf(" %d (%s)", v->versions[i].version,
		    v->versions[i].status);
	putchar('\n');
	if (!full)
		return 0;
	if (s->diffuse_reflectance >= 0 || s->specular_reflectance >= 0)
		printf("  surface:      diffuse %g, specular %g (declared)\n",
		    s->diffuse_reflectance, s->specular_reflectance);
	printf("  content:      sha256 %s\n", s->content_sha256);
	for (i = 0; i < s->n_sets; i++) {
		const struct tr_gonio_set *set = &s->sets[i];

		printf("  %s %s (%s, %s), %zu incidences\n",
		    tr_kind_name(set->kind), tr_side_name(set->side),
		    set->format, tr_layout_name(set->layout), set->n_inc);
		print_prov(&set->prov);
		for (j = 0; j < set->n_inc; j++) {
			const struct tr_incidence *inc = &set->inc[j];
			struct range t = range_of(inc->theta_deg, inc->n);

			printf("    in (%5.1f, %5.1f): %6zu samples, theta_out "
			    "%g..%g\n", inc->theta_in_deg, inc->phi_in_deg,
			    inc->n, t.lo, t.hi);
		}
	}
	for (i = 0; i < s->n_curves; i++) {
		const struct tr_sphere_curve *c = &s->curves[i];
		struct range t = range_of(c->theta_deg, c->n);

		printf("  sphere %s %s (%s), %zu angles %g..%g\n",
		    tr_quantity_name(c->quantity), tr_side_name(c->side),
		    c->format, c->n, t.lo, t.hi);
		print_prov(&c->prov);
	}
	if (s->n_docs > 0) {
		const struct tr_bsdf_doc *d = &s->docs[0];
		char val[512];

		printf("  bsdf-xml:     %s, %s, %zu blocks:", d->source ?
		    tr_text_line_str(val, sizeof(val), d->source) : "?",
		    d->structure ? tr_text_line_str(name, sizeof(name),
		    d->structure) : "?", d->n_blocks);
		for (i = 0; i < d->n_blocks; i++) {
			const struct tr_bsdf_block *b = &d->blocks[i];

			printf("%s %s %s", i ? "," : "",
			    tr_text_line_str(name, sizeof(name),
			    b->wavelength), tr_text_line_str(val,
			    sizeof(val), b->direction));
			/* Which Layer element, and which layer of a system,
			 * when it is not the first's or the system's. */
			if (b->layer > 0)
				printf(" (Layer %d)", b->layer + 1);
			if (b->layer_number != NULL &&
			    strcasecmp(b->layer_number, "System") != 0)
				printf(" (LayerNumber %s)", tr_text_line_str(val,
				    sizeof(val), b->layer_number));
		}
		putchar('\n');
		for (i = 0; i < d->n_fields; i++) {
			printf("    %-28s ", tr_text_line_str(name,
			    sizeof(name), d->fields[i].name));
			printf("%s", tr_text_line_str(val, sizeof(val),
			    d->fields[i].value));
			if (d->fields[i].unit)
				printf(" %s", tr_text_line_str(val, sizeof(val),
				    d->fields[i].unit));
			putchar('\n');
		}
	}
	{
		/* The IGSDB columns, each with where it comes from or why
		 * it cannot be derived (no silent blanks). */
		struct tr_err serr = TR_ERR_INIT;
		struct tr_summary sm;
		int c;

		if (tr_summary_of_sub(s, &sm, &serr) == 0) {
			printf("  IGSDB summary (from the %s):\n", s->n_docs ?
			    "BSDF XML document" : "gonio and sphere data");
			for (c = 0; c < TR_SUM_N; c++) {
				if (!isnan(sm.v[c]))
					printf("    %-15s %.4f  %s\n",
					    tr_summary_label(c), sm.v[c],
					    sm.from[c] ? sm.from[c] : "");
				else
					printf("    %-15s -       %s\n",
					    tr_summary_label(c), sm.why[c] ?
					    sm.why[c] : "not derived");
			}
		}
	}
	printf("  raw files:    %zu\n", s->n_raw);
	return 0;
}

int
cmd_show(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ "full", no_argument, NULL, 'f' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_version *v = NULL;
	char slug[128];
	int c, json = 0, full = 0, version;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'j': json = 1; break;
		case 'f': full = 1; break;
		default: return cli_usage_error("show", "bad option");
		}
	}
	if (optind + 1 != argc)
		return cli_usage_error("show", "give one PRODUCT[@VERSION]");
	if (cli_parse_ref(argv[optind], slug, sizeof(slug), &version) < 0)
		return cli_usage_error("show", "'%s' is not PRODUCT[@VERSION]",
		    argv[optind]);
	if (tr_db_load_version(ctx->db, slug, version, 0, &v, &err) < 0)
		return cli_fail(&err);
	if (json) {
		json_t *root = version_json(v), *ev = json_array();

		json_object_set_new(root, "review_events", ev);
		if (tr_db_review_each(ctx->db, slug, v->version, event_json, ev,
		    &err) < 0) {
			json_decref(root);
			tr_version_free(v);
			return cli_fail(&err);
		}
		cli_print_json(root);
		json_decref(root);
	} else {
		if (print_text(ctx, v, full, &err) < 0 ||
		    printf("  history:\n    %s  submitted\n",
		    v->created_at) < 0 ||
		    tr_db_review_each(ctx->db, slug, v->version, event_text,
		    NULL, &err) < 0) {
			tr_version_free(v);
			return cli_fail(&err);
		}
	}
	tr_version_free(v);
	return CLI_EXIT_OK;
}
