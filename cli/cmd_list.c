/* cmd_list.c - transreg list [--json] [--sort [-]COL] [--range
 * COL=MIN:MAX]...: one line per product; with --sort or --range the
 * catalog's search (db/search.c) over the BSDF XML summary columns
 * (qa/summary.h), as the principal may see them. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "cli/cli.h"
#include "common/num.h"
#include "qa/summary.h"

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

/* COL=MIN:MAX (either bound may be empty) into q. */
static int
parse_range(const char *arg, struct tr_search *q)
{
	char name[64], *eq, *colon;
	const char *why;
	int c;

	snprintf(name, sizeof(name), "%s", arg);
	if ((eq = strchr(name, '=')) == NULL ||
	    (colon = strchr(eq + 1, ':')) == NULL)
		return cli_usage_error("list", "--range takes COL=MIN:MAX, "
		    "not '%s'", arg);
	*eq = '\0';
	*colon = '\0';
	if ((c = tr_summary_find(name)) < 0)
		return cli_usage_error("list", "unknown summary column '%s' "
		    "(t_vis_front, t_vis_back, tdd_front, t_sol_front, ...)",
		    name);
	if ((eq[1] != '\0' && tr_parse_double(eq + 1, 0, 1,
	    &q->sum_min[c], &why) < 0) || (colon[1] != '\0' &&
	    tr_parse_double(colon + 1, 0, 1, &q->sum_max[c], &why) < 0))
		return cli_usage_error("list", "--range %s: bounds are numbers "
		    "within 0..1", arg);
	return 0;
}

/* The catalog search, printed: product@version, status, the sorted
 * column (or '-'), name. */
static int
search(struct cli_ctx *ctx, struct tr_search *q, int json)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_search_result res;
	int col = q->sort ? tr_summary_find(q->sort + (q->sort[0] ==
	    '-')) : -1, k;
	size_t i;

	q->limit = TR_SEARCH_LIMIT_MAX;
	if (tr_db_search_products(ctx->db, q, &ctx->principal, &res,
	    &err) < 0) {
		tr_search_result_release(&res);
		return cli_fail(&err);
	}
	if (json) {
		json_t *arr = json_array();

		for (i = 0; i < res.n; i++) {
			json_t *sum = json_object();

			for (k = 0; k < TR_SEARCH_SUM_COLS; k++)
				if (!isnan(res.rows[i].sum[k]))
					json_object_set_new(sum,
					    tr_summary_name(k),
					    json_real(res.rows[i].sum[k]));
			json_array_append_new(arr, json_pack("{s:s, s:i, s:s, "
			    "s:s, s:o}", "product", res.rows[i].slug,
			    "version", res.rows[i].version, "status",
			    res.rows[i].status, "name", res.rows[i].name,
			    "summary", sum));
		}
		json_dumpf(arr, stdout, JSON_INDENT(2));
		putchar('\n');
		json_decref(arr);
	} else {
		for (i = 0; i < res.n; i++) {
			printf("%s@%d\t%s\t", res.rows[i].slug,
			    res.rows[i].version, res.rows[i].status);
			if (col >= 0 && !isnan(res.rows[i].sum[col]))
				printf("%s %.4f", tr_summary_name(col),
				    res.rows[i].sum[col]);
			else
				printf("-");
			printf("\t%s\n", res.rows[i].name);
		}
	}
	if (res.total > (long)res.n)
		fprintf(stderr, "transreg: %ld products match, the first %zu "
		    "shown\n", res.total, res.n);
	tr_search_result_release(&res);
	return CLI_EXIT_OK;
}

int
cmd_list(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ "sort", required_argument, NULL, 's' },
		{ "range", required_argument, NULL, 'r' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_product_list l;
	struct tr_search q;
	size_t i;
	int c, json = 0, searching = 0, rc;

	tr_search_init(&q);
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'j':
			json = 1;
			break;
		case 's':
			q.sort = optarg;
			searching = 1;
			break;
		case 'r':
			if ((rc = parse_range(optarg, &q)) != 0)
				return rc;
			searching = 1;
			break;
		default:
			return cli_usage_error("list", "bad option");
		}
	}
	if (optind != argc)
		return cli_usage_error("list", "unexpected argument '%s'",
		    argv[optind]);
	if (searching)
		return search(ctx, &q, json);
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
