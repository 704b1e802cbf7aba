/* cmd_token.c - transreg token create|list|revoke: the access tokens of a
 * shared registry (docs/review.md).  Admins only: the local operator, or
 * an admin token. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "cli/cli.h"

static int
token_create(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "role", required_argument, NULL, 'r' },
		{ "manufacturer", required_argument, NULL, 'm' },
		{ "name", required_argument, NULL, 'n' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	const char *role_name = NULL, *mfr = NULL, *label = NULL;
	char token[TR_TOKEN_LEN + 1];
	enum tr_role role;
	int c;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'r': role_name = optarg; break;
		case 'm': mfr = optarg; break;
		case 'n': label = optarg; break;
		default: return cli_usage_error("token", "bad option");
		}
	}
	if (optind != argc || role_name == NULL || label == NULL)
		return cli_usage_error("token", "create needs --role ROLE and "
		    "--name LABEL");
	if (tr_role_parse(role_name, &role, &err) < 0)
		return cli_usage_error("token", "%s", err.msg);
	if (tr_db_token_create(ctx->db, &ctx->principal, label, role, mfr,
	    token, &err) < 0)
		return err.code == TR_EUSAGE ?
		    cli_usage_error("token", "%s", err.msg) : cli_fail(&err);
	printf("%s\n", token);
	fprintf(stderr, "transreg: token '%s' (%s%s%s) created; it is shown "
	    "only this once\n", label, role_name, mfr ? " of " : "",
	    mfr ? mfr : "");
	memset(token, 0, sizeof(token));
	return CLI_EXIT_OK;
}

static int
print_row(const struct tr_token_row *r, void *arg)
{
	json_t *list = arg;

	if (list != NULL) {
		json_t *o = json_object();

		json_object_set_new(o, "label", json_string(r->label));
		json_object_set_new(o, "role", json_string(r->role));
		json_object_set_new(o, "manufacturer", r->manufacturer ?
		    json_string(r->manufacturer) : json_null());
		json_object_set_new(o, "created_at",
		    json_string(r->created_at));
		json_object_set_new(o, "created_by",
		    json_string(r->created_by));
		json_object_set_new(o, "revoked_at", r->revoked_at ?
		    json_string(r->revoked_at) : json_null());
		json_array_append_new(list, o);
		return 0;
	}
	printf("%s\t%s\t%s\t%s\t%s\n", r->label, r->role,
	    r->manufacturer ? r->manufacturer : "-", r->created_at,
	    r->revoked_at ? r->revoked_at : "active");
	return 0;
}

static int
token_list(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	json_t *list = NULL;
	int c, rc = CLI_EXIT_OK;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("token", "bad option");
		if (list == NULL)
			list = json_array();
	}
	if (optind != argc) {
		json_decref(list);
		return cli_usage_error("token", "list takes no arguments");
	}
	if (tr_db_token_each(ctx->db, &ctx->principal, print_row, list,
	    &err) < 0)
		rc = cli_fail(&err);
	else if (list != NULL) {
		cli_print_json(list);
	}
	json_decref(list);
	return rc;
}

static int
token_revoke(int argc, char **argv, struct cli_ctx *ctx)
{
	struct tr_err err = TR_ERR_INIT;

	if (argc != 2)
		return cli_usage_error("token", "revoke needs one LABEL");
	if (tr_db_token_revoke(ctx->db, &ctx->principal, argv[1], &err) < 0)
		return cli_fail(&err);
	fprintf(stderr, "transreg: token '%s' revoked\n", argv[1]);
	return CLI_EXIT_OK;
}

int
cmd_token(int argc, char **argv, struct cli_ctx *ctx)
{
	if (argc < 2)
		return cli_usage_error("token", "no subcommand given");
	if (strcmp(argv[1], "create") == 0)
		return token_create(argc - 1, argv + 1, ctx);
	if (strcmp(argv[1], "list") == 0)
		return token_list(argc - 1, argv + 1, ctx);
	if (strcmp(argv[1], "revoke") == 0)
		return token_revoke(argc - 1, argv + 1, ctx);
	return cli_usage_error("token", "'%s' is not create, list or revoke",
	    argv[1]);
}
