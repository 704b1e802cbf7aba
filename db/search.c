/* search.c - the catalog's product listing: filters, visibility and
 * pagination in SQL.  The statement is put together from fixed fragments
 * only; every value the caller gave is a bound parameter, so that no
 * search text can change the SQL. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "db/db_int.h"

#define SQL_MAX		4096
#define MAX_BINDS	24

struct bindv {
	char		 type;		/* i, r, t */
	int64_t		 i;
	double		 r;
	const char	*t;
};

/* A statement under construction: SQL text and its values in order. */
struct qb {
	char		 sql[SQL_MAX];
	size_t		 len;
	size_t		 n;
	struct bindv	 b[MAX_BINDS];
};

/* Append a fixed fragment (never a caller's value); programming errors
 * (too long) are asserted against by the sizes above. */
static void
qb_add(struct qb *q, const char *frag)
{
	size_t n = strlen(frag);

	if (q->len + n >= sizeof(q->sql))
		abort();		/* fragments are constants */
	memcpy(q->sql + q->len, frag, n + 1);
	q->len += n;
}

static void
qb_text(struct qb *q, const char *frag, const char *v)
{
	qb_add(q, frag);
	q->b[q->n].type = 't';
	q->b[q->n++].t = v;
}

static void
qb_int(struct qb *q, const char *frag, int64_t v)
{
	qb_add(q, frag);
	q->b[q->n].type = 'i';
	q->b[q->n++].i = v;
}

static void
qb_real(struct qb *q, const char *frag, double v)
{
	qb_add(q, frag);
	q->b[q->n].type = 'r';
	q->b[q->n++].r = v;
}

static int
qb_bind(struct tr_db *db, struct tr_stmt *st, const struct qb *q,
    struct tr_err *err)
{
	size_t i;
	int rc = 0;

	for (i = 0; i < q->n && rc == 0; i++) {
		const struct bindv *b = &q->b[i];
		int k = (int)i + 1;

		switch (b->type) {
		case 'i': rc = db->eng->bind_int(st, k, b->i); break;
		case 'r': rc = db->eng->bind_real(st, k, b->r); break;
		default:
			rc = b->t ? db->eng->bind_text(st, k, b->t) :
			    db->eng->bind_null(st, k);
			break;
		}
	}
	if (rc != 0)
		return tr_err_set(err, TR_EDB, "cannot bind search parameter "
		    "%zu", i);
	return 0;
}

void
tr_search_init(struct tr_search *q)
{
	memset(q, 0, sizeof(*q));
	q->t0_min = q->t0_max = q->tdd_min = q->tdd_max = NAN;
}

void
tr_search_result_release(struct tr_search_result *r)
{
	size_t i;

	if (r == NULL)
		return;
	for (i = 0; i < r->n; i++) {
		struct tr_search_row *w = &r->rows[i];

		free(w->slug);
		free(w->manufacturer);
		free(w->manufacturer_name);
		free(w->name);
		free(w->type);
		free(w->status);
		free(w->created_at);
		free(w->qa_verdict);
	}
	free(r->rows);
	r->rows = NULL;
	r->n = 0;
	r->total = 0;
}

static int
empty(const char *s)
{
	return s == NULL || s[0] == '\0';
}

static int
check_range(const char *lo_name, double lo, const char *hi_name, double hi,
    struct tr_err *err)
{
	if (!isnan(lo) && !(lo >= 0 && lo <= 1))
		return tr_err_field(err, TR_EUSAGE, NULL, lo_name,
		    "must be a number within 0..1");
	if (!isnan(hi) && !(hi >= 0 && hi <= 1))
		return tr_err_field(err, TR_EUSAGE, NULL, hi_name,
		    "must be a number within 0..1");
	if (!isnan(lo) && !isnan(hi) && lo > hi)
		return tr_err_field(err, TR_EUSAGE, NULL, lo_name,
		    "is above '%s'", hi_name);
	return 0;
}

/* The sort keys and their fixed ORDER BY fragments: unknown values (a
 * product never checked) last in either direction, then the slug. */
static const struct {
	const char	*key;
	const char	*asc, *desc;
} sorts[] = {
	{ "slug", "p.slug", "p.slug DESC" },
	{ "name", "lower(v.name), p.slug", "lower(v.name) DESC, p.slug" },
	{ "manufacturer", "m.slug, p.slug", "m.slug DESC, p.slug" },
	{ "type", "v.type, p.slug", "v.type DESC, p.slug" },
	{ "t0", "d.t0 IS NULL, d.t0, p.slug",
	    "d.t0 IS NULL, d.t0 DESC, p.slug" },
	{ "tdd", "d.tdd IS NULL, d.tdd, p.slug",
	    "d.tdd IS NULL, d.tdd DESC, p.slug" },
	{ "qa", "q.verdict IS NULL, q.verdict, p.slug",
	    "q.verdict IS NULL, q.verdict DESC, p.slug" },
	{ "created", "v.created_at, p.slug", "v.created_at DESC, p.slug" },
};

