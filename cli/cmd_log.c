/* cmd_log.c - transreg log [--json]: the append-only audit log. */
#include <getopt.h>
#include <stdio.h>

#include <jansson.h>

#include "cli/cli.h"

static int
print_row(const struct tr_audit_row *r, void *arg)
{
	json_t *arr = arg;

	if (arr != NULL)
		json_array_append_new(arr, json_pack("{s:I, s:s, s:s, s:s, "
		    "s:s, s:s?}", "id", (json_int_t)r->id, "at", r->at,
		    "actor", r->actor, "action", r->action, "target",
		    r->target, "detail", r->detail));
	else
		printf("%s\t%s\t%s\t%s%s%s\n", r->at, r->actor, r->action,
		    r->target, r->detail ? "\t" : "", r->detail ? r->detail : "");
	return 0;
}

int
cmd_log(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' }, { NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	json_t *arr = NULL;
	int c, rc;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("log", "bad option");
		if (arr == NULL)
			arr = json_array();
	}
	if (optind != argc) {
		json_decref(arr);
		return cli_usage_error("log", "unexpected argument '%s'",
		    argv[optind]);
	}
	rc = tr_db_audit_each(ctx->db, print_row, arr, &err);
	if (rc == 0 && arr != NULL) {
		cli_print_json(arr);
	}
	json_decref(arr);
	return rc < 0 ? cli_fail(&err) : CLI_EXIT_OK;
}
