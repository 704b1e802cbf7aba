/* migrate_to.c - copy an SQLite registry into an empty PostgreSQL one,
 * and compare two registries table by table by hashes ('transreg
 * migrate-to').
 *
 * The tables and their columns are the SQLite source's (PRAGMA
 * table_list and table_info, asked of the source only); schema_migration
 * is left out, as each engine keeps its own, and so are virtual tables
 * and their shadow tables (the trigram index of schema 0014, an index
 * of search_entry on PostgreSQL).  Tables are copied parents
 * first (PRAGMA foreign_key_list), rows in id order, each value bound by
 * its SQLite type.  On PostgreSQL the copy runs with
 * session_replication_role = replica, so that no trigger fires: the
 * append-only and transition triggers (review_event checks a transition
 * against the version's current status, which a copy has already moved
 * on) would refuse rows that are history.  That needs a superuser.
 *
 * A table's hash is the SHA-256 of its rows in id order, each value
 * canonical whatever the engine: a type tag (n, i, r, t, b), the length
 * of its text, ':' and the text: the decimal integer, the real as %.17g,
 * the text or the blob bytes; each row ends in '\n'. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/hash.h"
#include "db/db_int.h"

#define MAX_TABLES	64
#define MAX_COLS	64
#define MAX_NAME	64

struct table {
	char	name[MAX_NAME];
	int	ncols;
	char	cols[MAX_COLS][MAX_NAME];
	int	has_id;
	int	nparents;
	char	parents[MAX_TABLES][MAX_NAME];
	int	placed;
};

struct schema {
	int		n;
	struct table	t[MAX_TABLES];
};

static int
is_pg(const struct tr_db *db)
{
	return strcmp(db->eng->name, "postgresql") == 0;
}

/* Only [a-z0-9_] names are taken, so that they need no quoting rules
 * beyond the double quotes put around them. */
static int
plain_name(const char *s)
{
	size_t i;

	if (s == NULL || *s == '\0' || strlen(s) >= MAX_NAME)
		return 0;
	for (i = 0; s[i] != '\0'; i++)
		if (!((s[i] >= 'a' && s[i] <= 'z') || s[i] == '_' ||
		    (s[i] >= '0' && s[i] <= '9')))
			return 0;
	return 1;
}

