/* export.c - a version's exports, made once and kept: the registry's
 * export cache (schema 0013, db/cache.h) in front of the writers, for
 * the CLI's 'transreg export' and the server's downloads alike.
 *
 * Every writer is deterministic (export/export.h), so an export can be
 * kept and served again as long as nothing it depends on has changed.
 * The key names all of it, hashed (export_key):
 *   - this build: TR_VERSION and TR_BUILD_ID (the SHA-256 of the
 *     library's sources, schema and compiler flags, Makefile);
 *   - the registry's engine and schema version (a migration may add
 *     rows to old versions: 0011 gave them their documents; an entry
 *     copied by 'transreg migrate-to' is not found on the other engine);
 *   - the version: its row id, number, status, creation time and every
 *     field of its head that a writer reads (names, type, thickness,
 *     description, note, reflectances, submitter, manufacturer, the
 *     manifest) and its content hash; its measurements, files and
 *     documents are append-only rows of that id;
 *   - its latest QA run (the exports that read verdicts take them from
 *     it) and the registry's current signing key;
 *   - the image plugin this process uses for the report's maps (path,
 *     size, time: the one it loaded, else the one it would load; found
 *     once per process, common/image.h);
 *   - the format, its version and the variant flags.
 * A change of any of these gives another key, so a stale entry is never
 * found; the entry it replaces is deleted when the new one is kept.
 * What is read back is checked against the SHA-256 kept with it. */
#include <assert.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/app.h"
#include "build_id.h"
#include "common/hash.h"
#include "common/image.h"
#include "common/version.h"
#include "db/cache.h"
#include "db/keys.h"

struct tr_app_exporter {
	struct tr_db		*db;
	const struct tr_version	*head;		/* the caller's */
	struct tr_version	*full;		/* loaded here on a miss */
	int			 head_flags;	/* what head was loaded with */
	char			 slug[128];
	int			 flags, opts;
	const struct tr_export_format *fmt[TR_EXPORT_MAX_FORMATS];
	size_t			 n_fmt;
	struct tr_sha256	 base;		/* the key's inputs but the
						 * format's */
	unsigned long		 plugin_gen;	/* of the plugin id in it */
	int			 have_ctx;
	struct tr_qa_run	 run;
	struct tr_export_ctx	 ec;
	struct tr_export_memo	 memo;
	struct tr_export_keep	 keep;
	char			 missed[TR_SHA256_HEX];	/* last key not
							 * found */
	struct tr_app_export_stats stats;
	pthread_t		 preload;	/* the image plugin's */
	int			 preloading;
};

/* One field of the key, hashed: its name, its length and its bytes,
 * so that no two lists of fields hash alike; NULL is "-". */
static void
hash_field(struct tr_sha256 *h, const char *name, const char *val)
{
	char len[32];
	int n;

	if (val == NULL) {
		n = snprintf(len, sizeof(len), "%s\n-\n", name);
		tr_sha256_update(h, len, (size_t)n);
		return;
	}
	n = snprintf(len, sizeof(len), "%s\n%zu:", name, strlen(val));
	tr_sha256_update(h, len, (size_t)n);
	tr_sha256_update(h, val, strlen(val));
	tr_sha256_update(h, "\n", 1);
}

static void
hash_int(struct tr_sha256 *h, const char *name, long long v)
{
	char buf[32];

	snprintf(buf, sizeof(buf), "%lld", v);
	hash_field(h, name, buf);
}

static void
hash_real(struct tr_sha256 *h, const char *name, double v)
{
	char buf[64];

	snprintf(buf, sizeof(buf), "%a", v);
	hash_field(h, name, buf);
}

/* Everything the key holds but the format's part, into *h: v's head
 * (of product slug), the registry's other inputs in, the image plugin's
 * id.  The CLI's exporter and a server worker's memo both make it
 * here, so that they find each other's entries. */
