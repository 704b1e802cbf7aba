/* cmd_serve.c - transreg serve [--listen ADDR:PORT] [--threads N]
 * [--max-upload BYTES] [--timeout SECONDS] [--per-address N]
 * [--head-timeout SECONDS] [--body-timeout SECONDS]: run the registry server
 * (server/server.h) on the registry of --db until SIGINT or SIGTERM.
 * The server is the plugin transreg-serve.so (server.h), loaded here. */
#include <arpa/inet.h>
#include <dlfcn.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "build_id.h"
#include "cli/cli.h"
#include "common/num.h"
#include "common/plugin.h"
#include "server/server.h"

/* Where 'make install' puts the plugin (the Makefile says). */
#ifndef TR_SERVER_PLUGIN
#define TR_SERVER_PLUGIN	NULL
#endif

struct server_fns {
	void	(*opts_init)(struct tr_server_opts *);
	int	(*run)(const struct tr_server_opts *, struct tr_err *);
};

/* The server's entry points from transreg-serve.so, of this very build.
 * The plugin stays loaded (RTLD_NODELETE). */
static int
server_load(struct server_fns *f, struct tr_err *err)
{
	const char *(*build)(void);
	void *dl;
	int rc;

	if ((rc = tr_plugin_open("no HTTP server", TR_SERVER_PLUGIN_FILE,
	    TR_SERVER_PLUGIN, "tr_server_plugin_abi", TR_SERVER_PLUGIN_ABI, &dl,
	    NULL, 0, err)) < 0)
		return rc;
	if (tr_plugin_sym(dl, "tr_server_plugin_build", &build) < 0 ||
	    tr_plugin_sym(dl, "tr_server_opts_init", &f->opts_init) < 0 ||
	    tr_plugin_sym(dl, "tr_server_run", &f->run) < 0)
		rc = -2;
	else
		rc = strcmp(build(), TR_BUILD_ID) != 0 ? -1 : 0;
	dlclose(dl);
	if (rc == -1)
		return tr_err_set(err, TR_ENOTFOUND, "no HTTP server: %s is of "
		    "another build of transreg", TR_SERVER_PLUGIN_FILE);
	if (rc < 0)
		return tr_err_set(err, TR_ENOTFOUND, "no HTTP server: %s lacks "
		    "an entry point", TR_SERVER_PLUGIN_FILE);
	return 0;
}

/* "ADDR:PORT", "[V6]:PORT" or ":PORT" (loopback) into o. */
static int
parse_listen(const char *s, struct tr_server_opts *o, char *addr,
    size_t len)
{
	const char *colon, *why;
	struct in_addr a4;
	struct in6_addr a6;
	size_t n;
	long port;

	if (s[0] == '[') {
		const char *end = strchr(s, ']');

		if (end == NULL || end[1] != ':')
			return -1;
		n = (size_t)(end - s - 1);
		colon = end + 1;
		s++;
	} else {
		if ((colon = strrchr(s, ':')) == NULL)
			return -1;
		n = (size_t)(colon - s);
	}
	if (n >= len)
		return -1;
	memcpy(addr, s, n);
	addr[n] = '\0';
	if (n == 0)
		snprintf(addr, len, "127.0.0.1");
	if (tr_parse_long(colon + 1, 0, 65535, &port, &why) < 0)
		return -1;
	/* Numeric only: no name lookups for where to listen. */
	if (inet_pton(AF_INET, addr, &a4) != 1 &&
	    inet_pton(AF_INET6, addr, &a6) != 1)
		return -1;
	o->addr = addr;
	o->port = (unsigned)port;
	return 0;
}

