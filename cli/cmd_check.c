/* cmd_check.c - transreg check: run every QA check on a stored version
 * (and store the run) or on files before submission (writing nothing);
 * print the verdicts; exit 1 if any check fails. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "app/app.h"
#include "cli/cli.h"
#include "ingest/ingest.h"
#include "qa/json.h"

static void
print_quantity(const char *name, const struct tr_qa_quantity *q)
{
	if (q->source == TR_QA_SRC_NONE)
		printf("  %-10s -\n", name);
	else
		printf("  %-10s %.4f (%s)\n", name, q->value,
		    tr_qa_source_name(q->source));
}

static void
print_table(const char *what, const struct tr_qa_run *run, const char *label)
{
	const struct tr_qa_derived *d = &run->derived;
	size_t i;

	printf("%s: %s/%d, profile %s: %s\n", what, TR_QA_RULESET_NAME,
	    run->ruleset_version, label,
	    tr_qa_verdict_name(tr_qa_run_verdict(run)));
	for (i = 0; i < run->n_results; i++)
		printf("  %-24s %-15s %s\n", run->results[i].name,
		    tr_qa_verdict_name(run->results[i].verdict),
		    run->results[i].reason);
	printf("derived quantities (%s side):\n", tr_side_name(d->side));
	print_quantity("T(0)", &d->t0);
	print_quantity("T_dd", &d->tdd);
	print_quantity("R_dh", &d->rdh);
	print_quantity("R_diffuse", &d->rd);
	if (d->rs.source == TR_QA_SRC_GONIO)
		printf("  %-10s %.4f (gonio, %g degree cone)\n", "R_specular",
		    d->rs.value, d->cone_half_angle_deg);
	else
		print_quantity("R_specular", &d->rs);
}

static int
report(const struct tr_qa_run *run, const char *what, const char *label,
    int json)
{
	if (json) {
		json_t *j = tr_qa_run_json(run);

		json_object_set_new(j, "target", json_string(what));
		json_object_set_new(j, "profile", json_string(label));
		cli_print_json(j);
		json_decref(j);
	} else
		print_table(what, run, label);
	return tr_qa_run_verdict(run) == TR_QA_FAIL ? CLI_EXIT_FAIL :
	    CLI_EXIT_OK;
}

static int
check_files(const char *manifest,
    const struct tr_qa_profile *prof, const char *label, int json)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *sub = NULL;
	struct tr_qa_run run;
	int rc;

	memset(&run, 0, sizeof(run));
	if (tr_ingest_manifest(manifest, &sub, &err) < 0) {
		rc = cli_fail(&err);
		cli_not_a_manifest(manifest);
		return rc;
	}
	if (tr_qa_run_checks(sub, prof, &run, &err) < 0)
		rc = cli_fail(&err);
	else
		rc = report(&run, manifest, label, json);
	tr_qa_run_release(&run);
	tr_submission_free(sub);
	return rc;
}

static int
check_version(struct cli_ctx *ctx, const char *ref,
    const struct tr_qa_profile *prof, const char *label, int json)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version *v = NULL;
	struct tr_qa_run run;
	char slug[128], what[160];
	int version, rc;

	if (cli_parse_ref(ref, slug, sizeof(slug), &version) < 0)
		return cli_usage_error("check", "'%s' is not PRODUCT[@VERSION]",
		    ref);
	if ((rc = cli_open_db(ctx)) != CLI_EXIT_OK)
		return rc;
	if (tr_db_load_version(ctx->db, slug, version, 0, &v, &err) < 0)
		return cli_fail(&err);
	memset(&run, 0, sizeof(run));
	snprintf(what, sizeof(what), "%s@%d", slug, v->version);
	if (tr_app_qa_store(ctx->db, &v->sub, prof, label, slug, v->version,
	    ctx->actor, &run,
	    &err) < 0)
		rc = cli_fail(&err);
	else
		rc = report(&run, what, label, json);
	tr_qa_run_release(&run);
	tr_version_free(v);
	return rc;
}

int
cmd_check(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ "files", required_argument, NULL, 'f' },
		{ "profile", required_argument, NULL, 'p' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_qa_profile prof;
	const char *files = NULL, *profile = "default";
	char label[80];
	int c, json = 0;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'j': json = 1; break;
		case 'f': files = optarg; break;
		case 'p': profile = optarg; break;
		default: return cli_usage_error("check", "bad option");
		}
	}
	if ((files != NULL) == (optind + 1 == argc))
		return cli_usage_error("check", "give one PRODUCT[@VERSION] or "
		    "--files MANIFEST.json");
	if (tr_qa_profile_load(profile, &prof, label, sizeof(label), &err) < 0)
		return cli_fail(&err);
	if (files != NULL)
		return check_files(files, &prof, label, json);
	return check_version(ctx, argv[optind], &prof, label, json);
}
