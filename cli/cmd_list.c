/* cmd_list.c - transreg list [--json]: one line per product. */
#include <getopt.h>
#include <stdio.h>

#include <jansson.h>

#include "cli/cli.h"

static int
print_json(const struct tr_product_list *l)
{
	json_t *arr = json_array();
	size_t i;
	int rc;

	for (i = 0; i < l->n; i++) {
		const struct tr_product_row *r = &l->rows[i];

		json_array_append_new(arr, json_pack("{s:s, s:s, s:s, s:s, "
		    "s:i, s:s, s:i}", "product", r->slug, "manufacturer",
		    r->manufacturer, "name", r->name, "type", r->type,
		    "latest_version", r->latest_version, "latest_status",
		    r->latest_status, "versions", r->n_versions));
	}
	rc = json_dumpf(arr, stdout, JSON_INDENT(2)) == 0 ? 0 : -1;
	putchar('\n');
	json_decref(arr);
	return rc;
}

int
cmd_list(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' }, { NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_product_list l;
	size_t i;
	int c, json = 0;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("list", "bad option");
		json = 1;
	}
	if (optind != argc)
		return cli_usage_error("list", "unexpected argument '%s'",
		    argv[optind]);
	if (tr_db_list_products(ctx->db, &l, &err) < 0)
		return cli_fail(&err);
	if (json)
		print_json(&l);
	else
		for (i = 0; i < l.n; i++)
			printf("%s@%d\t%s\t%s\t%s\t%s\n", l.rows[i].slug,
			    l.rows[i].latest_version, l.rows[i].latest_status,
			    l.rows[i].type, l.rows[i].manufacturer,
			    l.rows[i].name);
	tr_product_list_release(&l);
	return CLI_EXIT_OK;
}
