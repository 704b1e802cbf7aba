/* search.c - the catalog's product listing: filters, visibility and
 * pagination in SQL, over the search table search_entry (schema 0012:
 * one row per product and scope, kept by the registry's triggers, so a
 * search reads one narrow indexed table instead of finding each
 * product's latest visible version, QA run and summary).  The statement
 * is put together from fixed fragments only; every value the caller
 * gave is a bound parameter, so that no search text can change the
 * SQL. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db/db_int.h"
#include "qa/summary.h"

#define SQL_MAX		8192
#define MAX_BINDS	64

/* The summary's stored columns, as SQL fragments (fixed text): index c
 * is summary column c. */
static const char *const sum_sql[TR_SEARCH_SUM_COLS] = {
	"e.t_vis_front", "e.t_vis_back", "e.r_vis_front", "e.r_vis_back",
	"e.tdd_front", "e.tdd_back", "e.rdd_front", "e.rdd_back",
	"e.tdir_front", "e.tdir_back", "e.t_sol_front", "e.t_sol_back",
	"e.r_sol_front", "e.r_sol_back"
};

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
	int c;

	memset(q, 0, sizeof(*q));
	q->t0_min = q->t0_max = q->tdd_min = q->tdd_max = NAN;
	for (c = 0; c < TR_SEARCH_SUM_COLS; c++)
		q->sum_min[c] = q->sum_max[c] = NAN;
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
 * product never checked) last in either direction, then the slug.
 * Schema 0014 has an index per key and direction in these orders
 * (search_entry_by_KEY[_desc]; the slug's is the key), which SQLite's
 * planner takes for a sorted page, reading only its offset and limit. */
static const struct {
	const char	*key;
	const char	*asc, *desc;
} sorts[] = {
	{ "slug", "e.slug", "e.slug DESC" },
	{ "name", "lower(e.name), e.slug", "lower(e.name) DESC, e.slug" },
	{ "manufacturer", "e.mfr_slug, e.slug", "e.mfr_slug DESC, e.slug" },
	{ "type", "e.type, e.slug", "e.type DESC, e.slug" },
	{ "t0", "e.t0 IS NULL, e.t0, e.slug",
	    "e.t0 IS NULL, e.t0 DESC, e.slug" },
	{ "tdd", "e.tdd IS NULL, e.tdd, e.slug",
	    "e.tdd IS NULL, e.tdd DESC, e.slug" },
	{ "qa", "e.qa_verdict IS NULL, e.qa_verdict, e.slug",
	    "e.qa_verdict IS NULL, e.qa_verdict DESC, e.slug" },
	{ "created", "e.created_at, e.slug", "e.created_at DESC, e.slug" },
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
	for (i = 0; i < TR_SEARCH_SUM_COLS; i++) {
		char lo[40], hi[40];

		snprintf(lo, sizeof(lo), "%s_min", tr_summary_name(i));
		snprintf(hi, sizeof(hi), "%s_max", tr_summary_name(i));
		if ((rc = check_range(lo, q->sum_min[i], hi, q->sum_max[i],
		    err)) < 0)
			return rc;
	}
	if (order_by(q->sort) == NULL && tr_summary_find(q->sort +
	    (q->sort[0] == '-')) < 0)
		return tr_err_field(err, TR_EUSAGE, NULL, "sort", "must be "
		    "slug, name, manufacturer, type, t0, tdd, qa, created or "
		    "a summary column (t_vis_front, tdd_front, t_sol_front, "
		    "...), '-' before it for descending");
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

/* ---- the trigram candidates (SQLite, schema 0014) --------------------
 *
 * A text of 3 characters or more is looked up in search_trgm, the FTS5
 * trigram index of search_text, before the LIKE: up to TRGM_PROBES of
 * its trigrams (spread over it) are counted there, each up to
 * TRGM_RARE rows, and the rarest (up to TRGM_USE of those below
 * TRGM_RARE) make the candidate query, "t1" AND "t2" ...  Every row
 * whose search_text holds the text holds each of its trigrams (the
 * tokenizer folds the case of every letter, a superset of LIKE's ASCII
 * folding), so the candidates hold every match; the exact LIKE of
 * before is applied to them.  A FTS5 phrase reads the whole list of
 * each of its trigrams, so trigrams common to most rows ('sca' of
 * 'scale') are left out of the query; when every trigram probed is
 * common, the text matches many rows and the scan (which stops when
 * the page is full) is kept. */
#define TRGM_PROBES	6
#define TRGM_RARE	128
#define TRGM_USE	3
#define TRGM_PHRASE	(2 * 3 * 4 + 3)		/* a quoted trigram */

/* The offsets of the characters of s (n bytes) in off[0..] and the
 * end's, when s is well-formed UTF-8 (no overlong form, surrogate or
 * code point above U+10FFFF); returns the number of characters, or -1
 * when s is not UTF-8. */
static int
utf8_chars(const char *s, size_t n, size_t *off)
{
	const unsigned char *u = (const unsigned char *)s;
	size_t i = 0;
	int k = 0;

	while (i < n) {
		unsigned c = u[i], lo = 0x80, hi = 0xbf;
		size_t len, j;

		if (c < 0x80)
			len = 1;
		else if (c >= 0xc2 && c <= 0xdf)
			len = 2;
		else if (c >= 0xe0 && c <= 0xef) {
			len = 3;
			if (c == 0xe0)
				lo = 0xa0;
			else if (c == 0xed)
				hi = 0x9f;
		} else if (c >= 0xf0 && c <= 0xf4) {
			len = 4;
			if (c == 0xf0)
				lo = 0x90;
			else if (c == 0xf4)
				hi = 0x8f;
		} else
			return -1;
		if (i + len > n)
			return -1;
		for (j = 1; j < len; j++) {
			unsigned d = u[i + j];

			if (d < (j == 1 ? lo : 0x80) || d > (j == 1 ? hi : 0xbf))
				return -1;
		}
		off[k++] = i;
		i += len;
	}
	off[k] = n;
	return k;
}

/* The FTS5 phrase of bytes s[0..n): in double quotes, each '"' doubled. */
static void
phrase(char *out, const char *s, size_t n)
{
	size_t i, k = 0;

	out[k++] = '"';
	for (i = 0; i < n; i++) {
		if (s[i] == '"')
			out[k++] = '"';
		out[k++] = s[i];
	}
	out[k++] = '"';
	out[k] = '\0';
}

/* The candidate query for text into *out (malloc'ed), or *out = NULL
 * when the scan is to be used (fewer than 3 characters, not UTF-8,
 * every trigram probed common, or not SQLite). */
static int
trigram_query(struct tr_db *db, const char *text, char **out,
    struct tr_err *err)
{
	size_t off[TR_SEARCH_TEXT_MAX + 2], n = strlen(text);
	struct {
		char	 q[TRGM_PHRASE + 1];
		long	 rows;
	} pr[TRGM_PROBES], tmp;
	struct tr_stmt *st = NULL;
	int nc, nt, np = 0, i, j, k, rc = 0;
	char *q;

	*out = NULL;
	if (strcmp(tr_db_engine_name(db), "sqlite") != 0 ||
	    n > TR_SEARCH_TEXT_MAX || (nc = utf8_chars(text, n, off)) < 3)
		return 0;
	nt = nc - 2;			/* trigrams: one per start */
	for (i = 0; i < TRGM_PROBES && i < nt; i++) {
		int at = nt <= TRGM_PROBES ? i :
		    (int)((long)i * (nt - 1) / (TRGM_PROBES - 1));

		phrase(pr[np].q, text + off[at], off[at + 3] - off[at]);
		for (j = 0; j < np; j++)
			if (strcmp(pr[j].q, pr[np].q) == 0)
				break;
		if (j == np)
			np++;
	}
	if ((rc = tr_db__prepare(db, "SELECT count(*) FROM (SELECT 1 FROM "
	    "search_trgm WHERE search_trgm MATCH ? LIMIT ?)", &st, err)) < 0)
		return rc;
	for (i = 0; i < np; i++) {
		if ((rc = tr_db__bind(db, st, err, "ti", pr[i].q,
		    (int64_t)TRGM_RARE)) < 0 ||
		    (rc = tr_db__step(db, st, err)) < 0)
			goto done;
		pr[i].rows = rc == 1 ? (long)db->eng->column_int(st, 0) : 0;
		db->eng->reset(st);
		if (pr[i].rows == 0) {	/* no row holds it: none matches */
			np = i + 1;
			break;
		}
	}
	/* The rarest first (insertion sort: a handful). */
	for (i = 1; i < np; i++)
		for (j = i; j > 0 && pr[j].rows < pr[j - 1].rows; j--) {
			tmp = pr[j];
			pr[j] = pr[j - 1];
			pr[j - 1] = tmp;
		}
	rc = 0;
	if (np == 0 || pr[0].rows >= TRGM_RARE)
		goto done;
	if ((q = malloc(TRGM_USE * (TRGM_PHRASE + 5) + 1)) == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	q[0] = '\0';
	for (i = k = 0; i < np && i < TRGM_USE && pr[i].rows < TRGM_RARE;
	    i++) {
		if (i > 0) {
			memcpy(q + k, " AND ", 5);
			k += 5;
		}
		n = strlen(pr[i].q);
		memcpy(q + k, pr[i].q, n + 1);
		k += (int)n;
	}
	*out = q;
done:
	tr_db__finalize(db, st);
	return rc;
}

/* ---- the count from a copy of the search table (SQLite) ---------------
 *
 * The count of a full page is exact: with a text that most rows hold it
 * was a LIKE per row of the scope (about 70 ns each, most of it SQLite's
 * per-row work of calling a function: docs/performance.md), and a range
 * read its index.  Each connection keeps a copy of what the count
 * filters on, for every row of search_entry: scope, manufacturer, type,
 * verdict, the numbers, and search_text with its ASCII letters in lower
 * case, the texts of a scope one after another, each ended by a NUL.
 * The copy is taken again whenever the engine's stamp moved (any
 * commit, by this connection or another, or a schema change), and used
 * outside transactions only; so it holds what the count's statement
 * would read.
 *
 * The same answers as the SQL, row by row:
 * - the text: only a text of ASCII bytes without a newline is counted
 *   here (others go to the SQL, as before).  LIKE '%text%' folds ASCII
 *   letters only and compares character by character; an ASCII byte is
 *   a character of its own whatever surrounds it (SQLite's UTF-8
 *   decoder never takes one into a longer sequence), so an ASCII text
 *   matches where its folded bytes occur in the folded bytes of the
 *   row, which is what is searched.  LIKE reads a text up to its first
 *   NUL, and so does the copy; the text holds no NUL, so a match never
 *   spans two rows.
 * - a string equality (manufacturer, type, verdict): the same bytes;
 *   a value that is not a text, or holds a NUL, equals no bound text.
 * - a range: SQL NULL matches none (NaN here), integers and reals as
 *   numbers, a text or BLOB is above every number (SQLite's order),
 *   kept as +infinity: the bounds are within 0..1.
 * A row of another scope than 0 or 1, or a copy above COPY_MAX bytes,
 * and the copy is not used (the SQL counts). */
#define COPY_MAX	(64UL << 20)	/* bytes of a connection's copy */
#define COPY_NONE	UINT32_MAX	/* SQL NULL */
#define COPY_BAD	(UINT32_MAX - 1)	/* equals no text */
#define COPY_ABSENT	(UINT32_MAX - 2)	/* a text no row holds */
#define COPY_NUMS	(2 + TR_SEARCH_SUM_COLS)	/* t0, tdd, sums */

struct copy_row {
	uint32_t	 slug;		/* in strs */
	uint32_t	 mfr, type, qa;	/* in strs, or COPY_NONE, COPY_BAD */
	uint32_t	 sums;		/* the summary's columns: in sumv, from
					 * TR_SEARCH_SUM_COLS * sums; COPY_NONE
					 * when every one is NULL (most rows) */
	double		 num[2];	/* t0, tdd */
};

struct tr_search_copy {
	uint64_t	 stamp[3];
	int		 usable;	/* 0: the SQL counts (see above) */
	size_t		 n, cap;	/* rows */
	size_t		 start[3];	/* scope s: rows start[s]..start[s+1] */
	struct copy_row	*rows;
	uint32_t	*off;		/* row r's text: text + off[r] */
	char		*text;		/* folded texts, each NUL-ended */
	size_t		 text_len, text_cap;
	char		*strs;		/* NUL-ended strings */
	size_t		 strs_len, strs_cap;
	uint32_t	*htab;		/* the compared strings in strs, each
					 * once (open addressing, COPY_NONE
					 * free), so equal is the same offset */
	size_t		 hcap, hn;
	size_t		 freq[256];	/* of each byte in text */
	double		*sumv;
	size_t		 sumv_n, sumv_cap;	/* rows' summaries */
};

void
tr_db__search_copy_free(struct tr_search_copy *c)
{
	if (c == NULL)
		return;
	free(c->rows);
	free(c->off);
	free(c->text);
	free(c->strs);
	free(c->htab);
	free(c->sumv);
	free(c);
}

static size_t
copy_bytes(const struct tr_search_copy *c)
{
	return c->cap * (sizeof(*c->rows) + sizeof(*c->off)) + c->text_cap +
	    c->strs_cap + c->sumv_cap * TR_SEARCH_SUM_COLS * sizeof(double) +
	    c->hcap * sizeof(*c->htab);
}

/* Room for more bytes in *buf (*cap, doubling); 0, or -1 above COPY_MAX
 * or out of memory. */
static int
copy_grow(struct tr_search_copy *c, char **buf, size_t *cap, size_t need)
{
	size_t ncap = *cap ? *cap : 4096;
	char *nb;

	if (need <= *cap)
		return 0;
	while (ncap < need)
		ncap *= 2;
	if (copy_bytes(c) - *cap + ncap > COPY_MAX ||
	    (nb = realloc(*buf, ncap)) == NULL)
		return -1;
	*buf = nb;
	*cap = ncap;
	return 0;
}

static size_t
copy_hash(const char *p, size_t n)
{
	size_t h = 2166136261u, i;

	for (i = 0; i < n; i++)
		h = (h ^ (unsigned char)p[i]) * 16777619u;
	return h;
}

/* Where the string p (n bytes) is in c->htab: its slot, holding its
 * offset or COPY_NONE (free). */
static size_t
copy_slot(const struct tr_search_copy *c, const char *p, size_t n)
{
	size_t i = copy_hash(p, n) & (c->hcap - 1);

	while (c->htab[i] != COPY_NONE && !(strlen(c->strs + c->htab[i]) ==
	    n && memcmp(c->strs + c->htab[i], p, n) == 0))
		i = (i + 1) & (c->hcap - 1);
	return i;
}

/* The offset of the string v in the copy, or COPY_ABSENT. */
static uint32_t
copy_find(const struct tr_search_copy *c, const char *v)
{
	size_t i;

	if (c->hcap == 0)
		return COPY_ABSENT;
	i = copy_slot(c, v, strlen(v));
	return c->htab[i] == COPY_NONE ? COPY_ABSENT : c->htab[i];
}

/* Column i, a string compared for equality, into c->strs: once for each
 * distinct one when interned (intern != 0), else as it comes. */
static int
copy_str(struct tr_db *db, struct tr_stmt *st, int i,
    struct tr_search_copy *c, int intern, uint32_t *out)
{
	enum tr_coltype t = db->eng->column_type(st, i);
	const void *p;
	size_t n, k = 0;

	if (t == TR_COL_NULL) {
		*out = COPY_NONE;
		return 0;
	}
	p = db->eng->column_blob(st, i, &n);
	if (t != TR_COL_TEXT || (n > 0 && memchr(p, '\0', n) != NULL)) {
		*out = COPY_BAD;
		return 0;
	}
	if (intern) {
		if (2 * (c->hn + 1) > c->hcap) {	/* at most half full */
			size_t ncap = c->hcap ? 2 * c->hcap : 64, j;
			uint32_t *old = c->htab;
			size_t ocap = c->hcap;

			if (copy_bytes(c) + (ncap - ocap) * sizeof(*old) >
			    COPY_MAX || (c->htab = malloc(ncap *
			    sizeof(*old))) == NULL) {
				c->htab = old;
				return -1;
			}
			c->hcap = ncap;
			for (j = 0; j < ncap; j++)
				c->htab[j] = COPY_NONE;
			for (j = 0; j < ocap; j++)
				if (old[j] != COPY_NONE)
					c->htab[copy_slot(c, c->strs + old[j],
					    strlen(c->strs + old[j]))] = old[j];
			free(old);
		}
		k = copy_slot(c, p, n);
		if (c->htab[k] != COPY_NONE) {
			*out = c->htab[k];
			return 0;
		}
	}
	if (c->strs_len + n + 1 >= COPY_ABSENT ||
	    copy_grow(c, &c->strs, &c->strs_cap, c->strs_len + n + 1) < 0)
		return -1;
	if (n > 0)
		memcpy(c->strs + c->strs_len, p, n);
	c->strs[c->strs_len + n] = '\0';
	*out = (uint32_t)c->strs_len;
	c->strs_len += n + 1;
	if (intern) {
		c->htab[k] = *out;
		c->hn++;
	}
	return 0;
}

static double
copy_num(struct tr_db *db, struct tr_stmt *st, int i)
{
	switch (db->eng->column_type(st, i)) {
	case TR_COL_NULL:	return NAN;
	case TR_COL_INT:
	case TR_COL_REAL:	return db->eng->column_real(st, i);
	default:		return INFINITY;
	}
}

/* Room for more rows' summaries; 0, or -1 above COPY_MAX or out of
 * memory. */
static int
copy_grow_sums(struct tr_search_copy *c)
{
	size_t ncap = c->sumv_cap ? 2 * c->sumv_cap : 64;
	double *nv;

	if (copy_bytes(c) + (ncap - c->sumv_cap) * TR_SEARCH_SUM_COLS *
	    sizeof(double) > COPY_MAX || ncap >= COPY_BAD ||
	    (nv = realloc(c->sumv, ncap * TR_SEARCH_SUM_COLS *
	    sizeof(double))) == NULL)
		return -1;
	c->sumv = nv;
	c->sumv_cap = ncap;
	return 0;
}

/* Take the copy again into c (rows, texts; c->usable set). */
static int
copy_load(struct tr_db *db, struct tr_search_copy *c, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	char sql[1024];
	int rc, k, scope = 0;
	size_t len;

	c->usable = 0;
	c->n = c->text_len = c->strs_len = c->sumv_n = c->hn = 0;
	if (c->htab != NULL)
		memset(c->htab, 0xff, c->hcap * sizeof(*c->htab));
	memset(c->freq, 0, sizeof(c->freq));
	c->start[0] = c->start[1] = c->start[2] = 0;
	len = (size_t)snprintf(sql, sizeof(sql), "SELECT e.scope, e.mfr_slug, "
	    "e.type, e.qa_verdict, e.search_text, e.t0, e.tdd, e.slug");
	for (k = 0; k < TR_SEARCH_SUM_COLS; k++)
		len += (size_t)snprintf(sql + len, sizeof(sql) - len, ", %s",
		    sum_sql[k]);
	snprintf(sql + len, sizeof(sql) - len, " FROM search_entry e "
	    "ORDER BY e.scope, e.slug");
	/* The rows' arrays at their size (and a few more for rows that a
	 * commit adds meanwhile: they grow from there), not doubled. */
	if ((rc = tr_db__prepare(db, "SELECT count(*) FROM search_entry", &st,
	    err)) < 0 || (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 1 && db->eng->column_int(st, 0) >= 0 &&
	    db->eng->column_int(st, 0) < (int64_t)(COPY_MAX /
	    sizeof(*c->rows))) {
		size_t want = (size_t)db->eng->column_int(st, 0) + 16;
		struct copy_row *nr;
		uint32_t *no;

		if (want != c->cap) {
			if ((nr = realloc(c->rows, want * sizeof(*nr))) == NULL)
				goto nomem;
			c->rows = nr;
			if ((no = realloc(c->off, (want + 1) * sizeof(*no))) ==
			    NULL)
				goto nomem;
			c->off = no;
			c->cap = want;
		}
	}
	tr_db__finalize(db, st);
	if ((rc = tr_db__prepare(db, sql, &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct copy_row *w;
		const char *t;
		int64_t s;
		size_t n, j;

		if (db->eng->column_type(st, 0) != TR_COL_INT ||
		    (s = db->eng->column_int(st, 0)) < scope || s > 1)
			goto unusable;	/* not 0 or 1, or out of order */
		for (; scope < s; scope++)
			c->start[scope + 1] = c->n;
		if (c->n == c->cap) {
			size_t ncap = c->cap ? 2 * c->cap : 1024;
			struct copy_row *nr;
			uint32_t *no;

			if (copy_bytes(c) + (ncap - c->cap) * (sizeof(*nr) +
			    sizeof(*no)) > COPY_MAX)
				goto unusable;
			if ((nr = realloc(c->rows, ncap * sizeof(*nr))) == NULL)
				goto nomem;
			c->rows = nr;
			if ((no = realloc(c->off, (ncap + 1) * sizeof(*no))) ==
			    NULL)
				goto nomem;
			c->off = no;
			c->cap = ncap;
		}
		w = &c->rows[c->n];
		/* The slug is the page's key (below): a text without NUL. */
		if (copy_str(db, st, 1, c, 1, &w->mfr) < 0 ||
		    copy_str(db, st, 2, c, 1, &w->type) < 0 ||
		    copy_str(db, st, 3, c, 1, &w->qa) < 0 ||
		    copy_str(db, st, 7, c, 0, &w->slug) < 0 ||
		    w->slug == COPY_NONE || w->slug == COPY_BAD)
			goto unusable;
		w->num[0] = copy_num(db, st, 5);
		w->num[1] = copy_num(db, st, 6);
		w->sums = COPY_NONE;
		for (k = 0; k < TR_SEARCH_SUM_COLS; k++)
			if (db->eng->column_type(st, 8 + k) != TR_COL_NULL)
				break;
		if (k < TR_SEARCH_SUM_COLS) {
			if (c->sumv_n == c->sumv_cap && copy_grow_sums(c) < 0)
				goto unusable;
			w->sums = (uint32_t)c->sumv_n++;
			for (k = 0; k < TR_SEARCH_SUM_COLS; k++)
				c->sumv[w->sums * TR_SEARCH_SUM_COLS + k] =
				    copy_num(db, st, 8 + k);
		}
		/* As LIKE reads it: the value as text, to its first NUL. */
		t = db->eng->column_text(st, 4);
		n = t != NULL ? strlen(t) : 0;
		if (c->text_len + n + 1 >= UINT32_MAX ||
		    copy_grow(c, &c->text, &c->text_cap, c->text_len + n + 1) <
		    0)
			goto unusable;
		c->off[c->n] = (uint32_t)c->text_len;
		for (j = 0; j < n; j++) {
			char ch = t[j];

			ch = ch >= 'A' && ch <= 'Z' ? (char)(ch - 'A' + 'a') :
			    ch;
			c->freq[(unsigned char)ch]++;
			c->text[c->text_len++] = ch;
		}
		c->text[c->text_len++] = '\0';
		c->n++;
	}
	if (rc < 0)
		goto done;
	for (; scope < 2; scope++)
		c->start[scope + 1] = c->n;
	if (c->off != NULL)
		c->off[c->n] = (uint32_t)c->text_len;
	c->usable = c->off != NULL;
	rc = 0;
	goto done;
nomem:
	rc = tr_err_set(err, TR_ENOMEM, "out of memory");
	goto done;
unusable:
	rc = 0;			/* the SQL counts */
done:
	tr_db__finalize(db, st);
	return rc;
}

/* q's filters other than the text and scope, for the rows of the copy:
 * the strings compared, and each column with a range, its bounds (an
 * absent one is -/+infinity: every number and text passes it, NULL
 * (NaN) fails every comparison, as in SQL). */
struct copy_q {
	int		 mfr, type, qa;		/* a filter on each: */
	uint32_t	 mfr_id, type_id, qa_id;	/* its text in strs */
	int		 qa_none;		/* qa=none: verdict IS NULL */
	int		 n;
	int		 col[COPY_NUMS];
	double		 lo[COPY_NUMS], hi[COPY_NUMS];
};

static void
copy_q_init(struct copy_q *f, const struct tr_search_copy *c,
    const struct tr_search *q)
{
	const double *lo[COPY_NUMS], *hi[COPY_NUMS];
	int k;

	memset(f, 0, sizeof(*f));
	if ((f->mfr = !empty(q->manufacturer)))
		f->mfr_id = copy_find(c, q->manufacturer);
	if ((f->type = !empty(q->type)))
		f->type_id = copy_find(c, q->type);
	if (!empty(q->qa)) {
		f->qa_none = strcmp(q->qa, "none") == 0;
		if ((f->qa = !f->qa_none))
			f->qa_id = copy_find(c, q->qa);
	}
	lo[0] = &q->t0_min;
	hi[0] = &q->t0_max;
	lo[1] = &q->tdd_min;
	hi[1] = &q->tdd_max;
	for (k = 0; k < TR_SEARCH_SUM_COLS; k++) {
		lo[2 + k] = &q->sum_min[k];
		hi[2 + k] = &q->sum_max[k];
	}
	for (k = 0; k < COPY_NUMS; k++) {
		if (isnan(*lo[k]) && isnan(*hi[k]))
			continue;
		f->col[f->n] = k;
		f->lo[f->n] = isnan(*lo[k]) ? -INFINITY : *lo[k];
		f->hi[f->n] = isnan(*hi[k]) ? INFINITY : *hi[k];
		f->n++;
	}
}

/* Whether row w passes the filters f. */
static int
copy_filters(const struct tr_search_copy *c, const struct copy_row *w,
    const struct copy_q *f)
{
	int k;

	/* An interned text is equal to another at the same offset only;
	 * COPY_NONE, COPY_BAD and COPY_ABSENT equal nothing. */
	if ((f->mfr && w->mfr != f->mfr_id) ||
	    (f->type && w->type != f->type_id) ||
	    (f->qa && w->qa != f->qa_id) ||
	    (f->qa_none && w->qa != COPY_NONE))
		return 0;
	for (k = 0; k < f->n; k++) {
		int col = f->col[k];
		double v = col < 2 ? w->num[col] : w->sums == COPY_NONE ? NAN :
		    c->sumv[w->sums * TR_SEARCH_SUM_COLS + col - 2];

		if (!(v >= f->lo[k] && v <= f->hi[k]))
			return 0;
	}
	return 1;
}

/* visible()'s manufacturer rule for row w: 0 any row, 1 mfr_slug = mfr
 * (mfr: its offset, or COPY_ABSENT), -1 mfr_slug <> mfr (which NULL
 * fails, as in SQL). */
static int
copy_mfr(const struct copy_row *w, int mfr_rule, uint32_t mfr)
{
	if (mfr_rule == 0)
		return 1;
	if (mfr_rule > 0)
		return w->mfr == mfr;
	return w->mfr != COPY_NONE && w->mfr != mfr;
}

/* Match number k (from 0) is row r: note it for copy_count_scope's
 * nth and nlast; 1 when the walk is to stop. */
static int
copy_at(long k, long r, long nth, long nlast, long *at, long *at_last)
{
	if (nth < 0)
		return 0;
	if (k == nth)
		*at = r;
	if (k >= nth)
		*at_last = r;
	return k >= nlast;
}

/* The rows of one scope that match: rows lo..hi, the folded text nd
 * (n bytes, NULL: no text); mfr_rule 0: every row, 1: rows of mfr
 * only, -1: rows of other makers than mfr (visible()).  nth >= 0: the
 * row of the match after nth others into *at (untouched when there is
 * none), and of the match after nlast others, or of the last match when
 * there are fewer, into *at_last, where the walk stops. */
static long
copy_count_scope(const struct tr_search_copy *c, size_t lo, size_t hi,
    const struct copy_q *q, const char *nd, size_t n, int mfr_rule,
    uint32_t mfr, long nth, long nlast, long *at, long *at_last)
{
	const char *p, *end, *h;
	long total = 0;
	size_t r, j, k;

	if (nd == NULL) {
		for (r = lo; r < hi; r++)
			if (copy_mfr(&c->rows[r], mfr_rule, mfr) &&
			    copy_filters(c, &c->rows[r], q) &&
			    copy_at(total++, (long)r, nth, nlast, at, at_last))
				break;
		return total;
	}
	if (lo >= hi)
		return 0;
	/* Each hit of the text's rarest byte in the copy (its k-th), then
	 * the whole text there; after a match, the next row. */
	for (k = 0, j = 1; j < n; j++)
		if (c->freq[(unsigned char)nd[j]] <
		    c->freq[(unsigned char)nd[k]])
			k = j;
	p = c->text + c->off[lo];
	end = c->text + c->off[hi];
	r = lo;
	while ((size_t)(end - p) >= n && (h = memchr(p + k,
	    (unsigned char)nd[k], (size_t)(end - p) - n + 1)) != NULL) {
		p = h - k;
		for (j = 0; j < n && p[j] == nd[j]; j++)
			;
		if (j < n) {
			p++;
			continue;
		}
		while (c->text + c->off[r + 1] <= p)
			r++;
		if (copy_mfr(&c->rows[r], mfr_rule, mfr) &&
		    copy_filters(c, &c->rows[r], q) &&
		    copy_at(total++, (long)r, nth, nlast, at, at_last))
			break;
		p = c->text + c->off[r + 1];
	}
	return total;
}

/* The text of q for the copy, ASCII letters in lower case, into nd
 * (*n bytes; 0: no text); 0, or -1 when the SQL is to match it (a byte
 * beyond ASCII or a newline). */
static int
copy_text(const struct tr_search *q, char nd[TR_SEARCH_TEXT_MAX + 1],
    size_t *n)
{
	size_t i;

	*n = 0;
	if (empty(q->text))
		return 0;
	if ((*n = strlen(q->text)) > TR_SEARCH_TEXT_MAX)
		return -1;
	for (i = 0; i < *n; i++) {
		unsigned char ch = (unsigned char)q->text[i];

		if (ch >= 0x80 || ch == '\n')
			return -1;
		nd[i] = ch >= 'A' && ch <= 'Z' ? (char)(ch - 'A' + 'a') :
		    (char)ch;
	}
	nd[*n] = '\0';
	return 0;
}

/* The connection's copy, taken again if the stamp moved; *out NULL when
 * there is none to use (another engine, inside a transaction, or not
 * usable). */
static int
copy_fresh(struct tr_db *db, struct tr_search_copy **out,
    struct tr_err *err)
{
	struct tr_search_copy *c = db->scopy;
	uint64_t stamp[3];
	int rc;

	*out = NULL;
	if (db->eng->stamp == NULL || db->eng->stamp(db, stamp) != 1)
		return 0;
	if (c == NULL) {
		if ((c = calloc(1, sizeof(*c))) == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		db->scopy = c;
	} else if (memcmp(c->stamp, stamp, sizeof(stamp)) == 0)
		goto fresh;
	/* (Read after the stamp: the copy is at least as new as it.) */
	memcpy(c->stamp, stamp, sizeof(stamp));
	if ((rc = copy_load(db, c, err)) < 0) {
		memset(c->stamp, 0, sizeof(c->stamp));
		c->usable = 0;
		return rc;
	}
fresh:
	if (c->usable)
		*out = c;
	return 0;
}

/* Whether the connection has not changed since its copy was checked:
 * no commit anywhere, no change of its own. */
static int
copy_still(struct tr_db *db, const struct tr_search_copy *c)
{
	uint64_t stamp[3];

	return db->eng->stamp(db, stamp) == 1 &&
	    memcmp(c->stamp, stamp, sizeof(stamp)) == 0;
}

/* The count of q as p from the connection's copy: 1 with *total, 0 when
 * the SQL is to count (see above), < 0 on error. */
static int
copy_count(struct tr_db *db, const struct tr_search *q,
    const struct tr_principal *p, long *total, struct tr_err *err)
{
	struct tr_search_copy *c;
	struct copy_q f;
	char nd[TR_SEARCH_TEXT_MAX + 1];
	const char *mfr, *t;
	uint32_t mid;
	size_t n;
	int rc;

	if (copy_text(q, nd, &n) < 0)
		return 0;
	if ((rc = copy_fresh(db, &c, err)) < 0 || c == NULL)
		return rc;
	t = n ? nd : NULL;
	copy_q_init(&f, c, q);
	mfr = p->role == TR_ROLE_MANUFACTURER && p->manufacturer[0] != '\0' ?
	    p->manufacturer : NULL;
	mid = mfr != NULL ? copy_find(c, mfr) : COPY_ABSENT;
	if (p->role == TR_ROLE_ADMIN || p->role == TR_ROLE_REVIEWER)
		*total = copy_count_scope(c, c->start[1], c->start[2], &f, t, n,
		    0, 0, -1, -1, NULL, NULL);
	else if (mfr != NULL)
		*total = copy_count_scope(c, c->start[1], c->start[2], &f, t, n,
		    1, mid, -1, -1, NULL, NULL) + copy_count_scope(c,
		    c->start[0], c->start[1], &f, t, n, -1, mid, -1, -1, NULL,
		    NULL);
	else
		*total = copy_count_scope(c, c->start[0], c->start[1], &f, t, n,
		    0, 0, -1, -1, NULL, NULL);
	return 1;
}

/* The page's keys, for a page in slug order: the slugs of its first and
 * last rows (the match after q->offset others, and the one limit - 1
 * after it or the last), from the copy, so that the page's statement
 * reads the rows between them (slug >= ? AND slug <= ?) instead of
 * walking the rows before the page or between its matches.  The copy's
 * rows of a scope are in slug order (the table's key, the same bytes
 * compared), and it matches as the SQL does (above).  1 with *first,
 * *last (borrowed from the copy) and *cp; 0 when the page is to be read
 * from its offset (another order, a manufacturer's two scopes, a text
 * for the SQL, no copy, or the offset at or past the end). */
static int
copy_page_keys(struct tr_db *db, const struct tr_search *q,
    const struct tr_principal *p, long limit, const char **first,
    const char **last, struct tr_search_copy **cp, struct tr_err *err)
{
	int all = p->role == TR_ROLE_ADMIN || p->role == TR_ROLE_REVIEWER;
	struct tr_search_copy *c;
	struct copy_q f;
	char nd[TR_SEARCH_TEXT_MAX + 1];
	long at = -1, at_last = -1;
	size_t n;
	int rc;

	*first = *last = NULL;
	if (!(empty(q->sort) || strcmp(q->sort, "slug") == 0) ||
	    (p->role == TR_ROLE_MANUFACTURER && p->manufacturer[0] != '\0') ||
	    copy_text(q, nd, &n) < 0)
		return 0;
	if ((rc = copy_fresh(db, &c, err)) < 0 || c == NULL)
		return rc;
	copy_q_init(&f, c, q);
	copy_count_scope(c, c->start[all], c->start[all + 1], &f, n ? nd :
	    NULL, n, 0, 0, q->offset, q->offset + limit - 1, &at,
	    &at_last);
	if (at < 0 || at_last < at)
		return 0;
	*first = c->strs + c->rows[at].slug;
	*last = c->strs + c->rows[at_last].slug;
	*cp = c;
	return 1;
}

/* The visibility rule of tr_access_may_see, as the scope of the rows:
 * published and withdrawn versions for everyone (scope 0), every
 * version for reviewers and administrators (scope 1), and for a
 * manufacturer every version of its own products and the published and
 * withdrawn ones of the others. */
static void
visible(struct qb *w, const struct tr_principal *p)
{
	int all = p->role == TR_ROLE_ADMIN || p->role == TR_ROLE_REVIEWER;
	const char *mfr = p->role == TR_ROLE_MANUFACTURER &&
	    p->manufacturer[0] != '\0' ? p->manufacturer : NULL;

	if (all)
		qb_add(w, " e.scope = 1");
	else if (mfr != NULL) {
		qb_text(w, " ((e.scope = 1 AND e.mfr_slug = ?)", mfr);
		qb_text(w, " OR (e.scope = 0 AND e.mfr_slug <> ?))", mfr);
	} else
		qb_add(w, " e.scope = 0");
}

/* The FROM and WHERE clauses, shared by the count and the page.
 *
 * The text matches when the product's slug, its version's name or its
 * manufacturer's name, in lower case, holds it (a LIKE of "%text%", the
 * text's own % and _ escaped).  search_text is the three joined by a
 * newline, so one LIKE over it answers the same whenever the text holds
 * no newline (then a match cannot span two of them); with a newline,
 * the three are matched one by one (and on PostgreSQL the LIKE over
 * search_text as well, which every match passes, for its trigram index,
 * 0014).  On SQLite lower() and LIKE both fold ASCII letters only (and
 * LIKE folds them itself), so lower() of the column changes no answer
 * there and is left out.  fts, when not NULL (SQLite), is the trigram
 * candidate query (trigram_query): the rows are those of search_trgm's
 * candidates, then the LIKE.
 *
 * For the page (page != 0), the ranges are written "+e.col" so that
 * SQLite does not answer them from an index: looking up every row in
 * range and sorting them costs more than walking the rows in the page's
 * order (the key, or the sort's index of 0014) until the page is full
 * (the count, which needs no order, uses the indexes). */
static void
from_where(struct tr_db *db, struct qb *w, const struct tr_search *q,
    const struct tr_principal *p, const char *pattern, const char *fts,
    int page)
{
	int sqlite = strcmp(tr_db_engine_name(db), "sqlite") == 0;
	const char *pl = page ? "+" : "";
	char frag[64];

	if (fts != NULL)
		qb_text(w, " FROM search_trgm t CROSS JOIN search_entry e"
		    " ON e.product_id = t.rowid >> 1 AND e.scope = (t.rowid & 1)"
		    " WHERE search_trgm MATCH ? AND", fts);
	else
		qb_add(w, " FROM search_entry e WHERE");
	visible(w, p);
	if (pattern != NULL && strchr(pattern, '\n') == NULL)
		qb_text(w, sqlite ? " AND e.search_text LIKE ? ESCAPE '\\'" :
		    " AND lower(e.search_text) LIKE ? ESCAPE '\\'", pattern);
	else if (pattern != NULL) {
		if (!sqlite)
			qb_text(w, " AND lower(e.search_text) LIKE ? "
			    "ESCAPE '\\'", pattern);
		qb_text(w, " AND (lower(e.slug) LIKE ? ESCAPE '\\'", pattern);
		qb_text(w, " OR lower(e.name) LIKE ? ESCAPE '\\'", pattern);
		qb_text(w, " OR lower(e.mfr_name) LIKE ? ESCAPE '\\')",
		    pattern);
	}
	if (!empty(q->manufacturer))
		qb_text(w, " AND e.mfr_slug = ?", q->manufacturer);
	if (!empty(q->type))
		qb_text(w, " AND e.type = ?", q->type);
	if (!isnan(q->t0_min)) {
		snprintf(frag, sizeof(frag), " AND %se.t0 >= ?", pl);
		qb_real(w, frag, q->t0_min);
	}
	if (!isnan(q->t0_max)) {
		snprintf(frag, sizeof(frag), " AND %se.t0 <= ?", pl);
		qb_real(w, frag, q->t0_max);
	}
	if (!isnan(q->tdd_min)) {
		snprintf(frag, sizeof(frag), " AND %se.tdd >= ?", pl);
		qb_real(w, frag, q->tdd_min);
	}
	if (!isnan(q->tdd_max)) {
		snprintf(frag, sizeof(frag), " AND %se.tdd <= ?", pl);
		qb_real(w, frag, q->tdd_max);
	}
	{
		int c;

		for (c = 0; c < TR_SEARCH_SUM_COLS; c++) {
			if (!isnan(q->sum_min[c])) {
				snprintf(frag, sizeof(frag), " AND %s%s >= ?",
				    pl, sum_sql[c]);
				qb_real(w, frag, q->sum_min[c]);
			}
			if (!isnan(q->sum_max[c])) {
				snprintf(frag, sizeof(frag), " AND %s%s <= ?",
				    pl, sum_sql[c]);
				qb_real(w, frag, q->sum_max[c]);
			}
		}
	}
	if (!empty(q->qa)) {
		if (strcmp(q->qa, "none") == 0)
			qb_add(w, " AND e.qa_verdict IS NULL");
		else
			qb_text(w, " AND e.qa_verdict = ?", q->qa);
	}
}

/* " ORDER BY" and the fixed fragments of sort (validated). */
static void
add_order(struct qb *w, const char *sort)
{
	int c;

	qb_add(w, " ORDER BY ");
	if (order_by(sort) != NULL) {
		qb_add(w, order_by(sort));
		return;
	}
	/* Fixed fragments only: c indexes sum_sql. */
	c = tr_summary_find(sort + (sort[0] == '-'));
	qb_add(w, sum_sql[c]);
	qb_add(w, " IS NULL, ");
	qb_add(w, sum_sql[c]);
	qb_add(w, sort[0] == '-' ? " DESC, e.slug" : " ASC, e.slug");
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
		{
			int c;

			for (c = 0; c < TR_SEARCH_SUM_COLS; c++)
				w->sum[c] = col_real_or_nan(db, st, 11 + c);
		}
		w->n_versions = (int)db->eng->column_int(st, 11 +
		    TR_SEARCH_SUM_COLS);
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
	struct qb *cnt = NULL, *page = NULL, *kpage = NULL;
	struct tr_search_copy *c = NULL;
	struct tr_stmt *st = NULL;
	char *pattern = NULL, *fts = NULL;
	const char *key = NULL, *key_last = NULL;
	long limit;
	int rc, i;

	memset(out, 0, sizeof(*out));
	if ((rc = validate(q, &limit, err)) < 0)
		return rc;
	cnt = calloc(1, sizeof(*cnt));
	page = calloc(1, sizeof(*page));
	kpage = calloc(1, sizeof(*kpage));
	if (cnt == NULL || page == NULL || kpage == NULL || (!empty(q->text) &&
	    (pattern = like_pattern(q->text)) == NULL)) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	if ((rc = copy_page_keys(db, q, p, limit, &key, &key_last, &c,
	    err)) < 0)
		goto done;
	/* (With the keys, the page reads a handful of rows: no candidates.) */
	if (key == NULL && pattern != NULL && (rc = trigram_query(db, q->text,
	    &fts, err)) < 0)
		goto done;
	qb_add(cnt, "SELECT count(*)");
	from_where(db, cnt, q, p, pattern, fts, 0);
	qb_add(page, "SELECT e.slug, e.mfr_slug, e.mfr_name, e.name, e.type, "
	    "e.version, e.status, e.created_at, e.qa_verdict, e.t0, e.tdd");
	for (i = 0; i < TR_SEARCH_SUM_COLS; i++) {
		qb_add(page, ", ");
		qb_add(page, sum_sql[i]);
	}
	qb_add(page, ", e.n_versions");
	/* The same page between its first and last rows' keys. */
	*kpage = *page;
	from_where(db, page, q, p, pattern, fts, 1);
	add_order(page, q->sort);
	qb_int(page, " LIMIT ?", limit);
	qb_int(page, " OFFSET ?", q->offset);

	if (key != NULL) {
		from_where(db, kpage, q, p, pattern, NULL, 1);
		qb_text(kpage, " AND e.slug >= ?", key);
		qb_text(kpage, " AND e.slug <= ?", key_last);
		add_order(kpage, q->sort);
		qb_int(kpage, " LIMIT ?", limit);
		if ((rc = fetch_rows(db, kpage, limit, out, err)) < 0)
			goto done;
		/* A commit between the key and the page: from the offset. */
		if (!copy_still(db, c)) {
			tr_search_result_release(out);
			key = NULL;
		}
	}
	if (key == NULL && (rc = fetch_rows(db, page, limit, out, err)) < 0)
		goto done;
	/* A page that is not full ends the list: its total is known. */
	if (out->n < (size_t)limit && (out->n > 0 || q->offset == 0)) {
		out->total = q->offset + (long)out->n;
		goto done;
	}
	if ((rc = copy_count(db, q, p, &out->total, err)) != 0)
		goto done;	/* counted from the copy, or an error */
	if ((rc = tr_db__prepare(db, cnt->sql, &st, err)) < 0 ||
	    (rc = qb_bind(db, st, cnt, err)) < 0 ||
	    (rc = tr_db__step(db, st, err)) < 0)
		goto done;
	out->total = rc == 1 ? (long)db->eng->column_int(st, 0) : 0;
	rc = 0;
done:
	tr_db__finalize(db, st);
	free(fts);
	free(pattern);
	free(cnt);
	free(page);
	free(kpage);
	return rc < 0 ? rc : 0;
}
