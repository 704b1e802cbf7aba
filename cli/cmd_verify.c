/* cmd_verify.c - transreg verify [-q]: re-hash every stored raw file and
 * report each mismatch; transreg verify --log: walk the audit chain and
 * name the first entry that does not fit (docs/trust.md).  Exit 1 when
 * anything fails. */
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

static int
verify_log(struct cli_ctx *ctx, int quiet)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_log_check c;

	if (tr_db_verify_log(ctx->db, &c, &err) < 0)
		return cli_fail(&err);
	if (!quiet && c.last_unchained > 0)
		printf("entries 1..%lld predate the chain (schema 0009): %ld "
		    "present, hashed together into the first chained entry's "
		    "prev_hash\n", (long long)c.last_unchained, c.n_prefix);
	if (!c.ok) {
		printf("BAD entry %lld: %s\n", (long long)c.bad_id, c.reason);
		fprintf(stderr, "transreg: verify: the audit chain breaks at "
		    "entry %lld\n", (long long)c.bad_id);
		return CLI_EXIT_FAIL;
	}
	if (c.n_chained == 0)
		printf("verified the audit chain: no chained entries yet; "
		    "head %s\n", c.head);
	else
		printf("verified the audit chain: %ld entries, head entry %lld "
		    "%s\n", c.n_chained, (long long)c.head_id, c.head);
	return CLI_EXIT_OK;
}

int
cmd_verify(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "log", no_argument, NULL, 'l' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	long checked, bad;
	int c, quiet = 0, log = 0;

	while ((c = getopt_long(argc, argv, "q", opts, NULL)) != -1) {
		if (c == 'q')
			quiet = 1;
		else if (c == 'l')
			log = 1;
		else
			return cli_usage_error("verify", "bad option");
	}
	if (optind != argc)
		return cli_usage_error("verify", "unexpected argument '%s'",
		    argv[optind]);
	if (log)
		return verify_log(ctx, quiet);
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
