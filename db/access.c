/* access.c - who may do what: roles and their checks, access tokens
 * (stored as hashes), the review workflow's status transitions and what
 * readers are told about a version.  Schema 0004; docs/review.md.
 *
 * Tokens are 32 random bytes (randombytes_buf) shown once as "trg_" and
 * 43 base64url characters.  The registry keeps only their BLAKE2b-256
 * hash (crypto_generichash, keyed with a fixed public string for domain
 * separation).  A fast hash is enough, and the right choice: the secret
 * has 256 bits of entropy, so no guessing attack benefits from a slow
 * password hash, while a deterministic hash lets each request (the HTTP
 * server) find its token with one indexed lookup instead of an Argon2
 * run per stored token. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sodium.h>

#include "common/hash.h"
#include "db/db_int.h"
#include "db/release.h"

#define TOKEN_PREFIX	"trg_"
#define TOKEN_BYTES	32
#define HASH_KEY	"transreg-token/1"	/* 16 bytes: KEYBYTES_MIN */

static const char *const role_names[] = {
	"anonymous", "manufacturer", "reviewer", "admin"
};

/* The transition table: the only status changes a version may make. */
static const struct {
	const char	*from, *to;
} transitions[] = {
	{ "submitted",	"published" },
	{ "submitted",	"rejected" },
	{ "submitted",	"retracted" },
	{ "published",	"withdrawn" },
};

const char *
tr_role_name(enum tr_role role)
{
	if ((unsigned)role >= sizeof(role_names) / sizeof(role_names[0]))
		return "anonymous";
	return role_names[role];
}

int
tr_role_parse(const char *name, enum tr_role *out, struct tr_err *err)
{
	int i;

	for (i = TR_ROLE_MANUFACTURER; i <= TR_ROLE_ADMIN; i++)
		if (strcmp(name, role_names[i]) == 0) {
			*out = (enum tr_role)i;
			return 0;
		}
	return tr_err_set(err, TR_EUSAGE, "unknown role '%s' (admin, "
	    "reviewer, manufacturer)", name);
}

void
tr_principal_anonymous(struct tr_principal *p)
{
	memset(p, 0, sizeof(*p));
	p->role = TR_ROLE_ANONYMOUS;
}

void
tr_principal_local(struct tr_principal *p, const char *label)
{
	memset(p, 0, sizeof(*p));
	p->role = TR_ROLE_ADMIN;
	snprintf(p->label, sizeof(p->label), "%s", label ? label : "local");
}

static const char *
who(const struct tr_principal *p)
{
	return p->role == TR_ROLE_ANONYMOUS ? "an anonymous reader" : p->label;
}

int
tr_access_may_submit(const struct tr_principal *p, const char *mfr_slug,
    struct tr_err *err)
{
	if (p->role == TR_ROLE_ADMIN)
		return 0;
	if (p->role == TR_ROLE_MANUFACTURER) {
		if (mfr_slug != NULL && strcmp(p->manufacturer, mfr_slug) == 0)
			return 0;
		return tr_err_set(err, TR_EPERM, "token '%s' may submit only "
		    "for manufacturer '%s', not '%s'", p->label,
		    p->manufacturer, mfr_slug ? mfr_slug : "");
	}
	return tr_err_set(err, TR_EPERM, "%s (%s) may not submit", who(p),
	    tr_role_name(p->role));
}

int
tr_status_transition_allowed(const char *from, const char *to)
{
	size_t i;

	if (from == NULL || to == NULL)
		return 0;
	for (i = 0; i < sizeof(transitions) / sizeof(transitions[0]); i++)
		if (strcmp(transitions[i].from, from) == 0 &&
		    strcmp(transitions[i].to, to) == 0)
			return 1;
	return 0;
}

