/* cmd_submit.c - transreg submit [--no-check] MANIFEST...: read, check and
 * store each submission in its own transaction, then run the QA checks on
 * it and store the run (unless --no-check: bulk imports, benchmarks). */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "app/app.h"
#include "cli/cli.h"
#include "ingest/ingest.h"

static int
submit_one(struct cli_ctx *ctx, const char *path, int qa)
{
	struct tr_err err = TR_ERR_INIT, qa_err = TR_ERR_INIT;
	struct tr_submission *sub = NULL;
	struct tr_qa_run run;
	int version = 0, rc;

	memset(&run, 0, sizeof(run));
	if ((rc = tr_ingest_manifest(path, &sub, &err)) < 0) {
		tr_submission_free(sub);
		rc = cli_fail(&err);
		cli_not_a_manifest(path);
		return rc;
	}
	if ((rc = tr_app_submit_drop_raw(ctx->db, sub, &ctx->principal,
	    ctx->actor, qa, &version, &run, &qa_err, &err)) < 0) {
		tr_submission_free(sub);
		return cli_fail(&err);
	}
	printf("%s@%d\n", sub->product_slug, version);
	if (qa_err.code != 0)
		cli_fail(&qa_err);	/* stored; the QA run can be redone */
	else if (qa) {
		size_t k;

		fprintf(stderr, "transreg: %s@%d: QA (profile default): %s\n",
		    sub->product_slug, version,
		    tr_qa_verdict_name(tr_qa_run_verdict(&run)));
		/* What to fix first: each failed check, then each warning. */
		for (k = 0; k < run.n_results; k++)
			if (run.results[k].verdict == TR_QA_FAIL)
				fprintf(stderr, "  %-24s fail  %s\n",
				    run.results[k].name, run.results[k].reason);
		for (k = 0; k < run.n_results; k++)
			if (run.results[k].verdict == TR_QA_WARN)
				fprintf(stderr, "  %-24s warn  %s\n",
				    run.results[k].name, run.results[k].reason);
	}
	tr_qa_run_release(&run);
	tr_submission_free(sub);
	return CLI_EXIT_OK;
}

int
cmd_submit(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "no-check", no_argument, NULL, 'n' }, { NULL, 0, NULL, 0 }
	};
	int c, i, n, failed = 0, qa = 1;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'n')
			return cli_usage_error("submit", "bad option");
		qa = 0;
	}
	n = argc - optind;
	if (n < 1)
		return cli_usage_error("submit", "no manifest given");
	for (i = optind; i < argc; i++) {
		if (n > 1)
			fprintf(stderr, "transreg: [%d/%d] %s\n", i - optind + 1,
			    n, argv[i]);
		if (submit_one(ctx, argv[i], qa) != CLI_EXIT_OK)
			failed++;
		fflush(stdout);
	}
	if (n > 1)
		fprintf(stderr, "transreg: %d stored, %d failed\n", n - failed,
		    failed);
	return failed ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}
