/* cmd_mirror.c - transreg mirror pull URL: copy the published versions
 * of a remote registry's exports, with their signatures, into this one
 * (docs/trust.md).  HTTP through libcurl.  Nothing is stored before it
 * is checked: each export's .minisig must be signed by a key trusted for
 * that origin (--trust, remembered from earlier pulls), verify over the
 * bytes, and its trusted comment must name the product, version and
 * format asked for and the bytes' SHA-256 (which the ETag must agree
 * with).  A version is stored in one transaction once all its exports
 * have passed; the first answer that fails stops the pull, so a pull
 * resumes after the versions stored, and pulling again stores nothing
 * twice.  transreg mirror list: what is mirrored.  libcurl is in the
 * plugin transreg-curl.so (cli/curl_plugin.h), loaded by a pull only. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <dlfcn.h>
#include <jansson.h>

#include "cli/cli.h"
#include "cli/curl_plugin.h"
#include "common/hash.h"
#include "common/plugin.h"
#include "common/sign.h"
#include "db/mirror.h"

#define JSON_MAX	(16UL << 20)	/* a JSON answer */
#define MAX_TRUST	16
#define MAX_FORMATS	32
#define PAGE		100

struct fetch {
	struct tr_buf	 body;
	char		 etag[80];
	char		 ctype[128];
	char		 fname[200];	/* Content-Disposition filename */
	long		 status;
};

static void
fetch_release(struct fetch *f)
{
	tr_buf_release(&f->body);
	memset(f, 0, sizeof(*f));
}

static size_t
on_body(char *p, size_t size, size_t n, void *arg)
{
	struct fetch *f = arg;
	struct tr_err err = TR_ERR_INIT;

	if (tr_buf_add(&f->body, p, size * n, &err) < 0)
		return 0;		/* over the cap: curl fails */
	return size * n;
}

/* "Name: value\r\n" into buf when the name matches (case-insensitive). */
static void
header_value(const char *line, size_t n, const char *name, char *buf,
    size_t len)
{
	size_t k = strlen(name), v;

	if (n <= k + 1 || strncasecmp(line, name, k) != 0 || line[k] != ':')
		return;
	line += k + 1;
	n -= k + 1;
	while (n > 0 && (*line == ' ' || *line == '\t')) {
		line++;
		n--;
	}
	while (n > 0 && (line[n - 1] == '\r' || line[n - 1] == '\n'))
		n--;
	v = n < len - 1 ? n : len - 1;
	memcpy(buf, line, v);
	buf[v] = '\0';
}

static size_t
on_header(char *p, size_t size, size_t n, void *arg)
{
	struct fetch *f = arg;
	char disp[320] = "";
	const char *q, *e;

	header_value(p, size * n, "ETag", f->etag, sizeof(f->etag));
	header_value(p, size * n, "Content-Type", f->ctype, sizeof(f->ctype));
	header_value(p, size * n, "Content-Disposition", disp, sizeof(disp));
	if ((q = strstr(disp, "filename=\"")) != NULL &&
	    (e = strchr(q + 10, '"')) != NULL &&
	    (size_t)(e - q - 10) < sizeof(f->fname)) {
		memcpy(f->fname, q + 10, (size_t)(e - q - 10));
		f->fname[e - q - 10] = '\0';
	}
	return size * n;
}

/* Where 'make install' puts the plugin (the Makefile says). */
#ifndef TR_CURL_PLUGIN
#define TR_CURL_PLUGIN	NULL
#endif

/* libcurl, through the plugin: its entry points (curl_plugin.h). */
struct http {
	void	*dl, *h;
	void	*(*open)(void);
	void	 (*close)(void *);
	int	 (*get)(void *, const char *, tr_curl_plugin_cb *,
		    tr_curl_plugin_cb *, void *, long *, char *, size_t);
};

