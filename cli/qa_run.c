/* qa_run.c - running the QA checks and storing the run: shared by
 * 'check' and 'audit'. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "cli/cli.h"
#include "qa/json.h"

/* Dump j as compact JSON and drop the reference; NULL when out of memory. */
static char *
dump_new(json_t *j)
{
	char *s = j ? json_dumps(j, JSON_COMPACT | JSON_SORT_KEYS |
	    JSON_REAL_PRECISION(10)) : NULL;

	json_decref(j);
	return s;
}

static int
store(struct cli_ctx *ctx, const struct tr_qa_run *run, const char *label,
    const char *slug, int version, struct tr_err *err)
{
	struct tr_db_qa_result res[TR_QA_N_RULES];
	struct tr_db_qa_run rec;
	char ruleset[64], *texts[TR_QA_N_RULES + 2] = { NULL };
	size_t i, nt = 0;
	int rc = 0;

	snprintf(ruleset, sizeof(ruleset), "%s/%d", TR_QA_RULESET_NAME,
	    run->ruleset_version);
	rec.ruleset = ruleset;
	rec.profile = label;
	rec.verdict = tr_qa_verdict_name(tr_qa_run_verdict(run));
	rec.params_json = texts[nt++] = dump_new(tr_qa_profile_json(
	    &run->profile));
	rec.derived_json = texts[nt++] = dump_new(tr_qa_derived_json(
	    &run->derived));
	rec.n_results = run->n_results;
	rec.results = res;
	for (i = 0; i < run->n_results && i < TR_QA_N_RULES; i++) {
		const struct tr_qa_result *r = &run->results[i];

		res[i].check = r->name;
		res[i].rule_version = r->version;
		res[i].verdict = tr_qa_verdict_name(r->verdict);
		res[i].reason = r->reason;
		res[i].metrics_json = texts[nt++] = dump_new(
		    tr_qa_result_metrics_json(r));
	}
	for (i = 0; i < nt; i++)
		if (texts[i] == NULL)
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
	if (rc == 0)
		rc = tr_db_qa_store(ctx->db, slug, version, &rec, ctx->actor,
		    NULL, err);
	for (i = 0; i < nt; i++)
		free(texts[i]);
	return rc;
}

int
cli_qa_run(struct cli_ctx *ctx, const struct tr_submission *sub,
    const struct tr_qa_profile *prof, const char *label, const char *slug,
    int version, struct tr_qa_run *run, struct tr_err *err)
{
	int rc;

	if ((rc = tr_qa_run_checks(sub, prof, run, err)) < 0)
		return rc;
	if (slug == NULL)
		return 0;
	return store(ctx, run, label, slug, version, err);
}

/* QA on submit: run the default profile and store the run. */
int
cli_qa_after_submit(struct cli_ctx *ctx, const struct tr_submission *sub,
    int version, struct tr_err *err)
{
	struct tr_qa_profile prof;
	struct tr_qa_run run;
	int rc;

	tr_qa_profile_init(&prof);
	memset(&run, 0, sizeof(run));
	if ((rc = cli_qa_run(ctx, sub, &prof, "default", sub->product_slug,
	    version, &run, err)) == 0)
		fprintf(stderr, "transreg: %s@%d: QA (profile default): %s\n",
		    sub->product_slug, version,
		    tr_qa_verdict_name(tr_qa_run_verdict(&run)));
	tr_qa_run_release(&run);
	return rc;
}