static void
key_base(struct tr_sha256 *h, struct tr_db *db, const char *slug,
    const struct tr_version *v, const struct tr_db_cache_inputs *in,
    const char *plugin)
{
	const struct tr_submission *s = &v->sub;

	tr_sha256_init(h);
	hash_field(h, "key", "transreg-export-cache/2");
	hash_field(h, "transreg", TR_VERSION);
	hash_field(h, "build", TR_BUILD_ID);
	hash_field(h, "engine", tr_db_engine_name(db));
	hash_int(h, "schema", in->schema_version);
	hash_int(h, "version_id", (long long)v->id);
	hash_int(h, "version", v->version);
	hash_field(h, "slug", slug);
	hash_field(h, "status", v->status);
	hash_field(h, "created_at", v->created_at);
	hash_field(h, "content_sha256", s->content_sha256);
	hash_field(h, "product_slug", s->product_slug);
	hash_field(h, "product_name", s->product_name);
	hash_field(h, "product_type", s->product_type);
	hash_real(h, "thickness_mm", s->thickness_mm);
	hash_field(h, "description", s->description);
	hash_field(h, "note", s->note);
	hash_real(h, "diffuse_reflectance", s->diffuse_reflectance);
	hash_real(h, "specular_reflectance", s->specular_reflectance);
	hash_field(h, "submitter", s->submitter);
	hash_field(h, "manufacturer_slug", s->manufacturer_slug);
	hash_field(h, "manufacturer_name", s->manufacturer_name);
	hash_field(h, "manufacturer_contact", s->manufacturer_contact);
	hash_field(h, "manifest", s->manifest_json);
	hash_int(h, "qa_run", (long long)in->qa_run_id);
	hash_field(h, "signing_key", in->key_id);
	hash_field(h, "image_plugin", plugin);
}

/* The base of x's key, read from the registry now (the CLI's exports:
 * two statements were already made by then, one more is nothing). */
static int
key_base_read(struct tr_app_exporter *x, struct tr_err *err)
{
	struct tr_db_cache_inputs in;
	char plugin[4300];
	int rc;

	if ((rc = tr_db_export_cache_inputs(x->db, x->head->id, &in, err)) < 0)
		return rc;
	x->plugin_gen = tr_image_plugin_id(plugin, sizeof(plugin));
	key_base(&x->base, x->db, x->slug, x->head, &in, plugin);
	return 0;
}

void
tr_app_key_memo_init(struct tr_app_key_memo *m)
{
	size_t i;

	memset(m, 0, sizeof(*m));
	for (i = 0; i < TR_APP_KEY_MEMO_VERSIONS; i++)
		tr_db_key_row_init(&m->ver[i].kr);
}

void
tr_app_key_memo_release(struct tr_app_key_memo *m)
{
	size_t i;

	for (i = 0; i < TR_APP_KEY_MEMO_VERSIONS; i++) {
		tr_db_key_row_release(&m->ver[i].kr);
		m->ver[i].valid = 0;
		m->ver[i].n_key = 0;
	}
}

/* The entry of slug@version in m, else the least recently used one. */
static size_t
memo_slot(const struct tr_app_key_memo *m, const char *slug, int version)
{
	size_t i, old = 0;

	for (i = 0; i < TR_APP_KEY_MEMO_VERSIONS; i++) {
		const struct tr_app_key_ver *s = &m->ver[i];

		if (s->valid && version != 0 && s->kr.head->version == version &&
		    s->kr.head->sub.product_slug != NULL &&
		    strcmp(s->kr.head->sub.product_slug, slug) == 0)
			return i;
		if (s->used < m->ver[old].used)
			old = i;
	}
	return old;
}

int
tr_app_key_memo_get(struct tr_app_key_memo *m, struct tr_db *db,
    const char *slug, int version, const struct tr_version **head,
    struct tr_err *err)
{
	struct tr_app_key_ver *s;
	char plugin[4300];
	unsigned long gen;
	int rc, changed;