static int
http_open(struct http *c, struct tr_err *err)
{
	int rc;

	memset(c, 0, sizeof(*c));
	if ((rc = tr_plugin_open("no HTTP client", TR_CURL_PLUGIN_FILE,
	    TR_CURL_PLUGIN, "tr_curl_plugin_abi", TR_CURL_PLUGIN_ABI, &c->dl,
	    NULL, 0, err)) < 0)
		return rc;
	if (tr_plugin_sym(c->dl, "tr_curl_plugin_open", &c->open) < 0 ||
	    tr_plugin_sym(c->dl, "tr_curl_plugin_close", &c->close) < 0 ||
	    tr_plugin_sym(c->dl, "tr_curl_plugin_get", &c->get) < 0) {
		dlclose(c->dl);
		c->dl = NULL;
		return tr_err_set(err, TR_ENOTFOUND, "no HTTP client: %s lacks "
		    "an entry point", TR_CURL_PLUGIN_FILE);
	}
	if ((c->h = c->open()) == NULL) {
		dlclose(c->dl);
		c->dl = NULL;
		return tr_err_set(err, TR_EIO, "cannot initialise libcurl");
	}
	return 0;
}

static void
http_close(struct http *c)
{
	if (c->dl == NULL)
		return;
	c->close(c->h);
	dlclose(c->dl);
	memset(c, 0, sizeof(*c));
}

/* GET url into f (up to max bytes); an answer other than 200 is TR_EIO
 * naming the status. */
static int
get(struct http *c, const char *url, size_t max, struct fetch *f,
    struct tr_err *err)
{
	char msg[256] = "";
	int rc;

	memset(f, 0, sizeof(*f));
	tr_buf_init(&f->body, max);
	if ((rc = c->get(c->h, url, on_body, on_header, f, &f->status, msg,
	    sizeof(msg))) < 0) {
		fetch_release(f);
		return tr_err_at(err, TR_EIO, url, 0, 0, "%s%s", msg,
		    rc == -2 ? " (the answer is over the size cap)" : "");
	}
	if (f->status != 200) {
		long st = f->status;

		fetch_release(f);
		return tr_err_at(err, st == 404 ? TR_ENOTFOUND : TR_EIO, url, 0,
		    0, "HTTP %ld", st);
	}
	return 0;
}

static int
get_json(struct http *c, const char *url, json_t **out, struct tr_err *err)
{
	struct fetch f;
	json_error_t je;
	int rc;

	*out = NULL;
	if ((rc = get(c, url, JSON_MAX, &f, err)) < 0)
		return rc;
	*out = json_loadb(f.body.data ? (const char *)f.body.data : "",
	    f.body.len, 0, &je);
	fetch_release(&f);
	if (*out == NULL || !json_is_object(*out)) {
		json_decref(*out);
		*out = NULL;
		return tr_err_at(err, TR_EPARSE, url, je.line, je.column,
		    "not a JSON object: %s", je.text);
	}
	return 0;
}

/* A slug or format name as this registry takes them: [a-z0-9-], not
 * empty, shorter than len. */
static int
plain(const char *s, size_t len)
{
	size_t i;

	if (s == NULL || *s == '\0' || strlen(s) >= len)
		return 0;
	for (i = 0; s[i] != '\0'; i++)
		if (!((s[i] >= 'a' && s[i] <= 'z') || (s[i] >= '0' &&
		    s[i] <= '9') || s[i] == '-' || s[i] == '_' || s[i] == '.'))
			return 0;
	return s[0] != '.' && s[0] != '-';
}

struct pull {
	struct cli_ctx		*ctx;
	struct http		 curl;
	const char		*origin;
	struct tr_sign_pub	 trust[MAX_TRUST];
	size_t			 ntrust;
	int			 stored, skipped;
};

/* One export of slug@version in format: fetched, checked, into rec and
 * the buffers given (owned by the caller). */
