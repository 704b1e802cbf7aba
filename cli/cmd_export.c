/* cmd_export.c - transreg export: write a version's exports into a
 * directory (atomically, recording each file's hash, each signed by the
 * registry's key into FILE.minisig when it has one), or recognise an
 * exported file and check its signature with --verify. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "app/app.h"
#include <jansson.h>

#include "cli/cli.h"
#include "common/hash.h"
#include "common/sign.h"
#include "common/version.h"
#include "db/keys.h"
#include "db/mirror.h"
#include "export/export.h"
#include "ingest/bundleparts.h"

#define MAX_FORMATS	16

/* mkdir -p for one level below an existing parent, or an existing dir. */
static int
ensure_dir(const char *dir, struct tr_err *err)
{
	struct stat st;

	if (stat(dir, &st) == 0) {
		if (!S_ISDIR(st.st_mode))
			return tr_err_at(err, TR_EIO, dir, 0, 0,
			    "exists and is not a directory");
		return 0;
	}
	if (mkdir(dir, 0777) != 0 && errno != EEXIST)
		return tr_err_sys(err, TR_EIO, dir, "cannot create directory");
	return 0;
}

/* path.minisig: the signature of the n bytes at data, by key. */
static int
write_sig(const struct tr_sign_key *key, const char *path,
    const struct tr_export_format *fmt, const char *name, const void *data,
    size_t n, const char *hex, const char *slug, int version,
    struct tr_err *err)
{
	struct tr_buf sig;
	char comment[TR_SIGN_COMMENT_MAX], spath[4200], shex[TR_SHA256_HEX];
	int rc;

	snprintf(spath, sizeof(spath), "%s.minisig", path);
	if ((rc = tr_sign_export_comment(slug, version, fmt->name, name, hex,
	    comment, sizeof(comment), err)) < 0 ||
	    (rc = tr_sign_file(key, data, n, comment, &sig, err)) < 0)
		return rc;
	rc = tr_file_write_atomic(spath, sig.data, sig.len, err);
	tr_sha256_hex(sig.data, sig.len, shex);
	tr_buf_release(&sig);
	if (rc == 0)
		printf("%s\t%s\t%s\n", fmt->name, spath, shex);
	return rc;
}

static int
write_out(struct cli_ctx *ctx, const char *dir,
    const struct tr_export_format *fmt, const struct tr_export_out *out,
    const char *slug, int version, const struct tr_sign_key *key,
    int readonly, struct tr_err *err)
{
	struct tr_db_export_rec recs[TR_EXPORT_MAX_FILES];
	char hex[TR_EXPORT_MAX_FILES][TR_SHA256_HEX], path[4096];
	size_t i;
	int rc, n;

	for (i = 0; i < out->n; i++) {
		const struct tr_export_file *f = &out->file[i];

		n = snprintf(path, sizeof(path), "%s/%s", dir, f->name);
		if (n < 0 || (size_t)n >= sizeof(path))
			return tr_err_at(err, TR_EIO, dir, 0, 0, "path too long");
		if ((rc = tr_file_write_atomic(path, f->data.data, f->data.len,
		    err)) < 0)
			return rc;
		tr_sha256_hex(f->data.data ? (const void *)f->data.data : "",
		    f->data.len, hex[i]);
		recs[i].format = fmt->name;
		recs[i].format_version = fmt->version;
		recs[i].file_name = f->name;
		recs[i].sha256 = hex[i];
		recs[i].size = f->data.len;
		recs[i].tool_version = TR_VERSION;
		printf("%s\t%s\t%s\n", fmt->name, path, hex[i]);
		if (key != NULL && (rc = write_sig(key, path, fmt, f->name,
		    f->data.data, f->data.len, hex[i], slug, version,
		    err)) < 0)
			return rc;
	}
	if (readonly)		/* said once by do_export */
		return 0;
	return tr_db_export_record(ctx->db, slug, version, recs, out->n,
	    ctx->actor, err);
}

int
cli_export_cache_off(int no_cache)
{
	const char *e = getenv("TRANSREG_EXPORT_CACHE");

	return no_cache || (e != NULL && (strcmp(e, "off") == 0 ||
	    strcmp(e, "0") == 0 || strcmp(e, "no") == 0));
}

