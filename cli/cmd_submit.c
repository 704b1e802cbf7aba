/* cmd_submit.c - transreg submit MANIFEST...: read, check and store each
 * submission in its own transaction. */
#include <stdio.h>

#include "cli/cli.h"
#include "ingest/ingest.h"

static int
submit_one(struct cli_ctx *ctx, const char *path)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *sub = NULL;
	int version = 0, rc;

	if ((rc = tr_ingest_manifest(path, &sub, &err)) < 0 ||
	    (rc = tr_db_submit_as(ctx->db, sub, &ctx->principal, &version,
	    &err)) < 0) {
		tr_submission_free(sub);
		return cli_fail(&err);
	}
	printf("%s@%d\n", sub->product_slug, version);
	if (ctx->token != NULL && cli_qa_after_submit(ctx, sub, version,
	    &err) < 0)
		cli_fail(&err);		/* stored; the QA run can be redone */
	tr_submission_free(sub);
	return CLI_EXIT_OK;
}

int
cmd_submit(int argc, char **argv, struct cli_ctx *ctx)
{
	int i, failed = 0;

	if (argc < 2)
		return cli_usage_error("submit", "no manifest given");
	for (i = 1; i < argc; i++) {
		if (argc > 2)
			fprintf(stderr, "transreg: [%d/%d] %s\n", i, argc - 1,
			    argv[i]);
		if (submit_one(ctx, argv[i]) != CLI_EXIT_OK)
			failed++;
		fflush(stdout);
	}
	if (argc > 2)
		fprintf(stderr, "transreg: %d stored, %d failed\n",
		    argc - 1 - failed, failed);
	return failed ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}