static int
pull_export(struct pull *pl, const char *slug, int version,
    const char *format, struct tr_db_mirror_rec *rec, struct fetch *body,
    struct fetch *sig, char hex[TR_SHA256_HEX], char *fname, size_t flen,
    char *keyid, struct tr_err *err)
{
	struct tr_sign_sig s;
	char url[1024], val[256], want[64];
	size_t i;
	int rc;

	snprintf(url, sizeof(url), "%s/api/v1/products/%s/versions/%d/"
	    "exports/%s", pl->origin, slug, version, format);
	if ((rc = get(&pl->curl, url, TR_MIRROR_MAX_BYTES, body, err)) < 0)
		return rc;
	strncat(url, ".minisig", sizeof(url) - strlen(url) - 1);
	if ((rc = get(&pl->curl, url, TR_SIGN_FILE_MAX, sig, err)) < 0) {
		if (rc == TR_ENOTFOUND)
			snprintf(err->msg, sizeof(err->msg), "HTTP 404: the "
			    "origin serves no signature, and nothing unsigned "
			    "is mirrored");
		return rc;
	}
	if (sig->body.len == 0 || memchr(sig->body.data, '\0',
	    sig->body.len) != NULL)
		return tr_err_at(err, TR_EPARSE, url, 0, 0, "not a signature "
		    "file (empty, or NUL bytes)");
	if ((rc = tr_sign_parse(sig->body.data, sig->body.len, &s, err)) < 0) {
		snprintf(err->where, sizeof(err->where), "%.250s", url);
		return rc;
	}
	tr_sign_id_hex(s.id, keyid);
	for (i = 0; i < pl->ntrust; i++)
		if (memcmp(pl->trust[i].id, s.id, sizeof(s.id)) == 0)
			break;
	if (i == pl->ntrust)
		return tr_err_at(err, TR_EVERIFY, url, 0, 0, "signed by key %s, "
		    "which is not trusted for %.200s (give --trust PUBKEY)",
		    keyid, pl->origin);
	if ((rc = tr_sign_verify(&s, &pl->trust[i], body->body.data,
	    body->body.len, err)) < 0) {
		url[strlen(url) - 8] = '\0';
		snprintf(err->where, sizeof(err->where), "%.250s", url);
		return rc;
	}
	/* The signed comment must name what was asked for, and the bytes. */
	tr_sha256_hex(body->body.data ? (const void *)body->body.data : "",
	    body->body.len, hex);
	snprintf(want, sizeof(want), "%d", version);
	if (tr_sign_comment_field(s.trusted, "product", val,
	    sizeof(val)) != 0 || strcmp(val, slug) != 0 ||
	    tr_sign_comment_field(s.trusted, "version", val,
	    sizeof(val)) != 0 || strcmp(val, want) != 0 ||
	    tr_sign_comment_field(s.trusted, "format", val,
	    sizeof(val)) != 0 || strcmp(val, format) != 0 ||
	    tr_sign_comment_field(s.trusted, "sha256", val,
	    sizeof(val)) != 0 || strcmp(val, hex) != 0 ||
	    tr_sign_comment_field(s.trusted, "file", fname, flen) != 0 ||
	    !plain(fname, flen))
		return tr_err_at(err, TR_EVERIFY, url, 0, 0, "the signed "
		    "comment '%.300s' does not name %s@%d, format %s, sha256 "
		    "%.16s...", s.trusted, slug, version, format, hex);
	snprintf(val, sizeof(val), "\"%s\"", hex);
	if (body->etag[0] != '\0' && strcmp(body->etag, val) != 0)
		return tr_err_at(err, TR_EVERIFY, url, 0, 0, "ETag %.80s is not "
		    "the body's SHA-256", body->etag);
	rec->product = slug;
	rec->version = version;
	rec->format = format;
	rec->file_name = fname;
	rec->media_type = body->ctype[0] ? body->ctype :
	    "application/octet-stream";
	rec->body = body->body.data;
	rec->len = body->body.len;
	rec->sha256 = hex;
	rec->signature = (const char *)sig->body.data;
	rec->key_id = keyid;
	return 0;
}

/* Every export of slug@version, then one transaction. */
static int
pull_version(struct pull *pl, const char *slug, int version,
    struct tr_err *err)
{
	struct tr_db_mirror_rec recs[MAX_FORMATS];
	struct fetch body[MAX_FORMATS], sig[MAX_FORMATS];
	char hex[MAX_FORMATS][TR_SHA256_HEX], fname[MAX_FORMATS][200];
	char keyid[MAX_FORMATS][TR_SIGN_ID_HEX], url[1024];
	const char *formats[MAX_FORMATS];
	json_t *v = NULL, *arr, *e;
	size_t i, n = 0, nf = 0;
	int rc, have, missing = 0;

