/* release.c - signed release statements (release.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/buf.h"
#include "common/hash.h"
#include "db/db_int.h"
#include "db/keys.h"
#include "db/release.h"

#define STATEMENT_MAX	(256 * 1024)

/* value with its bytes outside [A-Za-z0-9._~:@/+-] as %XX. */
static int
esc(struct tr_buf *b, const char *value, struct tr_err *err)
{
	static const char hexd[] = "0123456789ABCDEF";
	const unsigned char *p;
	char e[3];
	int rc;

	for (p = (const unsigned char *)(value ? value : ""); *p; p++) {
		if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
		    (*p >= '0' && *p <= '9') || strchr("._~:@/+-", *p)) {
			if ((rc = tr_buf_add(b, p, 1, err)) < 0)
				return rc;
			continue;
		}
		e[0] = '%';
		e[1] = hexd[*p >> 4];
		e[2] = hexd[*p & 15];
		if ((rc = tr_buf_add(b, e, 3, err)) < 0)
			return rc;
	}
	return 0;
}

/* "key=value\n", the value escaped. */
static int
put(struct tr_buf *b, const char *key, const char *value, struct tr_err *err)
{
	int rc;

	if ((rc = tr_buf_puts(b, key, err)) < 0 ||
	    (rc = tr_buf_puts(b, "=", err)) < 0 ||
	    (rc = esc(b, value, err)) < 0)
		return rc;
	return tr_buf_puts(b, "\n", err);
}

/* The values of one statement line "key=..." (the first), into buf. */
static int
field(const char *stmt, const char *key, char *buf, size_t len)
{
	size_t k = strlen(key);
	const char *p = stmt, *e;

	while (p != NULL && *p != '\0') {
		e = strchr(p, '\n');
		if (e == NULL)
			break;
		if ((size_t)(e - p) > k && strncmp(p, key, k) == 0 &&
		    p[k] == '=') {
			if ((size_t)(e - p - k - 1) >= len)
				return TR_ETOOBIG;
			memcpy(buf, p + k + 1, (size_t)(e - p - k - 1));
			buf[e - p - k - 1] = '\0';
			return 0;
		}
		p = e + 1;
	}
	return TR_ENOTFOUND;
}

/* "export=FORMAT FILE SHA256\n" for each export of vid recorded so far,
 * in the order first recorded. */
static int
exports(struct tr_db *db, int64_t vid, struct tr_buf *b, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT format, file_name, sha256, "
	    "min(id) FROM export_file WHERE version_id = ? GROUP BY format, "
	    "file_name, sha256 ORDER BY min(id)", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", vid)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		if ((rc = tr_buf_puts(b, "export=", err)) < 0 ||
		    (rc = esc(b, db->eng->column_text(st, 0), err)) < 0 ||
		    (rc = tr_buf_puts(b, " ", err)) < 0 ||
		    (rc = esc(b, db->eng->column_text(st, 1), err)) < 0 ||
		    (rc = tr_buf_puts(b, " ", err)) < 0 ||
		    (rc = esc(b, db->eng->column_text(st, 2), err)) < 0 ||
		    (rc = tr_buf_puts(b, "\n", err)) < 0)
			break;
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

int
tr_db__release_make(struct tr_db *db, const struct tr_sign_key *k,
    int64_t vid, const char *slug, int version, const char *verdict,
    int overridden, const char *reviewer, const char *now,
    struct tr_err *err)
{
	struct tr_db_key cur;
	struct tr_sign_pub pub;
	struct tr_stmt *st = NULL;
	struct tr_buf b, sig;
	char id[TR_SIGN_ID_HEX], b64[TR_SIGN_PUB_B64], num[32], head[128];
	char hex[TR_SHA256_HEX], comment[TR_SIGN_COMMENT_MAX];
	char *content = NULL;
	int rc;

