/* manifest.c - the submission manifest (docs/manifest.md): JSON read with
 * jansson, checked key by key, and every file it names read and parsed.
 * Produces a struct tr_submission; touches nothing but the files it
 * reads. */
#include <fnmatch.h>
#include <stdarg.h>
#include <glob.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <jansson.h>

#include "common/buf.h"
#include "common/image.h"
#include "common/num.h"
#include "common/hash.h"
#include "common/textw.h"
#include "ingest/ingest.h"

#define FORMAT_V1	"transreg-submission/1"
#define MAX_TOTAL_BYTES	(512UL << 20)

/* What the checks below need at hand. */
struct mctx {
	const char		*name;		/* manifest, for messages */
	const char		*base;		/* directory of the manifest */
	struct tr_submission	*sub;
	size_t			 cap_raw;
	size_t			 total_bytes;
	struct tr_err		*err;
	char			 today[16];	/* YYYY-MM-DD, UTC */
};

static const char *product_types[] = {
	"translucent-panel", "fritted-glazing", "fabric", "film",
	"diffusing-glazing", "other", NULL
};

static const char *
json_type_name(const json_t *v)
{
	switch (json_typeof(v)) {
	case JSON_OBJECT:	return "an object";
	case JSON_ARRAY:	return "an array";
	case JSON_STRING:	return "a string";
	case JSON_INTEGER:
	case JSON_REAL:		return "a number";
	case JSON_TRUE:
	case JSON_FALSE:	return "a boolean";
	default:		return "null";
	}
}

