/* cmd_list.c - transreg list [filters] [--sort KEY] [--json]: the
 * products with their latest version, as an aligned table, with the
 * filters and sort keys of the API's search (db/search.c does both). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "cli/cli.h"
#include "common/num.h"
#include "common/textw.h"

static json_t *
num_or_null(double v)
{
	return isnan(v) ? json_null() : json_real(v);
}

static json_t *
str_or_null(const char *s)
{
	return s != NULL ? json_string(s) : json_null();
}

/* The API's product object (docs/server.md), and the version count. */
static json_t *
row_json(const struct tr_search_row *w)
{
	return json_pack("{s:s, s:s, s:s, s:{s:s, s:s}, s:i, s:s, s:s, s:o, "
	    "s:o, s:o, s:i}", "product", w->slug, "name", w->name, "type",
	    w->type, "manufacturer", "slug", w->manufacturer, "name",
	    w->manufacturer_name, "version", w->version, "status", w->status,
	    "created_at", w->created_at, "qa", str_or_null(w->qa_verdict),
	    "t0", num_or_null(w->t0), "tdd", num_or_null(w->tdd), "versions",
	    w->n_versions);
}

static void
num_cell(char *buf, size_t len, double v)
{
	if (isnan(v))
		snprintf(buf, len, "-");
	else
		snprintf(buf, len, "%.4f", v);
}

/* One bound: "--t0 0.2..0.3", either side may be left out. */
static int
range_arg(const char *opt, const char *s, double *lo, double *hi)
{
	const char *dots = strstr(s, ".."), *why;
	char a[64];
	size_t n;

	if (dots == NULL || (n = (size_t)(dots - s)) >= sizeof(a))
		return cli_usage_error("list", "%s '%s': want MIN..MAX (either "
		    "may be left out), within 0..1", opt, s);
	memcpy(a, s, n);
	a[n] = '\0';
	if ((n > 0 && tr_parse_double(a, 0, 1, lo, &why) < 0) ||
	    (dots[2] != '\0' && tr_parse_double(dots + 2, 0, 1, hi, &why) < 0))
		return cli_usage_error("list", "%s '%s': a bound is %s (want "
		    "numbers within 0..1)", opt, s, why);
	return 0;
}

int
cmd_list(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ "q", required_argument, NULL, 'q' },
		{ "manufacturer", required_argument, NULL, 'm' },
		{ "type", required_argument, NULL, 't' },
		{ "t0", required_argument, NULL, '0' },
		{ "tdd", required_argument, NULL, 'd' },
		{ "qa", required_argument, NULL, 'a' },
		{ "sort", required_argument, NULL, 's' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_search q;
	struct tr_search_result res;
	json_t *arr = NULL;
	size_t i, n, width = 7;
	long total;
	int c, json = 0, rc = CLI_EXIT_OK, first = 1;
	long got = 0;

	tr_search_init(&q);
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'j': json = 1; break;
		case 'q': q.text = optarg; break;
		case 'm': q.manufacturer = optarg; break;
		case 't': q.type = optarg; break;
		case 'a': q.qa = optarg; break;
		case 's': q.sort = optarg; break;
		case '0':
			if (range_arg("--t0", optarg, &q.t0_min, &q.t0_max) != 0)
				return CLI_EXIT_USAGE;
			break;
		case 'd':
			if (range_arg("--tdd", optarg, &q.tdd_min,
			    &q.tdd_max) != 0)
				return CLI_EXIT_USAGE;
			break;
		default: return cli_usage_error("list", "bad option");
		}
	}
	if (optind != argc)
		return cli_usage_error("list", "unexpected argument '%s'",
		    argv[optind]);
	if (json)
		arr = json_array();
	/* Every page, in the search's order. */
	q.limit = TR_SEARCH_LIMIT_MAX;
	do {
		char t0[16], tdd[16], ref[96], name[256];

		q.offset = got;
		if (tr_db_search_products(ctx->db, &q, &ctx->principal, &res,
		    &err) < 0) {
			tr_search_result_release(&res);
			json_decref(arr);
			return cli_fail(&err);
		}
		for (i = 0; first && i < res.n; i++)
			if (strlen(res.rows[i].slug) + 8 > width)
				width = strlen(res.rows[i].slug) + 8;
		if (!json && first && res.n > 0)
			printf("%-*s  %-10s  %-18s  %6s  %6s  %-14s  %s\n",
			    (int)width, "product", "status", "type", "T(0)",
			    "T_dd", "QA", "name");
		for (i = 0; i < res.n; i++) {
			const struct tr_search_row *w = &res.rows[i];

			if (json) {
				json_array_append_new(arr, row_json(w));
				continue;
			}
			snprintf(ref, sizeof(ref), "%s@%d", w->slug,
			    w->version);
			num_cell(t0, sizeof(t0), w->t0);
			num_cell(tdd, sizeof(tdd), w->tdd);
			/* a terminal is line-oriented too */
			tr_text_line_str(name, sizeof(name), w->name);
			printf("%-*s  %-10s  %-18s  %6s  %6s  %-14s  %s\n",
			    (int)width, ref, w->status, w->type, t0, tdd,
			    w->qa_verdict ? w->qa_verdict : "-", name);
		}
		got += (long)res.n;
		total = res.total;
		n = res.n;
		first = 0;
		tr_search_result_release(&res);
	} while (got < total && n > 0);
	if (!json && got == 0)
		fprintf(stderr, "transreg: no product matches\n");
	if (json) {
		if (json_dumpf(arr, stdout, JSON_INDENT(2)) != 0)
			rc = CLI_EXIT_FAIL;
		putchar('\n');
		json_decref(arr);
	}
	return rc;
}