int
tr_access_may_transition(const struct tr_principal *p, const char *from,
    const char *to, const char *mfr_slug, struct tr_err *err)
{
	if (!tr_status_transition_allowed(from, to))
		return tr_err_set(err, TR_EPERM, "a %s version cannot become "
		    "%s", from ? from : "?", to ? to : "?");
	/* Retracting is the owner's own step: a reviewer rejects instead
	 * (the local operator, an admin, may act for the owner). */
	if (strcmp(to, "retracted") == 0) {
		if (p->role == TR_ROLE_ADMIN || (p->role ==
		    TR_ROLE_MANUFACTURER && mfr_slug != NULL &&
		    strcmp(p->manufacturer, mfr_slug) == 0))
			return 0;
		return tr_err_set(err, TR_EPERM, "%s (%s) may not retract a "
		    "version: only its manufacturer may; a reviewer rejects "
		    "it", who(p), tr_role_name(p->role));
	}
	if (p->role == TR_ROLE_ADMIN || p->role == TR_ROLE_REVIEWER)
		return 0;
	if (p->role == TR_ROLE_MANUFACTURER && strcmp(to, "withdrawn") == 0 &&
	    mfr_slug != NULL && strcmp(p->manufacturer, mfr_slug) == 0)
		return 0;
	return tr_err_set(err, TR_EPERM, "%s (%s) may not make a version %s",
	    who(p), tr_role_name(p->role), to);
}

int
tr_access_may_admin(const struct tr_principal *p, struct tr_err *err)
{
	if (p->role == TR_ROLE_ADMIN)
		return 0;
	return tr_err_set(err, TR_EPERM, "%s (%s) may not manage tokens",
	    who(p), tr_role_name(p->role));
}

int
tr_access_may_see(const struct tr_principal *p, const char *status,
    const char *mfr_slug)
{
	if (status != NULL && (strcmp(status, "published") == 0 ||
	    strcmp(status, "withdrawn") == 0))
		return 1;
	switch (p->role) {
	case TR_ROLE_ADMIN:
	case TR_ROLE_REVIEWER:
		return 1;
	case TR_ROLE_MANUFACTURER:
		return mfr_slug != NULL && p->manufacturer[0] != '\0' &&
		    strcmp(p->manufacturer, mfr_slug) == 0;
	default:
		return 0;
	}
}

/* ---- helpers ------------------------------------------------------- */

static const char *
col_text(struct tr_db *db, struct tr_stmt *st, int i)
{
	if (db->eng->column_type(st, i) == TR_COL_NULL)
		return NULL;
	return db->eng->column_text(st, i);
}

/* Labels: 1..TR_LABEL_MAX of A-Z a-z 0-9 . _ -, starting with a letter
 * or digit; so never "cli:..." (the local operator's actors). */
static int
check_label(const char *label, struct tr_err *err)
{
	size_t i, n = strlen(label);

	if (n == 0 || n > TR_LABEL_MAX)
		return tr_err_set(err, TR_EUSAGE, "token label must have 1 to "
		    "%d characters", TR_LABEL_MAX);
	for (i = 0; i < n; i++) {
		char c = label[i];

		if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
		    (c >= '0' && c <= '9') ||
		    (i > 0 && (c == '.' || c == '_' || c == '-'))))
			return tr_err_set(err, TR_EUSAGE, "token label '%s' "
			    "may hold only A-Z, a-z, 0-9, '.', '_' and '-' "
			    "(not first)", label);
	}
	return 0;
}

/* As the manifest's slugs: a-z, 0-9 and '-' (not first), 1..64. */
static int
check_slug(const char *slug, struct tr_err *err)
{
	size_t i, n = strlen(slug);

	for (i = 0; i < n; i++) {
		char c = slug[i];

		if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
		    (c == '-' && i > 0)))
			break;
	}
	if (n == 0 || n > 64 || i < n)
		return tr_err_set(err, TR_EUSAGE, "manufacturer slug '%s' may "
		    "hold only a-z, 0-9 and '-' (not first), 1 to 64", slug);
	return 0;
}