static int
ferr(struct mctx *m, int code, const char *field, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int
ferr(struct mctx *m, int code, const char *field, const char *fmt, ...)
{
	va_list ap;
	char msg[sizeof(m->err->msg)];

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	return tr_err_field(m->err, code, m->name, field, "%s", msg);
}

/* Reject keys of obj not in the NULL-terminated list allowed. */
static int
only_keys(struct mctx *m, json_t *obj, const char *field,
    const char *const *allowed)
{
	const char *key;
	json_t *v;
	char path[256];
	int i;

	json_object_foreach(obj, key, v) {
		for (i = 0; allowed[i] != NULL; i++)
			if (strcmp(key, allowed[i]) == 0)
				break;
		if (allowed[i] == NULL) {
			snprintf(path, sizeof(path), "%s%s%s", field,
			    *field ? "." : "", key);
			return ferr(m, TR_EPARSE, path, "unknown key '%s'", key);
		}
	}
	return 0;
}

/* Get an optional string member; required ones must be present and
 * non-empty.  *out is malloc'ed (or NULL when absent). */
static int
get_string(struct mctx *m, json_t *obj, const char *parent, const char *key,
    int required, char **out)
{
	json_t *v = json_object_get(obj, key);
	char path[256], what[64];
	const char *s;
	size_t len;
	long at;
	int multi;

	*out = NULL;
	snprintf(path, sizeof(path), "%s%s%s", parent, *parent ? "." : "", key);
	if (v == NULL || json_is_null(v)) {
		if (required)
			return ferr(m, TR_EPARSE, path,
			    "missing required key '%s'", key);
		return 0;
	}
	if (!json_is_string(v))
		return ferr(m, TR_EPARSE, path, "'%s' must be a string, not %s",
		    key, json_type_name(v));
	s = json_string_value(v);
	len = json_string_length(v);
	if (len > TR_MAX_TEXT)
		return ferr(m, TR_ETOOBIG, path, "'%s' is longer than %d bytes",
		    key, TR_MAX_TEXT);
	if (strlen(s) != len)
		return ferr(m, TR_EPARSE, path, "'%s' contains a NUL byte", key);
	/* Names end up on one line of every export (common/textw.h): only
	 * the fields documented as multi-line may hold a newline or tab. */
	multi = strcmp(path, "product.description") == 0 ||
	    strcmp(key, "notes") == 0;
	if ((at = tr_text_check(s, len, multi ? TR_TEXT_MULTILINE : 0, what,
	    sizeof(what))) >= 0)
		return ferr(m, TR_EPARSE, path, "'%s' contains %s at byte %ld "
		    "(%s)", key, what, at + 1, multi ? "this field may hold "
		    "newlines and tabs, no other control character" :
		    "this field is one line: no newline, tab or other control "
		    "character");
	if (required && len == 0)
		return ferr(m, TR_EPARSE, path, "'%s' must not be empty", key);
	if ((*out = tr_strdup(s)) == NULL)
		return tr_err_set(m->err, TR_ENOMEM, "out of memory");
	return 0;
}

/* Optional number in [min, max]; *out untouched when absent. */
static int
get_number(struct mctx *m, json_t *obj, const char *parent, const char *key,
    double min, double max, double *out)
{
	json_t *v = json_object_get(obj, key);
	char path[256];
	double x;

	snprintf(path, sizeof(path), "%s%s%s", parent, *parent ? "." : "", key);
	if (v == NULL || json_is_null(v))
		return 0;
	if (!json_is_number(v))
		return ferr(m, TR_EPARSE, path, "'%s' must be a number, not %s",
		    key, json_type_name(v));
	x = json_number_value(v);
	if (!tr_isfinite(x) || x < min || x > max)
		return ferr(m, TR_ERANGE, path, "'%s' is %g, outside %g..%g",
		    key, x, min, max);
	*out = x;
	return 0;
}

static int
get_object(struct mctx *m, json_t *obj, const char *key, int required,
    json_t **out)
{
	json_t *v = json_object_get(obj, key);

	*out = NULL;
	if (v == NULL || json_is_null(v)) {
		if (required)
			return ferr(m, TR_EPARSE, key,
			    "missing required key '%s'", key);
		return 0;
	}
	if (!json_is_object(v))
		return ferr(m, TR_EPARSE, key, "'%s' must be an object, not %s",
		    key, json_type_name(v));
	*out = v;
	return 0;
}

/* Slugs: lowercase letters, digits and '-', 1..64, not starting with '-'. */
static int
check_slug(struct mctx *m, const char *field, const char *s)
{
	if (strlen(s) > 64)
		return ferr(m, TR_EPARSE, field, "slug '%.20s...' is longer "
		    "than 64 characters", s);
	if (!tr_slug_valid(s))
		return ferr(m, TR_EPARSE, field, "slug '%s' may hold only a-z, "
		    "0-9 and '-' (not first)", s);
	return 0;
}

static int
check_date(struct mctx *m, const char *field, const char *s)
{
	int i, y, mo, d;
	static const int mdays[] = { 31, 29, 31, 30, 31, 30, 31, 31, 30, 31,
	    30, 31 };

	for (i = 0; i < 10; i++)
		if (s[i] == '\0' || (i == 4 || i == 7 ? s[i] != '-' :
		    (s[i] < '0' || s[i] > '9')))
			break;
	if (i != 10 || s[10] != '\0')
		return ferr(m, TR_EPARSE, field, "date '%s' is not YYYY-MM-DD",
		    s);
	y = (s[0] - '0') * 1000 + (s[1] - '0') * 100 + (s[2] - '0') * 10 +
	    (s[3] - '0');
	mo = (s[5] - '0') * 10 + (s[6] - '0');
	d = (s[8] - '0') * 10 + (s[9] - '0');
	if (y < 1900 || mo < 1 || mo > 12 || d < 1 || d > mdays[mo - 1] ||
	    (mo == 2 && d == 29 && !(y % 4 == 0 && (y % 100 != 0 ||
	    y % 400 == 0))))
		return ferr(m, TR_ERANGE, field, "date '%s' does not exist", s);
	if (strcmp(s, m->today) > 0)
		return ferr(m, TR_ERANGE, field, "date '%s' is in the future",
		    s);
	return 0;
}

static int
read_provenance(struct mctx *m, json_t *obj, const char *parent,
    struct tr_provenance *p)
{
	static const char *const keys[] = { "lab", "instrument", "method",
	    "operator", "measured_on", "sample_id", "sample_size",
	    "illuminated_diameter_mm", "detector_solid_angle_sr",
	    "relative_uncertainty", "detection_limit", "orientation",
	    "notes", NULL };
	char path[256];
	int rc;

	if ((rc = only_keys(m, obj, parent, keys)) < 0 ||
	    (rc = get_string(m, obj, parent, "lab", 0, &p->lab)) < 0 ||
	    (rc = get_string(m, obj, parent, "instrument", 0,
	    &p->instrument)) < 0 ||
	    (rc = get_string(m, obj, parent, "method", 0, &p->method)) < 0 ||
	    (rc = get_string(m, obj, parent, "operator", 0,
	    &p->operator_name)) < 0 ||
	    (rc = get_string(m, obj, parent, "measured_on", 0,
	    &p->measured_on)) < 0 ||
	    (rc = get_string(m, obj, parent, "sample_id", 0,
	    &p->sample_id)) < 0 ||
	    (rc = get_string(m, obj, parent, "sample_size", 0,
	    &p->sample_size)) < 0 ||
	    (rc = get_string(m, obj, parent, "orientation", 0,
	    &p->orientation)) < 0 ||
	    (rc = get_string(m, obj, parent, "notes", 0, &p->notes)) < 0 ||
	    (rc = get_number(m, obj, parent, "illuminated_diameter_mm", 0.1,
	    10000, &p->illuminated_diameter_mm)) < 0 ||
	    (rc = get_number(m, obj, parent, "detector_solid_angle_sr", 1e-12,
	    6.2832, &p->detector_solid_angle_sr)) < 0 ||
	    (rc = get_number(m, obj, parent, "relative_uncertainty", 0, 1,
	    &p->relative_uncertainty)) < 0 ||
	    (rc = get_number(m, obj, parent, "detection_limit", 0, 1e6,
	    &p->detection_limit)) < 0)
		return rc;
	snprintf(path, sizeof(path), "%s.measured_on", parent);
	if (p->measured_on != NULL &&
	    (rc = check_date(m, path, p->measured_on)) < 0)
		return rc;
	return 0;
}

/* Check that rel stays below the manifest's directory and write its
 * canonical form ("." and empty segments dropped) to out. */
static int
normalize_relpath(struct mctx *m, const char *field, const char *rel,
    char *out, size_t outlen)
{
	const char *p = rel;
	size_t o = 0;

	char what[64];
	long at;

	if (*rel == '\0')
		return ferr(m, TR_EPARSE, field, "empty file name");
	if ((at = tr_text_check(rel, strlen(rel), 0, what, sizeof(what))) >= 0)
		return ferr(m, TR_EPARSE, field, "file name contains %s at byte "
		    "%ld", what, at + 1);
	if (*rel == '/')
		return ferr(m, TR_EPARSE, field, "path '%s' must be relative "
		    "to the manifest", rel);
	while (*p != '\0') {
		size_t n = strcspn(p, "/");

		if (n == 2 && p[0] == '.' && p[1] == '.')
			return ferr(m, TR_EPARSE, field, "path '%s' leaves the "
			    "manifest's directory", rel);
		if (n > 0 && !(n == 1 && p[0] == '.')) {
			if (o + n + 2 > outlen)
				return ferr(m, TR_EPARSE, field, "path '%.40s...' "
				    "is too long", rel);
			if (o > 0)
				out[o++] = '/';
			memcpy(out + o, p, n);
			o += n;
		}
		p += n;
		if (*p == '/')
			p++;
	}
	if (o == 0)
		return ferr(m, TR_EPARSE, field, "'%s' names no file", rel);
	out[o] = '\0';
	return 0;
}

/* The path of rel as the user would type it: relative to the current
 * directory, i.e. under the manifest's directory. */
static int
join(struct mctx *m, char *buf, size_t len, const char *rel)
{
	int n = strcmp(m->base, ".") == 0 ? snprintf(buf, len, "%s", rel) :
	    snprintf(buf, len, "%s/%s", m->base, rel);

	if (n < 0 || (size_t)n >= len)
		return tr_err_at(m->err, TR_EPARSE, rel, 0, 0, "path too long");
	return 0;
}

static size_t
join_prefix_len(const struct mctx *m)
{
	return strcmp(m->base, ".") == 0 ? 0 : strlen(m->base) + 1;
}

/* A file reached through a symbolic link must still lie below the
 * manifest's directory. */
static int
check_inside(struct mctx *m, const char *field, const char *full)
{
	char real[PATH_MAX], base[PATH_MAX];
	size_t n;

	if (realpath(full, real) == NULL || realpath(m->base, base) == NULL)
		return 0;		/* tr_file_read reports it */
	n = strlen(base);
	if (strcmp(base, "/") == 0 || (strncmp(real, base, n) == 0 &&
	    real[n] == '/'))
		return 0;
	/* Not where it leads: that would name a file outside. */
	return ferr(m, TR_EPERM, field, "'%s' leads outside the manifest's "
	    "directory", full);
}

/* A pattern is expanded only below the manifest's directory: refused
 * before anything is expanded when one of its components could match
 * ".." (".[.]", ".?", "\.\." as well as ".."; glob(3) matches
 * components as fnmatch(3) with FNM_PERIOD does), and when the
 * directory its literal part names leads outside (a symbolic link).
 * The messages name the pattern, never what it would match. */
static int
pattern_inside(struct mctx *m, const char *field, const char *pat)
{
	char comp[256], full[4096], lit[4096];
	const char *p = pat;
	size_t n, nlit = 0;
	int wild = 0;

	lit[0] = '\0';
	while (*p != '\0') {
		n = strcspn(p, "/");
		if (n >= sizeof(comp) || nlit + n + 2 > sizeof(lit))
			return ferr(m, TR_EPARSE, field, "pattern '%.40s...' is "
			    "too long", pat);
		memcpy(comp, p, n);
		comp[n] = '\0';
		if (n > 0 && fnmatch(comp, "..", FNM_PERIOD) == 0)
			return ferr(m, TR_EPARSE, field, "pattern '%s' could "
			    "match '..': patterns are expanded only inside the "
			    "manifest's directory", pat);
		if (n > 0 && strpbrk(comp, "*?[\\") != NULL)
			wild = 1;
		p += n;
		if (*p == '/')
			p++;
		/* The directories before the first wildcard, and not the
		 * last component (the files themselves). */
		if (!wild && n > 0 && *p != '\0') {
			if (nlit > 0)
				lit[nlit++] = '/';
			memcpy(lit + nlit, comp, n);
			nlit += n;
			lit[nlit] = '\0';
		}
	}
	if (nlit == 0)
		return 0;
	if (join(m, full, sizeof(full), lit) < 0)
		return -1;
	if (check_inside(m, field, full) < 0)
		return ferr(m, TR_EPERM, field, "pattern '%s' leads outside the "
		    "manifest's directory", pat);
	return 0;
}

/* Read the file at rel (relative to the manifest) into a new raw entry;
 * *index gets its place in sub->raw.  Its hash is left to the caller
 * unless hash is nonzero. */
static int
add_raw_at(struct mctx *m, const char *field, const char *rel,
    size_t *index, int hash)
{
	struct tr_submission *s = m->sub;
	struct tr_buf b = TR_BUF_INIT;
	char full[4096];
	size_t i;
	int rc;

	for (i = 0; i < s->n_raw; i++)
		if (strcmp(s->raw[i].path, rel) == 0)
			return ferr(m, TR_EPARSE, field, "file '%s' is named "
			    "twice", rel);
	if (s->n_raw >= TR_MAX_FILES)
		return ferr(m, TR_ETOOBIG, field, "more than %d files",
		    TR_MAX_FILES);
	if ((rc = join(m, full, sizeof(full), rel)) < 0 ||
	    (rc = check_inside(m, field, full)) < 0)
		return rc;
	if ((rc = tr_file_read(full, TR_MAX_FILE_BYTES, &b, m->err)) < 0) {
		size_t k = strlen(m->err->msg);

		snprintf(m->err->msg + k, sizeof(m->err->msg) - k,
		    " (named by %s)", field);
		return rc;
	}
	if (m->total_bytes + b.len > MAX_TOTAL_BYTES) {
		tr_buf_release(&b);
		return ferr(m, TR_ETOOBIG, field, "submission is larger than "
		    "%lu bytes", MAX_TOTAL_BYTES);
	}
	if (s->n_raw == m->cap_raw) {
		size_t ncap = m->cap_raw ? 2 * m->cap_raw : 16;
		void *p = realloc(s->raw, ncap * sizeof(*s->raw));

		if (p == NULL) {
			tr_buf_release(&b);
			return tr_err_set(m->err, TR_ENOMEM, "out of memory");
		}
		s->raw = p;
		m->cap_raw = ncap;
	}
	m->total_bytes += b.len;
	s->raw[s->n_raw].path = tr_strdup(rel);
	s->raw[s->n_raw].data = b.data;
	s->raw[s->n_raw].size = b.len;
	if (hash)
		tr_sha256_hex(b.data, b.len, s->raw[s->n_raw].sha256);
	if (s->raw[s->n_raw].path == NULL) {
		tr_buf_release(&b);
		return tr_err_set(m->err, TR_ENOMEM, "out of memory");
	}
	*index = s->n_raw++;
	return 0;
}

static int
add_raw(struct mctx *m, const char *field, const char *rel, size_t *index)
{
	return add_raw_at(m, field, rel, index, 1);
}

/* Expand the "file" or "files" member of a measurement into relative
 * paths (globs sorted), calling fn for each.  A pattern matching nothing
 * is an error. */
typedef int (*file_fn)(struct mctx *m, const char *field, const char *rel,
    void *arg);

static int
each_file(struct mctx *m, json_t *meas, const char *parent, int allow_many,
    file_fn fn, void *arg)
{
	json_t *one = json_object_get(meas, "file");
	json_t *many = json_object_get(meas, "files");
	char field[256], full[4096], rel[4096];
	size_t i, k, blen = join_prefix_len(m);
	int rc;

	if (one != NULL && many != NULL)
		return ferr(m, TR_EPARSE, parent, "give 'file' or 'files', "
		    "not both");
	if (one == NULL && many == NULL)
		return ferr(m, TR_EPARSE, parent, "missing required key "
		    "'file'%s", allow_many ? " or 'files'" : "");
	if (one != NULL) {
		snprintf(field, sizeof(field), "%s.file", parent);
		if (!json_is_string(one))
			return ferr(m, TR_EPARSE, field, "'file' must be a "
			    "string, not %s", json_type_name(one));
		if ((rc = normalize_relpath(m, field, json_string_value(one),
		    rel, sizeof(rel))) < 0)
			return rc;
		return fn(m, field, rel, arg);
	}
	snprintf(field, sizeof(field), "%s.files", parent);
	if (!allow_many)
		return ferr(m, TR_EPARSE, field, "this kind takes one 'file'");
	if (!json_is_array(many) || json_array_size(many) == 0)
		return ferr(m, TR_EPARSE, field, "'files' must be a non-empty "
		    "array of file names or patterns");
	for (i = 0; i < json_array_size(many); i++) {
		json_t *pat = json_array_get(many, i);
		glob_t g;

		snprintf(field, sizeof(field), "%s.files[%zu]", parent, i);
		if (!json_is_string(pat))
			return ferr(m, TR_EPARSE, field, "file pattern must be "
			    "a string, not %s", json_type_name(pat));
		if ((rc = normalize_relpath(m, field, json_string_value(pat),
		    rel, sizeof(rel))) < 0 ||
		    (rc = pattern_inside(m, field, rel)) < 0 ||
		    (rc = join(m, full, sizeof(full), rel)) < 0)
			return rc;
		memset(&g, 0, sizeof(g));
		if (glob(full, GLOB_ERR, NULL, &g) != 0 || g.gl_pathc == 0) {
			globfree(&g);
			return ferr(m, TR_ENOTFOUND, field, "no file matches "
			    "'%s'", json_string_value(pat));
		}
		/* Every match must lie inside, else the pattern is refused
		 * without naming the match (a symbolic link to outside). */
		for (k = 0, rc = 0; k < g.gl_pathc && rc == 0; k++) {
			struct tr_err quiet = TR_ERR_INIT;
			struct tr_err *keep = m->err;

			m->err = &quiet;
			rc = normalize_relpath(m, field, g.gl_pathv[k] + blen,
			    rel, sizeof(rel));
			if (rc == 0)
				rc = check_inside(m, field, g.gl_pathv[k]);
			m->err = keep;
			if (rc < 0)
				rc = ferr(m, TR_EPERM, field, "pattern '%s' leads "
				    "outside the manifest's directory",
				    json_string_value(pat));
			else
				rc = fn(m, field, rel, arg);
		}
		globfree(&g);
		if (rc < 0)
			return rc;
	}
	return 0;
}

/* Display name of a raw file: the path as the user would type it. */
static void
display(struct mctx *m, const char *rel, char *buf, size_t len)
{
	if (join(m, buf, len, rel) < 0)
		snprintf(buf, len, "%s", rel);
}

static int
append_note(char **dst, const char *what)
{
	size_t a = *dst ? strlen(*dst) : 0, b = strlen(what);
	char *p;

	if (*dst != NULL && strstr(*dst, what) != NULL)
		return 0;
	if (a + b + 3 > TR_MAX_TEXT)
		return 0;
	if ((p = realloc(*dst, a + b + 3)) == NULL)
		return TR_ENOMEM;
	if (a > 0)
		memcpy(p + a, "; ", 2), a += 2;
	memcpy(p + a, what, b + 1);
	*dst = p;
	return 0;
}

/* Room in set->inc for one more incidence after the n taken (those
 * stored and those read but not yet parsed). */
static int
grow_incidences(struct mctx *m, struct tr_gonio_set *set, size_t n,
    size_t *cap)
{
	void *p;

	if (n < *cap)
		return 0;
	if (n >= TR_MAX_INCIDENCES)
		return tr_err_set(m->err, TR_ETOOBIG, "more than %d incidences "
		    "in one measurement set", TR_MAX_INCIDENCES);
	*cap = *cap ? 2 * *cap : 16;
	if ((p = realloc(set->inc, *cap * sizeof(*set->inc))) == NULL)
		return tr_err_set(m->err, TR_ENOMEM, "out of memory");
	set->inc = p;
	return 0;
}

static int
check_distinct_incidence(struct mctx *m, const struct tr_gonio_set *set,
    size_t from, const char *shown)
{
	size_t i, j;

	for (i = from; i < set->n_inc; i++)
		for (j = 0; j < i; j++) {
			const struct tr_incidence *a = &set->inc[i];
			const struct tr_incidence *b = &set->inc[j];
			double dphi = a->phi_in_deg - b->phi_in_deg;

			if (a->theta_in_deg < 1e-9 && b->theta_in_deg < 1e-9)
				dphi = 0;
			if (a->theta_in_deg - b->theta_in_deg > -1e-9 &&
			    a->theta_in_deg - b->theta_in_deg < 1e-9 &&
			    dphi > -1e-9 && dphi < 1e-9)
				return tr_err_at(m->err, TR_EPARSE, shown, 0, 0,
				    "incidence (%g, %g) is also in '%s'",
				    a->theta_in_deg, a->phi_in_deg,
				    b->source ? b->source : "this file");
		}
	return 0;
}

/* PAB-Opto files are read in order by the manifest's thread; each file
 * read is hashed and parsed by whichever of two threads is free (a
 * helper started with the measurement's first file: tr_ingest_pabopto
 * and the hash read the file's bytes and write only the job's own
 * incidence, hash and error), and the results are stored in the files'
 * order once PAB_BATCH files are read or the measurement's files are
 * all read.  The first error in the files' order is the one reported,
 * as when each file was read, parsed and stored before the next was
 * read; incidences parsed after it are dropped.  The same values in the
 * same order, and the same messages. */
#define PAB_BATCH	32

struct pab_job {
	size_t			 ix;		/* its raw file, sub->raw[ix] */
	const unsigned char	*data;		/* sub->raw[ix].data */
	size_t			 size;
	char			 shown[4096];	/* its name in messages */
	char			 sha256[TR_SHA256_HEX];
	struct tr_incidence	 inc;
	struct tr_pab_info	 info;
	struct tr_err		 err;
	int			 rc;
};

struct gonio_arg {
	struct tr_gonio_set	*set;
	size_t			 cap;
	/* PAB-Opto: jobs[0..n_jobs) read; the helper and pab_flush take
	 * them in turn (next) under lock once published (n_ready). */
	struct pab_job		*jobs;
	size_t			 n_jobs;
	pthread_mutex_t		 lock;
	pthread_cond_t		 more;
	size_t			 n_ready, next;
	int			 all_read;	/* no more jobs in this batch */
	int			 helper;	/* started, not yet joined */
	pthread_t		 th;
};

/* Hash and parse jobs until none is left to take (and, with wait, none
 * is still to come). */
static void
pab_take(struct gonio_arg *ga, int wait)
{
	for (;;) {
		struct pab_job *j;

		pthread_mutex_lock(&ga->lock);
		while (wait && ga->next == ga->n_ready && !ga->all_read)
			pthread_cond_wait(&ga->more, &ga->lock);
		if (ga->next == ga->n_ready) {
			pthread_mutex_unlock(&ga->lock);
			return;
		}
		j = &ga->jobs[ga->next++];
		pthread_mutex_unlock(&ga->lock);
		tr_sha256_hex(j->data, j->size, j->sha256);
		memset(&j->inc, 0, sizeof(j->inc));
		memset(&j->info, 0, sizeof(j->info));
		j->err = (struct tr_err)TR_ERR_INIT;
		j->rc = tr_ingest_pabopto(j->shown, j->data, j->size,
		    ga->set->kind, ga->set->side, &j->inc, &j->info, &j->err);
	}
}

static void *
pab_helper(void *arg)
{
	pab_take(arg, 1);
	return NULL;
}

/* Hash and parse the files read so far and store their incidences in
 * order.  Returns 0, or the first error in the files' order (in m->err;
 * an error already there stays when these files are all well). */
static int
pab_flush(struct mctx *m, struct gonio_arg *ga)
{
	struct tr_gonio_set *set = ga->set;
	char note[512];
	size_t i;
	int rc = 0;

	pthread_mutex_lock(&ga->lock);
	ga->all_read = 1;
	pthread_cond_broadcast(&ga->more);
	pthread_mutex_unlock(&ga->lock);
	pab_take(ga, 0);
	if (ga->helper) {
		pthread_join(ga->th, NULL);
		ga->helper = 0;
	}
	for (i = 0; i < ga->n_jobs; i++) {
		struct pab_job *j = &ga->jobs[i];
		struct tr_incidence *inc;

		if (rc < 0 || j->rc < 0) {
			if (rc == 0) {
				*m->err = j->err;
				rc = j->rc;
			}
			tr_incidence_release(&j->inc);
			continue;
		}
		memcpy(m->sub->raw[j->ix].sha256, j->sha256, TR_SHA256_HEX);
		inc = &set->inc[set->n_inc];
		*inc = j->inc;
		set->n_inc++;
		if ((inc->source = tr_strdup(m->sub->raw[j->ix].path)) == NULL)
			rc = tr_err_set(m->err, TR_ENOMEM, "out of memory");
		else if ((rc = check_distinct_incidence(m, set,
		    set->n_inc - 1, j->shown)) < 0)
			;
		else {
			snprintf(note, sizeof(note), "pab-opto files: %s "
			    "values, #upphi %g, light on the file's %s side",
			    j->info.is_dsf ? "DSF" : "BSDF", j->info.upphi_deg,
			    j->info.file_theta_in_back ? "back" : "front");
			if (append_note(&set->prov.orientation, note) < 0)
				rc = tr_err_set(m->err, TR_ENOMEM,
				    "out of memory");
		}
	}
	ga->n_jobs = ga->n_ready = ga->next = 0;
	ga->all_read = 0;
	return rc;
}

/* Read one PAB-Opto file (its hash comes with its parse) and hand it to
 * the threads; pab_flush stores it, when PAB_BATCH files are waiting or
 * the measurement's files are all read (the caller of each_file
 * flushes, after an error too). */
static int
add_pab_file(struct mctx *m, const char *field, const char *rel, void *arg)
{
	struct gonio_arg *ga = arg;
	struct pab_job *j;
	size_t ix;
	int rc;

	if ((rc = add_raw_at(m, field, rel, &ix, 0)) < 0 ||
	    (rc = grow_incidences(m, ga->set, ga->set->n_inc + ga->n_jobs,
	    &ga->cap)) < 0)
		return rc;
	j = &ga->jobs[ga->n_jobs++];
	j->ix = ix;
	j->data = m->sub->raw[ix].data;
	j->size = m->sub->raw[ix].size;
	display(m, rel, j->shown, sizeof(j->shown));
	pthread_mutex_lock(&ga->lock);
	ga->n_ready = ga->n_jobs;
	pthread_cond_signal(&ga->more);
	pthread_mutex_unlock(&ga->lock);
	if (!ga->helper)
		ga->helper = pthread_create(&ga->th, NULL, pab_helper, ga) == 0;
	return ga->n_jobs == PAB_BATCH ? pab_flush(m, ga) : 0;
}

static int
add_sector_file(struct mctx *m, const char *field, const char *rel,
    void *arg)
{
	struct gonio_arg *ga = arg;
	struct tr_gonio_set *set = ga->set;
	char shown[4096];
	size_t ix, first = set->n_inc, i;
	int rc;

	if ((rc = add_raw(m, field, rel, &ix)) < 0)
		return rc;
	display(m, rel, shown, sizeof(shown));
	if ((rc = tr_ingest_sector_grid(shown, m->sub->raw[ix].data,
	    m->sub->raw[ix].size, set->kind, set, m->err)) < 0)
		return rc;
	ga->cap = set->n_inc;
	for (i = first; i < set->n_inc; i++)
		if ((set->inc[i].source = tr_strdup(rel)) == NULL)
			return tr_err_set(m->err, TR_ENOMEM, "out of memory");
	return check_distinct_incidence(m, set, first, shown);
}

static int
add_sphere_file(struct mctx *m, const char *field, const char *rel,
    void *arg)
{
	struct tr_sphere_curve *c = arg;
	char shown[4096];
	size_t ix;
	int rc;

	if ((rc = add_raw(m, field, rel, &ix)) < 0)
		return rc;
	display(m, rel, shown, sizeof(shown));
	if ((rc = tr_ingest_sphere_csv(shown, m->sub->raw[ix].data,
	    m->sub->raw[ix].size, c->prov.relative_uncertainty, c,
	    m->err)) < 0)
		return rc;
	if ((c->source = tr_strdup(rel)) == NULL)
		return tr_err_set(m->err, TR_ENOMEM, "out of memory");
	return 0;
}

/* Format "bsdf-xml" (kind "bsdf"): one file, every transmission and
 * reflection matrix of one wavelength band, one set per direction present
 * (up to 4); each set gets the measurement's provenance plus what the
 * file said. */
struct bsdf_arg {
	const char	*wavelength;
	json_t		*prov;
	const char	*prov_field;
};

static int
add_bsdf_file(struct mctx *m, const char *field, const char *rel, void *arg)
{
	struct bsdf_arg *ba = arg;
	struct tr_submission *s = m->sub;
	struct tr_gonio_set *sets = NULL, *set;
	struct tr_bsdf_doc doc, *nd;
	char shown[4096], *note;
	size_t ix, n = 0, i, k;
	int rc;

	if ((rc = add_raw(m, field, rel, &ix)) < 0)
		return rc;
	display(m, rel, shown, sizeof(shown));
	if ((rc = tr_ingest_bsdf_xml_doc(shown, s->raw[ix].data,
	    s->raw[ix].size, ba->wavelength, &sets, &n, &doc, m->err)) < 0)
		return rc;
	/* The file as it came in, for the lossless export. */
	if ((nd = realloc(s->docs, (s->n_docs + 1) * sizeof(*nd))) == NULL ||
	    (doc.source = tr_strdup(rel)) == NULL) {
		if (nd != NULL)
			s->docs = nd;
		tr_bsdf_doc_release(&doc);
		rc = tr_err_set(m->err, TR_ENOMEM, "out of memory");
		goto done;
	}
	s->docs = nd;
	s->docs[s->n_docs++] = doc;
	if (s->n_sets + n > TR_MAX_SETS) {
		rc = ferr(m, TR_ETOOBIG, field, "more than %d measurement sets "
		    "in the submission", TR_MAX_SETS);
		goto done;
	}
	for (i = 0; i < n && rc == 0; i++) {
		set = &s->sets[s->n_sets++];
		*set = sets[i];
		memset(&sets[i], 0, sizeof(sets[i]));
		tr_provenance_init(&sets[i].prov);
		note = set->prov.orientation;
		tr_provenance_init(&set->prov);
		if ((rc = read_provenance(m, ba->prov, ba->prov_field,
		    &set->prov)) == 0 && append_note(&set->prov.orientation,
		    note) < 0)
			rc = tr_err_set(m->err, TR_ENOMEM, "out of memory");
		free(note);
		for (k = 0; k < set->n_inc && rc == 0; k++)
			if ((set->inc[k].source = tr_strdup(rel)) == NULL)
				rc = tr_err_set(m->err, TR_ENOMEM,
				    "out of memory");
	}
done:
	for (i = 0; i < n; i++)
		tr_gonio_set_release(&sets[i]);
	free(sets);
	return rc;
}

/* A band name as BSDF XML files write them: "Visible", "Solar", "CIE-u",
 * "550". */
static int
band_name(const char *s)
{
	size_t i;

	for (i = 0; s[i] != '\0'; i++)
		if (!((s[i] >= 'A' && s[i] <= 'Z') || (s[i] >= 'a' &&
		    s[i] <= 'z') || (s[i] >= '0' && s[i] <= '9') ||
		    s[i] == '-' || s[i] == '.' || s[i] == '_') || i >= 32)
			return 0;
	return i > 0;
}

static int
read_bsdf_measurement(struct mctx *m, json_t *meas, const char *parent,
    json_t *prov, const char *kind, const char *format, const char *side,
    const char *wavelength)
{
	struct bsdf_arg ba;
	char field[96], pfield[96];

	if (strcmp(kind, "bsdf") != 0) {
		snprintf(field, sizeof(field), "%s.kind", parent);
		return ferr(m, TR_EPARSE, field, "format 'bsdf-xml' takes kind "
		    "'bsdf' (every matrix of the file), not '%s'", kind);
	}
	if (strcmp(format, "bsdf-xml") != 0) {
		snprintf(field, sizeof(field), "%s.format", parent);
		return ferr(m, TR_EPARSE, field, "unknown format '%s' for bsdf "
		    "data (bsdf-xml)", format);
	}
	if (side != NULL) {
		snprintf(field, sizeof(field), "%s.side", parent);
		return ferr(m, TR_EPARSE, field, "'side' does not apply to kind "
		    "'bsdf': the file's directions give each matrix its side");
	}
	if (wavelength != NULL && !band_name(wavelength)) {
		snprintf(field, sizeof(field), "%s.wavelength", parent);
		return ferr(m, TR_EPARSE, field, "wavelength '%.64s' is not a "
		    "band name (Visible, Solar, NIR, CIE-u, 550: letters, "
		    "digits, '-', '.', at most 32)", wavelength);
	}
	snprintf(pfield, sizeof(pfield), "%s.provenance", parent);
	ba.wavelength = wavelength;	/* NULL: Visible, else Solar, ... */
	ba.prov = prov;
	ba.prov_field = pfield;
	return each_file(m, meas, parent, 0, add_bsdf_file, &ba);
}

/* Format "luminance-image": fisheye luminance images, one per incidence,
 * averaged into the sector grid of "sectors" (ingest/lumimg.c).  The
 * images and masks are raw files; a mask may serve several images. */
static int
req_number(struct mctx *m, json_t *obj, const char *parent, const char *key,
    double min, double max, double *out)
{
	char path[256];

	if (json_object_get(obj, key) == NULL) {
		snprintf(path, sizeof(path), "%s.%s", parent, key);
		return ferr(m, TR_EPARSE, path, "missing required key '%s'",
		    key);
	}
	return get_number(m, obj, parent, key, min, max, out);
}

/* obj.key as an object (required). */
static int
sub_object(struct mctx *m, json_t *obj, const char *parent, const char *key,
    json_t **out)
{
	char path[256];

	snprintf(path, sizeof(path), "%s.%s", parent, key);
	*out = json_object_get(obj, key);
	if (*out == NULL)
		return ferr(m, TR_EPARSE, path, "missing required key '%s'",
		    key);
	if (!json_is_object(*out))
		return ferr(m, TR_EPARSE, path, "'%s' must be an object, not %s",
		    key, json_type_name(*out));
	return 0;
}

static int
read_projection(struct mctx *m, json_t *img, const char *parent,
    struct tr_lumimg_geom *g)
{
	static const char *const keys[] = { "type", "centre_x_px",
	    "centre_y_px", "radius_px", "phi0_deg", "mirror", NULL };
	char path[256], fpath[300];
	char *type = NULL;
	json_t *pj, *mir;
	int rc;

	snprintf(path, sizeof(path), "%s.projection", parent);
	memset(g, 0, sizeof(*g));
	if ((rc = sub_object(m, img, parent, "projection", &pj)) < 0 ||
	    (rc = only_keys(m, pj, path, keys)) < 0 ||
	    (rc = get_string(m, pj, path, "type", 1, &type)) < 0)
		return rc;
	snprintf(fpath, sizeof(fpath), "%s.type", path);
	if (strcmp(type, "equidistant") == 0)
		g->projection = TR_FISHEYE_EQUIDISTANT;
	else if (strcmp(type, "equisolid") == 0)
		g->projection = TR_FISHEYE_EQUISOLID;
	else
		rc = ferr(m, TR_EPARSE, fpath, "unknown projection '%s' "
		    "(equidistant, equisolid)", type);
	free(type);
	if (rc < 0 ||
	    (rc = req_number(m, pj, path, "centre_x_px", 0, TR_IMAGE_MAX_SIDE,
	    &g->centre_x_px)) < 0 ||
	    (rc = req_number(m, pj, path, "centre_y_px", 0, TR_IMAGE_MAX_SIDE,
	    &g->centre_y_px)) < 0 ||
	    (rc = req_number(m, pj, path, "radius_px", TR_LUMIMG_MIN_RADIUS_PX,
	    TR_IMAGE_MAX_SIDE, &g->radius_px)) < 0 ||
	    (rc = req_number(m, pj, path, "phi0_deg", 0, 360,
	    &g->phi0_deg)) < 0)
		return rc;
	mir = json_object_get(pj, "mirror");
	snprintf(fpath, sizeof(fpath), "%s.mirror", path);
	if (mir != NULL && !json_is_boolean(mir))
		return ferr(m, TR_EPARSE, fpath, "'mirror' must be true or "
		    "false, not %s", json_type_name(mir));
	g->mirror = mir != NULL && json_is_true(mir);
	return 0;
}

/* The raw entry of rel: the existing one (a shared mask) or a new one. */
static int
raw_once(struct mctx *m, const char *field, const char *rel, size_t *ix)
{
	size_t i;

	for (i = 0; i < m->sub->n_raw; i++)
		if (strcmp(m->sub->raw[i].path, rel) == 0) {
			*ix = i;
			return 0;
		}
	return add_raw(m, field, rel, ix);
}

static int
read_image(struct mctx *m, json_t *img, const char *parent,
    const struct tr_lumimg_grid *grid, struct gonio_arg *ga)
{
	static const char *const keys[] = { "file", "mask", "theta_in_deg",
	    "phi_in_deg", "illuminance_lux", "luminance_scale", "projection",
	    NULL };
	struct tr_gonio_set *set = ga->set;
	struct tr_lumimg im;
	struct tr_incidence *inc;
	char field[300], rel[4096], mrel[4096], shown[4096], mshown[4096];
	char *file = NULL, *mask = NULL;
	size_t ix, mix = 0;
	int rc;

	memset(&im, 0, sizeof(im));
	im.luminance_scale = 1;
	if (!json_is_object(img))
		return ferr(m, TR_EPARSE, parent, "each image must be an object, "
		    "not %s", json_type_name(img));
	if ((rc = only_keys(m, img, parent, keys)) < 0 ||
	    (rc = get_string(m, img, parent, "file", 1, &file)) < 0 ||
	    (rc = get_string(m, img, parent, "mask", 0, &mask)) < 0 ||
	    (rc = req_number(m, img, parent, "theta_in_deg", 0, 90,
	    &im.theta_in_deg)) < 0 ||
	    (rc = req_number(m, img, parent, "phi_in_deg", 0, 360,
	    &im.phi_in_deg)) < 0 ||
	    (rc = req_number(m, img, parent, "illuminance_lux", 0, 1e6,
	    &im.illuminance_lux)) < 0 ||
	    (rc = get_number(m, img, parent, "luminance_scale", 0, 1e6,
	    &im.luminance_scale)) < 0 ||
	    (rc = read_projection(m, img, parent, &im.geom)) < 0)
		goto done;
	snprintf(field, sizeof(field), "%s.theta_in_deg", parent);
	if (im.theta_in_deg >= 90) {
		rc = ferr(m, TR_ERANGE, field, "'theta_in_deg' must be below 90");
		goto done;
	}
	snprintf(field, sizeof(field), "%s.phi_in_deg", parent);
	if (im.phi_in_deg >= 360) {
		rc = ferr(m, TR_ERANGE, field, "'phi_in_deg' must be below 360");
		goto done;
	}
	snprintf(field, sizeof(field), "%s.illuminance_lux", parent);
	if (!(im.illuminance_lux > 0)) {
		rc = ferr(m, TR_ERANGE, field, "'illuminance_lux' must be above "
		    "0");
		goto done;
	}
	snprintf(field, sizeof(field), "%s.luminance_scale", parent);
	if (!(im.luminance_scale > 0)) {
		rc = ferr(m, TR_ERANGE, field, "'luminance_scale' must be above "
		    "0");
		goto done;
	}
	snprintf(field, sizeof(field), "%s.file", parent);
	if ((rc = normalize_relpath(m, field, file, rel, sizeof(rel))) < 0 ||
	    (rc = add_raw(m, field, rel, &ix)) < 0)
		goto done;
	if (mask != NULL) {
		snprintf(field, sizeof(field), "%s.mask", parent);
		if ((rc = normalize_relpath(m, field, mask, mrel,
		    sizeof(mrel))) < 0 ||
		    (rc = raw_once(m, field, mrel, &mix)) < 0)
			goto done;
		display(m, mrel, mshown, sizeof(mshown));
		im.mask_name = mshown;
		im.mask = m->sub->raw[mix].data;
		im.mask_len = m->sub->raw[mix].size;
	}
	display(m, rel, shown, sizeof(shown));
	im.name = shown;
	im.data = m->sub->raw[ix].data;
	im.len = m->sub->raw[ix].size;
	if ((rc = grow_incidences(m, set, set->n_inc, &ga->cap)) < 0)
		goto done;
	inc = &set->inc[set->n_inc];
	if ((rc = tr_ingest_lumimg(&im, grid, inc, NULL, m->err)) < 0)
		goto done;
	set->n_inc++;
	if ((inc->source = tr_strdup(rel)) == NULL) {
		rc = tr_err_set(m->err, TR_ENOMEM, "out of memory");
		goto done;
	}
	rc = check_distinct_incidence(m, set, set->n_inc - 1, shown);
done:
	free(file);
	free(mask);
	return rc;
}

static int
read_lumimg_measurement(struct mctx *m, json_t *meas, const char *parent,
    struct tr_gonio_set *set)
{
	static const char *const gkeys[] = { "altitude_step_deg",
	    "azimuth_step_deg", NULL };
	struct tr_lumimg_grid grid;
	struct gonio_arg ga;
	json_t *sj, *imgs;
	char path[256], field[300], note[256];
	size_t i, n;
	long k;
	int rc;

	snprintf(path, sizeof(path), "%s.sectors", parent);
	if (json_object_get(meas, "file") != NULL ||
	    json_object_get(meas, "files") != NULL)
		return ferr(m, TR_EPARSE, parent, "format 'luminance-image' "
		    "names its files in 'images', not 'file' or 'files'");
	if ((rc = sub_object(m, meas, parent, "sectors", &sj)) < 0 ||
	    (rc = only_keys(m, sj, path, gkeys)) < 0 ||
	    (rc = req_number(m, sj, path, "altitude_step_deg", 1, 90,
	    &grid.altitude_step_deg)) < 0 ||
	    (rc = req_number(m, sj, path, "azimuth_step_deg", 1, 360,
	    &grid.azimuth_step_deg)) < 0)
		return rc;
	k = lround(90 / grid.altitude_step_deg);
	snprintf(field, sizeof(field), "%s.altitude_step_deg", path);
	if (fabs(k * grid.altitude_step_deg - 90) > 1e-9)
		return ferr(m, TR_ERANGE, field, "'altitude_step_deg' %g does "
		    "not divide 90", grid.altitude_step_deg);
	k = lround(360 / grid.azimuth_step_deg);
	snprintf(field, sizeof(field), "%s.azimuth_step_deg", path);
	if (fabs(k * grid.azimuth_step_deg - 360) > 1e-9)
		return ferr(m, TR_ERANGE, field, "'azimuth_step_deg' %g does "
		    "not divide 360", grid.azimuth_step_deg);
	snprintf(path, sizeof(path), "%s.images", parent);
	imgs = json_object_get(meas, "images");
	if (imgs == NULL)
		return ferr(m, TR_EPARSE, path, "missing required key "
		    "'images'");
	if (!json_is_array(imgs) || (n = json_array_size(imgs)) == 0)
		return ferr(m, TR_EPARSE, path, "'images' must be a non-empty "
		    "array");
	if (n > TR_MAX_INCIDENCES)
		return ferr(m, TR_ETOOBIG, path, "more than %d images",
		    TR_MAX_INCIDENCES);
	memset(&ga, 0, sizeof(ga));
	ga.set = set;
	for (i = 0; i < n; i++) {
		snprintf(path, sizeof(path), "%s.images[%zu]", parent, i);
		if ((rc = read_image(m, json_array_get(imgs, i), path, &grid,
		    &ga)) < 0)
			return rc;
	}
	snprintf(note, sizeof(note), "luminance images: averaged on a %g x %g "
	    "degree sector grid", grid.altitude_step_deg,
	    grid.azimuth_step_deg);
	if (append_note(&set->prov.orientation, note) < 0)
		return tr_err_set(m->err, TR_ENOMEM, "out of memory");
	return 0;
}

static int
read_measurement(struct mctx *m, json_t *meas, size_t idx)
{
	static const char *const keys[] = { "kind", "side", "format", "file",
	    "files", "provenance", "wavelength", "sectors", "images", NULL };
	struct tr_submission *s = m->sub;
	char parent[64], field[96], *kind = NULL, *side = NULL,
	    *format = NULL, *wavelength = NULL;
	json_t *prov;
	enum tr_side sd = TR_SIDE_FRONT;
	int rc, sphere;

	snprintf(parent, sizeof(parent), "measurements[%zu]", idx);
	if (!json_is_object(meas))
		return ferr(m, TR_EPARSE, parent, "each measurement must be an "
		    "object, not %s", json_type_name(meas));
	if ((rc = only_keys(m, meas, parent, keys)) < 0 ||
	    (rc = get_string(m, meas, parent, "kind", 1, &kind)) < 0 ||
	    (rc = get_string(m, meas, parent, "side", 0, &side)) < 0 ||
	    (rc = get_string(m, meas, parent, "format", 1, &format)) < 0 ||
	    (rc = get_string(m, meas, parent, "wavelength", 0,
	    &wavelength)) < 0)
		goto done;
	snprintf(field, sizeof(field), "%s.side", parent);
	if (side != NULL && tr_side_parse(side, &sd) < 0) {
		rc = ferr(m, TR_EPARSE, field, "unknown side '%s' (front, "
		    "back)", side);
		goto done;
	}
	snprintf(field, sizeof(field), "%s.provenance", parent);
	prov = json_object_get(meas, "provenance");
	if (prov == NULL || !json_is_object(prov)) {
		rc = ferr(m, TR_EPARSE, field, prov ? "'provenance' must be an "
		    "object" : "missing required key 'provenance'");
		goto done;
	}
	sphere = strcmp(kind, "sphere-transmittance") == 0 ||
	    strcmp(kind, "sphere-reflectance") == 0;
	if (strcmp(kind, "bsdf") == 0 || strcmp(format, "bsdf-xml") == 0) {
		rc = read_bsdf_measurement(m, meas, parent, prov, kind, format,
		    side, wavelength);
		goto done;
	}
	if (wavelength != NULL) {
		snprintf(field, sizeof(field), "%s.wavelength", parent);
		rc = ferr(m, TR_EPARSE, field, "'wavelength' applies only to "
		    "format 'bsdf-xml'");
		goto done;
	}
	if (strcmp(format, "luminance-image") != 0 &&
	    (json_object_get(meas, "sectors") != NULL ||
	    json_object_get(meas, "images") != NULL)) {
		snprintf(field, sizeof(field), "%s.%s", parent,
		    json_object_get(meas, "images") ? "images" : "sectors");
		rc = ferr(m, TR_EPARSE, field, "'%s' applies only to format "
		    "'luminance-image'", json_object_get(meas, "images") ?
		    "images" : "sectors");
		goto done;
	}
	snprintf(field, sizeof(field), "%s.format", parent);
	if (sphere) {
		struct tr_sphere_curve *c;

		if (strcmp(format, "csv") != 0) {
			rc = ferr(m, TR_EPARSE, field, "unknown format '%s' for "
			    "a sphere curve (csv)", format);
			goto done;
		}
		c = &s->curves[s->n_curves++];
		memset(c, 0, sizeof(*c));
		tr_provenance_init(&c->prov);
		c->side = sd;
		c->format = format;
		format = NULL;
		snprintf(field, sizeof(field), "%s.provenance", parent);
		if ((rc = read_provenance(m, prov, field, &c->prov)) < 0 ||
		    (rc = each_file(m, meas, parent, 0, add_sphere_file,
		    c)) < 0)
			goto done;
		c->quantity = kind[7] == 't' ? TR_Q_TRANSMITTANCE :
		    TR_Q_REFLECTANCE;
	} else {
		struct tr_gonio_set *set;
		struct gonio_arg ga;
		file_fn fn;
		enum tr_kind k;

		if (tr_kind_parse(kind, &k) < 0) {
			snprintf(field, sizeof(field), "%s.kind", parent);
			rc = ferr(m, TR_EPARSE, field, "unknown kind '%s' (btdf, "
			    "brdf, bsdf, sphere-transmittance, "
			    "sphere-reflectance)", kind);
			goto done;
		}
		if (strcmp(format, "pab-opto") == 0)
			fn = add_pab_file;
		else if (strcmp(format, "sector-grid") == 0 ||
		    strcmp(format, "luminance-image") == 0)
			fn = add_sector_file;
		else {
			rc = ferr(m, TR_EPARSE, field, "unknown format '%s' for "
			    "%s data (pab-opto, sector-grid, luminance-image)",
			    format, kind);
			goto done;
		}
		if (s->n_sets >= TR_MAX_SETS) {
			rc = ferr(m, TR_ETOOBIG, parent, "more than %d "
			    "measurement sets in the submission", TR_MAX_SETS);
			goto done;
		}
		set = &s->sets[s->n_sets++];
		memset(set, 0, sizeof(*set));
		tr_provenance_init(&set->prov);
		set->kind = k;
		set->side = sd;
		set->layout = fn == add_pab_file ? TR_LAYOUT_POINTS :
		    TR_LAYOUT_SECTORS;
		set->format = format;
		format = NULL;
		snprintf(field, sizeof(field), "%s.provenance", parent);
		if ((rc = read_provenance(m, prov, field, &set->prov)) < 0)
			goto done;
		if (strcmp(set->format, "luminance-image") == 0) {
			if ((rc = read_lumimg_measurement(m, meas, parent,
			    set)) < 0)
				goto done;
		} else {
			int frc;

			memset(&ga, 0, sizeof(ga));
			ga.set = set;
			if (fn == add_pab_file && (ga.jobs = malloc(PAB_BATCH *
			    sizeof(*ga.jobs))) == NULL) {
				rc = tr_err_set(m->err, TR_ENOMEM,
				    "out of memory");
				goto done;
			}
			if (ga.jobs != NULL) {
				pthread_mutex_init(&ga.lock, NULL);
				pthread_cond_init(&ga.more, NULL);
			}
			rc = each_file(m, meas, parent, 1, fn, &ga);
			/* The files read before an error come first. */
			if (ga.jobs != NULL) {
				if ((frc = pab_flush(m, &ga)) < 0)
					rc = frc;
				pthread_cond_destroy(&ga.more);
				pthread_mutex_destroy(&ga.lock);
				free(ga.jobs);
			}
			if (rc < 0)
				goto done;
		}
	}
	rc = 0;
done:
	free(kind);
	free(side);
	free(format);
	free(wavelength);
	return rc;
}

static int
read_parties(struct mctx *m, json_t *root)
{
	static const char *const mkeys[] = { "slug", "name", "contact", NULL };
	static const char *const pkeys[] = { "slug", "name", "type",
	    "thickness_mm", "description", NULL };
	struct tr_submission *s = m->sub;
	json_t *mf, *pr;
	int rc, i;

	if ((rc = get_object(m, root, "manufacturer", 1, &mf)) < 0 ||
	    (rc = only_keys(m, mf, "manufacturer", mkeys)) < 0 ||
	    (rc = get_string(m, mf, "manufacturer", "slug", 1,
	    &s->manufacturer_slug)) < 0 ||
	    (rc = check_slug(m, "manufacturer.slug",
	    s->manufacturer_slug)) < 0 ||
	    (rc = get_string(m, mf, "manufacturer", "name", 1,
	    &s->manufacturer_name)) < 0 ||
	    (rc = get_string(m, mf, "manufacturer", "contact", 0,
	    &s->manufacturer_contact)) < 0)
		return rc;
	if ((rc = get_object(m, root, "product", 1, &pr)) < 0 ||
	    (rc = only_keys(m, pr, "product", pkeys)) < 0 ||
	    (rc = get_string(m, pr, "product", "slug", 1,
	    &s->product_slug)) < 0 ||
	    (rc = check_slug(m, "product.slug", s->product_slug)) < 0 ||
	    (rc = get_string(m, pr, "product", "name", 1,
	    &s->product_name)) < 0 ||
	    (rc = get_string(m, pr, "product", "type", 1,
	    &s->product_type)) < 0 ||
	    (rc = get_string(m, pr, "product", "description", 0,
	    &s->description)) < 0 ||
	    (rc = get_number(m, pr, "product", "thickness_mm", 0.001, 10000,
	    &s->thickness_mm)) < 0)
		return rc;
	for (i = 0; product_types[i] != NULL; i++)
		if (strcmp(s->product_type, product_types[i]) == 0)
			return 0;
	return ferr(m, TR_EPARSE, "product.type", "unknown product type '%s' "
	    "(translucent-panel, fritted-glazing, fabric, film, "
	    "diffusing-glazing, other)", s->product_type);
}

static int
read_surface(struct mctx *m, json_t *root)
{
	static const char *const keys[] = { "diffuse_reflectance",
	    "specular_reflectance", NULL };
	struct tr_submission *s = m->sub;
	json_t *sf;
	int rc;

	if ((rc = get_object(m, root, "surface", 0, &sf)) < 0 || sf == NULL)
		return rc;
	if ((rc = only_keys(m, sf, "surface", keys)) < 0 ||
	    (rc = get_number(m, sf, "surface", "diffuse_reflectance", 0, 1,
	    &s->diffuse_reflectance)) < 0 ||
	    (rc = get_number(m, sf, "surface", "specular_reflectance", 0, 1,
	    &s->specular_reflectance)) < 0)
		return rc;
	if (s->diffuse_reflectance >= 0 && s->specular_reflectance >= 0 &&
	    s->diffuse_reflectance + s->specular_reflectance > 1)
		return ferr(m, TR_ERANGE, "surface", "diffuse + specular "
		    "reflectance is %g, above 1", s->diffuse_reflectance +
		    s->specular_reflectance);
	return 0;
}

static int
read_root(struct mctx *m, json_t *root)
{
	static const char *const keys[] = { "format", "manufacturer",
	    "product", "note", "submitter", "surface", "measurements", NULL };
	struct tr_submission *s = m->sub;
	json_t *meas;
	char *format = NULL;
	size_t i, n;
	int rc;

	if (!json_is_object(root))
		return ferr(m, TR_EPARSE, NULL, "manifest must be a JSON "
		    "object, not %s", json_type_name(root));
	if ((rc = get_string(m, root, "", "format", 1, &format)) < 0)
		return rc;
	if (strcmp(format, FORMAT_V1) != 0) {
		rc = ferr(m, TR_EPARSE, "format", "unknown format '%s' "
		    "(expected '%s')", format, FORMAT_V1);
		free(format);
		return rc;
	}
	free(format);
	if ((rc = only_keys(m, root, "", keys)) < 0 ||
	    (rc = read_parties(m, root)) < 0 ||
	    (rc = get_string(m, root, "", "note", 0, &s->note)) < 0 ||
	    (rc = get_string(m, root, "", "submitter", 0, &s->submitter)) < 0 ||
	    (rc = read_surface(m, root)) < 0)
		return rc;
	meas = json_object_get(root, "measurements");
	if (meas == NULL)
		return ferr(m, TR_EPARSE, "measurements", "missing required "
		    "key 'measurements'");
	if (!json_is_array(meas) || (n = json_array_size(meas)) == 0)
		return ferr(m, TR_EPARSE, "measurements", "'measurements' must "
		    "be a non-empty array");
	if (n > TR_MAX_SETS)
		return ferr(m, TR_ETOOBIG, "measurements", "more than %d "
		    "measurements", TR_MAX_SETS);
	/* Room for every set: a bsdf-xml measurement yields up to 4. */
	if ((s->sets = calloc(TR_MAX_SETS, sizeof(*s->sets))) == NULL ||
	    (s->curves = calloc(n, sizeof(*s->curves))) == NULL)
		return tr_err_set(m->err, TR_ENOMEM, "out of memory");
	for (i = 0; i < n; i++)
		if ((rc = read_measurement(m, json_array_get(meas, i), i)) < 0)
			return rc;
	return 0;
}

static void
today(char buf[16])
{
	time_t t = time(NULL);
	struct tm tm;

	gmtime_r(&t, &tm);
	strftime(buf, 16, "%Y-%m-%d", &tm);
}

static char *
dir_of(const char *path)
{
	const char *slash = strrchr(path, '/');
	char *d;

	if (slash == NULL)
		return strdup(".");
	if (slash == path)
		return strdup("/");
	if ((d = malloc((size_t)(slash - path) + 1)) == NULL)
		return NULL;
	memcpy(d, path, (size_t)(slash - path));
	d[slash - path] = '\0';
	return d;
}

int
tr_ingest_manifest_mem(const char *name, const char *base_dir,
    const unsigned char *data, size_t len, struct tr_submission **out,
    struct tr_err *err)
{
	struct tr_submission *s;
	struct mctx m;
	json_error_t je;
	json_t *root = NULL;
	const unsigned char *nul, *json = data;
	size_t jlen = len;
	const char *slash;
	int rc;

	*out = NULL;
	if (len > TR_MAX_MANIFEST_BYTES)
		return tr_err_at(err, TR_ETOOBIG, name, 0, 0, "manifest is "
		    "larger than %lu bytes", TR_MAX_MANIFEST_BYTES);
	if (len == 0)
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "empty manifest");
	if ((nul = memchr(data, '\0', len)) != NULL) {
		const unsigned char *p, *bol = data;
		long line = 1;

		for (p = data; p < nul; p++)
			if (*p == '\n') {
				line++;
				bol = p + 1;
			}
		return tr_err_at(err, TR_EPARSE, name, line,
		    (long)(nul - bol) + 1, "manifest contains a NUL byte");
	}
	if ((s = calloc(1, sizeof(*s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	tr_submission_init(s);
	memset(&m, 0, sizeof(m));
	m.name = name;
	m.base = base_dir;
	m.sub = s;
	m.err = err;
	today(m.today);
	/* The manifest is the first raw file, kept byte for byte. */
	if ((s->raw = calloc(16, sizeof(*s->raw))) == NULL ||
	    (s->raw[0].data = malloc(len + 1)) == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	m.cap_raw = 16;
	slash = strrchr(name, '/');
	s->raw[0].path = tr_strdup(slash ? slash + 1 : name);
	memcpy(s->raw[0].data, data, len);
	s->raw[0].data[len] = '\0';
	s->raw[0].size = len;
	tr_sha256_hex(data, len, s->raw[0].sha256);
	s->n_raw = 1;
	/* A UTF-8 byte-order mark is not JSON, but editors write one. */
	if (jlen >= 3 && json[0] == 0xef && json[1] == 0xbb && json[2] == 0xbf) {
		json += 3;
		jlen -= 3;
	}
	root = json_loadb((const char *)json, jlen, JSON_REJECT_DUPLICATES,
	    &je);
	if (root == NULL) {
		rc = tr_err_at(err, TR_EPARSE, name, je.line, je.column,
		    "invalid JSON: %s", je.text);
		goto done;
	}
	if ((rc = read_root(&m, root)) < 0)
		goto done;
	if ((s->manifest_json = json_dumps(root, JSON_COMPACT |
	    JSON_SORT_KEYS)) == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	tr_submission_hash(s);
	*out = s;
	s = NULL;
	rc = 0;
done:
	json_decref(root);
	tr_submission_free(s);
	return rc;
}

int
tr_ingest_manifest(const char *path, struct tr_submission **out,
    struct tr_err *err)
{
	struct tr_buf b = TR_BUF_INIT;
	char *base;
	int rc;

	*out = NULL;
	if ((rc = tr_file_read(path, TR_MAX_MANIFEST_BYTES, &b, err)) < 0)
		return rc;
	if ((base = dir_of(path)) == NULL) {
		tr_buf_release(&b);
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	rc = tr_ingest_manifest_mem(path, base, b.data, b.len, out, err);
	free(base);
	tr_buf_release(&b);
	return rc;
}
