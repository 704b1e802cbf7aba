/* cmd_compare.c - transreg compare PRODUCT[@V] PRODUCT[@V]... [--json]:
 * several products side by side, as a practitioner choosing between them
 * wants them: a table of T_dh(theta_in) at every angle any of them was
 * measured at (the sphere curve when the version has one, else the
 * goniophotometer's; '-' where a version has no value: nothing is
 * interpolated), then T(0), T_dd, R_dh, the QA verdict and the status.
 * The values are app/compare.c's, which the catalog's compare page
 * plots. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "app/app.h"
#include "cli/cli.h"

static void
cell(char *buf, size_t len, double v)
{
	if (isnan(v))
		snprintf(buf, len, "-");
	else
		snprintf(buf, len, "%.4f", v);
}

static json_t *
jnum(double v)
{
	return isnan(v) ? json_null() : json_real(v);
}

static void
row(const char *head, const char *const *cells, size_t n, const int *wid)
{
	size_t i;

	printf("%-10s", head);
	for (i = 0; i < n; i++)
		printf("  %*s", wid[i], cells[i]);
	putchar('\n');
}

static void
print_table(const struct tr_app_cmp_item *it, size_t n, const double *th,
    size_t n_th)
{
	char buf[TR_APP_COMPARE_MAX][32], head[32];
	const char *cells[TR_APP_COMPARE_MAX];
	int wid[TR_APP_COMPARE_MAX];
	size_t i, k;

	for (i = 0; i < n; i++) {
		wid[i] = (int)strlen(it[i].label);
		if (wid[i] < 7)
			wid[i] = 7;
		cells[i] = it[i].label;
	}
	row("T(theta)", cells, n, wid);
	for (k = 0; k < n_th; k++) {
		snprintf(head, sizeof(head), "%g deg", th[k]);
		for (i = 0; i < n; i++) {
			cell(buf[i], sizeof(buf[i]), tr_app_compare_at(&it[i],
			    th[k]));
			cells[i] = buf[i];
		}
		row(head, cells, n, wid);
	}
	putchar('\n');
#define SUMMARY(title, expr) do { \
	for (i = 0; i < n; i++) { expr; } \
	row(title, cells, n, wid); \
} while (0)
	SUMMARY("T(0)", (cell(buf[i], sizeof(buf[i]), it[i].t0),
	    cells[i] = buf[i]));
	SUMMARY("T_dd", (cell(buf[i], sizeof(buf[i]), it[i].tdd),
	    cells[i] = buf[i]));
	SUMMARY("R_dh", (cell(buf[i], sizeof(buf[i]), it[i].rdh),
	    cells[i] = buf[i]));
	SUMMARY("T from", cells[i] = it[i].source ? it[i].source : "-");
	SUMMARY("QA", cells[i] = it[i].verdict);
	SUMMARY("status", cells[i] = it[i].status);
#undef SUMMARY
}

static json_t *
item_json(const struct tr_app_cmp_item *it)
{
	json_t *curve = json_array();
	size_t k;

	for (k = 0; k < it->n; k++)
		json_array_append_new(curve, json_pack("{s:f, s:f}",
		    "theta_deg", it->theta_deg[k], "t", it->value[k]));
	return json_pack("{s:s, s:s, s:s, s:s, s:s?, s:o, s:o, s:o, s:o, "
	    "s:s}", "product", it->label, "name", it->name, "type", it->type,
	    "status", it->status, "curve_source", it->source, "t_dh", curve,
	    "t0", jnum(it->t0), "t_dd", jnum(it->tdd), "r_dh", jnum(it->rdh),
	    "qa_verdict", it->verdict);
}

int
cmd_compare(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' }, { NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_version *v[TR_APP_COMPARE_MAX];
	struct tr_app_cmp_item it[TR_APP_COMPARE_MAX];
	double *th = NULL;
	size_t i, n = 0, n_th = 0;
	int c, json = 0, rc = CLI_EXIT_OK;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("compare", "bad option");
		json = 1;
	}
	if (argc - optind < 2 || argc - optind > TR_APP_COMPARE_MAX)
		return cli_usage_error("compare", "give 2 to %d "
		    "PRODUCT[@VERSION]", TR_APP_COMPARE_MAX);
	memset(v, 0, sizeof(v));
	memset(it, 0, sizeof(it));
	for (i = 0; (int)i < argc - optind; i++) {
		char slug[128];
		int version, yes = 0;

		if (cli_parse_ref(argv[optind + (int)i], slug, sizeof(slug),
		    &version) < 0) {
			rc = cli_usage_error("compare", "'%s' is not "
			    "PRODUCT[@VERSION]", argv[optind + (int)i]);
			goto done;
		}
		if (tr_db_load_version(ctx->db, slug, version, 0, &v[i],
		    &err) < 0 || tr_db_may_see_version(ctx->db,
		    &ctx->principal, slug, v[i]->version, &yes, &err) < 0) {
			rc = cli_fail(&err);
			goto done;
		}
		n = i + 1;
		if (!yes) {
			rc = cli_error(CLI_EXIT_FAIL, "%s@%d: no such version",
			    slug, v[i]->version);
			goto done;
		}
		if (tr_app_compare_item(v[i], slug, &it[i], &err) < 0) {
			rc = cli_fail(&err);
			goto done;
		}
	}
	if (tr_app_compare_angles(it, n, &th, &n_th, &err) < 0) {
		rc = cli_fail(&err);
		goto done;
	}
	if (json) {
		json_t *arr = json_array();

		for (i = 0; i < n; i++)
			json_array_append_new(arr, item_json(&it[i]));
		cli_print_json(arr);
		json_decref(arr);
	} else
		print_table(it, n, th, n_th);
done:
	free(th);
	for (i = 0; i < TR_APP_COMPARE_MAX; i++) {
		tr_app_compare_item_release(&it[i]);
		tr_version_free(v[i]);
	}
	return rc;
}
