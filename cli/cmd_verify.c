/* cmd_verify.c - transreg verify [-q]: re-hash every stored raw file and
 * report each mismatch; exit 1 when any file fails. */
#include <getopt.h>
#include <stdio.h>

#include "cli/cli.h"

static void
report(const struct tr_verify_item *it, void *arg)
{
	int quiet = *(int *)arg;

	if (!it->ok)
		printf("BAD %s@%d %s: %s\n", it->product, it->version, it->path,
		    it->reason);
	else if (!quiet)
		printf("ok  %s@%d %s\n", it->product, it->version, it->path);
}

int
cmd_verify(int argc, char **argv, struct cli_ctx *ctx)
{
	struct tr_err err = TR_ERR_INIT;
	long checked, bad;
	int c, quiet = 0;

	while ((c = getopt(argc, argv, "q")) != -1) {
		if (c != 'q')
			return cli_usage_error("verify", "bad option");
		quiet = 1;
	}
	if (optind != argc)
		return cli_usage_error("verify", "unexpected argument '%s'",
		    argv[optind]);
	if (tr_db_verify(ctx->db, report, &quiet, &checked, &bad, &err) < 0)
		return cli_fail(&err);
	if (bad > 0) {
		fprintf(stderr, "transreg: verify: %ld of %ld raw files do not "
		    "match their recorded hash\n", bad, checked);
		return CLI_EXIT_FAIL;
	}
	printf("verified %ld raw files\n", checked);
	return CLI_EXIT_OK;
}