	*head = NULL;
	m->cur = memo_slot(m, slug, version);
	s = &m->ver[m->cur];
	s->used = ++m->tick;
	if ((rc = tr_db_export_key_row(db, slug, version, &s->kr, &changed,
	    err)) < 0) {
		if (rc != TR_ENOTFOUND)
			s->valid = 0;	/* the row was emptied */
		return rc;
	}
	/* The plugin's identity: its generation alone, no copy, when the
	 * row is the same (it changes only with the generation). */
	gen = tr_image_plugin_id(NULL, 0);
	if (changed || !s->valid || gen != s->plugin_gen) {
		gen = tr_image_plugin_id(plugin, sizeof(plugin));
		key_base(&s->base, db, slug, s->kr.head, &s->kr.in, plugin);
		s->plugin_gen = gen;
		s->valid = 1;
		s->n_key = s->next_key = 0;
		m->n_made++;
	} else
		m->n_same++;
	*head = s->kr.head;
	return 0;
}

static void
key_of(const struct tr_sha256 *base, const struct tr_export_format *f,
    int flags, char hex[TR_SHA256_HEX])
{
	struct tr_sha256 h = *base;

	hash_field(&h, "format", f->name);
	hash_int(&h, "format_version", f->version);
	hash_int(&h, "flags", flags);
	tr_sha256_final_hex(&h, hex);
}

static void
export_key(const struct tr_app_exporter *x, const struct tr_export_format *f,
    int flags, char hex[TR_SHA256_HEX])
{
	key_of(&x->base, f, flags, hex);
}

void
tr_app_key_memo_key(struct tr_app_key_memo *m,
    const struct tr_export_format *fmt, int flags, char hex[TR_SHA256_HEX])
{
	struct tr_app_key_ver *s = &m->ver[m->cur];
	size_t i;

	assert(s->valid);
	for (i = 0; i < s->n_key; i++)
		if (s->key[i].fmt == fmt && s->key[i].flags == flags) {
			memcpy(hex, s->key[i].hex, TR_SHA256_HEX);
			return;
		}
	key_of(&s->base, fmt, flags, hex);
	i = s->next_key;
	s->next_key = (s->next_key + 1) % TR_APP_KEY_MEMO_KEYS;
	if (s->n_key < TR_APP_KEY_MEMO_KEYS)
		s->n_key++;
	s->key[i].fmt = fmt;
	s->key[i].flags = flags;
	memcpy(s->key[i].hex, hex, TR_SHA256_HEX);
}

/* The media types the writers give (a static string each, as struct
 * tr_export_file holds them); NULL for any other. */
static const char *
media_type(const char *s)
{
	static const char *const known[] = { "text/plain", "application/xml",
	    "application/json", "application/gzip", "image/png",
	    "image/svg+xml", "image/x-exr", "text/html", "text/markdown",
	    "text/csv", "application/octet-stream", NULL };
	int i;

	for (i = 0; s != NULL && known[i] != NULL; i++)
		if (strcmp(s, known[i]) == 0)
			return known[i];
	return NULL;
}

/* struct tr_export_keep's get: 1 with *out filled, else 0. */
static int
keep_get(void *arg, const struct tr_export_format *f, int flags,
    struct tr_export_out *out)
{
	struct tr_app_exporter *x = arg;
	struct tr_db_cache_file *files;
	struct tr_err err = TR_ERR_INIT;
	char key[TR_SHA256_HEX];
	size_t n = 0, i;
	int ok = 1;

	if (x->opts & TR_APP_EXPORT_NOCACHE)
		return 0;
	export_key(x, f, flags, key);
	if (strcmp(key, x->missed) == 0)
		return 0;
	if ((files = calloc(TR_DB_CACHE_MAX_FILES, sizeof(*files))) == NULL)
		return 0;
	if (tr_db_export_cache_get(x->db, key, files, &n, &err) < 0) {
		free(files);
		memcpy(x->missed, key, sizeof(key));
		return 0;
	}
	memset(out, 0, sizeof(*out));
	for (i = 0; i < n && ok; i++) {
		struct tr_export_file *o;

		if (n > TR_EXPORT_MAX_FILES || media_type(files[i].media_type)
		    == NULL || strlen(files[i].name) >= sizeof(o->name)) {
			ok = 0;
			break;
		}
		o = &out->file[out->n++];
		memcpy(o->name, files[i].name, strlen(files[i].name) + 1);
		o->media_type = media_type(files[i].media_type);
		o->data = files[i].body;		/* moved */
		o->data.max = TR_EXPORT_MAX_BYTES;
		tr_buf_init(&files[i].body, 0);
	}
	tr_db_cache_files_release(files, n);
	free(files);
	if (!ok) {
		tr_export_out_release(out);
		return 0;
	}
	x->stats.kept++;
	return 1;
}