static int
check_reason(const char *what, const char *r, struct tr_err *err)
{
	if (r == NULL || r[0] == '\0')
		return tr_err_set(err, TR_EUSAGE, "a %s is required", what);
	if (strlen(r) > TR_REASON_MAX)
		return tr_err_set(err, TR_EUSAGE, "the %s is longer than %d "
		    "bytes", what, TR_REASON_MAX);
	return 0;
}

/* The hex hash under which token is stored. */
static void
token_hash(const char *token, char hex[2 * crypto_generichash_BYTES + 1])
{
	unsigned char h[crypto_generichash_BYTES];

	crypto_generichash(h, sizeof(h), (const unsigned char *)token,
	    strlen(token), (const unsigned char *)HASH_KEY,
	    sizeof(HASH_KEY) - 1);
	sodium_bin2hex(hex, 2 * crypto_generichash_BYTES + 1, h, sizeof(h));
}

/* Run fn in one write transaction. */
static int
in_tx(struct tr_db *db, int (*fn)(struct tr_db *, void *, struct tr_err *),
    void *arg, struct tr_err *err)
{
	int rc;

	if ((rc = db->eng->begin(db, err)) < 0)
		return rc;
	if ((rc = fn(db, arg, err)) < 0 ||
	    (rc = db->eng->commit(db, err)) < 0) {
		db->eng->rollback(db);
		return rc;
	}
	return 0;
}

/* ---- tokens -------------------------------------------------------- */

struct create_args {
	const struct tr_principal *by;
	const char	*label, *mfr, *hash;
	enum tr_role	 role;
};

static int
create_tx(struct tr_db *db, void *arg, struct tr_err *err)
{
	struct create_args *a = arg;
	char now[32], detail[200];
	int64_t id;
	int rc;

	if ((rc = tr_db__run(db, err, &id, "SELECT id FROM access_token "
	    "WHERE label = ?", "t", a->label)) < 0)
		return rc;
	if (id != 0)
		return tr_err_set(err, TR_EEXISTS, "a token labelled '%s' "
		    "exists", a->label);
	tr_db__now(now);
	if ((rc = tr_db__run(db, err, NULL, "INSERT INTO access_token (label, "
	    "role, manufacturer, token_hash, created_at, created_by) VALUES "
	    "(?, ?, ?, ?, ?, ?)", "tttttt", a->label, tr_role_name(a->role),
	    a->mfr, a->hash, now, a->by->label)) < 0)
		return rc;
	if (a->mfr != NULL)
		snprintf(detail, sizeof(detail), "%s %s",
		    tr_role_name(a->role), a->mfr);
	else
		snprintf(detail, sizeof(detail), "%s", tr_role_name(a->role));
	return tr_db__audit(db, NULL, a->by->label, "token.create", a->label,
	    detail, err);
}

int
tr_db_token_create(struct tr_db *db, const struct tr_principal *by,
    const char *label, enum tr_role role, const char *mfr_slug,
    char token[TR_TOKEN_LEN + 1], struct tr_err *err)
{
	unsigned char raw[TOKEN_BYTES];
	char hex[2 * crypto_generichash_BYTES + 1];
	struct create_args a;
	int rc;

	token[0] = '\0';
	if ((rc = tr_access_may_admin(by, err)) < 0 ||
	    (rc = check_label(label, err)) < 0)
		return rc;
	if (role != TR_ROLE_MANUFACTURER && role != TR_ROLE_REVIEWER &&
	    role != TR_ROLE_ADMIN)
		return tr_err_set(err, TR_EUSAGE, "a token needs a role");
	if ((role == TR_ROLE_MANUFACTURER) != (mfr_slug != NULL))
		return tr_err_set(err, TR_EUSAGE, role == TR_ROLE_MANUFACTURER ?
		    "a manufacturer token needs its manufacturer" :
		    "only a manufacturer token names a manufacturer");
	if (mfr_slug != NULL && (rc = check_slug(mfr_slug, err)) < 0)
		return rc;
	randombytes_buf(raw, sizeof(raw));
	memcpy(token, TOKEN_PREFIX, sizeof(TOKEN_PREFIX) - 1);
	sodium_bin2base64(token + sizeof(TOKEN_PREFIX) - 1,
	    TR_TOKEN_LEN + 1 - (sizeof(TOKEN_PREFIX) - 1), raw, sizeof(raw),
	    sodium_base64_VARIANT_URLSAFE_NO_PADDING);
	sodium_memzero(raw, sizeof(raw));
	token_hash(token, hex);
	a.by = by;
	a.label = label;
	a.mfr = mfr_slug;
	a.hash = hex;
	a.role = role;
	if ((rc = in_tx(db, create_tx, &a, err)) < 0) {
		sodium_memzero(token, TR_TOKEN_LEN + 1);
		return rc;
	}
	return 0;
}

