/* cmd_init.c - transreg init: create a registry, or upgrade its schema. */
#include <stdio.h>

#include "cli/cli.h"

int
cmd_init(int argc, char **argv, struct cli_ctx *ctx)
{
	struct tr_err err = TR_ERR_INIT;
	int applied, have, want;

	(void)argv;
	if (argc != 1)
		return cli_usage_error("init", "init takes no arguments");
	if (tr_db_migrate(ctx->db, &applied, &err) < 0 ||
	    tr_db_schema_version(ctx->db, &have, &want, &err) < 0)
		return cli_fail(&err);
	if (applied > 0)
		printf("%s: schema %d (%d migration%s applied)\n", ctx->db_path,
		    have, applied, applied == 1 ? "" : "s");
	else
		printf("%s: schema %d, up to date\n", ctx->db_path, have);
	return CLI_EXIT_OK;
}
