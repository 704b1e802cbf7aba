/* main.c - the transreg program: global options, the command table, and
 * the checks every command shares (opening the registry, flushing
 * stdout). */
#include <getopt.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <pwd.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "cli/cli.h"

const struct cli_cmd cli_cmds[] = {
	{ "init",   cmd_init,   CMD_CREATE_DB, "create or upgrade a registry",
	    "" },
	{ "submit", cmd_submit, CMD_NEED_DB,   "add submissions to the registry",
	    "[--no-check] MANIFEST.json..." },
	{ "list",   cmd_list,   CMD_NEED_DB,   "list products",
	    "[--q TEXT] [--manufacturer SLUG] [--type TYPE] [--t0 MIN..MAX] "
	    "[--tdd MIN..MAX] [--range COL=MIN:MAX]... [--qa VERDICT] "
	    "[--sort [-]KEY] [--json]" },
	{ "show",   cmd_show,   CMD_NEED_DB,   "show a product version",
	    "PRODUCT[@VERSION] [--full] [--json]" },
	{ "log",    cmd_log,    CMD_NEED_DB,   "print the audit log",
	    "[--json]" },
	{ "verify", cmd_verify, CMD_NEED_DB,   "re-hash the raw files, or check "
	    "the audit chain and release statements",
	    "[-q] [--log | --release PRODUCT@VERSION]" },
	{ "check",  cmd_check,  0,             "run the QA checks on a version "
	    "or on files", "(PRODUCT[@VERSION] | --files MANIFEST.json) "
	    "[--json] [--profile NAME|FILE]" },
	{ "audit",  cmd_audit,  CMD_NEED_DB,   "run the QA checks over the "
	    "whole registry", "[--json] [--profile NAME|FILE] [--stale] "
	    "[--threads N]" },
	{ "report", cmd_report, CMD_NEED_DB,   "write plots and the QA table "
	    "of a version (the run is not stored)", "PRODUCT[@VERSION] --out "
	    "DIR [--profile NAME|FILE] [--scale product|incidence]" },
	{ "export", cmd_export, 0,               "write a version's exports, or "
	    "recognise one", "PRODUCT[@VERSION] --format F... --out DIR "
	    "[--classic] [--variant low|high] [--key FILE | --unsigned] "
	    "[--no-cache] | --verify FILE | --list | --warm "
	    "[PRODUCT[@VERSION]] [--variants]" },
	{ "diff",   cmd_diff,   CMD_NEED_DB,   "what changed between two "
	    "versions", "PRODUCT@A PRODUCT@B [--json]" },
	{ "compare", cmd_compare, CMD_NEED_DB, "several products' T(theta) "
	    "and summary side by side", "PRODUCT[@V] PRODUCT[@V]... "
	    "[--json]" },
	{ "devices", cmd_devices, 0,           "list USB HID devices (sensors)",
	    "[--sensors]" },
	{ "capture", cmd_capture, 0,           "record a sphere transmittance "
	    "curve from a HID light sensor", "sphere (--device VID:PID "
	    "[--serial S] | --replay FILE) --angles A:B:STEP|A,B,.. --out "
	    "FILE.csv [--reports N] [--timeout S]" },
	{ "help",   cmd_help,   0,             "show the manual page of a "
	    "command", "[COMMAND]" },
	{ "token",  cmd_token,  CMD_NEED_DB,   "create, list and revoke access "
	    "tokens", "create --role ROLE [--manufacturer SLUG] --name LABEL "
	    "| list [--json] | revoke LABEL" },
	{ "review", cmd_review, CMD_NEED_DB,   "publish, reject, withdraw or "
	    "retract a version; the review history", "(approve | reject | "
	    "withdraw | retract) "
	    "PRODUCT@VERSION --reason TEXT [--override TEXT] [--superseded-by "
	    "N] [--key FILE] [--no-exports] | log PRODUCT[@VERSION] [--json] "
	    "| queue" },
	{ "serve",  cmd_serve,  0,             "run the registry server: JSON "
	    "API and HTML catalog", "[--listen ADDR:PORT] [--threads N] "
	    "[--max-upload BYTES] [--timeout SECONDS] [--per-address N] "
	    "[--head-timeout SECONDS] [--body-timeout SECONDS] "
	    "[--key FILE | --unsigned]" },
	{ "manifest", cmd_manifest, 0,          "write a starting manifest for "
	    "data files", "init [--out FILE] [--force] FILE..." },
	{ "key",    cmd_key,    CMD_NEED_DB,   "the registry's signing key: "
	    "create, rotate, show", "init [--key FILE] | rotate --key FILE | "
	    "show | list [--json]" },
	{ "mirror", cmd_mirror, CMD_NEED_DB,   "copy a remote registry's "
	    "signed exports, verifying each", "pull URL [--trust PUBKEY]... | "
	    "list [--json]" },
	{ "migrate-to", cmd_migrate_to, CMD_NEED_DB, "copy the registry into "
	    "PostgreSQL and verify the copy", "[--verify-only] postgresql://..." },
	{ NULL, NULL, 0, NULL, NULL }
};

