/* qa_run.c - running the QA checks and storing the run, for 'check',
 * 'audit' and 'submit': thin wrappers over the library's
 * tr_db_qa_run_store (db/qa_store.c), which the server shares. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "qa/qa.h"

int
cli_qa_run(struct cli_ctx *ctx, const struct tr_submission *sub,
    const struct tr_qa_profile *prof, const char *label, const char *slug,
    int version, struct tr_qa_run *run, struct tr_err *err)
{
	return tr_db_qa_run_store(ctx->db, sub, prof, label, slug, version,
	    ctx->actor, run, err);
}

/* QA on submit: run the default profile and store the run. */
int
cli_qa_after_submit(struct cli_ctx *ctx, const struct tr_submission *sub,
    int version, struct tr_err *err)
{
	struct tr_qa_run run;
	int rc;

	memset(&run, 0, sizeof(run));
	if ((rc = tr_db_qa_after_submit(ctx->db, sub, version, ctx->actor,
	    &run, err)) == 0) {
		size_t i;

		fprintf(stderr, "transreg: %s@%d: QA (profile default): %s\n",
		    sub->product_slug, version,
		    tr_qa_verdict_name(tr_qa_run_verdict(&run)));
		/* What to fix first: each failed check, then each warning. */
		for (i = 0; i < run.n_results; i++)
			if (run.results[i].verdict == TR_QA_FAIL)
				fprintf(stderr, "  %-24s fail  %s\n",
				    run.results[i].name, run.results[i].reason);
		for (i = 0; i < run.n_results; i++)
			if (run.results[i].verdict == TR_QA_WARN)
				fprintf(stderr, "  %-24s warn  %s\n",
				    run.results[i].name, run.results[i].reason);
	}
	tr_qa_run_release(&run);
	return rc;
}
