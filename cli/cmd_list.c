/* cmd_list.c - transreg list [filters] [--sort KEY] [--json]: the
 * products with their latest version, as an aligned table, with the
 * filters and sort keys of the API's search (db/search.c does both),
 * the BSDF XML summary columns (qa/summary.h) among them. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "app/app.h"
#include "cli/cli.h"
#include "common/num.h"
#include "common/textw.h"
#include "qa/summary.h"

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
		{ "range", required_argument, NULL, 'r' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_search q;
	struct tr_search_result res;
	json_t *arr = NULL;
	size_t i, n, width = 7;
	long total;
	int c, json = 0, rc = CLI_EXIT_OK, first = 1, scol;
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
		case 'r':
			if (parse_range(optarg, &q) != 0)
				return CLI_EXIT_USAGE;
			break;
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
	/* Sorted by a summary column: that column too. */
	scol = q.sort != NULL && q.sort[0] != '\0' ? tr_summary_find(q.sort +
	    (q.sort[0] == '-')) : -1;
	if (json)
		arr = json_array();
	/* Every page, in the search's order. */
	q.limit = TR_SEARCH_LIMIT_MAX;
	do {
		char t0[16], tdd[16], ref[96], name[256], sc[16], sv[64] = "";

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
			printf("%-*s  %-10s  %-18s  %6s  %6s  %-14s  %s%s%s\n",
			    (int)width, "product", "status", "type", "T(0)",
			    "T_dd", "QA", scol >= 0 ? tr_summary_name(scol) :
			    "", scol >= 0 ? "  " : "", "name");
		for (i = 0; i < res.n; i++) {
			const struct tr_search_row *w = &res.rows[i];

			if (json) {
				json_array_append_new(arr,
				    tr_app_search_row_json(w, NULL));
				continue;
			}
			snprintf(ref, sizeof(ref), "%s@%d", w->slug,
			    w->version);
			num_cell(t0, sizeof(t0), w->t0);
			num_cell(tdd, sizeof(tdd), w->tdd);
			/* a terminal is line-oriented too */
			tr_text_line_str(name, sizeof(name), w->name);
			if (scol >= 0) {
				num_cell(sc, sizeof(sc), w->sum[scol]);
				snprintf(sv, sizeof(sv), "%*s  ",
				    (int)strlen(tr_summary_name(scol)), sc);
			}
			printf("%-*s  %-10s  %-18s  %6s  %6s  %-14s  %s%s\n",
			    (int)width, ref, w->status, w->type, t0, tdd,
			    w->qa_verdict ? w->qa_verdict : "-", sv, name);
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