int
cli_fail(const struct tr_err *err)
{
	char buf[1024];

	tr_err_format(err, buf, sizeof(buf));
	fprintf(stderr, "transreg: %s\n", buf);
	return CLI_EXIT_FAIL;
}

int
cli_error(int code, const char *fmt, ...)
{
	va_list ap;

	fputs("transreg: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	return code;
}

void
cli_usage(const struct cli_cmd *cmd, FILE *fp)
{
	fprintf(fp, "usage: transreg [--db PATH] %s %s\n  %s\n", cmd->name,
	    cmd->usage, cmd->summary);
}

static const struct cli_cmd *
find_cmd(const char *name)
{
	const struct cli_cmd *c;

	for (c = cli_cmds; c->name != NULL; c++)
		if (strcmp(c->name, name) == 0)
			return c;
	return NULL;
}

int
cli_usage_error(const char *cmdname, const char *fmt, ...)
{
	const struct cli_cmd *cmd = find_cmd(cmdname);
	va_list ap;

	fputs("transreg: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	if (cmd != NULL)
		cli_usage(cmd, stderr);
	return CLI_EXIT_USAGE;
}

int
cli_wants_help(int argc, char **argv)
{
	int i;

	for (i = 1; i < argc; i++) {
		if (strcmp(argv[i], "--") == 0)
			break;
		if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0)
			return 1;
	}
	return 0;
}

void
cli_print_json(const struct json_t *j)
{
	json_dumpf((const json_t *)j, stdout, JSON_INDENT(2) |
	    JSON_REAL_PRECISION(10));
	putchar('\n');
}

int
cli_parse_ref(const char *ref, char *slug, size_t len, int *version)
{
	const char *at = strchr(ref, '@');
	size_t n = at ? (size_t)(at - ref) : strlen(ref);
	char *end;
	long v;

	*version = 0;
	if (n == 0 || n >= len)
		return -1;
	memcpy(slug, ref, n);
	slug[n] = '\0';
	if (at == NULL)
		return 0;
	v = strtol(at + 1, &end, 10);
	if (at[1] < '1' || at[1] > '9' || *end != '\0' || v < 1 ||
	    v > 1000000)
		return -1;
	*version = (int)v;
	return 0;
}

static void
main_usage(FILE *fp)
{
	const struct cli_cmd *c;

	fputs("usage: transreg [--db PATH] [-v] COMMAND [ARGS]\n"
	    "       transreg COMMAND --help\n\n"
	    "A registry of measured optical data for translucent building "
	    "materials.\n\ncommands:\n", fp);
	for (c = cli_cmds; c->name != NULL; c++)
		fprintf(fp, "  %-8s %s\n", c->name, c->summary);
	fputs("\nThe registry is --db PATH, else $TRANSREG_DB, else "
	    "./transreg.db.\n", fp);
}

/* Who is acting: $TRANSREG_ACTOR, else "cli:" and the login name. */
static const char *
default_actor(struct cli_ctx *ctx)
{
	const char *a = getenv("TRANSREG_ACTOR");
	struct passwd *pw;

	if (a != NULL && *a != '\0')
		return a;
	if ((pw = getpwuid(getuid())) != NULL)
		snprintf(ctx->actor_buf, sizeof(ctx->actor_buf), "cli:%s",
		    pw->pw_name);
	else
		snprintf(ctx->actor_buf, sizeof(ctx->actor_buf), "cli:uid%ld",
		    (long)getuid());
	return ctx->actor_buf;
}

/* With a token (--token, else $TRANSREG_TOKEN), act as its principal
 * and audit as its label; without, as the local operator. */
static int
authenticate(struct cli_ctx *ctx)
{
	struct tr_err err = TR_ERR_INIT;

	if (ctx->token == NULL || ctx->db == NULL)
		return CLI_EXIT_OK;
	if (tr_db_token_authenticate(ctx->db, ctx->token, &ctx->principal,
	    &err) < 0)
		return cli_fail(&err);
	ctx->actor = ctx->principal.label;
	return CLI_EXIT_OK;
}

int
cli_open_db(struct cli_ctx *ctx)
{
	struct tr_err err = TR_ERR_INIT;

	if (tr_db_open(&ctx->db, ctx->db_path, 0, &err) < 0)
		return cli_fail(&err);
	if (tr_db_check_schema(ctx->db, &err) < 0) {
		snprintf(err.where, sizeof(err.where), "%s", ctx->db_path);
		return cli_fail(&err);
	}
	return authenticate(ctx);
}

int
cli_open_db_ro_ok(struct cli_ctx *ctx, int *readonly)
{
	struct tr_err err = TR_ERR_INIT, ro = TR_ERR_INIT;

	*readonly = 0;
	if (tr_db_open(&ctx->db, ctx->db_path, 0, &err) < 0) {
		/* Not writable (a read-only mount, another user's files):
		 * read it without writing, else say the first reason. */
		if (err.code != TR_EIO || tr_db_open(&ctx->db, ctx->db_path,
		    TR_DB_READONLY, &ro) < 0)
			return cli_fail(&err);
		*readonly = 1;
	}
	if (tr_db_check_schema(ctx->db, &err) < 0) {
		snprintf(err.where, sizeof(err.where), "%s", ctx->db_path);
		return cli_fail(&err);
	}
	return authenticate(ctx);
}

static int
open_db(const struct cli_cmd *cmd, struct cli_ctx *ctx)
{
	struct tr_err err = TR_ERR_INIT;

	if (tr_db_open(&ctx->db, ctx->db_path, (cmd->flags & CMD_CREATE_DB) ?
	    TR_DB_CREATE : 0, &err) < 0)
		return cli_fail(&err);
	if ((cmd->flags & CMD_NEED_DB) && tr_db_check_schema(ctx->db, &err) < 0) {
		snprintf(err.where, sizeof(err.where), "%s", ctx->db_path);
		return cli_fail(&err);
	}
	return (cmd->flags & CMD_NEED_DB) ? authenticate(ctx) : CLI_EXIT_OK;
}

/* A command other than the server runs once over its data: the Klems
 * writer triangulates each incidence into blocks of a few MB and frees
 * them, and glibc would map and unmap each (zeroed pages, 15 % of an
 * export of 145 incidences).  Keep them in the heap instead, reused by
 * the next incidence; the peak RSS stays the same.  The server keeps
 * glibc's defaults (many threads, long-lived). */
static void
one_pass_malloc(const char *cmd)
{
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
	if (strcmp(cmd, "serve") != 0) {
		(void)mallopt(M_MMAP_THRESHOLD, 32 << 20);
		(void)mallopt(M_TRIM_THRESHOLD, 64 << 20);
	}
#else
	(void)cmd;
#endif
}

int
main(int argc, char **argv)
{
	struct cli_ctx ctx;
	const struct cli_cmd *cmd;
	int i, rc;

	memset(&ctx, 0, sizeof(ctx));
	ctx.db_path = getenv("TRANSREG_DB");
	if (ctx.db_path == NULL || *ctx.db_path == '\0')
		ctx.db_path = "transreg.db";
	ctx.token = getenv("TRANSREG_TOKEN");
	for (i = 1; i < argc && argv[i][0] == '-'; i++) {
		if (strcmp(argv[i], "--db") == 0 && i + 1 < argc)
			ctx.db_path = argv[++i];
		else if (strncmp(argv[i], "--db=", 5) == 0)
			ctx.db_path = argv[i] + 5;
		else if (strcmp(argv[i], "--token") == 0 && i + 1 < argc)
			ctx.token = argv[++i];
		else if (strncmp(argv[i], "--token=", 8) == 0)
			ctx.token = argv[i] + 8;
		else if (strcmp(argv[i], "-v") == 0 ||
		    strcmp(argv[i], "--verbose") == 0)
			ctx.verbose++;
		else if (strcmp(argv[i], "-h") == 0 ||
		    strcmp(argv[i], "--help") == 0) {
			main_usage(stdout);
			return CLI_EXIT_OK;
		} else {
			fprintf(stderr, "transreg: unknown option '%s'\n",
			    argv[i]);
			main_usage(stderr);
			return CLI_EXIT_USAGE;
		}
	}
	if (i == argc) {
		main_usage(stderr);
		return CLI_EXIT_USAGE;
	}
	if ((cmd = find_cmd(argv[i])) == NULL) {
		fprintf(stderr, "transreg: '%s' is not a command; see "
		    "'transreg --help'\n", argv[i]);
		return CLI_EXIT_USAGE;
	}
	if (cli_wants_help(argc - i, argv + i)) {
		cli_usage(cmd, stdout);
		return CLI_EXIT_OK;
	}
	ctx.actor = default_actor(&ctx);
	tr_principal_local(&ctx.principal, ctx.actor);
	if (ctx.token != NULL && *ctx.token == '\0')
		ctx.token = NULL;
	if ((cmd->flags & (CMD_NEED_DB | CMD_CREATE_DB)) &&
	    (rc = open_db(cmd, &ctx)) != CLI_EXIT_OK) {
		tr_db_close(ctx.db);
		return rc;
	}
	optind = 1;
	one_pass_malloc(cmd->name);
	rc = cmd->fn(argc - i, argv + i, &ctx);
	tr_db_close(ctx.db);
	if (fflush(stdout) != 0 || ferror(stdout)) {
		perror("transreg: stdout");
		return CLI_EXIT_FAIL;
	}
	return rc;
}
