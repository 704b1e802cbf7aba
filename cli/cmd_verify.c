/* cmd_verify.c - transreg verify [-q]: re-hash every stored raw file and
 * report each mismatch; transreg verify --log: walk the audit chain and
 * name the first entry that does not fit, then check the chain heads
 * that the signed release statements anchor; transreg verify --release
 * PRODUCT@N: print a version's release statement and check it
 * (docs/trust.md).  Exit 1 when anything fails. */
#include <getopt.h>
#include <stdio.h>

#include "cli/cli.h"
#include "db/release.h"

static void
release_report(const char *slug, int version, const struct tr_err *e,
    void *arg)
{
	int quiet = *(int *)arg;

	if (e->code != 0)
		printf("BAD release statement of %s@%d: %s\n", slug, version,
		    e->msg);
	else if (!quiet)
		printf("ok  release statement of %s@%d\n", slug, version);
}

static void
report(const struct tr_verify_item *it, void *arg)
{
	int quiet = *(int *)arg;

	if (!it->ok)
		printf("BAD %s@%d %s: %s\n", it->product, it->version, it->path,
		    it->reason);
	else if (!quiet)
		printf("ok  %s@%d %s\n", it->product, it->version, it->path);
}

static int
verify_log(struct cli_ctx *ctx, int quiet)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_log_check c;
	long checked, bad;

	if (tr_db_verify_log(ctx->db, &c, &err) < 0)
		return cli_fail(&err);
	if (!quiet && c.last_unchained > 0)
		printf("entries 1..%lld predate the chain (schema 0009): %ld "
		    "present, hashed together into the first chained entry's "
		    "prev_hash\n", (long long)c.last_unchained, c.n_prefix);
	if (!c.ok) {
		printf("BAD entry %lld: %s\n", (long long)c.bad_id, c.reason);
		fprintf(stderr, "transreg: verify: the audit chain breaks at "
		    "entry %lld\n", (long long)c.bad_id);
		return CLI_EXIT_FAIL;
	}
	if (c.n_chained == 0)
		printf("verified the audit chain: no chained entries yet; "
		    "head %s\n", c.head);
	else
		printf("verified the audit chain: %ld entries, head entry %lld "
		    "%s\n", c.n_chained, (long long)c.head_id, c.head);
	/* The chain alone does not catch a rewrite from some entry on:
	 * the signed statements' heads do, up to the newest of them. */
	if (tr_db_release_check_all(ctx->db, release_report, &quiet,
	    &checked, &bad, &err) < 0)
		return cli_fail(&err);
	if (bad > 0) {
		fprintf(stderr, "transreg: verify: %ld of %ld release "
		    "statements do not verify\n", bad, checked);
		return CLI_EXIT_FAIL;
	}
	printf("verified %ld release statement%s\n", checked,
	    checked == 1 ? "" : "s");
	return CLI_EXIT_OK;
}

static int
verify_release(struct cli_ctx *ctx, const char *ref)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db_release r;
	char slug[128];
	int version, rc;

	if (cli_parse_ref(ref, slug, sizeof(slug), &version) < 0 ||
	    version == 0)
		return cli_usage_error("verify", "--release needs one "
		    "PRODUCT@VERSION");
	if (tr_db_release_get(ctx->db, slug, version, &r, &err) < 0)
		return cli_fail(&err);
	fputs(r.statement, stdout);
	rc = tr_db_release_check(ctx->db, &r, slug, version, &err);
	if (rc < 0) {
		tr_db_release_free(&r);
		fprintf(stderr, "transreg: verify: release statement of %s@%d: "
		    "%s\n", slug, version, err.msg);
		return CLI_EXIT_FAIL;
	}
	fprintf(stderr, "%s@%d: good release statement, signed by registry "
	    "key %s on %s\n", slug, version, r.key_id, r.created_at);
	tr_db_release_free(&r);
	return CLI_EXIT_OK;
}

int
cmd_verify(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "log", no_argument, NULL, 'l' },
		{ "release", required_argument, NULL, 'r' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	long checked, bad;
	const char *release = NULL;
	int c, quiet = 0, log = 0;

	while ((c = getopt_long(argc, argv, "q", opts, NULL)) != -1) {
		if (c == 'q')
			quiet = 1;
		else if (c == 'l')
			log = 1;
		else if (c == 'r')
			release = optarg;
		else
			return cli_usage_error("verify", "bad option");
	}
	if (optind != argc)
		return cli_usage_error("verify", "unexpected argument '%s'",
		    argv[optind]);
	if (log && release != NULL)
		return cli_usage_error("verify", "--log and --release are "
		    "separate checks");
	if (log)
		return verify_log(ctx, quiet);
	if (release != NULL)
		return verify_release(ctx, release);
	if (tr_db_verify(ctx->db, report, &quiet, &checked, &bad, &err) < 0)
		return cli_fail(&err);
	if (bad > 0) {
		fprintf(stderr, "transreg: verify: %ld of %ld raw files do not "
		    "match their recorded hash\n", bad, checked);
		return CLI_EXIT_FAIL;
	}
	printf("verified %ld raw files\n", checked);
	return CLI_EXIT_OK;
}