/* struct tr_export_keep's put: kept when it can be; a failure to keep
 * it costs only a later rebuild (counted in stats.put_failed). */
static void
keep_put(void *arg, const struct tr_export_format *f, int flags,
    const struct tr_export_out *out)
{
	struct tr_app_exporter *x = arg;
	struct tr_db_cache_file *files;
	struct tr_db_cache_entry e;
	struct tr_err err = TR_ERR_INIT;
	char key[TR_SHA256_HEX];
	size_t i;

	x->stats.made++;
	if ((x->opts & (TR_APP_EXPORT_NOCACHE | TR_APP_EXPORT_NOKEEP)) ||
	    out->n == 0 ||
	    out->n > TR_DB_CACHE_MAX_FILES)
		return;
	/* A load of the image plugin found another than the one the key
	 * names (replaced on disk before this process loaded it): what was
	 * made is not to be kept under that key. */
	if (tr_image_plugin_id(NULL, 0) != x->plugin_gen) {
		x->stats.put_failed++;
		return;
	}
	for (i = 0; i < out->n; i++)
		if (media_type(out->file[i].media_type) == NULL)
			return;
	if ((files = calloc(out->n, sizeof(*files))) == NULL) {
		x->stats.put_failed++;
		return;
	}
	for (i = 0; i < out->n; i++) {
		snprintf(files[i].name, sizeof(files[i].name), "%s",
		    out->file[i].name);
		snprintf(files[i].media_type, sizeof(files[i].media_type), "%s",
		    out->file[i].media_type);
		files[i].body = out->file[i].data;	/* borrowed */
	}
	export_key(x, f, flags, key);
	e.key = key;
	e.version_id = x->head->id;
	e.format = f->name;
	e.format_version = f->version;
	e.variant = flags;
	e.tool_version = TR_VERSION;
	if (tr_db_export_cache_put(x->db, &e, files, out->n, &err) < 0)
		x->stats.put_failed++;
	else if (strcmp(key, x->missed) == 0)
		x->missed[0] = '\0';
	free(files);
}

/* The exporter, but for its key's base. */
static int
exporter_new(struct tr_app_exporter **out, struct tr_db *db,
    const struct tr_version *v, int load_flags, const char *slug, int flags,
    const struct tr_export_format *const *fmt, size_t n, int opts,
    struct tr_err *err)
{
	struct tr_app_exporter *x;

