/* cmd_key.c - transreg key init|rotate|show|list: the registry's signing
 * key (docs/trust.md).  The secret key goes to a file of mode 0600
 * (--key FILE, else $TRANSREG_KEY), never into the registry; the public
 * keys and their validity go into the registry.  Also the one place the
 * CLI finds the key it signs exports with (cli_signing_key). */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "cli/cli.h"
#include "common/sign.h"
#include "db/keys.h"

static const char *
key_path(const char *opt)
{
	const char *p = opt ? opt : getenv("TRANSREG_KEY");

	return p != NULL && *p != '\0' ? p : NULL;
}

/* key init / key rotate: a new key pair; the secret to path (which must
 * not exist), the public key into the registry. */
static int
key_new(int argc, char **argv, struct cli_ctx *ctx, int rotate)
{
	static const struct option opts[] = {
		{ "key", required_argument, NULL, 'k' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_sign_key k;
	struct tr_sign_pub p;
	const char *opt = NULL, *path;
	char hex[TR_SIGN_ID_HEX], b64[TR_SIGN_PUB_B64];
	int c;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'k')
			return cli_usage_error("key", "bad option");
		opt = optarg;
	}
	if (optind != argc)
		return cli_usage_error("key", "%s takes no arguments",
		    rotate ? "rotate" : "init");
	if ((path = key_path(opt)) == NULL)
		return cli_usage_error("key", "where should the secret key go? "
		    "give --key FILE or set TRANSREG_KEY");
	if (ctx->principal.role != TR_ROLE_ADMIN)
		return cli_error(CLI_EXIT_FAIL, "only an admin may %s the "
		    "registry's signing key", rotate ? "rotate" : "create");
	if (tr_sign_keygen(&k, &err) < 0)
		return cli_fail(&err);
	tr_sign_key_pub(&k, &p);
	/* The file first: if the registry then refuses, no key is listed
	 * whose secret is lost; the file is removed again. */
	if (tr_sign_key_write(path, &k, &err) < 0) {
		tr_sign_key_wipe(&k);
		return cli_fail(&err);
	}
	tr_sign_key_wipe(&k);
	if (tr_db_key_add(ctx->db, &p, rotate, ctx->actor, &err) < 0) {
		unlink(path);
		return cli_fail(&err);
	}
	tr_sign_id_hex(p.id, hex);
	tr_sign_pub_b64(&p, b64);
	printf("%s\n", b64);
	fprintf(stderr, "transreg: signing key %s %s; its secret is in %s "
	    "(mode 0600): keep it there, out of backups others can read\n",
	    hex, rotate ? "is now current, the previous one retired" :
	    "created", path);
	return CLI_EXIT_OK;
}

static json_t *
key_json(const struct tr_db_key *k)
{
	return json_pack("{s:s, s:s, s:s, s:o, s:b, s:s}", "key_id", k->key_id,
	    "public_key", k->public_key, "valid_from", k->valid_from,
	    "valid_until", k->valid_until[0] ? json_string(k->valid_until) :
	    json_null(), "current", k->valid_until[0] == '\0', "created_by",
	    k->created_by);
}

static int
key_show(int argc, char **argv, struct cli_ctx *ctx)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db_key k;

	(void)argv;
	if (argc != 1)
		return cli_usage_error("key", "show takes no arguments");
	if (tr_db_key_current(ctx->db, &k, &err) < 0)
		return cli_fail(&err);
	printf("%s\n", k.public_key);
	return CLI_EXIT_OK;
}

static int
key_list(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_db_key *keys;
	size_t i, n;
	int c, json = 0;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("key", "bad option");
		json = 1;
	}
	if (optind != argc)
		return cli_usage_error("key", "list takes no arguments");
	if (tr_db_key_list(ctx->db, &keys, &n, &err) < 0)
		return cli_fail(&err);
	if (json) {
		json_t *arr = json_array();

		for (i = 0; i < n; i++)
			json_array_append_new(arr, key_json(&keys[i]));
		cli_print_json(arr);
		json_decref(arr);
	} else
		for (i = 0; i < n; i++)
			printf("%s\t%s\t%s\t%s\n", keys[i].key_id,
			    keys[i].public_key, keys[i].valid_from,
			    keys[i].valid_until[0] ? keys[i].valid_until :
			    "current");
	free(keys);
	return CLI_EXIT_OK;
}

int
cmd_key(int argc, char **argv, struct cli_ctx *ctx)
{
	if (argc < 2)
		return cli_usage_error("key", "no subcommand given");
	if (strcmp(argv[1], "init") == 0)
		return key_new(argc - 1, argv + 1, ctx, 0);
	if (strcmp(argv[1], "rotate") == 0)
		return key_new(argc - 1, argv + 1, ctx, 1);
	if (strcmp(argv[1], "show") == 0)
		return key_show(argc - 1, argv + 1, ctx);
	if (strcmp(argv[1], "list") == 0)
		return key_list(argc - 1, argv + 1, ctx);
	return cli_usage_error("key", "'%s' is not init, rotate, show or list",
	    argv[1]);
}

int
cli_signing_key(struct cli_ctx *ctx, const char *opt, int unsigned_ok,
    struct tr_sign_key **out, struct tr_err *err)
{
	struct tr_db_key cur;
	struct tr_sign_key *k;
	struct tr_sign_pub p;
	struct tr_err e2 = TR_ERR_INIT;
	const char *path = key_path(opt);
	char hex[TR_SIGN_ID_HEX], b64[TR_SIGN_PUB_B64];
	int have, rc;

	*out = NULL;
	rc = tr_db_key_current(ctx->db, &cur, &e2);
	if (rc < 0 && rc != TR_ENOTFOUND) {
		*err = e2;
		return rc;
	}
	have = rc == 0;
	if (unsigned_ok)
		return 0;
	if (path == NULL) {
		if (!have)
			return 0;	/* a registry that does not sign */
		return tr_err_set(err, TR_EUSAGE, "this registry signs its "
		    "exports with key %s: give --key FILE or set TRANSREG_KEY "
		    "(or --unsigned)", cur.key_id);
	}
	if (!have)
		return tr_err_set(err, TR_ENOTFOUND, "this registry has no "
		    "signing key; see 'transreg key init'");
	if ((k = malloc(sizeof(*k))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((rc = tr_sign_key_read(path, k, err)) < 0) {
		free(k);
		return rc;
	}
	tr_sign_key_pub(k, &p);
	tr_sign_id_hex(p.id, hex);
	tr_sign_pub_b64(&p, b64);
	if (strcmp(hex, cur.key_id) != 0 || strcmp(b64, cur.public_key) != 0) {
		tr_sign_key_wipe(k);
		free(k);
		return tr_err_at(err, TR_EPERM, path, 0, 0, "key %s is not this "
		    "registry's current signing key (%s)", hex, cur.key_id);
	}
	*out = k;
	return 0;
}

void
cli_signing_key_free(struct tr_sign_key *k)
{
	if (k == NULL)
		return;
	tr_sign_key_wipe(k);
	free(k);
}
