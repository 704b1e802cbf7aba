/* cmd_report.c - transreg report PRODUCT[@VERSION] --out DIR: run the QA
 * checks on a stored version and write the report (plots, QA table as
 * Markdown and HTML) into DIR; print each file written.  The run is not
 * stored: a report is a view ('transreg check' stores runs). */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "app/app.h"
#include "cli/cli.h"
#include "qa/json.h"

static void
print_path(const char *path, void *arg)
{
	(void)arg;
	printf("%s\n", path);
}

int
cmd_report(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "out", required_argument, NULL, 'o' },
		{ "profile", required_argument, NULL, 'p' },
		{ "scale", required_argument, NULL, 's' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_qa_profile prof;
	struct tr_version *v = NULL;
	const char *out = NULL, *profile = "default";
	char label[80], slug[128];
	int c, version, rc, per_inc = 0;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'o': out = optarg; break;
		case 'p': profile = optarg; break;
		case 's':
			if (strcmp(optarg, "product") == 0)
				per_inc = 0;
			else if (strcmp(optarg, "incidence") == 0)
				per_inc = 1;
			else
				return cli_usage_error("report", "--scale is "
				    "'product' (one colour scale for every "
				    "incidence) or 'incidence' (each its own), "
				    "not '%s'", optarg);
			break;
		default: return cli_usage_error("report", "bad option");
		}
	}
	if (optind + 1 != argc)
		return cli_usage_error("report", "give one PRODUCT[@VERSION]");
	if (out == NULL || *out == '\0')
		return cli_usage_error("report", "give --out DIR");
	if (cli_parse_ref(argv[optind], slug, sizeof(slug), &version) < 0)
		return cli_usage_error("report", "'%s' is not PRODUCT[@VERSION]",
		    argv[optind]);
	if (tr_qa_profile_load(profile, &prof, label, sizeof(label), &err) < 0)
		return cli_fail(&err);
	if (tr_db_load_version(ctx->db, slug, version, 0, &v, &err) < 0)
		return cli_fail(&err);
	rc = CLI_EXIT_OK;
	if (tr_app_report_write(out, v, slug, &prof, label, per_inc,
	    print_path, NULL, &err) < 0)
		rc = cli_fail(&err);
	tr_version_free(v);
	return rc;
}