/* TRANSREG_EXPORT_CACHE=off (or 0, no): every export made afresh. */
static int
cache_opts(int no_cache)
{
	return cli_export_cache_off(no_cache) ? TR_APP_EXPORT_NOCACHE : 0;
}

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

struct warm_arg {
	int	list;
};

static void
warm_one(const char *slug, int version, const struct tr_export_format *fmt,
    int flags, int result, const struct tr_err *e, void *arg)
{
	const struct warm_arg *w = arg;
	const char *var = flags & TR_EXPORT_LOW ? "-low" : flags &
	    TR_EXPORT_HIGH ? "-high" : "";
	static const char *const said[] = { "kept", "made", "not kept",
	    "failed" };
	char buf[1024];

	if (w->list)
		printf("%s@%d\t%s%s\t%s\n", slug, version, fmt->name, var,
		    said[result]);
	if (result == TR_APP_WARM_FAILED) {
		tr_err_format(e, buf, sizeof(buf));
		cli_error(CLI_EXIT_FAIL, "%s@%d: export '%s%s' not made: %s",
		    slug, version, fmt->name, var, buf);
	} else if (result == TR_APP_WARM_NOT_KEPT)
		cli_error(CLI_EXIT_FAIL, "%s@%d: export '%s%s' made but not "
		    "kept in the export cache (a write failed)", slug,
		    version, fmt->name, var);
}

int
cli_warm_version(struct cli_ctx *ctx, const char *slug, int version,
    int opts, int list)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_app_warm_stats st;
	struct warm_arg w;
	double t0 = now_s();

	memset(&st, 0, sizeof(st));
	w.list = list;
	if (tr_app_export_warm(ctx->db, slug, version, opts, warm_one, &w,
	    &st, &err) < 0) {
		char buf[1024];

		tr_err_format(&err, buf, sizeof(buf));
		cli_error(CLI_EXIT_FAIL, "%s@%d: no exports made: %s", slug,
		    version, buf);
		return -1;
	}
	if (st.failed + st.not_kept > 0 && !list)
		cli_error(CLI_EXIT_FAIL, "%s@%d: %u of %u exports not made or "
		    "not kept now (each is made at its first download)", slug,
		    version, st.failed + st.not_kept, st.made + st.kept +
		    st.failed + st.not_kept);
	if (ctx->verbose)
		fprintf(stderr, "transreg: %s@%d: exports: %u made and kept, "
		    "%u kept already, %u not kept, %u failed, in %.2f s\n",
		    slug, version, st.made, st.kept, st.not_kept, st.failed,
		    now_s() - t0);
	return (int)(st.failed + st.not_kept);
}

/* transreg export --warm [PRODUCT[@VERSION]]: every published version
 * of the registry, or of one product, or the one version named. */
static int
do_warm(struct cli_ctx *ctx, const char *ref, int opts)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version_ref *refs = NULL;
	char slug[128];
	size_t i, n = 0, done = 0;
	int version = 0, bad = 0, r;

	if (ref != NULL && cli_parse_ref(ref, slug, sizeof(slug),
	    &version) < 0)
		return cli_usage_error("export", "'%s' is not PRODUCT[@VERSION]",
		    ref);
	if (ref != NULL && version > 0)
		return cli_warm_version(ctx, slug, version, opts, 1) == 0 ?
		    CLI_EXIT_OK : CLI_EXIT_FAIL;
	if (tr_db_list_versions(ctx->db, &refs, &n, &err) < 0)
		return cli_fail(&err);
	for (i = 0; i < n; i++) {
		if (ref != NULL && strcmp(refs[i].slug, slug) != 0)
			continue;
		if (refs[i].status == NULL ||
		    strcmp(refs[i].status, "published") != 0)
			continue;
		r = cli_warm_version(ctx, refs[i].slug, refs[i].version, opts,
		    1);
		bad += r != 0;
		done++;
	}
	tr_version_refs_free(refs, n);
	if (ref != NULL && done == 0) {
		struct tr_version_state vs;

		/* No such product, or none of its versions published. */
		if (tr_db_version_state(ctx->db, slug, 0, &vs, &err) < 0)
			return cli_fail(&err);
		tr_version_state_release(&vs);
		fprintf(stderr, "transreg: %s: no published version to "
		    "export\n", slug);
	}
	return bad ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}