	*out = NULL;
	if (n > TR_EXPORT_MAX_FORMATS)
		return tr_err_set(err, TR_EUSAGE, "more than %d formats",
		    TR_EXPORT_MAX_FORMATS);
	if ((x = calloc(1, sizeof(*x))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	x->db = db;
	x->head = v;
	x->head_flags = load_flags;
	snprintf(x->slug, sizeof(x->slug), "%s", slug);
	x->flags = flags;
	x->opts = opts;
	memcpy(x->fmt, fmt, n * sizeof(*fmt));
	x->n_fmt = n;
	tr_export_memo_init(&x->memo);
	memset(&x->run, 0, sizeof(x->run));
	x->keep.get = keep_get;
	x->keep.put = keep_put;
	x->keep.arg = x;
	*out = x;
	return 0;
}

int
tr_app_exporter_open(struct tr_app_exporter **out, struct tr_db *db,
    const struct tr_version *v, int load_flags, const char *slug, int flags,
    const struct tr_export_format *const *fmt, size_t n, int opts,
    struct tr_err *err)
{
	int rc;

	if ((rc = exporter_new(out, db, v, load_flags, slug, flags, fmt, n,
	    opts, err)) < 0)
		return rc;
	/* The key is made even with the cache off: the server keys its
	 * workers' in-memory downloads by it too. */
	if ((rc = key_base_read(*out, err)) < 0) {
		tr_app_exporter_free(*out);
		*out = NULL;
		return rc;
	}
	return 0;
}

int
tr_app_exporter_open_memo(struct tr_app_exporter **out, struct tr_db *db,
    struct tr_app_key_memo *m, const char *slug, int flags,
    const struct tr_export_format *const *fmt, size_t n, int opts,
    struct tr_err *err)
{
	const struct tr_app_key_ver *s = &m->ver[m->cur];
	int rc;

	assert(s->valid && s->kr.head != NULL);
	if ((rc = exporter_new(out, db, s->kr.head, TR_DB_LOAD_HEAD, slug,
	    flags, fmt, n, opts, err)) < 0)
		return rc;
	(*out)->base = s->base;
	(*out)->plugin_gen = s->plugin_gen;
	return 0;
}

/* The image plugin loaded (dlopen of OpenImageIO and its libraries:
 * about 0.16 s, an eighth of a bundle made) on another thread while the
 * first exports are made, so that the bundle's report finds it loaded
 * (a second dlopen waits for the first, then only finds it).  Nothing
 * changes in what is made: the report loads it as before, and says so
 * when it cannot. */
static void *
preload_images(void *arg)
{
	struct tr_err e = TR_ERR_INIT;

	(void)arg;
	(void)tr_image_available(&e);
	return NULL;
}

/* The context, once: the version's body loaded when the caller's copy
 * lacks it, then the QA run of tr_app_export_ctx_stored. */
static int
make_ctx(struct tr_app_exporter *x, struct tr_err *err)
{
	const struct tr_version *v = x->head;
	int rc, raw = 0;
	size_t i;

	if (x->have_ctx)
		return 0;
	for (i = 0; i < x->n_fmt; i++)
		if (tr_export_format_needs_raw(x->fmt[i]))
			raw = TR_DB_LOAD_RAW;
	if ((x->head_flags & TR_DB_LOAD_HEAD) || (raw &&
	    !(x->head_flags & TR_DB_LOAD_RAW))) {
		if ((rc = tr_db_load_version(x->db, x->slug, v->version, raw,
		    &x->full, err)) < 0)
			return rc;
		if (x->full->id != v->id)
			return tr_err_set(err, TR_ERROR, "'%s@%d' changed while "
			    "it was exported", x->slug, v->version);
		v = x->full;
	}
	/* A bundle to be made holds the report, whose maps (of gonio
	 * data) need the plugin. */
	for (i = 0; i < x->n_fmt && !x->preloading; i++)
		if (strcmp(x->fmt[i]->name, "bundle") == 0 && v->sub.n_sets > 0 &&
		    pthread_create(&x->preload, NULL, preload_images, NULL) == 0)
			x->preloading = 1;
	if ((rc = tr_app_export_ctx_stored(x->db, v, x->slug, x->flags,
	    x->fmt, x->n_fmt, &x->run, &x->ec, err)) < 0)
		return rc;
	x->ec.memo = &x->memo;
	x->ec.keep = &x->keep;
	x->have_ctx = 1;
	return 0;
}

int
tr_app_exporter_run(struct tr_app_exporter *x,
    const struct tr_export_format *fmt, struct tr_export_out *out,
    struct tr_err *err)
{
	int rc;

	memset(out, 0, sizeof(*out));
	/* A kept output needs neither the body nor a QA run. */
	if (!x->have_ctx && keep_get(x, fmt, x->flags, out) == 1)
		return 0;
	if ((rc = make_ctx(x, err)) < 0)
		return rc;
	return tr_export_run_kept(fmt, &x->ec, out, err);
}

void
tr_app_exporter_key(const struct tr_app_exporter *x,
    const struct tr_export_format *fmt, char hex[TR_SHA256_HEX])
{
	export_key(x, fmt, x->flags, hex);
}

const struct tr_app_export_stats *
tr_app_exporter_stats(const struct tr_app_exporter *x)
{
	return &x->stats;
}

void
tr_app_exporter_free(struct tr_app_exporter *x)
{
	if (x == NULL)
		return;
	if (x->preloading)
		pthread_join(x->preload, NULL);
	tr_export_memo_release(&x->memo);
	tr_qa_run_release(&x->run);
	tr_version_free(x->full);
	free(x);
}

/* --- exports made at publication, and on an operator's demand -------- */

/* The formats of the table that flags applies to: all of them for the
 * nominal exports, those with variants for a variant. */
static size_t
formats_for(int flags, const struct tr_export_format **fmt)
{
	const struct tr_export_format *f;
	size_t n = 0;

	for (f = tr_export_formats; f->name != NULL &&
	    n < TR_EXPORT_MAX_FORMATS; f++)
		if (flags == 0 || tr_export_format_has_variants(f))
			fmt[n++] = f;
	return n;
}

/* One exporter over every format of flags: each export made and kept
 * (or found kept already), each told to cb. */
static int
warm_flags(struct tr_db *db, const struct tr_version *v, const char *slug,
    int flags, int opts, void (*cb)(const char *slug, int version,
    const struct tr_export_format *fmt, int flags, int result,
    const struct tr_err *e, void *arg),
    void *arg,
    struct tr_app_warm_stats *st, struct tr_err *err)
{
	const struct tr_export_format *fmt[TR_EXPORT_MAX_FORMATS] = { NULL };
	struct tr_app_exporter *x = NULL;
	size_t n = formats_for(flags, fmt), i;
	int rc;

	if ((rc = tr_app_exporter_open(&x, db, v, TR_DB_LOAD_HEAD, slug, flags,
	    fmt, n, opts & TR_APP_EXPORT_NOKEEP, err)) < 0)
		return rc;
	for (i = 0; i < n; i++) {
		struct tr_app_export_stats before = x->stats;
		struct tr_export_out out;
		struct tr_err e = TR_ERR_INIT;
		int res;

		if (tr_app_exporter_run(x, fmt[i], &out, &e) < 0)
			res = TR_APP_WARM_FAILED;
		else if (x->stats.kept > before.kept &&
		    x->stats.made == before.made)
			res = TR_APP_WARM_KEPT;
		else if (x->stats.put_failed > before.put_failed)
			res = TR_APP_WARM_NOT_KEPT;
		else
			res = TR_APP_WARM_MADE;
		tr_export_out_release(&out);
		switch (res) {
		case TR_APP_WARM_KEPT: st->kept++; break;
		case TR_APP_WARM_MADE: st->made++; break;
		case TR_APP_WARM_NOT_KEPT: st->not_kept++; break;
		default: st->failed++; break;
		}
		if (cb != NULL)
			cb(slug, v->version, fmt[i], flags, res, &e, arg);
	}
	tr_app_exporter_free(x);
	return 0;
}

int
tr_app_export_warm(struct tr_db *db, const char *slug, int version, int opts,
    void (*cb)(const char *slug, int version,
    const struct tr_export_format *fmt, int flags, int result,
    const struct tr_err *e, void *arg),
    void *arg, struct tr_app_warm_stats *st,
    struct tr_err *err)
{
	static const int variants[] = { TR_EXPORT_LOW, TR_EXPORT_HIGH };
	struct tr_version *v = NULL;
	size_t i;
	int rc;

	if ((rc = tr_db_load_version(db, slug, version, TR_DB_LOAD_HEAD, &v,
	    err)) < 0)
		return rc;
	rc = warm_flags(db, v, slug, 0, opts, cb, arg, st, err);
	for (i = 0; rc == 0 && (opts & TR_APP_WARM_VARIANTS) &&
	    i < sizeof(variants) / sizeof(variants[0]); i++)
		rc = warm_flags(db, v, slug, variants[i], opts, cb, arg, st,
		    err);
	tr_version_free(v);
	return rc;
}