static int
load_columns(struct tr_db *src, struct table *t, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	char sql[128];
	const char *c;
	int rc;

	snprintf(sql, sizeof(sql), "PRAGMA table_info(\"%s\")", t->name);
	if ((rc = tr_db__prepare(src, sql, &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(src, st, err)) == 1) {
		c = src->eng->column_text(st, 1);
		if (!plain_name(c) || t->ncols == MAX_COLS) {
			rc = tr_err_set(err, TR_EDB, "table '%s': cannot copy "
			    "column '%s'", t->name, c ? c : "");
			break;
		}
		snprintf(t->cols[t->ncols++], MAX_NAME, "%s", c);
		if (strcmp(c, "id") == 0)
			t->has_id = 1;
	}
	tr_db__finalize(src, st);
	if (rc == 0 && t->ncols == 0)
		rc = tr_err_set(err, TR_EDB, "table '%s' has no columns",
		    t->name);
	if (rc < 0)
		return rc;
	snprintf(sql, sizeof(sql), "PRAGMA foreign_key_list(\"%s\")",
	    t->name);
	if ((rc = tr_db__prepare(src, sql, &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(src, st, err)) == 1) {
		c = src->eng->column_text(st, 2);
		if (c == NULL || strcmp(c, t->name) == 0 ||
		    t->nparents == MAX_TABLES)
			continue;
		snprintf(t->parents[t->nparents++], MAX_NAME, "%s", c);
	}
	tr_db__finalize(src, st);
	return rc;
}

static int
placed(const struct schema *s, const char *name)
{
	int i;

	for (i = 0; i < s->n; i++)
		if (strcmp(s->t[i].name, name) == 0)
			return s->t[i].placed;
	return 1;			/* not copied: nothing to wait for */
}

/* The source's tables and columns, parents before children. */
static int
load_schema(struct tr_db *src, struct schema *s, struct tr_err *err)
{
	struct schema in;
	struct tr_stmt *st = NULL;
	const char *name;
	int i, k, ready, progress, rc;

	if (strcmp(src->eng->name, "sqlite") != 0)
		return tr_err_set(err, TR_EUSAGE, "the source must be an "
		    "SQLite registry, not %s", src->eng->name);
	memset(&in, 0, sizeof(in));
	/* Ordinary tables only: not the FTS5 index of schema 0014
	 * (search_trgm, a virtual table, and its shadow tables), which
	 * PostgreSQL has as an index of search_entry. */
	if ((rc = tr_db__prepare(src, "SELECT name FROM pragma_table_list "
	    "WHERE schema = 'main' AND type = 'table' AND "
	    "name NOT LIKE 'sqlite_%' AND name <> 'schema_migration' "
	    "ORDER BY name", &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(src, st, err)) == 1) {
		name = src->eng->column_text(st, 0);
		if (!plain_name(name) || in.n == MAX_TABLES) {
			rc = tr_err_set(err, TR_EDB, "cannot copy table '%s'",
			    name ? name : "");
			break;
		}
		snprintf(in.t[in.n++].name, MAX_NAME, "%s", name);
	}
	tr_db__finalize(src, st);
	if (rc < 0)
		return rc;
	for (i = 0; i < in.n; i++)
		if ((rc = load_columns(src, &in.t[i], err)) < 0)
			return rc;
	/* Topological order: repeatedly take every table whose parents are
	 * placed, in name order. */
	memset(s, 0, sizeof(*s));
	do {
		progress = 0;
		for (i = 0; i < in.n; i++) {
			if (in.t[i].placed)
				continue;
			for (ready = 1, k = 0; k < in.t[i].nparents; k++)
				ready &= placed(&in, in.t[i].parents[k]);
			if (!ready)
				continue;
			s->t[s->n++] = in.t[i];
			in.t[i].placed = 1;
			progress = 1;
		}
	} while (progress);
	if (s->n != in.n)
		return tr_err_set(err, TR_EDB, "the source's foreign keys form "
		    "a cycle; cannot order the copy");
	return 0;
}

/* "SELECT "a", "b" FROM "t" ORDER BY id" (or by every column). */
static int
select_sql(const struct table *t, char *buf, size_t len, struct tr_err *err)
{
	size_t o;
	int i, k;

	o = (size_t)snprintf(buf, len, "SELECT ");
	for (i = 0; i < t->ncols && o < len; i++)
		o += (size_t)snprintf(buf + o, len - o, "%s\"%s\"",
		    i ? ", " : "", t->cols[i]);
	if (o < len)
		o += (size_t)snprintf(buf + o, len - o, " FROM \"%s\" ORDER BY ",
		    t->name);
	if (t->has_id && o < len)
		o += (size_t)snprintf(buf + o, len - o, "\"id\"");
	for (k = 1; !t->has_id && k <= t->ncols && o < len; k++)
		o += (size_t)snprintf(buf + o, len - o, "%s%d", k > 1 ? ", " :
		    "", k);
	if (o >= len)
		return tr_err_set(err, TR_ETOOBIG, "table '%s': statement too "
		    "long", t->name);
	return 0;
}

static int
insert_sql(const struct table *t, char *buf, size_t len, struct tr_err *err)
{
	size_t o;
	int i;

	o = (size_t)snprintf(buf, len, "INSERT INTO \"%s\" (", t->name);
	for (i = 0; i < t->ncols && o < len; i++)
		o += (size_t)snprintf(buf + o, len - o, "%s\"%s\"",
		    i ? ", " : "", t->cols[i]);
	if (o < len)
		o += (size_t)snprintf(buf + o, len - o, ") VALUES (");
	for (i = 0; i < t->ncols && o < len; i++)
		o += (size_t)snprintf(buf + o, len - o, "%s?", i ? ", " : "");
	if (o < len)
		o += (size_t)snprintf(buf + o, len - o, ")");
	if (o >= len)
		return tr_err_set(err, TR_ETOOBIG, "table '%s': statement too "
		    "long", t->name);
	return 0;
}

/* Bind column i of the source row in from as parameter i + 1 of to. */
static int
bind_value(struct tr_db *src, struct tr_stmt *from, struct tr_db *dst,
    struct tr_stmt *to, int i)
{
	const void *p;
	size_t n;

	switch (src->eng->column_type(from, i)) {
	case TR_COL_INT:
		return dst->eng->bind_int(to, i + 1,
		    src->eng->column_int(from, i));
	case TR_COL_REAL:
		return dst->eng->bind_real(to, i + 1,
		    src->eng->column_real(from, i));
	case TR_COL_TEXT:
		return dst->eng->bind_text(to, i + 1,
		    src->eng->column_text(from, i));
	case TR_COL_BLOB:
		p = src->eng->column_blob(from, i, &n);
		return dst->eng->bind_blob(to, i + 1, p, n);
	case TR_COL_NULL:
	default:
		return dst->eng->bind_null(to, i + 1);
	}
}

static int
copy_table(struct tr_db *src, struct tr_db *dst, const struct table *t,
    long *rows, struct tr_err *err)
{
	struct tr_stmt *sel = NULL, *ins = NULL;
	char sql[4096];
	int i, rc;

	*rows = 0;
	if ((rc = select_sql(t, sql, sizeof(sql), err)) < 0 ||
	    (rc = tr_db__prepare(src, sql, &sel, err)) < 0)
		goto done;
	if ((rc = insert_sql(t, sql, sizeof(sql), err)) < 0 ||
	    (rc = tr_db__prepare(dst, sql, &ins, err)) < 0)
		goto done;
	while ((rc = tr_db__step(src, sel, err)) == 1) {
		dst->eng->reset(ins);
		for (i = 0; i < t->ncols; i++)
			if (bind_value(src, sel, dst, ins, i) < 0) {
				rc = tr_err_set(err, TR_EDB, "cannot bind "
				    "column '%s'", t->cols[i]);
				goto done;
			}
		if ((rc = tr_db__step(dst, ins, err)) < 0)
			goto done;
		(*rows)++;
	}
done:
	if (rc < 0 && err->where[0] == '\0')
		snprintf(err->where, sizeof(err->where), "table %s", t->name);
	tr_db__finalize(dst, ins);
	tr_db__finalize(src, sel);
	return rc < 0 ? rc : 0;
}

static int
count_rows(struct tr_db *db, const char *table, int64_t *n,
    struct tr_err *err)
{
	char sql[128];

	snprintf(sql, sizeof(sql), "SELECT count(*) FROM \"%s\"", table);
	return tr_db__run(db, err, n, sql, "");
}

int
tr_db_copy_to(struct tr_db *src, struct tr_db *dst,
    void (*progress)(const char *table, long rows, void *arg), void *arg,
    struct tr_err *err)
{
	struct schema *s;
	char sql[256];
	int64_t n;
	long rows;
	int i, in_src = 0, in_dst = 0, rc;

	if ((s = malloc(sizeof(*s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if (!is_pg(dst)) {
		rc = tr_err_set(err, TR_EUSAGE, "the target must be a "
		    "PostgreSQL registry (postgresql://...)");
		goto done;
	}
	/* A read transaction on the source: one snapshot for the copy. */
	if ((rc = tr_db__exec(src, "BEGIN", err)) < 0)
		goto done;
	in_src = 1;
	if ((rc = load_schema(src, s, err)) < 0)
		goto done;
	if ((rc = dst->eng->begin(dst, err)) < 0)
		goto done;
	in_dst = 1;
	/* Empty target: no products, and nothing else either, as copied
	 * ids would collide. */
	if ((rc = count_rows(dst, "product", &n, err)) < 0)
		goto done;
	if (n > 0) {
		rc = tr_err_set(err, TR_EEXISTS, "the target registry already "
		    "holds %lld product%s; migrate-to copies into an empty "
		    "registry only", (long long)n, n == 1 ? "" : "s");
		goto done;
	}
	for (i = 0; i < s->n; i++) {
		if ((rc = count_rows(dst, s->t[i].name, &n, err)) < 0)
			goto done;
		/* audit_chain's one row is made by the migration; the
		 * source's replaces it, with the audit log it describes. */
		if (n > 0 && strcmp(s->t[i].name, "audit_chain") != 0) {
			rc = tr_err_set(err, TR_EEXISTS, "the target registry "
			    "is not empty: table '%s' holds %lld rows; "
			    "migrate-to copies into an empty registry only",
			    s->t[i].name, (long long)n);
			goto done;
		}
	}
	if ((rc = tr_db__exec(dst, "SET LOCAL session_replication_role = "
	    "replica", err)) < 0) {
		char msg[sizeof(err->msg)];

		snprintf(msg, sizeof(msg), "%s", err->msg);
		rc = tr_err_set(err, TR_EPERM, "cannot disable the target's "
		    "triggers for the copy (SET session_replication_role "
		    "needs a PostgreSQL superuser): %.300s", msg);
		goto done;
	}
	if ((rc = tr_db__exec(dst, "DELETE FROM audit_chain", err)) < 0)
		goto done;
	for (i = 0; i < s->n; i++) {
		if ((rc = copy_table(src, dst, &s->t[i], &rows, err)) < 0)
			goto done;
		if (s->t[i].has_id) {
			snprintf(sql, sizeof(sql), "SELECT setval("
			    "pg_get_serial_sequence(?, 'id'), max(\"id\")) "
			    "FROM \"%s\"", s->t[i].name);
			if ((rc = tr_db__run(dst, err, NULL, sql, "t",
			    s->t[i].name)) < 0)
				goto done;
		}
		if (progress != NULL)
			progress(s->t[i].name, rows, arg);
	}
	rc = dst->eng->commit(dst, err);
	in_dst = 0;
done:
	if (in_dst)
		dst->eng->rollback(dst);
	if (in_src)
		src->eng->rollback(src);
	free(s);
	return rc;
}

static void
put_value(struct tr_sha256 *h, char tag, const void *p, size_t n)
{
	char head[32];
	int k = snprintf(head, sizeof(head), "%c%zu:", tag, n);

	tr_sha256_update(h, head, (size_t)k);
	if (n > 0)
		tr_sha256_update(h, p, n);
}

static int
hash_table(struct tr_db *db, const struct table *t, char hex[65],
    long *rows, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_sha256 h;
	char sql[4096], num[48];
	const void *p;
	size_t n;
	int i, k, rc;

	*rows = 0;
	tr_sha256_init(&h);
	if ((rc = select_sql(t, sql, sizeof(sql), err)) < 0 ||
	    (rc = tr_db__prepare(db, sql, &st, err)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		for (i = 0; i < t->ncols; i++) {
			switch (db->eng->column_type(st, i)) {
			case TR_COL_INT:
				k = snprintf(num, sizeof(num), "%lld",
				    (long long)db->eng->column_int(st, i));
				put_value(&h, 'i', num, (size_t)k);
				break;
			case TR_COL_REAL:
				k = snprintf(num, sizeof(num), "%.17g",
				    db->eng->column_real(st, i));
				put_value(&h, 'r', num, (size_t)k);
				break;
			case TR_COL_TEXT:
				p = db->eng->column_text(st, i);
				put_value(&h, 't', p, p ? strlen(p) : 0);
				break;
			case TR_COL_BLOB:
				p = db->eng->column_blob(st, i, &n);
				put_value(&h, 'b', p, n);
				break;
			case TR_COL_NULL:
			default:
				put_value(&h, 'n', NULL, 0);
				break;
			}
		}
		tr_sha256_update(&h, "\n", 1);
		(*rows)++;
	}
done:
	tr_db__finalize(db, st);
	tr_sha256_final_hex(&h, hex);
	return rc < 0 ? rc : 0;
}

static const struct table *
find_table(const struct schema *s, const char *name)
{
	int i;

	for (i = 0; i < s->n; i++)
		if (strcmp(s->t[i].name, name) == 0)
			return &s->t[i];
	return NULL;
}

int
tr_db_table_hash(struct tr_db *db, struct tr_db *schema_src,
    const char *table, char hex[65], long *rows, struct tr_err *err)
{
	struct schema *s;
	const struct table *t;
	int rc;

	hex[0] = '\0';
	*rows = 0;
	if ((s = malloc(sizeof(*s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((rc = load_schema(schema_src, s, err)) < 0)
		goto done;
	if ((t = find_table(s, table)) == NULL) {
		rc = tr_err_set(err, TR_ENOTFOUND, "no table '%s'", table);
		goto done;
	}
	rc = hash_table(db, t, hex, rows, err);
done:
	free(s);
	return rc;
}

int
tr_db_compare_to(struct tr_db *src, struct tr_db *dst,
    void (*cb)(const struct tr_table_cmp *c, void *arg), void *arg,
    long *n_bad, struct tr_err *err)
{
	struct schema *s;
	struct tr_table_cmp c;
	char hs[65], hd[65];
	long rs, rd, bad = 0;
	int i, rc;

	if (n_bad != NULL)
		*n_bad = 0;
	if ((s = malloc(sizeof(*s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((rc = load_schema(src, s, err)) < 0)
		goto done;
	for (i = 0; i < s->n; i++) {
		if ((rc = hash_table(src, &s->t[i], hs, &rs, err)) < 0 ||
		    (rc = hash_table(dst, &s->t[i], hd, &rd, err)) < 0)
			goto done;
		c.table = s->t[i].name;
		c.src_rows = rs;
		c.dst_rows = rd;
		c.src_sha256 = hs;
		c.dst_sha256 = hd;
		c.ok = rs == rd && strcmp(hs, hd) == 0;
		bad += !c.ok;
		if (cb != NULL)
			cb(&c, arg);
	}
	if (n_bad != NULL)
		*n_bad = bad;
done:
	free(s);
	return rc;
}