static int
do_export(struct cli_ctx *ctx, const char *ref, const char **formats,
    size_t nfmt, const char *dir, int flags, const char *keyfile,
    int unsigned_ok, int no_cache, int readonly)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version *v = NULL;
	struct tr_sign_key *key = NULL;
	struct tr_app_exporter *x = NULL;
	const struct tr_export_format *fmt[MAX_FORMATS];
	char slug[128];
	size_t i;
	int version, rc = CLI_EXIT_OK;
	size_t n_failed = 0;

	if (cli_parse_ref(ref, slug, sizeof(slug), &version) < 0)
		return cli_usage_error("export", "'%s' is not PRODUCT[@VERSION]",
		    ref);
	for (i = 0; i < nfmt; i++)
		if ((fmt[i] = tr_export_format_find(formats[i])) == NULL)
			return cli_usage_error("export", "unknown format '%s'; "
			    "see 'transreg export --list'", formats[i]);
	if (cli_signing_key(ctx, keyfile, unsigned_ok, &key, &err) < 0) {
		rc = err.code == TR_EUSAGE ? cli_usage_error("export", "%s",
		    err.msg) : cli_fail(&err);
		goto done;
	}
	/* The version's head: its measurements (and, for the bundle, the
	 * raw files' bytes: a 145 x 5000 set is 19 MB) are loaded by the
	 * exporter only when an export is not kept already. */
	if (tr_db_load_version(ctx->db, slug, version, TR_DB_LOAD_HEAD, &v,
	    &err) < 0 || ensure_dir(dir, &err) < 0 ||
	    tr_app_exporter_open(&x, ctx->db, v, TR_DB_LOAD_HEAD, slug, flags,
	    fmt, nfmt, cache_opts(no_cache) | (readonly ?
	    TR_APP_EXPORT_NOKEEP : 0), &err) < 0) {
		rc = cli_fail(&err);
		goto done;
	}
	/* A read-only registry: what it keeps is read, nothing written. */
	if (readonly)
		fprintf(stderr, "transreg: %s: the registry is read-only: the "
		    "exports are written but neither recorded ('export "
		    "--verify' will not know them) nor kept\n",
		    ctx->db_path);
	/* Every format that can be made is written; each that cannot is
	 * named with its reason, and the exit status is 1 at the end. */
	for (i = 0; i < nfmt; i++) {
		struct tr_export_out out;

		if (tr_app_exporter_run(x, fmt[i], &out, &err) < 0 ||
		    write_out(ctx, dir, fmt[i], &out, slug, v->version,
		    key, readonly, &err) < 0) {
			if (nfmt > 1) {
				char buf[1024];

				tr_err_format(&err, buf, sizeof(buf));
				cli_error(CLI_EXIT_FAIL, "%s not written: %s",
				    fmt[i]->name, buf);
				n_failed++;
			}
			rc = nfmt > 1 ? CLI_EXIT_FAIL : cli_fail(&err);
			tr_err_clear(&err);
		}
		tr_export_out_release(&out);
	}
	if (n_failed > 0)
		cli_error(CLI_EXIT_FAIL, "%zu of %zu formats not written",
		    n_failed, nfmt);
	if (ctx->verbose) {
		const struct tr_app_export_stats *st = tr_app_exporter_stats(x);

		fprintf(stderr, "transreg: export cache%s: %u kept, %u made, "
		    "%u not kept\n", cache_opts(no_cache) ? " (off)" : "",
		    st->kept, st->made, st->put_failed);
	}
done:
	tr_app_exporter_free(x);
	cli_signing_key_free(key);
	tr_version_free(v);
	return rc;
}

/* Check path.minisig, if there is one, against the n bytes of the file
 * (SHA-256 hex) and the registry's keys, and say what it proves. */