int
tr_db_token_authenticate(struct tr_db *db, const char *token,
    struct tr_principal *out, struct tr_err *err)
{
	char hex[2 * crypto_generichash_BYTES + 1];
	struct tr_stmt *st = NULL;
	const char *s;
	int rc;

	tr_principal_anonymous(out);
	if (strlen(token) != TR_TOKEN_LEN ||
	    strncmp(token, TOKEN_PREFIX, sizeof(TOKEN_PREFIX) - 1) != 0)
		return tr_err_set(err, TR_EPERM, "malformed token (expected "
		    "'%s' and 43 characters)", TOKEN_PREFIX);
	token_hash(token, hex);
	if ((rc = tr_db__prepare(db, "SELECT label, role, manufacturer, "
	    "revoked_at FROM access_token WHERE token_hash = ?", &st,
	    err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "t", hex)) < 0 ||
	    (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 0) {
		rc = tr_err_set(err, TR_EPERM, "unknown token");
		goto done;
	}
	if ((s = col_text(db, st, 3)) != NULL) {
		rc = tr_err_set(err, TR_EPERM, "token '%s' was revoked at %s",
		    db->eng->column_text(st, 0), s);
		goto done;
	}
	snprintf(out->label, sizeof(out->label), "%s",
	    db->eng->column_text(st, 0));
	if ((s = col_text(db, st, 2)) != NULL)
		snprintf(out->manufacturer, sizeof(out->manufacturer), "%s", s);
	if ((rc = tr_role_parse(db->eng->column_text(st, 1), &out->role,
	    err)) < 0)
		rc = tr_err_set(err, TR_EDB, "token '%s' has a bad role",
		    out->label);
done:
	tr_db__finalize(db, st);
	if (rc < 0)
		tr_principal_anonymous(out);
	return rc < 0 ? rc : 0;
}

struct revoke_args {
	const struct tr_principal *by;
	const char	*label;
};

static int
revoke_tx(struct tr_db *db, void *arg, struct tr_err *err)
{
	struct revoke_args *a = arg;
	struct tr_stmt *st = NULL;
	char now[32];
	int64_t id = 0;
	int rc, revoked = 0;

	if ((rc = tr_db__prepare(db, "SELECT id, revoked_at FROM access_token "
	    "WHERE label = ?", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "t", a->label)) == 0 &&
	    (rc = tr_db__step(db, st, err)) == 1) {
		id = db->eng->column_int(st, 0);
		revoked = col_text(db, st, 1) != NULL;
	}
	tr_db__finalize(db, st);
	if (rc < 0)
		return rc;
	if (id == 0)
		return tr_err_set(err, TR_ENOTFOUND, "no token labelled '%s'",
		    a->label);
	if (revoked)
		return tr_err_set(err, TR_EEXISTS, "token '%s' is already "
		    "revoked", a->label);
	tr_db__now(now);
	if ((rc = tr_db__run(db, err, NULL, "UPDATE access_token SET "
	    "revoked_at = ? WHERE id = ?", "ti", now, id)) < 0)
		return rc;
	return tr_db__audit(db, NULL, a->by->label, "token.revoke", a->label,
	    NULL, err);
}

int
tr_db_token_revoke(struct tr_db *db, const struct tr_principal *by,
    const char *label, struct tr_err *err)
{
	struct revoke_args a;
	int rc;

	if ((rc = tr_access_may_admin(by, err)) < 0)
		return rc;
	a.by = by;
	a.label = label;
	return in_tx(db, revoke_tx, &a, err);
}

int
tr_db_token_each(struct tr_db *db, const struct tr_principal *by,
    int (*cb)(const struct tr_token_row *row, void *arg), void *arg,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	if ((rc = tr_access_may_admin(by, err)) < 0)
		return rc;
	if ((rc = tr_db__prepare(db, "SELECT label, role, manufacturer, "
	    "created_at, created_by, revoked_at FROM access_token "
	    "ORDER BY label", &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_token_row r;

		r.label = col_text(db, st, 0);
		r.role = col_text(db, st, 1);
		r.manufacturer = col_text(db, st, 2);
		r.created_at = col_text(db, st, 3);
		r.created_by = col_text(db, st, 4);
		r.revoked_at = col_text(db, st, 5);
		if (cb(&r, arg) != 0) {
			rc = 0;
			break;
		}
	}
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

int
tr_db_submit_as(struct tr_db *db, const struct tr_submission *sub,
    const struct tr_principal *by, int *version_out, struct tr_err *err)
{
	int rc;

	if ((rc = tr_access_may_submit(by, sub->manufacturer_slug, err)) < 0)
		return rc;
	return tr_db_submit(db, sub, by->label, version_out, err);
}

/* ---- review -------------------------------------------------------- */

struct review_args {
	const struct tr_principal *by;
	const char	*slug;
	int		 version;
	const struct tr_review_req *req;
};

/* The version's id, status and manufacturer (malloc'ed into *status,
 * *mfr); version 0 is the latest.  TR_ENOTFOUND when missing. */
static int
find_version(struct tr_db *db, const char *slug, int version, int64_t *id,
    int *vnum, char **status, char **mfr, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	*status = *mfr = NULL;
	if ((rc = tr_db__prepare(db, "SELECT v.id, v.version, v.status, "
	    "m.slug FROM product p "
	    "JOIN manufacturer m ON m.id = p.manufacturer_id "
	    "JOIN product_version v ON v.product_id = p.id "
	    "WHERE p.slug = ? AND (v.version = ? OR (? = 0 AND v.version = "
	    "(SELECT max(version) FROM product_version x WHERE "
	    "x.product_id = p.id)))", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "tii", slug, (int64_t)version,
	    (int64_t)version)) < 0 || (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 0) {
		rc = tr_db__no_version(err, slug, version);
		goto done;
	}
	*id = db->eng->column_int(st, 0);
	*vnum = (int)db->eng->column_int(st, 1);
	*status = tr_db__col_dup(db, st, 2);
	*mfr = tr_db__col_dup(db, st, 3);
	rc = (*status == NULL || *mfr == NULL) ?
	    tr_err_set(err, TR_ENOMEM, "out of memory") : 0;
done:
	tr_db__finalize(db, st);
	if (rc < 0) {
		free(*status);
		free(*mfr);
		*status = *mfr = NULL;
	}
	return rc < 0 ? rc : 0;
}

/* The latest QA run of version id: *run_id 0 when none; verdict and the
 * failing checks' names (comma-separated) into the buffers. */
static int
latest_qa(struct tr_db *db, int64_t vid, int64_t *run_id, char *verdict,
    size_t vlen, char *fails, size_t flen, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	size_t n = 0;
	int rc;

	*run_id = 0;
	verdict[0] = fails[0] = '\0';
	if ((rc = tr_db__prepare(db, "SELECT id, verdict FROM qa_run WHERE "
	    "version_id = ? ORDER BY id DESC LIMIT 1", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", vid)) == 0 &&
	    (rc = tr_db__step(db, st, err)) == 1) {
		*run_id = db->eng->column_int(st, 0);
		snprintf(verdict, vlen, "%s", db->eng->column_text(st, 1));
	}
	tr_db__finalize(db, st);
	st = NULL;
	if (rc < 0 || *run_id == 0)
		return rc < 0 ? rc : 0;
	if ((rc = tr_db__prepare(db, "SELECT check_name FROM qa_result WHERE "
	    "run_id = ? AND verdict = 'fail' ORDER BY seq", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", *run_id)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1 && n + 1 < flen) {
		int k = snprintf(fails + n, flen - n, "%s%s", n ? ", " : "",
		    db->eng->column_text(st, 0));

		if (k < 0 || (size_t)k >= flen - n)
			break;
		n += (size_t)k;
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

/* For a withdrawal: check the given superseding version, or find the
 * newest later published one (*sup 0 when none). */
static int
superseding(struct tr_db *db, const char *slug, int version, int *sup,
    struct tr_err *err)
{
	int64_t n = 0;
	int rc;

	if (*sup != 0) {
		if (*sup == version)
			return tr_err_set(err, TR_EUSAGE, "a version cannot "
			    "supersede itself");
		if ((rc = tr_db__run(db, err, &n, "SELECT count(*) FROM "
		    "product_version v JOIN product p ON p.id = v.product_id "
		    "WHERE p.slug = ? AND v.version = ? AND v.status = "
		    "'published'", "ti", slug, (int64_t)*sup)) < 0)
			return rc;
		if (n == 0)
			return tr_err_set(err, TR_EUSAGE, "'%s@%d' is not a "
			    "published version", slug, *sup);
		return 0;
	}
	if ((rc = tr_db__run(db, err, &n, "SELECT coalesce(max(v.version), 0) "
	    "FROM product_version v JOIN product p ON p.id = v.product_id "
	    "WHERE p.slug = ? AND v.version > ? AND v.status = 'published'",
	    "ti", slug, (int64_t)version)) < 0)
		return rc;
	*sup = (int)n;
	return 0;
}

static const char *
action_for(const char *to)
{
	if (strcmp(to, "published") == 0)
		return "version.publish";
	if (strcmp(to, "rejected") == 0)
		return "version.reject";
	if (strcmp(to, "retracted") == 0)
		return "version.retract";
	return "version.withdraw";
}

static int
review_tx(struct tr_db *db, void *arg, struct tr_err *err)
{
	struct review_args *a = arg;
	const struct tr_review_req *req = a->req;
	const char *override = req->override_reason;
	char *status = NULL, *mfr = NULL, *detail = NULL;
	char now[32], target[200], verdict[32], fails[400];
	int64_t vid, run_id = 0;
	int vnum, sup = req->superseded_by, rc;
	size_t dlen;

	if ((rc = find_version(db, a->slug, a->version, &vid, &vnum, &status,
	    &mfr, err)) < 0)
		return rc;
	snprintf(target, sizeof(target), "%s@%d", a->slug, vnum);
	if ((rc = tr_access_may_transition(a->by, status, req->to, mfr,
	    err)) < 0) {
		snprintf(err->where, sizeof(err->where), "%s", target);
		goto done;
	}
	verdict[0] = fails[0] = '\0';
	if (strcmp(req->to, "published") == 0) {
		int needs;

		if ((rc = latest_qa(db, vid, &run_id, verdict, sizeof(verdict),
		    fails, sizeof(fails), err)) < 0)
			goto done;
		needs = run_id == 0 || strcmp(verdict, "fail") == 0;
		if (needs && override == NULL) {
			rc = run_id == 0 ? tr_err_set(err, TR_EPERM, "'%s' has "
			    "no QA run; publishing it needs --override REASON",
			    target) : tr_err_set(err, TR_EPERM, "'%s' failed "
			    "QA (%s); publishing it needs --override REASON",
			    target, fails[0] ? fails : "fail");
			goto done;
		}
		if (!needs && override != NULL) {
			rc = tr_err_set(err, TR_EUSAGE, "'%s' passed QA (%s); "
			    "no override is needed", target, verdict);
			goto done;
		}
		if (override != NULL && (rc = check_reason("override reason",
		    override, err)) < 0)
			goto done;
	} else if (override != NULL) {
		rc = tr_err_set(err, TR_EUSAGE, "an override applies only to "
		    "publishing");
		goto done;
	}
	if (strcmp(req->to, "withdrawn") == 0) {
		if ((rc = superseding(db, a->slug, vnum, &sup, err)) < 0)
			goto done;
	} else if (sup != 0) {
		rc = tr_err_set(err, TR_EUSAGE, "only a withdrawn version is "
		    "superseded");
		goto done;
	}
	tr_db__now(now);
	if ((rc = tr_db__run(db, err, NULL, "INSERT INTO review_event "
	    "(version_id, from_status, to_status, reason, override_reason, "
	    "qa_run_id, qa_verdict, superseded_by, actor, at) VALUES "
	    "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", "itttt" "ItI" "tt", vid, status,
	    req->to, req->reason, override, run_id,
	    verdict[0] ? verdict : NULL, (int64_t)sup, a->by->label,
	    now)) < 0)
		goto done;
	if ((rc = tr_db__run(db, err, NULL, "UPDATE product_version SET "
	    "status = ? WHERE id = ?", "ti", req->to, vid)) < 0)
		goto done;
	dlen = strlen(req->reason) + (override ? strlen(override) : 0) + 200;
	if ((detail = malloc(dlen)) == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	if (override != NULL)
		snprintf(detail, dlen, "%s; QA %s overridden: %s", req->reason,
		    verdict[0] ? verdict : "not run", override);
	else if (sup != 0)
		snprintf(detail, dlen, "%s; superseded by %s@%d", req->reason,
		    a->slug, sup);
	else
		snprintf(detail, dlen, "%s", req->reason);
	if ((rc = tr_db__audit(db, now, a->by->label, action_for(req->to),
	    target, detail, err)) < 0)
		goto done;
	if (req->key != NULL && strcmp(req->to, "published") == 0)
		rc = tr_db__release_make(db, req->key, vid, a->slug, vnum,
		    verdict, override != NULL, a->by->label, now, err);
done:
	free(detail);
	free(status);
	free(mfr);
	return rc;
}

int
tr_db_review(struct tr_db *db, const struct tr_principal *by,
    const char *slug, int version, const struct tr_review_req *req,
    struct tr_err *err)
{
	struct review_args a;
	int rc;

	if (req->to == NULL || (strcmp(req->to, "published") != 0 &&
	    strcmp(req->to, "rejected") != 0 &&
	    strcmp(req->to, "retracted") != 0 &&
	    strcmp(req->to, "withdrawn") != 0))
		return tr_err_set(err, TR_EUSAGE, "a review makes a version "
		    "published, rejected, retracted or withdrawn");
	if (by->role == TR_ROLE_ANONYMOUS)
		return tr_err_set(err, TR_EPERM, "an anonymous reader may not "
		    "review");
	if ((rc = check_reason("reason", req->reason, err)) < 0)
		return rc;
	if (version < 1)
		return tr_err_set(err, TR_EUSAGE, "a review names the version "
		    "(PRODUCT@VERSION)");
	a.by = by;
	a.slug = slug;
	a.version = version;
	a.req = req;
	return in_tx(db, review_tx, &a, err);
}

int
tr_db_review_each(struct tr_db *db, const char *slug, int version,
    int (*cb)(const struct tr_review_event *ev, void *arg), void *arg,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT p.slug, v.version, "
	    "e.from_status, e.to_status, e.reason, e.override_reason, "
	    "e.qa_verdict, e.superseded_by, e.actor, e.at FROM review_event e "
	    "JOIN product_version v ON v.id = e.version_id "
	    "JOIN product p ON p.id = v.product_id "
	    "WHERE p.slug = ? AND (? = 0 OR v.version = ?) ORDER BY e.id",
	    &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "tii", slug, (int64_t)version,
	    (int64_t)version)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_review_event ev;

		ev.product = col_text(db, st, 0);
		ev.version = (int)db->eng->column_int(st, 1);
		ev.from = col_text(db, st, 2);
		ev.to = col_text(db, st, 3);
		ev.reason = col_text(db, st, 4);
		ev.override_reason = col_text(db, st, 5);
		ev.qa_verdict = col_text(db, st, 6);
		ev.superseded_by = (int)db->eng->column_int(st, 7);
		ev.actor = col_text(db, st, 8);
		ev.at = col_text(db, st, 9);
		if (cb(&ev, arg) != 0) {
			rc = 0;
			break;
		}
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

void
tr_version_state_release(struct tr_version_state *s)
{
	if (s == NULL)
		return;
	free(s->status);
	free(s->manufacturer);
	free(s->withdrawn_reason);
	free(s->override_reason);
	memset(s, 0, sizeof(*s));
}

/* The reason (and superseding version) of the event that made version
 * vid status to; nothing when there is none. */
static int
event_of(struct tr_db *db, int64_t vid, const char *to, char **reason,
    char **override, int *sup, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT reason, override_reason, "
	    "superseded_by FROM review_event WHERE version_id = ? AND "
	    "to_status = ? ORDER BY id DESC LIMIT 1", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "it", vid, to)) == 0 &&
	    (rc = tr_db__step(db, st, err)) == 1) {
		if (reason != NULL)
			*reason = tr_db__col_dup(db, st, 0);
		if (override != NULL)
			*override = tr_db__col_dup(db, st, 1);
		if (sup != NULL)
			*sup = (int)db->eng->column_int(st, 2);
	}
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

int
tr_db_version_state(struct tr_db *db, const char *slug, int version,
    struct tr_version_state *out, struct tr_err *err)
{
	int64_t vid;
	int rc;

	memset(out, 0, sizeof(*out));
	if ((rc = find_version(db, slug, version, &vid, &out->version,
	    &out->status, &out->manufacturer, err)) < 0)
		return rc;
	if (strcmp(out->status, "withdrawn") == 0)
		rc = event_of(db, vid, "withdrawn", &out->withdrawn_reason,
		    NULL, &out->superseded_by, err);
	if (rc == 0 && (strcmp(out->status, "published") == 0 ||
	    strcmp(out->status, "withdrawn") == 0))
		rc = event_of(db, vid, "published", NULL,
		    &out->override_reason, NULL, err);
	if (rc < 0)
		tr_version_state_release(out);
	return rc;
}

int
tr_db_version_status(struct tr_db *db, const char *slug, int version,
    struct tr_version_state *out, struct tr_err *err)
{
	int64_t vid;

	memset(out, 0, sizeof(*out));
	return find_version(db, slug, version, &vid, &out->version,
	    &out->status, &out->manufacturer, err);
}

int
tr_db_may_see_version(struct tr_db *db, const struct tr_principal *p,
    const char *slug, int version, int *yes, struct tr_err *err)
{
	char *status = NULL, *mfr = NULL;
	int64_t vid;
	int vnum, rc;

	*yes = 0;
	if ((rc = find_version(db, slug, version, &vid, &vnum, &status, &mfr,
	    err)) < 0)
		return rc;
	*yes = tr_access_may_see(p, status, mfr);
	free(status);
	free(mfr);
	return 0;
}
