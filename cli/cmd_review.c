/* cmd_review.c - transreg review: approve (publish), reject or withdraw a
 * version with a reason, or retract one's own submitted version, the review history of a product, and the queue
 * of versions awaiting review.  The role checks and the QA rule are the
 * library's (tr_db_review); docs/review.md.  Also the QA run that follows
 * a submission. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "app/app.h"
#include "cli/cli.h"
#include "db/keys.h"
#include "qa/qa.h"

static const char *
target_status(const char *verb)
{
	if (strcmp(verb, "approve") == 0)
		return "published";
	if (strcmp(verb, "reject") == 0)
		return "rejected";
	if (strcmp(verb, "withdraw") == 0)
		return "withdrawn";
	if (strcmp(verb, "retract") == 0)
		return "retracted";
	return NULL;
}

static int
decide(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "reason", required_argument, NULL, 'r' },
		{ "override", required_argument, NULL, 'o' },
		{ "superseded-by", required_argument, NULL, 's' },
		{ "key", required_argument, NULL, 'k' },
		{ "no-exports", no_argument, NULL, 'n' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_review_req req;
	struct tr_sign_key *key = NULL;
	struct tr_db_key cur;
	const char *keyfile = NULL;
	char slug[128], *end;
	int c, version, rc, signed_it, no_exports = 0;
	long v;

	memset(&req, 0, sizeof(req));
	req.to = target_status(argv[0]);
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'r': req.reason = optarg; break;
		case 'o': req.override_reason = optarg; break;
		case 'k': keyfile = optarg; break;
		case 'n': no_exports = 1; break;
		case 's':
			v = strtol(optarg, &end, 10);
			if (*optarg < '1' || *optarg > '9' || *end != '\0' ||
			    v > 1000000)
				return cli_usage_error("review",
				    "--superseded-by takes a version number");
			req.superseded_by = (int)v;
			break;
		default: return cli_usage_error("review", "bad option");
		}
	}
	if (optind + 1 != argc || cli_parse_ref(argv[optind], slug,
	    sizeof(slug), &version) < 0 || version == 0)
		return cli_usage_error("review", "%s needs one PRODUCT@VERSION",
		    argv[0]);
	if (req.reason == NULL || req.reason[0] == '\0')
		return cli_usage_error("review", "%s needs --reason TEXT",
		    argv[0]);
	if (keyfile != NULL && strcmp(req.to, "published") != 0)
		return cli_usage_error("review", "--key signs the release "
		    "statement of a version approved");
	if (no_exports && strcmp(req.to, "published") != 0)
		return cli_usage_error("review", "--no-exports is for approve: "
		    "the exports made at publication");
	if (keyfile == NULL)
		keyfile = getenv("TRANSREG_KEY");
	/* Publishing with the registry's key signs a release statement
	 * (docs/trust.md); without it, the version is published unsigned,
	 * and said so. */
	if (strcmp(req.to, "published") == 0) {
		if (keyfile != NULL && cli_signing_key(ctx, keyfile, 0, &key,
		    &err) < 0)
			return cli_fail(&err);
		if (keyfile == NULL && tr_db_key_current(ctx->db, &cur,
		    &err) == 0)
			fprintf(stderr, "transreg: %s@%d: no release statement "
			    "signed: give --key FILE or set TRANSREG_KEY\n",
			    slug, version);
		err = (struct tr_err)TR_ERR_INIT;
	}
	req.key = key;
	rc = tr_db_review(ctx->db, &ctx->principal, slug, version, &req,
	    &err);
	signed_it = key != NULL;
	cli_signing_key_free(key);
	if (rc < 0)
		return err.code == TR_EUSAGE ?
		    cli_usage_error("review", "%s", err.msg) : cli_fail(&err);
	printf("%s@%d\t%s\n", slug, version, req.to);
	if (signed_it)
		printf("%s@%d\trelease statement signed\n", slug, version);
	/* The approval has committed: the exports are made now, so that
	 * the first download reads them back; a failure is reported, the
	 * version stays published. */
	if (strcmp(req.to, "published") == 0 && !no_exports &&
	    !cli_export_cache_off(0))
		cli_warm_version(ctx, slug, version, 0, 0);
	return CLI_EXIT_OK;
}