static int
verify_sig(struct cli_ctx *ctx, const char *path, const void *data, size_t n,
    const char *hex)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_buf b = TR_BUF_INIT;
	struct tr_sign_sig sig;
	struct tr_sign_pub pub;
	struct tr_db_key k;
	char spath[4200], id[TR_SIGN_ID_HEX], field[TR_SHA256_HEX + 8];
	char origin[512];
	int rc;

	snprintf(spath, sizeof(spath), "%s.minisig", path);
	if (access(spath, F_OK) != 0) {
		/* Worth saying only where files are signed. */
		if (tr_db_key_current(ctx->db, &k, &err) == 0)
			printf("%s: not signed (no %s)\n", path, spath);
		return CLI_EXIT_OK;
	}
	if (tr_file_read(spath, TR_SIGN_FILE_MAX, &b, &err) < 0)
		return cli_fail(&err);
	rc = tr_sign_parse(b.data, b.len, &sig, &err);
	tr_buf_release(&b);
	if (rc < 0) {
		if (strcmp(err.where, "signature") == 0)
			snprintf(err.where, sizeof(err.where), "%.200s", spath);
		return cli_fail(&err);
	}
	tr_sign_id_hex(sig.id, id);
	origin[0] = '\0';
	if (tr_db_key_find(ctx->db, id, &k, &err) < 0) {
		if (err.code != TR_ENOTFOUND)
			return cli_fail(&err);
		/* A registry this one mirrors? */
		if (tr_db_mirror_key_find(ctx->db, id, &k, origin,
		    sizeof(origin), &err) < 0) {
			if (err.code != TR_ENOTFOUND)
				return cli_fail(&err);
			fprintf(stderr, "transreg: %s: signed by key %s, which "
			    "is not one of this registry's keys\n", spath, id);
			return CLI_EXIT_FAIL;
		}
	}
	if (tr_sign_pub_parse(k.public_key, &pub, &err) < 0 ||
	    tr_sign_verify(&sig, &pub, data, n, &err) < 0) {
		fprintf(stderr, "transreg: %s: BAD signature by key %s: %s\n",
		    spath, id, err.msg);
		return CLI_EXIT_FAIL;
	}
	if (tr_sign_comment_field(sig.trusted, "sha256", field,
	    sizeof(field)) == 0 && strcmp(field, hex) != 0) {
		fprintf(stderr, "transreg: %s: the signed comment names sha256 "
		    "%.16s..., not this file's %.16s...\n", spath, field, hex);
		return CLI_EXIT_FAIL;
	}
	if (origin[0] != '\0')
		printf("%s: good signature by key %s of the mirrored registry "
		    "%s (trusted since %s): %s\n", path, id, origin,
		    k.valid_from, sig.trusted);
	else if (k.valid_until[0] != '\0')
		printf("%s: good signature by registry key %s (retired %s, "
		    "valid from %s): %s\n", path, id, k.valid_until,
		    k.valid_from, sig.trusted);
	else
		printf("%s: good signature by registry key %s (current, valid "
		    "from %s): %s\n", path, id, k.valid_from, sig.trusted);
	return CLI_EXIT_OK;
}

/* What a bundle holds, from its bundle.json: two bundles of the same
 * version differ when one was made without the image plugin. */
static void
bundle_parts(const char *path, const void *data, size_t len)
{
	struct tr_err err = TR_ERR_INIT;
	json_t *j = NULL, *rep;
	const char *maps, *why;
	int rc;

	rc = tr_ingest_bundle_parts(data, len, &j, &err);
	if (rc == TR_ENOTFOUND) {
		printf("%s: a bundle that does not list its parts (made before "
		    "bundle.json); whether its report has its maps, only its "
		    "contents tell\n", path);
		return;
	}
	if (rc < 0) {
		printf("%s: its list of parts cannot be read: %s\n", path,
		    err.msg);
		return;
	}
	rep = json_object_get(j, "report");
	maps = json_string_value(json_object_get(rep, "maps"));
	why = json_string_value(json_object_get(rep, "maps_missing_because"));
	printf("%s: holds %zu exports, the QA report ", path,
	    json_array_size(json_object_get(j, "exports")));
	if (maps != NULL && strcmp(maps, "included") == 0)
		printf("with its %d PNG and EXR maps",
		    (int)json_integer_value(json_object_get(rep, "png_maps")));
	else if (maps != NULL && strcmp(maps, "missing") == 0)
		printf("WITHOUT its PNG and EXR maps (%s)", why ? why :
		    "reason not recorded");
	else
		printf("(no BTDF: no maps)");
	printf(" and %d raw files\n",
	    (int)json_integer_value(json_object_get(j, "raw_files")));
	json_decref(j);
}

