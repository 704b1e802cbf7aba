/* cli.h - what the transreg commands share: the context main() sets up,
 * the command table's shape and a few printing helpers. */
#ifndef TR_CLI_CLI_H
#define TR_CLI_CLI_H

#include <stdio.h>

#include "common/err.h"
#include "db/db.h"

enum { CLI_EXIT_OK = 0, CLI_EXIT_FAIL = 1, CLI_EXIT_USAGE = 2 };

enum cmd_flags {
	CMD_NEED_DB = 1 << 0,		/* open an existing, current registry */
	CMD_CREATE_DB = 1 << 1		/* open, creating it if missing */
};

struct cli_ctx {
	const char	*db_path;
	struct tr_db	*db;
	int		 verbose;
	const char	*actor;		/* who, for the audit log */
	char		 actor_buf[128];
	const char	*token;		/* --token, else $TRANSREG_TOKEN */
	struct tr_principal principal;	/* the token's, else the local
					 * operator (an admin, as actor) */
};

struct cli_cmd {
	const char	*name;
	int		(*fn)(int argc, char **argv, struct cli_ctx *ctx);
	int		 flags;
	const char	*summary;
	const char	*usage;		/* options and arguments */
};

/* Print "transreg: where: msg" to stderr; returns CLI_EXIT_FAIL. */
int	cli_fail(const struct tr_err *err);
/* Print "transreg: msg" (printf-style) to stderr; returns code. */
int	cli_error(int code, const char *fmt, ...)
	    __attribute__((format(printf, 2, 3)));
/* Print the usage of cmd to fp. */
void	cli_usage(const struct cli_cmd *cmd, FILE *fp);
/* Usage error: message, then the usage to stderr; returns CLI_EXIT_USAGE. */
int	cli_usage_error(const char *cmdname, const char *fmt, ...)
	    __attribute__((format(printf, 2, 3)));
/* Handle -h/--help as the only option: 1 if help was printed. */
int	cli_wants_help(int argc, char **argv);
/* Print j to stdout as indented JSON (reals to 10 digits) and a newline;
 * j is not released. */
struct json_t;
void	cli_print_json(const struct json_t *j);
/* Split "slug[@N]" into slug and version (0 when absent). */
int	cli_parse_ref(const char *ref, char *slug, size_t len, int *version);

/* Open ctx->db_path for a command that opens it itself (schema must be
 * current).  Prints the error; returns CLI_EXIT_OK or CLI_EXIT_FAIL. */
int	cli_open_db(struct cli_ctx *ctx);
/* The same, but a registry that cannot be opened for writing (TR_EIO:
 * a read-only file system, another user's files) is opened read-only
 * instead, and *readonly set to 1: for a command that can do its work
 * without writing. */
int	cli_open_db_ro_ok(struct cli_ctx *ctx, int *readonly);

/* 1 when the export cache is off: no_cache, or TRANSREG_EXPORT_CACHE
 * is off, 0 or no (cmd_export.c). */
int	cli_export_cache_off(int no_cache);
/* Make and keep every export of slug@version (tr_app_export_warm, opts
 * TR_APP_WARM_*), saying on stderr what failed, and with -v what was
 * made and how long it took; with list, one line per format on stdout
 * (PRODUCT@VERSION, format, made | kept | not kept | failed).  Returns
 * the number of exports that failed or were not kept, or -1 when the
 * version could not be exported at all (said on stderr). */
int	cli_warm_version(struct cli_ctx *ctx, const char *slug, int version,
	    int opts, int list);

int	cmd_init(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_submit(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_list(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_show(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_log(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_verify(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_check(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_audit(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_report(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_export(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_diff(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_compare(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_devices(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_capture(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_token(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_review(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_migrate_to(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_serve(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_manifest(int argc, char **argv, struct cli_ctx *ctx);
/* After a failed read of path as a manifest: when it is a data file, say
 * what a manifest is and how to start one (cmd_manifest.c). */
void	cli_not_a_manifest(const char *path);
int	cmd_key(int argc, char **argv, struct cli_ctx *ctx);
int	cmd_mirror(int argc, char **argv, struct cli_ctx *ctx);

/* The key to sign exports with (cmd_key.c): the file opt, else
 * $TRANSREG_KEY, which must hold the registry's current key.  *out is
 * NULL when nothing is to be signed: unsigned_ok, or a registry without
 * a key and no file given; a registry with a key and no file given is
 * TR_EUSAGE.  Free *out with cli_signing_key_free. */
struct tr_sign_key;
int	cli_signing_key(struct cli_ctx *ctx, const char *opt, int unsigned_ok,
	    struct tr_sign_key **out, struct tr_err *err);
void	cli_signing_key_free(struct tr_sign_key *k);

int	cmd_help(int argc, char **argv, struct cli_ctx *ctx);

extern const struct cli_cmd cli_cmds[];

#endif
