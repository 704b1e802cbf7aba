/* cmd_audit.c - transreg audit: run every QA check over every stored
 * version, one row each, storing a new run per version; or, with --stale,
 * list the versions whose latest run used an older rule set.  The checks
 * run on --threads N threads (TRANSREG_THREADS, else every online
 * processor; tr_app_audit), the rows and stored runs in the same order
 * and with the same numbers whatever N; at most 2 x N versions are loaded
 * at a time, so memory stays bounded by the largest. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "app/app.h"
#include "cli/cli.h"
#include "common/num.h"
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

struct rows {
	json_t	*arr;		/* --json: the rows, else NULL */
	size_t	 n, counts[4];	/* counts[] by overall verdict */
	int	 bar;		/* the progress bar on stderr */
};

/* Print the row of one checked version (its run is stored). */
static int
print_row(void *arg, size_t i, const struct tr_version_ref *r,
    const struct tr_qa_run *run, struct tr_err *err)
{
	struct rows *rows = arg;
	char what[160];
	size_t k;

	(void)err;
	rows->counts[tr_qa_run_verdict(run)]++;
	if (rows->arr != NULL)
		json_array_append_new(rows->arr, row_json(r, run));
	else {
		snprintf(what, sizeof(what), "%s@%d", r->slug, r->version);
		printf("%-32s %-10s %-15s", what, r->status,
		    tr_qa_verdict_name(tr_qa_run_verdict(run)));
		for (k = 0; k < run->n_results; k++)
			printf("  %c ", letter(run->results[k].verdict));
		putchar('\n');
	}
	fflush(stdout);
	if (rows->bar)
		progress(i + 1, rows->n);
	return 0;
}

/* The thread count: --threads, else TRANSREG_THREADS, else the online
 * processors.  Returns 0, or -1 with *bad the text that is wrong. */
static int
thread_count(const char *opt, int *out, const char **bad, const char **why)
{
	const char *env = getenv("TRANSREG_THREADS");
	long v;

	*bad = opt != NULL ? opt : env;
	if (opt == NULL && (env == NULL || *env == '\0')) {
		*out = tr_app_audit_threads_default();
		return 0;
	}
	if (tr_parse_long(*bad, 1, TR_APP_AUDIT_THREADS_MAX, &v, why) < 0)
		return -1;
	*out = (int)v;
	return 0;
}

int
cmd_audit(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ "profile", required_argument, NULL, 'p' },
		{ "stale", no_argument, NULL, 's' },
		{ "threads", required_argument, NULL, 't' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_version_ref *refs = NULL;
	struct tr_qa_profile prof;
	const char *profile = "default", *threads_opt = NULL, *bad, *why;
	struct rows rows;
	size_t n = 0;
	char label[80];
	int c, json = 0, stale = 0, threads, rc = CLI_EXIT_OK;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'j': json = 1; break;
		case 'p': profile = optarg; break;
		case 's': stale = 1; break;
		case 't': threads_opt = optarg; break;
		default: return cli_usage_error("audit", "bad option");
		}
	}
	if (optind != argc)
		return cli_usage_error("audit", "unexpected argument '%s'",
		    argv[optind]);
	if (thread_count(threads_opt, &threads, &bad, &why) < 0)
		return cli_usage_error("audit", "%s: '%s' is %s (1..%d)",
		    threads_opt != NULL ? "--threads" : "TRANSREG_THREADS",
		    bad, why, TR_APP_AUDIT_THREADS_MAX);
	if (tr_qa_profile_load(profile, &prof, label, sizeof(label), &err) < 0 ||
	    tr_db_list_versions(ctx->db, &refs, &n, &err) < 0)
		return cli_fail(&err);
	if (stale) {
		rc = list_stale(refs, n, json);
		tr_version_refs_free(refs, n);
		return rc;
	}
	memset(&rows, 0, sizeof(rows));
	rows.n = n;
	rows.bar = isatty(STDERR_FILENO) && n > 1;
	if (json)
		rows.arr = json_array();
	else
		print_header();
	if (rows.bar)
		progress(0, n);
	if (tr_app_audit(ctx->db, refs, n, &prof, label, ctx->actor, threads,
	    print_row, &rows, &err) < 0) {
		if (rows.bar)
			fputs("\r\033[K", stderr);
		rc = cli_fail(&err);
	}
	if (rows.arr != NULL) {
		cli_print_json(rows.arr);
		json_decref(rows.arr);
	}
	tr_version_refs_free(refs, n);
	if (rc != CLI_EXIT_OK)
		return rc;
	fprintf(stderr, "transreg: audited %zu versions: %zu pass, %zu warn, "
	    "%zu fail, %zu not applicable\n", n, rows.counts[TR_QA_PASS],
	    rows.counts[TR_QA_WARN], rows.counts[TR_QA_FAIL],
	    rows.counts[TR_QA_NA]);
	return rows.counts[TR_QA_FAIL] ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}