	snprintf(url, sizeof(url), "%s/api/v1/products/%s/versions/%d",
	    pl->origin, slug, version);
	if ((rc = get_json(&pl->curl, url, &v, err)) < 0)
		return rc;
	arr = json_object_get(v, "exports");
	json_array_foreach(arr, i, e) {
		const char *f = json_string_value(json_object_get(e, "format"));

		if (!plain(f, 64) || nf == MAX_FORMATS) {
			json_decref(v);
			return tr_err_at(err, TR_EPARSE, url, 0, 0, "export %zu: "
			    "not a format name, or more than %d", i,
			    MAX_FORMATS);
		}
		formats[nf++] = f;
	}
	if (nf == 0) {
		json_decref(v);
		return tr_err_at(err, TR_EPARSE, url, 0, 0, "no exports listed");
	}
	for (i = 0; i < nf; i++) {
		if ((rc = tr_db_mirror_have(pl->ctx->db, pl->origin, slug,
		    version, formats[i], &have, err)) < 0) {
			json_decref(v);
			return rc;
		}
		missing += !have;
	}
	if (missing == 0) {
		pl->skipped++;
		json_decref(v);
		return 0;
	}
	memset(body, 0, sizeof(body));
	memset(sig, 0, sizeof(sig));
	for (i = 0; i < nf; i++) {
		if ((rc = pull_export(pl, slug, version, formats[i], &recs[n],
		    &body[n], &sig[n], hex[n], fname[n], sizeof(fname[n]),
		    keyid[n], err)) < 0)
			goto done;
		/* The .minisig as text, NUL-terminated for the database. */
		if ((rc = tr_buf_add(&sig[n].body, "", 1, err)) < 0)
			goto done;
		recs[n].signature = (const char *)sig[n].body.data;
		n++;
	}
	if ((rc = tr_db_mirror_store(pl->ctx->db, pl->origin, pl->trust,
	    pl->ntrust, recs, n, err)) < 0)
		goto done;
	for (i = 0; i < n; i++)
		printf("%s@%d\t%s\t%s\t%s\n", slug, version, recs[i].format,
		    recs[i].file_name, recs[i].sha256);
	pl->stored++;
done:
	for (i = 0; i < nf; i++) {
		fetch_release(&body[i]);
		fetch_release(&sig[i]);
	}
	json_decref(v);
	return rc;
}

static int
pull_product(struct pull *pl, const char *slug, struct tr_err *err)
{
	json_t *p = NULL, *arr, *e;
	char url[1024];
	size_t i;
	int rc = 0;

	snprintf(url, sizeof(url), "%s/api/v1/products/%s", pl->origin, slug);
	if ((rc = get_json(&pl->curl, url, &p, err)) < 0)
		return rc;
	arr = json_object_get(p, "versions");
	json_array_foreach(arr, i, e) {
		json_t *ver = json_object_get(e, "version");
		const char *st = json_string_value(json_object_get(e, "status"));

		if (!json_is_integer(ver) || json_integer_value(ver) < 1 ||
		    json_integer_value(ver) > 1000000 || st == NULL) {
			rc = tr_err_at(err, TR_EPARSE, url, 0, 0, "versions[%zu]: "
			    "no version number or status", i);
			break;
		}
		if (strcmp(st, "published") != 0)
			continue;
		if ((rc = pull_version(pl, slug, (int)json_integer_value(ver),
		    err)) < 0)
			break;
	}
	json_decref(p);
	return rc;
}

static int
pull(struct pull *pl, struct tr_err *err)
{
	json_t *page = NULL, *arr, *e;
	char url[1024];
	json_int_t total = 0, offset = 0;
	size_t i, n;
	int rc = 0;

	do {
		snprintf(url, sizeof(url), "%s/api/v1/products?limit=%d&"
		    "offset=%lld", pl->origin, PAGE, (long long)offset);
		if ((rc = get_json(&pl->curl, url, &page, err)) < 0)
			return rc;
		total = json_integer_value(json_object_get(page, "total"));
		arr = json_object_get(page, "products");
		n = json_array_size(arr);
		json_array_foreach(arr, i, e) {
			const char *slug = json_string_value(json_object_get(e,
			    "product"));

			if (!plain(slug, 128)) {
				rc = tr_err_at(err, TR_EPARSE, url, 0, 0,
				    "products[%zu]: not a product slug", i);
				break;
			}
			if ((rc = pull_product(pl, slug, err)) < 0)
				break;
		}
		json_decref(page);
		offset += (json_int_t)n;
	} while (rc == 0 && n > 0 && offset < total);
	return rc;
}