static int
do_verify(struct cli_ctx *ctx, const char *path)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_buf b = TR_BUF_INIT;
	struct tr_export_match m;
	char hex[TR_SHA256_HEX];
	int rc, src, mirrored = 0;

	if (tr_file_read(path, TR_EXPORT_MAX_BYTES, &b, &err) < 0)
		return cli_fail(&err);
	tr_sha256_hex(b.data ? (const void *)b.data : "", b.len, hex);
	rc = tr_db_export_lookup(ctx->db, hex, &m, &err);
	if (rc == TR_ENOTFOUND) {
		struct tr_db_mirror_file mf;

		/* Not this registry's own: one it mirrors? */
		rc = tr_db_mirror_get(ctx->db, NULL, 0, NULL, hex, &mf, &err);
		if (rc == 0) {
			printf("%s: unmodified export '%s' of %s@%d, mirrored "
			    "from %s\n", path, mf.format, mf.product,
			    mf.version, mf.origin);
			tr_db_mirror_file_release(&mf);
			mirrored = 1;
		}
	}
	if (mirrored)
		rc = CLI_EXIT_OK;
	else if (rc == TR_ENOTFOUND) {
		fprintf(stderr, "transreg: %s: not a recorded export: modified, "
		    "or not from this registry (sha256 %.16s...)\n", path, hex);
		rc = CLI_EXIT_FAIL;
	} else if (rc < 0)
		rc = cli_fail(&err);
	else {
		if (m.version < m.latest_version)
			printf("%s: unmodified export '%s' of %s@%d (%s), "
			    "superseded by %s@%d\n", path, m.format, m.slug,
			    m.version, m.status, m.slug, m.latest_version);
		else if (strcmp(m.status, "withdrawn") == 0 ||
		    strcmp(m.status, "rejected") == 0 ||
		    strcmp(m.status, "retracted") == 0)
			printf("%s: unmodified export '%s' of %s@%d, which is "
			    "%s\n", path, m.format, m.slug, m.version,
			    m.status);
		else
			printf("%s: unmodified export '%s' of %s@%d (%s), "
			    "current\n", path, m.format, m.slug, m.version,
			    m.status);
		rc = m.version < m.latest_version ? CLI_EXIT_FAIL :
		    CLI_EXIT_OK;
		if (strcmp(m.format, "bundle") == 0)
			bundle_parts(path, b.data, b.len);
		tr_export_match_release(&m);
	}
	src = verify_sig(ctx, path, b.data, b.len, hex);
	tr_buf_release(&b);
	return src != CLI_EXIT_OK ? src : rc;
}

static void
list_formats(void)
{
	const struct tr_export_format *f;

	for (f = tr_export_formats; f->name != NULL; f++)
		printf("%-14s %d  %s\n", f->name, f->version, f->summary);
}

