/* cmd_show.c - transreg show PRODUCT[@VERSION] [--json]: metadata,
 * provenance, a summary of every measurement (incidences, sample
 * counts, angle ranges) and the version's status history (review
 * events). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "cli/cli.h"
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

static void
print_text(const struct tr_version *v)
{
	const struct tr_submission *s = &v->sub;
	size_t i, j;

	printf("%s@%d  %s\n", s->product_slug, v->version, s->product_name);
	printf("  status:       %s\n", v->status);
	printf("  manufacturer: %s (%s)\n", s->manufacturer_name,
	    s->manufacturer_slug);
	printf("  type:         %s", s->product_type);
	if (s->thickness_mm >= 0)
		printf(", %g mm", s->thickness_mm);
	printf("\n  submitted:    %s by %s\n", v->created_at,
	    s->submitter ? s->submitter : "?");
	if (s->note)
		printf("  note:         %s\n", s->note);
	if (s->diffuse_reflectance >= 0 || s->specular_reflectance >= 0)
		printf("  surface:      diffuse %g, specular %g\n",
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
		struct tr_err err = TR_ERR_INIT;
		struct tr_summary sm;
		int c;

		printf("  bsdf-xml:     %s, %s, %zu blocks:", d->source ?
		    d->source : "?", d->structure ? d->structure : "?",
		    d->n_blocks);
		for (i = 0; i < d->n_blocks; i++)
			printf("%s %s %s", i ? "," : "",
			    d->blocks[i].wavelength, d->blocks[i].direction);
		putchar('\n');
		for (i = 0; i < d->n_fields; i++)
			printf("    %-28s %s%s%s\n", d->fields[i].name,
			    d->fields[i].value, d->fields[i].unit ? " " : "",
			    d->fields[i].unit ? d->fields[i].unit : "");
		if (tr_summary_of(d, &sm, &err) == 0) {
			printf("  summary:     ");
			for (c = 0; c < TR_SUM_N; c++)
				if (!isnan(sm.v[c]))
					printf(" %s %.4f", tr_summary_label(c),
					    sm.v[c]);
			putchar('\n');
		}
	}
	printf("  raw files:    %zu\n", s->n_raw);
	printf("  versions:    ");
	for (i = 0; i < v->n_versions; i++)
		printf(" %d (%s)", v->versions[i].version,
		    v->versions[i].status);
	putchar('\n');
}

int
cmd_show(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' }, { NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_version *v = NULL;
	char slug[128];
	int c, json = 0, version;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("show", "bad option");
		json = 1;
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
		print_text(v);
		printf("  history:\n    %s  submitted\n", v->created_at);
		if (tr_db_review_each(ctx->db, slug, v->version, event_text,
		    NULL, &err) < 0) {
			tr_version_free(v);
			return cli_fail(&err);
		}
	}
	tr_version_free(v);
	return CLI_EXIT_OK;
}