static int
mirror_pull(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "trust", required_argument, NULL, 't' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_db_key *known = NULL;
	struct pull pl;
	char origin[512];
	size_t i, n, nknown = 0;
	int c, rc;

	memset(&pl, 0, sizeof(pl));
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 't')
			return cli_usage_error("mirror", "bad option");
		if (pl.ntrust == MAX_TRUST)
			return cli_usage_error("mirror", "at most %d --trust",
			    MAX_TRUST);
		if (tr_sign_pub_parse(optarg, &pl.trust[pl.ntrust], &err) < 0)
			return cli_usage_error("mirror", "--trust '%.60s': %s",
			    optarg, err.msg);
		pl.ntrust++;
	}
	if (optind + 1 != argc)
		return cli_usage_error("mirror", "pull needs one URL");
	n = strlen(argv[optind]);
	while (n > 0 && argv[optind][n - 1] == '/')
		n--;
	if ((strncmp(argv[optind], "http://", 7) != 0 &&
	    strncmp(argv[optind], "https://", 8) != 0) || n >= sizeof(origin) ||
	    strpbrk(argv[optind], " \t\r\n?#") != NULL)
		return cli_usage_error("mirror", "'%s' is not an http:// or "
		    "https:// URL", argv[optind]);
	memcpy(origin, argv[optind], n);
	origin[n] = '\0';
	pl.origin = origin;
	pl.ctx = ctx;
	/* The keys trusted before for this origin, and those given now. */
	if (tr_db_mirror_keys(ctx->db, origin, &known, &nknown, &err) < 0)
		return cli_fail(&err);
	for (i = 0; i < nknown && pl.ntrust < MAX_TRUST; i++)
		if (tr_sign_pub_parse(known[i].public_key,
		    &pl.trust[pl.ntrust], &err) == 0)
			pl.ntrust++;
	free(known);
	if (pl.ntrust == 0)
		return cli_usage_error("mirror", "no key is trusted for %s yet: "
		    "give --trust PUBKEY, the origin's public key from a source "
		    "you trust ('transreg key show' there)", origin);
	if (http_open(&pl.curl, &err) < 0)
		return cli_fail(&err);
	rc = pull(&pl, &err);
	http_close(&pl.curl);
	fprintf(stderr, "transreg: mirror %s: %d version%s stored, %d already "
	    "mirrored\n", origin, pl.stored, pl.stored == 1 ? "" : "s",
	    pl.skipped);
	if (rc < 0) {
		fprintf(stderr, "transreg: mirror stopped; nothing of the "
		    "failed version was stored\n");
		return cli_fail(&err);
	}
	return CLI_EXIT_OK;
}

static int
list_row(const struct tr_db_mirror_file *f, void *arg)
{
	json_t *arr = arg;

	if (arr != NULL)
		return json_array_append_new(arr, json_pack("{s:s, s:i, s:s, "
		    "s:s, s:s, s:s, s:s, s:s}", "product", f->product, "version",
		    f->version, "format", f->format, "file", f->file_name,
		    "sha256", f->sha256, "key_id", f->key_id, "origin",
		    f->origin, "fetched_at", f->fetched_at)) == 0 ? 0 : -1;
	printf("%s@%d\t%s\t%s\t%s\t%s\t%s\n", f->product, f->version,
	    f->format, f->file_name, f->sha256, f->key_id, f->origin);
	return 0;
}

static int
mirror_list(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	json_t *arr = NULL;
	int c, rc;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("mirror", "bad option");
		if (arr == NULL)
			arr = json_array();
	}
	if (optind != argc) {
		json_decref(arr);
		return cli_usage_error("mirror", "list takes no arguments");
	}
	rc = tr_db_mirror_each(ctx->db, list_row, arr, &err);
	if (rc < 0 && err.code != 0)
		rc = cli_fail(&err);
	else if (rc != 0)
		rc = cli_error(CLI_EXIT_FAIL, "out of memory");
	else if (arr != NULL)
		cli_print_json(arr);
	json_decref(arr);
	return rc;
}

int
cmd_mirror(int argc, char **argv, struct cli_ctx *ctx)
{
	if (argc < 2)
		return cli_usage_error("mirror", "no subcommand given");
	if (strcmp(argv[1], "pull") == 0)
		return mirror_pull(argc - 1, argv + 1, ctx);
	if (strcmp(argv[1], "list") == 0)
		return mirror_list(argc - 1, argv + 1, ctx);
	return cli_usage_error("mirror", "'%s' is not pull or list", argv[1]);
}