int
cmd_export(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "format", required_argument, NULL, 'f' },
		{ "out", required_argument, NULL, 'o' },
		{ "classic", no_argument, NULL, 'c' },
		{ "verify", required_argument, NULL, 'v' },
		{ "list", no_argument, NULL, 'l' },
		{ "key", required_argument, NULL, 'k' },
		{ "unsigned", no_argument, NULL, 'u' },
		{ "variant", required_argument, NULL, 'V' },
		{ "no-cache", no_argument, NULL, 'n' },
		{ "warm", no_argument, NULL, 'w' },
		{ "variants", no_argument, NULL, 'a' },
		{ NULL, 0, NULL, 0 }
	};
	const char *formats[MAX_FORMATS], *dir = NULL, *verify = NULL;
	const char *keyfile = NULL;
	size_t nfmt = 0, i, k;
	int c, rc, flags = 0, unsigned_ok = 0, all = 0, no_cache = 0;
	int warm = 0, variants = 0, readonly = 0;

	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'f':
			if (strcmp(optarg, "all") == 0) {
				/* every format of the table, in its order */
				const struct tr_export_format *f;

				all = 1;
				for (f = tr_export_formats; f->name != NULL &&
				    nfmt < MAX_FORMATS; f++)
					formats[nfmt++] = f->name;
				break;
			}
			if (nfmt == MAX_FORMATS)
				return cli_usage_error("export", "too many "
				    "--format options");
			formats[nfmt++] = optarg;
			break;
		case 'o': dir = optarg; break;
		case 'c': flags |= TR_EXPORT_CLASSIC; break;
		case 'v': verify = optarg; break;
		case 'l': list_formats(); return CLI_EXIT_OK;
		case 'k': keyfile = optarg; break;
		case 'u': unsigned_ok = 1; break;
		case 'n': no_cache = 1; break;
		case 'w': warm = 1; break;
		case 'a': variants = 1; break;
		case 'V':
			if (strcmp(optarg, "low") == 0)
				flags |= TR_EXPORT_LOW;
			else if (strcmp(optarg, "high") == 0)
				flags |= TR_EXPORT_HIGH;
			else
				return cli_usage_error("export", "--variant is "
				    "low or high, not '%s'", optarg);
			break;
		default: return cli_usage_error("export", "bad option");
		}
	}
	/* A variant: with all, the formats that have one; a format named
	 * that has none is a usage error. */
	for (i = 0, k = 0; (flags & (TR_EXPORT_LOW | TR_EXPORT_HIGH)) &&
	    i < nfmt; i++) {
		const struct tr_export_format *f =
		    tr_export_format_find(formats[i]);

		if (f != NULL && tr_export_format_has_variants(f))
			formats[k++] = formats[i];
		else if (!all)
			return cli_usage_error("export", "'%s' has no --variant "
			    "(trans-normal, trans-diffuse, transdata, "
			    "bsdf-xml, bsdf-ttree and scene have)%s",
			    formats[i], strcmp(formats[i], "json") == 0 ?
			    ": the JSON record is the measured values, each "
			    "curve with its -1/+1 sigma band (low, high); a "
			    "scaled copy would pass for a measurement" : "");
		if (i + 1 == nfmt)
			nfmt = k;
	}
	if ((flags & TR_EXPORT_LOW) && (flags & TR_EXPORT_HIGH))
		return cli_usage_error("export", "give one --variant");
	if (variants && !warm)
		return cli_usage_error("export", "--variants goes with --warm");
	if (warm) {
		if (optind + 1 < argc || nfmt > 0 || dir != NULL || flags ||
		    verify != NULL || keyfile != NULL || unsigned_ok ||
		    no_cache)
			return cli_usage_error("export", "--warm [PRODUCT"
			    "[@VERSION]] takes only --variants");
		if (cli_export_cache_off(0))
			return cli_error(CLI_EXIT_USAGE, "--warm fills the "
			    "export cache, which TRANSREG_EXPORT_CACHE turns "
			    "off");
		if ((rc = cli_open_db(ctx)) != CLI_EXIT_OK)
			return rc;
		return do_warm(ctx, optind < argc ? argv[optind] : NULL,
		    variants ? TR_APP_WARM_VARIANTS : 0);
	}
	if (verify != NULL) {
		if (optind != argc || nfmt > 0 || dir != NULL ||
		    keyfile != NULL || unsigned_ok)
			return cli_usage_error("export", "--verify FILE takes "
			    "nothing else");
		if ((rc = cli_open_db(ctx)) != CLI_EXIT_OK)
			return rc;
		return do_verify(ctx, verify);
	}
	if (optind + 1 != argc || nfmt == 0 || dir == NULL)
		return cli_usage_error("export", "give PRODUCT[@VERSION], at "
		    "least one --format and --out DIR");
	/* The registry is opened here, not by main(): --list needs none. */
	if ((rc = cli_open_db_ro_ok(ctx, &readonly)) != CLI_EXIT_OK)
		return rc;
	if (keyfile != NULL && unsigned_ok)
		return cli_usage_error("export", "--key and --unsigned "
		    "contradict each other");
	return do_export(ctx, argv[optind], formats, nfmt, dir, flags,
	    keyfile, unsigned_ok, no_cache, readonly);
}