/* The ORDER BY fragment of sort, or NULL when it is not a key. */
static const char *
order_by(const char *sort)
{
	int desc = sort != NULL && sort[0] == '-';
	size_t i;

	if (empty(sort))
		return sorts[0].asc;
	for (i = 0; i < sizeof(sorts) / sizeof(sorts[0]); i++)
		if (strcmp(sort + desc, sorts[i].key) == 0)
			return desc ? sorts[i].desc : sorts[i].asc;
	return NULL;
}

static int
validate(const struct tr_search *q, long *limit, struct tr_err *err)
{
	static const char *const verdicts[] = { "pass", "warn", "fail",
	    "not-applicable", "none", NULL };
	int rc, i;

	*limit = q->limit == 0 ? TR_SEARCH_LIMIT_DEFAULT : q->limit;
	if (*limit < 1 || *limit > TR_SEARCH_LIMIT_MAX)
		return tr_err_field(err, TR_EUSAGE, NULL, "limit",
		    "must be within 1..%d", TR_SEARCH_LIMIT_MAX);
	if (q->offset < 0 || q->offset > TR_SEARCH_OFFSET_MAX)
		return tr_err_field(err, TR_EUSAGE, NULL, "offset",
		    "must be within 0..%ld", TR_SEARCH_OFFSET_MAX);
	if (q->text != NULL && strlen(q->text) > TR_SEARCH_TEXT_MAX)
		return tr_err_field(err, TR_EUSAGE, NULL, "q",
		    "is longer than %d bytes", TR_SEARCH_TEXT_MAX);
	if ((rc = check_range("t0_min", q->t0_min, "t0_max", q->t0_max,
	    err)) < 0 || (rc = check_range("tdd_min", q->tdd_min, "tdd_max",
	    q->tdd_max, err)) < 0)
		return rc;
	if (!empty(q->qa)) {
		for (i = 0; verdicts[i] != NULL; i++)
			if (strcmp(q->qa, verdicts[i]) == 0)
				break;
		if (verdicts[i] == NULL)
			return tr_err_field(err, TR_EUSAGE, NULL, "qa",
			    "must be pass, warn, fail, not-applicable or none");
	}
	if (order_by(q->sort) == NULL)
		return tr_err_field(err, TR_EUSAGE, NULL, "sort", "must be "
		    "slug, name, manufacturer, type, t0, tdd, qa or created, "
		    "'-' before it for descending");
	return 0;
}

/* "%text%" in lower case with \, % and _ escaped by '\'. */
static char *
like_pattern(const char *text)
{
	size_t i, k = 0, n = strlen(text);
	char *p = malloc(2 * n + 3);

	if (p == NULL)
		return NULL;
	p[k++] = '%';
	for (i = 0; i < n; i++) {
		char c = text[i];

		if (c == '\\' || c == '%' || c == '_')
			p[k++] = '\\';
		p[k++] = c >= 'A' && c <= 'Z' ? (char)(c - 'A' + 'a') : c;
	}
	p[k++] = '%';
	p[k] = '\0';
	return p;
}

/* The visibility rule of tr_access_may_see, in SQL, for the version
 * alias x: published and withdrawn versions for everyone, every version
 * for reviewers and administrators, a manufacturer's own. */
static void
visible(struct qb *w, const char *x, const struct tr_principal *p)
{
	int all = p->role == TR_ROLE_ADMIN || p->role == TR_ROLE_REVIEWER;
	const char *mfr = p->role == TR_ROLE_MANUFACTURER &&
	    p->manufacturer[0] != '\0' ? p->manufacturer : NULL;

	qb_add(w, " (");
	qb_add(w, x);
	qb_add(w, ".status IN ('published', 'withdrawn')");
	qb_int(w, " OR 1 = ?", all);
	qb_text(w, " OR m.slug = ?)", mfr);
}

/* ", count": the versions of the product the principal may see. */
static void
visible_count(struct qb *w, const struct tr_principal *p)
{
	qb_add(w, ", (SELECT count(*) FROM product_version y WHERE "
	    "y.product_id = p.id AND");
	visible(w, "y", p);
	qb_add(w, ")");
}

/* The FROM and WHERE clauses, shared by the count and the page.  The
 * visibility rule is tr_access_may_see's, in SQL. */