static int
print_event(const struct tr_review_event *ev, void *arg)
{
	json_t *list = arg;

	if (list != NULL) {
		json_array_append_new(list, json_pack("{s:s, s:i, s:s, s:s, "
		    "s:s, s:s?, s:s?, s:o, s:s, s:s}", "product", ev->product,
		    "version", ev->version, "from", ev->from, "to", ev->to,
		    "reason", ev->reason, "override_reason",
		    ev->override_reason, "qa_verdict", ev->qa_verdict,
		    "superseded_by", ev->superseded_by ?
		    json_integer(ev->superseded_by) : json_null(),
		    "actor", ev->actor, "at", ev->at));
		return 0;
	}
	printf("%s\t%s@%d\t%s -> %s\t%s\t%s", ev->at, ev->product,
	    ev->version, ev->from, ev->to, ev->actor, ev->reason);
	if (ev->override_reason != NULL)
		printf("\tQA %s overridden: %s", ev->qa_verdict ?
		    ev->qa_verdict : "not run", ev->override_reason);
	if (ev->superseded_by != 0)
		printf("\tsuperseded by %s@%d", ev->product, ev->superseded_by);
	putchar('\n');
	return 0;
}

static int
history(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_version_state vs;
	json_t *list = NULL;
	char slug[128];
	int c, version, rc = CLI_EXIT_OK;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("review", "bad option");
		if (list == NULL)
			list = json_array();
	}
	if (optind + 1 != argc || cli_parse_ref(argv[optind], slug,
	    sizeof(slug), &version) < 0) {
		json_decref(list);
		return cli_usage_error("review", "log needs one "
		    "PRODUCT[@VERSION]");
	}
	/* The product (and version) must exist, also to be told apart from
	 * one with no events. */
	if (tr_db_version_state(ctx->db, slug, version, &vs, &err) < 0) {
		json_decref(list);
		return cli_fail(&err);
	}
	tr_version_state_release(&vs);
	if (tr_db_review_each(ctx->db, slug, version, print_event, list,
	    &err) < 0)
		rc = cli_fail(&err);
	else if (list != NULL) {
		cli_print_json(list);
	}
	json_decref(list);
	return rc;
}

static int
queue(int argc, char **argv, struct cli_ctx *ctx)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version_ref *refs = NULL;
	size_t i, n = 0;

	(void)argv;
	if (argc != 1)
		return cli_usage_error("review", "queue takes no arguments");
	if (ctx->principal.role != TR_ROLE_ADMIN &&
	    ctx->principal.role != TR_ROLE_REVIEWER)
		return cli_error(CLI_EXIT_FAIL, "%s (%s) may not see the "
		    "review queue", ctx->principal.label,
		    tr_role_name(ctx->principal.role));
	if (tr_db_list_versions(ctx->db, &refs, &n, &err) < 0)
		return cli_fail(&err);
	for (i = 0; i < n; i++)
		if (refs[i].status != NULL &&
		    strcmp(refs[i].status, "submitted") == 0)
			printf("%s@%d\t%s\n", refs[i].slug, refs[i].version,
			    refs[i].qa_verdict ? refs[i].qa_verdict :
			    "no QA run");
	tr_version_refs_free(refs, n);
	return CLI_EXIT_OK;
}

int
cmd_review(int argc, char **argv, struct cli_ctx *ctx)
{
	if (argc < 2)
		return cli_usage_error("review", "no subcommand given");
	if (target_status(argv[1]) != NULL)
		return decide(argc - 1, argv + 1, ctx);
	if (strcmp(argv[1], "log") == 0)
		return history(argc - 1, argv + 1, ctx);
	if (strcmp(argv[1], "queue") == 0)
		return queue(argc - 1, argv + 1, ctx);
	return cli_usage_error("review", "'%s' is not approve, reject, "
	    "withdraw, retract, log or queue", argv[1]);
}