int
cmd_serve(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "listen", required_argument, NULL, 'l' },
		{ "threads", required_argument, NULL, 't' },
		{ "max-upload", required_argument, NULL, 'm' },
		{ "timeout", required_argument, NULL, 'T' },
		{ "per-address", required_argument, NULL, 'P' },
		{ "head-timeout", required_argument, NULL, 'H' },
		{ "body-timeout", required_argument, NULL, 'B' },
		{ "key", required_argument, NULL, 'k' },
		{ "unsigned", no_argument, NULL, 'u' },
		{ "no-export-cache", no_argument, NULL, 'n' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_sign_key *key = NULL;
	const char *keyfile = NULL;
	int unsigned_ok = 0, rc;
	struct tr_err err = TR_ERR_INIT;
	struct tr_server_opts o;
	struct server_fns srv;
	char addr[128];
	const char *why;
	long v;
	int c;

	if (server_load(&srv, &err) < 0)
		return cli_fail(&err);
	srv.opts_init(&o);
	/* TRANSREG_EXPORT_CACHE=off: as 'transreg export' reads it. */
	if ((why = getenv("TRANSREG_EXPORT_CACHE")) != NULL &&
	    (strcmp(why, "off") == 0 || strcmp(why, "0") == 0 ||
	    strcmp(why, "no") == 0))
		o.no_export_cache = 1;
	/* TRANSREG_PAGE_STORED_QA=off: the product page runs the checks
	 * for its numbers, as before the stored run was read (tests). */
	if ((why = getenv("TRANSREG_PAGE_STORED_QA")) != NULL &&
	    (strcmp(why, "off") == 0 || strcmp(why, "0") == 0 ||
	    strcmp(why, "no") == 0))
		o.no_stored_qa = 1;
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'l':
			if (parse_listen(optarg, &o, addr, sizeof(addr)) < 0)
				return cli_usage_error("serve", "--listen takes "
				    "a numeric ADDR:PORT or [ADDR]:PORT (port 0: "
				    "any free port), not '%s'", optarg);
			break;
		case 't':
			if (tr_parse_long(optarg, 1, TR_SERVER_THREADS_MAX, &v,
			    &why) < 0)
				return cli_usage_error("serve", "--threads: "
				    "'%s' is %s (1..%d)", optarg, why,
				    TR_SERVER_THREADS_MAX);
			o.threads = (unsigned)v;
			break;
		case 'm':
			if (tr_parse_long(optarg, 1024, (long)TR_SERVER_UPLOAD_MAX,
			    &v, &why) < 0)
				return cli_usage_error("serve", "--max-upload: "
				    "'%s' is %s (1024..%lu bytes)", optarg, why,
				    TR_SERVER_UPLOAD_MAX);
			o.max_upload = (size_t)v;
			break;
		case 'T':
			if (tr_parse_long(optarg, 1, 3600, &v, &why) < 0)
				return cli_usage_error("serve", "--timeout: "
				    "'%s' is %s (1..3600 seconds)", optarg, why);
			o.timeout_s = (unsigned)v;
			break;
		case 'P':
			if (tr_parse_long(optarg, 1, TR_SERVER_CONNECTIONS_MAX, &v,
			    &why) < 0)
				return cli_usage_error("serve", "--per-address: "
				    "'%s' is %s (1..%d)", optarg, why,
				    TR_SERVER_CONNECTIONS_MAX);
			o.per_address = (unsigned)v;
			break;
		case 'H':
		case 'B':
			if (tr_parse_long(optarg, 1, TR_SERVER_DEADLINE_MAX, &v,
			    &why) < 0)
				return cli_usage_error("serve", "--%s-timeout: "
				    "'%s' is %s (1..%d seconds)", c == 'H' ?
				    "head" : "body", optarg, why,
				    TR_SERVER_DEADLINE_MAX);
			if (c == 'H')
				o.head_timeout_s = (unsigned)v;
			else
				o.body_timeout_s = (unsigned)v;
			break;
		case 'k': keyfile = optarg; break;
		case 'u': unsigned_ok = 1; break;
		case 'n': o.no_export_cache = 1; break;
		default:
			return cli_usage_error("serve", "bad option");
		}
	}
	if (optind != argc)
		return cli_usage_error("serve", "unexpected argument '%s'",
		    argv[optind]);
	if (keyfile != NULL && unsigned_ok)
		return cli_usage_error("serve", "--key and --unsigned "
		    "contradict each other");
	/* The signing key, checked against the registry before serving
	 * (which opens the registry itself, once per worker). */
	if (tr_db_open(&ctx->db, ctx->db_path, 0, &err) < 0 ||
	    tr_db_check_schema(ctx->db, &err) < 0 ||
	    cli_signing_key(ctx, keyfile, unsigned_ok, &key, &err) < 0) {
		rc = err.code == TR_EUSAGE ? cli_usage_error("serve", "%s",
		    err.msg) : cli_fail(&err);
		if (ctx->db != NULL)
			tr_db_close(ctx->db);
		ctx->db = NULL;
		return rc;
	}
	tr_db_close(ctx->db);
	ctx->db = NULL;
	o.db_uri = ctx->db_path;
	o.key = key;
	rc = srv.run(&o, &err) < 0 ? cli_fail(&err) : CLI_EXIT_OK;
	cli_signing_key_free(key);
	return rc;
}