static void
from_where(struct qb *w, const struct tr_search *q,
    const struct tr_principal *p, const char *pattern)
{
	qb_add(w, " FROM product p JOIN manufacturer m ON m.id = "
	    "p.manufacturer_id JOIN product_version v ON v.product_id = p.id "
	    "AND v.version = (SELECT max(x.version) FROM product_version x "
	    "WHERE x.product_id = p.id AND");
	visible(w, "x", p);
	qb_add(w, ")");
	qb_add(w, " LEFT JOIN qa_run q ON q.id = (SELECT max(r.id) FROM "
	    "qa_run r WHERE r.version_id = v.id) LEFT JOIN qa_derived d ON "
	    "d.run_id = q.id WHERE 1 = 1");
	if (pattern != NULL) {
		qb_text(w, " AND (lower(p.slug) LIKE ? ESCAPE '\\'", pattern);
		qb_text(w, " OR lower(v.name) LIKE ? ESCAPE '\\'", pattern);
		qb_text(w, " OR lower(m.name) LIKE ? ESCAPE '\\')", pattern);
	}
	if (!empty(q->manufacturer))
		qb_text(w, " AND m.slug = ?", q->manufacturer);
	if (!empty(q->type))
		qb_text(w, " AND v.type = ?", q->type);
	if (!isnan(q->t0_min))
		qb_real(w, " AND d.t0 >= ?", q->t0_min);
	if (!isnan(q->t0_max))
		qb_real(w, " AND d.t0 <= ?", q->t0_max);
	if (!isnan(q->tdd_min))
		qb_real(w, " AND d.tdd >= ?", q->tdd_min);
	if (!isnan(q->tdd_max))
		qb_real(w, " AND d.tdd <= ?", q->tdd_max);
	if (!empty(q->qa)) {
		if (strcmp(q->qa, "none") == 0)
			qb_add(w, " AND q.id IS NULL");
		else
			qb_text(w, " AND q.verdict = ?", q->qa);
	}
}

static double
col_real_or_nan(struct tr_db *db, struct tr_stmt *st, int i)
{
	enum tr_coltype t = db->eng->column_type(st, i);

	if (t == TR_COL_REAL || t == TR_COL_INT)
		return db->eng->column_real(st, i);
	return NAN;
}

static int
fetch_rows(struct tr_db *db, const struct qb *q, long limit,
    struct tr_search_result *out, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	if ((out->rows = calloc((size_t)limit, sizeof(*out->rows))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((rc = tr_db__prepare(db, q->sql, &st, err)) < 0)
		return rc;
	if ((rc = qb_bind(db, st, q, err)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1 && out->n < (size_t)limit) {
		struct tr_search_row *w = &out->rows[out->n++];

		w->slug = tr_db__col_dup(db, st, 0);
		w->manufacturer = tr_db__col_dup(db, st, 1);
		w->manufacturer_name = tr_db__col_dup(db, st, 2);
		w->name = tr_db__col_dup(db, st, 3);
		w->type = tr_db__col_dup(db, st, 4);
		w->version = (int)db->eng->column_int(st, 5);
		w->status = tr_db__col_dup(db, st, 6);
		w->created_at = tr_db__col_dup(db, st, 7);
		w->qa_verdict = tr_db__col_dup(db, st, 8);
		w->t0 = col_real_or_nan(db, st, 9);
		w->tdd = col_real_or_nan(db, st, 10);
		w->n_versions = (int)db->eng->column_int(st, 11);
		if (w->slug == NULL || w->manufacturer == NULL ||
		    w->manufacturer_name == NULL || w->name == NULL ||
		    w->type == NULL || w->status == NULL ||
		    w->created_at == NULL) {
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
			break;
		}
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

int
tr_db_search_products(struct tr_db *db, const struct tr_search *q,
    const struct tr_principal *p, struct tr_search_result *out,
    struct tr_err *err)
{
	struct qb *cnt = NULL, *page = NULL;
	struct tr_stmt *st = NULL;
	char *pattern = NULL;
	long limit;
	int rc;

	memset(out, 0, sizeof(*out));
	if ((rc = validate(q, &limit, err)) < 0)
		return rc;
	cnt = calloc(1, sizeof(*cnt));
	page = calloc(1, sizeof(*page));
	if (cnt == NULL || page == NULL || (!empty(q->text) &&
	    (pattern = like_pattern(q->text)) == NULL)) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	qb_add(cnt, "SELECT count(*)");
	from_where(cnt, q, p, pattern);
	qb_add(page, "SELECT p.slug, m.slug, m.name, v.name, v.type, "
	    "v.version, v.status, v.created_at, q.verdict, d.t0, d.tdd");
	visible_count(page, p);
	from_where(page, q, p, pattern);
	qb_add(page, " ORDER BY ");
	qb_add(page, order_by(q->sort));
	qb_int(page, " LIMIT ?", limit);
	qb_int(page, " OFFSET ?", q->offset);

	if ((rc = tr_db__prepare(db, cnt->sql, &st, err)) < 0 ||
	    (rc = qb_bind(db, st, cnt, err)) < 0 ||
	    (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	out->total = rc == 1 ? (long)db->eng->column_int(st, 0) : 0;
	tr_db__finalize(db, st);
	st = NULL;
	rc = fetch_rows(db, page, limit, out, err);
done:
	tr_db__finalize(db, st);
	free(pattern);
	free(cnt);
	free(page);
	return rc < 0 ? rc : 0;
}
