/* cmd_migrate_to.c - transreg migrate-to [--verify-only] URI: copy the
 * SQLite registry (--db) into an empty PostgreSQL registry, then compare
 * the two table by table by hashes; exit 1 when any table differs. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"

static void
progress(const char *table, long rows, void *arg)
{
	(void)arg;
	fprintf(stderr, "transreg: copied %s (%ld rows)\n", table, rows);
}

static void
report(const struct tr_table_cmp *c, void *arg)
{
	(void)arg;
	if (c->ok)
		printf("ok  %-16s %6ld rows  sha256:%.16s\n", c->table,
		    c->src_rows, c->src_sha256);
	else
		printf("BAD %-16s %6ld rows  sha256:%.16s  target: %ld rows  "
		    "sha256:%.16s\n", c->table, c->src_rows, c->src_sha256,
		    c->dst_rows, c->dst_sha256);
}

struct names {
	char	buf[512];
};

static void
collect(const struct tr_table_cmp *c, void *arg)
{
	struct names *n = arg;
	size_t len = strlen(n->buf);

	report(c, NULL);
	if (!c->ok && len + strlen(c->table) + 4 < sizeof(n->buf))
		snprintf(n->buf + len, sizeof(n->buf) - len, "%s'%s'",
		    len ? ", " : "", c->table);
}

int
cmd_migrate_to(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "verify-only", no_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *dst = NULL;
	struct names bad;
	const char *uri;
	long n_bad = 0;
	int c, verify_only = 0, rc = CLI_EXIT_FAIL;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'V')
			return cli_usage_error("migrate-to", "bad option");
		verify_only = 1;
	}
	if (optind + 1 != argc)
		return cli_usage_error("migrate-to", optind == argc ?
		    "the target URI is missing" : "unexpected argument");
	uri = argv[optind];
	if (strcmp(tr_db_engine_name(ctx->db), "sqlite") != 0)
		return cli_error(CLI_EXIT_FAIL, "migrate-to: the source "
		    "registry '%s' must be SQLite", ctx->db_path);
	if (strncmp(uri, "postgresql://", 13) != 0 &&
	    strncmp(uri, "postgres://", 11) != 0)
		return cli_usage_error("migrate-to", "the target must be a "
		    "postgresql:// URI, not '%s'", uri);
	if (tr_db_open(&dst, uri, verify_only ? 0 : TR_DB_CREATE, &err) < 0)
		goto fail;
	if (!verify_only && tr_db_migrate(dst, NULL, &err) < 0)
		goto fail;
	if (tr_db_check_schema(dst, &err) < 0)
		goto fail;
	if (!verify_only && tr_db_copy_to(ctx->db, dst, ctx->verbose ?
	    progress : NULL, NULL, &err) < 0)
		goto fail;
	bad.buf[0] = '\0';
	if (tr_db_compare_to(ctx->db, dst, collect, &bad, &n_bad, &err) < 0)
		goto fail;
	if (n_bad > 0) {
		rc = cli_error(CLI_EXIT_FAIL, "migrate-to: the target differs "
		    "from the source in %ld table%s: %s", n_bad,
		    n_bad == 1 ? "" : "s", bad.buf);
		goto done;
	}
	fprintf(stderr, "transreg: %s: the target matches the source\n",
	    verify_only ? "verified" : "copied and verified");
	rc = CLI_EXIT_OK;
	goto done;
fail:
	rc = cli_fail(&err);
done:
	tr_db_close(dst);
	return rc;
}
