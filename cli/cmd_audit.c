/* cmd_audit.c - transreg audit: run every QA check over every stored
 * version, one row each, storing a new run per version; or, with --stale,
 * list the versions whose latest run used an older rule set.  Versions
 * are loaded one at a time, so memory stays bounded by the largest. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "app/app.h"
#include "cli/cli.h"
#include "qa/json.h"

static char
letter(enum tr_qa_verdict v)
{
	static const char l[] = "PWF-";

	return (unsigned)v < 4 ? l[v] : '?';
}

static void
progress(size_t done, size_t total)
{
	int i, w = 30, filled = total ? (int)(w * done / total) : w;

	fputs("\r[", stderr);
	for (i = 0; i < w; i++)
		fputc(i < filled ? '#' : ' ', stderr);
	fprintf(stderr, "] %zu/%zu", done, total);
	if (done == total)
		fputs("\r\033[K", stderr);
	fflush(stderr);
}

static int
list_stale(const struct tr_version_ref *refs, size_t n, int json)
{
	char current[64];
	json_t *arr = json ? json_array() : NULL;
	size_t i, stale = 0;

	snprintf(current, sizeof(current), "%s/%d", TR_QA_RULESET_NAME,
	    TR_QA_RULESET_VERSION);
	for (i = 0; i < n; i++) {
		const struct tr_version_ref *r = &refs[i];

		if (r->qa_ruleset != NULL && strcmp(r->qa_ruleset, current) == 0)
			continue;
		stale++;
		if (arr != NULL)
			json_array_append_new(arr, json_pack("{s:s, s:i, s:s?}",
			    "product", r->slug, "version", r->version,
			    "latest_ruleset", r->qa_ruleset));
		else
			printf("%s@%d\t%s\n", r->slug, r->version,
			    r->qa_ruleset ? r->qa_ruleset : "never checked");
	}
	if (arr != NULL) {
		cli_print_json(arr);
		json_decref(arr);
	} else
		fprintf(stderr, "transreg: %zu of %zu versions not checked "
		    "under %s\n", stale, n, current);
	return CLI_EXIT_OK;
}

static void
print_header(void)
{
	int k;

	printf("%-32s %-10s %-15s", "version", "status", "verdict");
	for (k = 0; k < TR_QA_N_RULES; k++)
		printf(" %.3s", tr_qa_rule_name((enum tr_qa_rule)k));
	putchar('\n');
}

static json_t *
row_json(const struct tr_version_ref *r, const struct tr_qa_run *run)
{
	json_t *checks = json_object();
	size_t k;

	for (k = 0; k < run->n_results; k++)
		json_object_set_new(checks, run->results[k].name, json_string(
		    tr_qa_verdict_name(run->results[k].verdict)));
	return json_pack("{s:s, s:i, s:s, s:s, s:o}", "product", r->slug,
	    "version", r->version, "status", r->status, "verdict",
	    tr_qa_verdict_name(tr_qa_run_verdict(run)), "checks", checks);
}

/* Check one version and print its row; counts[] by overall verdict. */
static int
audit_one(struct cli_ctx *ctx, const struct tr_version_ref *r,
    const struct tr_qa_profile *prof, const char *label, json_t *arr,
    size_t counts[4], struct tr_err *err)
{
	struct tr_version *v = NULL;
	struct tr_qa_run run;
	char what[160];
	size_t k;
	int rc;

	memset(&run, 0, sizeof(run));
	if ((rc = tr_db_load_version(ctx->db, r->slug, r->version, 0, &v,
	    err)) < 0)
		return rc;
	if ((rc = tr_app_qa_store(ctx->db, &v->sub, prof, label, r->slug,
	    r->version, ctx->actor,
	    &run, err)) < 0)
		goto done;
	counts[tr_qa_run_verdict(&run)]++;
	if (arr != NULL)
		json_array_append_new(arr, row_json(r, &run));
	else {
		snprintf(what, sizeof(what), "%s@%d", r->slug, r->version);
		printf("%-32s %-10s %-15s", what, r->status,
		    tr_qa_verdict_name(tr_qa_run_verdict(&run)));
		for (k = 0; k < run.n_results; k++)
			printf("  %c ", letter(run.results[k].verdict));
		putchar('\n');
	}
done:
	tr_qa_run_release(&run);
	tr_version_free(v);
	return rc;
}

int
cmd_audit(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ "profile", required_argument, NULL, 'p' },
		{ "stale", no_argument, NULL, 's' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_version_ref *refs = NULL;
	struct tr_qa_profile prof;
	const char *profile = "default";
	size_t n = 0, i, counts[4] = { 0, 0, 0, 0 };
	json_t *arr = NULL;
	char label[80];
	int c, json = 0, stale = 0, bar, rc = CLI_EXIT_OK;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'j': json = 1; break;
		case 'p': profile = optarg; break;
		case 's': stale = 1; break;
		default: return cli_usage_error("audit", "bad option");
		}
	}
	if (optind != argc)
		return cli_usage_error("audit", "unexpected argument '%s'",
		    argv[optind]);
	if (tr_qa_profile_load(profile, &prof, label, sizeof(label), &err) < 0 ||
	    tr_db_list_versions(ctx->db, &refs, &n, &err) < 0)
		return cli_fail(&err);
	if (stale) {
		rc = list_stale(refs, n, json);
		tr_version_refs_free(refs, n);
		return rc;
	}
	bar = isatty(STDERR_FILENO) && n > 1;
	if (json)
		arr = json_array();
	else
		print_header();
	for (i = 0; i < n; i++) {
		if (bar)
			progress(i, n);
		if (audit_one(ctx, &refs[i], &prof, label, arr, counts,
		    &err) < 0) {
			rc = cli_fail(&err);
			break;
		}
		fflush(stdout);
	}
	if (bar)
		progress(n, n);
	if (arr != NULL) {
		cli_print_json(arr);
		json_decref(arr);
	}
	tr_version_refs_free(refs, n);
	if (rc != CLI_EXIT_OK)
		return rc;
	fprintf(stderr, "transreg: audited %zu versions: %zu pass, %zu warn, "
	    "%zu fail, %zu not applicable\n", n, counts[TR_QA_PASS],
	    counts[TR_QA_WARN], counts[TR_QA_FAIL], counts[TR_QA_NA]);
	return counts[TR_QA_FAIL] ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}