	if ((rc = tr_db_key_current(db, &cur, err)) < 0)
		return rc;
	tr_sign_key_pub(k, &pub);
	tr_sign_id_hex(pub.id, id);
	tr_sign_pub_b64(&pub, b64);
	if (strcmp(id, cur.key_id) != 0 || strcmp(b64, cur.public_key) != 0)
		return tr_err_set(err, TR_EPERM, "key %s is not this registry's "
		    "current signing key (%s)", id, cur.key_id);
	if ((rc = tr_db__prepare(db, "SELECT content_sha256 FROM "
	    "product_version WHERE id = ?", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", vid)) == 0 &&
	    (rc = tr_db__step(db, st, err)) == 1)
		content = tr_db__col_dup(db, st, 0);
	tr_db__finalize(db, st);
	if (rc < 0)
		return rc;
	/* The audit entry of the publishing: the newest one. */
	if ((rc = tr_db__prepare(db, "SELECT id, hash FROM audit_log ORDER BY "
	    "id DESC LIMIT 1", &st, err)) < 0) {
		free(content);
		return rc;
	}
	head[0] = '\0';
	if ((rc = tr_db__step(db, st, err)) == 1)
		snprintf(head, sizeof(head), "%lld %s",
		    (long long)db->eng->column_int(st, 0),
		    db->eng->column_text(st, 1) ? db->eng->column_text(st, 1) :
		    "");
	tr_db__finalize(db, st);
	if (rc < 0) {
		free(content);
		return rc;
	}
	tr_buf_init(&b, STATEMENT_MAX);
	snprintf(num, sizeof(num), "%d", version);
	/* audit_head's space, between id and hash, is not escaped. */
	if ((rc = tr_buf_puts(&b, "transreg release v1\n", err)) < 0 ||
	    (rc = put(&b, "product", slug, err)) < 0 ||
	    (rc = put(&b, "version", num, err)) < 0 ||
	    (rc = put(&b, "content_sha256", content, err)) < 0 ||
	    (rc = put(&b, "qa_verdict", verdict && *verdict ? verdict : "none",
	    err)) < 0 ||
	    (rc = put(&b, "qa_override", overridden ? "yes" : "no", err)) < 0 ||
	    (rc = put(&b, "reviewer", reviewer, err)) < 0 ||
	    (rc = put(&b, "published_at", now, err)) < 0 ||
	    (rc = tr_buf_printf(&b, err, "audit_head=%s\n", head)) < 0 ||
	    (rc = put(&b, "key_id", id, err)) < 0 ||
	    (rc = exports(db, vid, &b, err)) < 0) {
		free(content);
		tr_buf_release(&b);
		return rc;
	}
	free(content);
	tr_sha256_hex(b.data, b.len, hex);
	snprintf(comment, sizeof(comment), "transreg release product=%s "
	    "version=%d sha256=%s", slug, version, hex);
	if ((rc = tr_sign_file(k, b.data, b.len, comment, &sig, err)) < 0) {
		tr_buf_release(&b);
		return rc;
	}
	rc = tr_db__run(db, err, NULL, "INSERT INTO release_statement "
		    "(version_id, statement, signature, key_id, created_at) "
		    "VALUES (?, ?, ?, ?, ?)", "ittt" "t", vid,
		    (const char *)b.data, (const char *)sig.data, id, now);
	tr_buf_release(&sig);
	tr_buf_release(&b);
	return rc;
}

void
tr_db_release_free(struct tr_db_release *r)
{
	if (r == NULL)
		return;
	free(r->statement);
	free(r->signature);
	memset(r, 0, sizeof(*r));
}

static void
release_row(struct tr_db *db, struct tr_stmt *st, int i,
    struct tr_db_release *out)
{
	const char *s;

	out->statement = tr_db__col_dup(db, st, i);
	out->signature = tr_db__col_dup(db, st, i + 1);
	s = db->eng->column_text(st, i + 2);
	snprintf(out->key_id, sizeof(out->key_id), "%s", s ? s : "");
	s = db->eng->column_text(st, i + 3);
	snprintf(out->created_at, sizeof(out->created_at), "%s", s ? s : "");
}

int
tr_db_release_get(struct tr_db *db, const char *slug, int version,
    struct tr_db_release *out, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	memset(out, 0, sizeof(*out));
	if ((rc = tr_db__prepare(db, "SELECT r.statement, r.signature, "
	    "r.key_id, r.created_at FROM release_statement r "
	    "JOIN product_version v ON v.id = r.version_id "
	    "JOIN product p ON p.id = v.product_id "
	    "WHERE p.slug = ? AND v.version = ?", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "ti", slug, (int64_t)version)) < 0 ||
	    (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 0) {
		rc = tr_err_set(err, TR_ENOTFOUND, "%s@%d has no release "
		    "statement (it was not published with the registry's key)",
		    slug, version);
		goto done;
	}
	release_row(db, st, 0, out);
	rc = out->statement && out->signature ? 0 :
	    tr_err_set(err, TR_ENOMEM, "out of memory");
done:
	tr_db__finalize(db, st);
	return rc;
}

static int
text_of(struct tr_db *db, const char *sql, const char *fmt, int64_t a,
    const char *s, int64_t b, char *buf, size_t len, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	const char *v;
	int rc;

	buf[0] = '\0';
	if ((rc = tr_db__prepare(db, sql, &st, err)) < 0)
		return rc;
	rc = strcmp(fmt, "i") == 0 ? tr_db__bind(db, st, err, "i", a) :
	    tr_db__bind(db, st, err, "ti", s, b);
	if (rc == 0 && (rc = tr_db__step(db, st, err)) == 1) {
		v = db->eng->column_text(st, 0);
		snprintf(buf, len, "%s", v ? v : "");
	}
	tr_db__finalize(db, st);
	return rc < 0 ? rc : rc == 1 ? 0 : TR_ENOTFOUND;
}

int
tr_db_release_check(struct tr_db *db, const struct tr_db_release *r,
    const char *slug, int version, struct tr_err *err)
{
	struct tr_sign_sig sig;
	struct tr_sign_pub pub;
	struct tr_db_key key;
	char hex[TR_SHA256_HEX], want[TR_SHA256_HEX + 8], got[128];
	char buf[128], head[128], *sp, *end;
	size_t n = strlen(r->statement);
	long long hid;
	long sv;
	int rc;

	if ((rc = tr_sign_parse(r->signature, strlen(r->signature), &sig,
	    err)) < 0)
		return rc;
	tr_sign_id_hex(sig.id, buf);
	if ((rc = tr_db_key_find(db, buf, &key, err)) < 0)
		return rc == TR_ENOTFOUND ? tr_err_set(err, TR_EVERIFY,
		    "signed by key %s, not one of this registry's", buf) : rc;
	if ((rc = tr_sign_pub_parse(key.public_key, &pub, err)) < 0 ||
	    (rc = tr_sign_verify(&sig, &pub, r->statement, n, err)) < 0)
		return rc;
	tr_sha256_hex(r->statement, n, hex);
	if (tr_sign_comment_field(sig.trusted, "sha256", want,
	    sizeof(want)) != 0 || strcmp(want, hex) != 0)
		return tr_err_set(err, TR_EVERIFY, "the trusted comment does "
		    "not name the statement's SHA-256");
	if (strncmp(r->statement, "transreg release v1\n", 20) != 0)
		return tr_err_set(err, TR_EVERIFY, "not a transreg release "
		    "statement (v1)");
	if (field(r->statement, "product", got, sizeof(got)) != 0 ||
	    field(r->statement, "version", buf, sizeof(buf)) != 0)
		return tr_err_set(err, TR_EVERIFY, "the statement names no "
		    "product or version");
	sv = strtol(buf, &end, 10);
	if (buf[0] < '1' || buf[0] > '9' || *end != '\0' || sv > 1000000)
		return tr_err_set(err, TR_EVERIFY, "the statement's version "
		    "'%.20s' is not a version number", buf);
	if (slug != NULL && (strcmp(got, slug) != 0 || sv != version))
		return tr_err_set(err, TR_EVERIFY, "the statement is of %s@%s, "
		    "not %s@%d", got, buf, slug, version);
	if (field(r->statement, "content_sha256", want, sizeof(want)) != 0)
		return tr_err_set(err, TR_EVERIFY, "the statement names no "
		    "content_sha256");
	rc = text_of(db, "SELECT v.content_sha256 FROM product_version v "
	    "JOIN product p ON p.id = v.product_id WHERE p.slug = ? AND "
	    "v.version = ?", "ti", 0, got, (int64_t)sv, hex, sizeof(hex), err);
	if (rc < 0 && rc != TR_ENOTFOUND)
		return rc;
	if (rc == TR_ENOTFOUND)
		return tr_err_set(err, TR_EVERIFY, "the registry has no %s@%ld",
		    got, sv);
	if (strcmp(want, hex) != 0)
		return tr_err_set(err, TR_EVERIFY, "content_sha256 %.12s... is "
		    "not the stored version's (%.12s...)", want, hex);
	if (field(r->statement, "audit_head", head, sizeof(head)) != 0 ||
	    (sp = strchr(head, ' ')) == NULL ||
	    (hid = strtoll(head, &end, 10)) < 1 || end != sp)
		return tr_err_set(err, TR_EVERIFY, "the statement names no "
		    "audit_head");
	rc = text_of(db, "SELECT coalesce(hash, '') FROM audit_log WHERE "
	    "id = ?", "i", (int64_t)hid, NULL, 0, got, sizeof(got), err);
	if (rc < 0 && rc != TR_ENOTFOUND)
		return rc;
	if (rc == TR_ENOTFOUND)
		return tr_err_set(err, TR_EVERIFY, "audit entry %lld, which the "
		    "statement anchors, is missing from the audit log", hid);
	if (strcmp(got, sp + 1) != 0)
		return tr_err_set(err, TR_EVERIFY, "audit entry %lld's hash is "
		    "not the one the statement signed (the audit chain was "
		    "rewritten up to it)", hid);
	return 0;
}

int
tr_db_release_check_all(struct tr_db *db,
    void (*cb)(const char *slug, int version, const struct tr_err *e,
    void *arg), void *arg, long *n_checked, long *n_bad, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	*n_checked = *n_bad = 0;
	if ((rc = tr_db__prepare(db, "SELECT p.slug, v.version, r.statement, "
	    "r.signature, r.key_id, r.created_at FROM release_statement r "
	    "JOIN product_version v ON v.id = r.version_id "
	    "JOIN product p ON p.id = v.product_id ORDER BY r.id", &st,
	    err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_db_release r;
		struct tr_err e = TR_ERR_INIT;
		char *slug = tr_db__col_dup(db, st, 0);
		int version = (int)db->eng->column_int(st, 1);

		release_row(db, st, 2, &r);
		if (slug == NULL || r.statement == NULL || r.signature == NULL)
			tr_err_set(&e, TR_ENOMEM, "out of memory");
		else
			tr_db_release_check(db, &r, slug, version, &e);
		(*n_checked)++;
		if (e.code != 0)
			(*n_bad)++;
		if (cb != NULL)
			cb(slug ? slug : "?", version, &e, arg);
		free(slug);
		tr_db_release_free(&r);
	}
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}
