/* db_pg.c - the PostgreSQL engine (libpq), for "postgresql://" and
 * "postgres://" URIs.
 *
 * Statements: the '?' parameters of db/ SQL are rewritten to $1..$n
 * (outside quoted strings, as db.c counts them) and every statement runs
 * through PQexecParams, at its first step(); its PGresult is kept and
 * step() walks its rows.  Nothing is prepared server-side, so an SQL
 * error shows at the first step, not at prepare().
 *
 * Parameters: integers and doubles are sent as text typed int8 and
 * float8 ("%.17g" round-trips exactly), strings as untyped text (the
 * server infers the column's type), BLOBs as binary bytea (format 1).
 *
 * Results are asked for in binary format: BYTEA comes back byte for byte
 * with no hex decoding or copy, and doubles exactly, whatever the
 * server's extra_float_digits.  Columns are decoded by type OID: int2,
 * int4, int8, oid and bool are TR_COL_INT; float4, float8 and numeric
 * TR_COL_REAL; bytea TR_COL_BLOB; text, varchar, char, name, json and
 * unknown TR_COL_TEXT; any other type is TR_COL_BLOB (its binary form).
 * column_text of a number formats it into a per-column scratch buffer.
 *
 * Transactions: begin() is BEGIN ISOLATION LEVEL READ COMMITTED, then a
 * transaction-level advisory lock that every writer takes
 * (pg_advisory_xact_lock(TR_PG_WRITE_LOCK)): as SQLite's BEGIN
 * IMMEDIATE, one write transaction at a time per database, so that the
 * "max(version) + 1" of a submission is computed and inserted before
 * the next writer reads it (per-product versions stay gapless and
 * unique).  READ COMMITTED takes a new snapshot per statement, so the
 * statements after the lock see everything committed before it.  Waits
 * are bounded by lock_timeout (as SQLite's busy_timeout); lock timeouts,
 * serialization failures and deadlocks are TR_EBUSY.  Readers take no
 * lock.  TR_DB_CREATE connects only (the admin creates the database;
 * 'transreg init' migrates it); TR_DB_READONLY makes every transaction
 * read-only.
 *
 * One connection per struct tr_db and no global state: each thread
 * (server worker) opens its own.
 *
 * Built as the plugin transreg-pg.so (with a copy of common/err.c, and
 * libpq), not into the library: libpq and the Kerberos, LDAP and TLS
 * libraries it brings would cost every command's start-up, PostgreSQL or
 * not.  db.c loads it when a PostgreSQL URI is opened and takes the
 * engine from tr_db_pg_plugin_engine (db_int.h). */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libpq-fe.h>

#include "db/db_int.h"

#define LOCK_TIMEOUT	"30s"
/* "transreg" in ASCII: the key of the advisory lock all writers take. */
#define TR_PG_WRITE_LOCK "8391086215289464167"

/* Type OIDs (server/catalog/pg_type.h; stable across versions). */
enum {
	OID_BOOL = 16, OID_BYTEA = 17, OID_CHAR = 18, OID_NAME = 19,
	OID_INT8 = 20, OID_INT2 = 21, OID_INT4 = 23, OID_TEXT = 25,
	OID_OID = 26, OID_JSON = 114, OID_FLOAT4 = 700, OID_FLOAT8 = 701,
	OID_UNKNOWN = 705, OID_BPCHAR = 1042, OID_VARCHAR = 1043,
	OID_NUMERIC = 1700
};

struct tr_stmt {
	PGconn		*conn;
	char		*sql;		/* with $n parameters */
	int		 nparams;
	char		**values;	/* NULL: SQL NULL */
	int		*lengths;
	int		*formats;
	Oid		*types;
	PGresult	*res;
	int		 executed;
	int		 row, nrows;
	char		(*scratch)[48];	/* column_text of numbers */
	int		 nscratch;
};

/* The message of an error result: the primary message and its detail,
 * else libpq's text on one line (no trailing newline).  The code comes
 * from the SQLSTATE: busy ones are TR_EBUSY; an undefined table is
 * TR_ENOTFOUND (db.c: no schema yet, as SQLite's failed prepare). */
static int
result_err(PGconn *conn, const PGresult *res, struct tr_err *err,
    const char *what)
{
	const char *state = res ? PQresultErrorField(res,
	    PG_DIAG_SQLSTATE) : NULL;
	const char *prim = res ? PQresultErrorField(res,
	    PG_DIAG_MESSAGE_PRIMARY) : NULL;
	const char *detail = res ? PQresultErrorField(res,
	    PG_DIAG_MESSAGE_DETAIL) : NULL;
	char buf[400], *q;
	size_t n;
	int code = TR_EDB;

	if (prim == NULL) {
		snprintf(buf, sizeof(buf), "%s", res ?
		    PQresultErrorMessage(res) : PQerrorMessage(conn));
		if (buf[0] == '\0')
			snprintf(buf, sizeof(buf), "%s", PQerrorMessage(conn));
		/* libpq's text ends in a newline and may hold more lines
		 * ("\n\tIs the server running..."): make it one line. */
		for (n = 0, q = buf; *q != '\0'; q++) {
			if (*q == '\n' || *q == '\t')
				*q = ' ';
			if (*q != ' ' || (n > 0 && buf[n - 1] != ' '))
				buf[n++] = *q;
		}
		while (n > 0 && buf[n - 1] == ' ')
			n--;
		buf[n] = '\0';
		prim = buf;
	}
	if (state != NULL) {
		if (strcmp(state, "40001") == 0 ||	/* serialization */
		    strcmp(state, "40P01") == 0 ||	/* deadlock */
		    strcmp(state, "55P03") == 0 ||	/* lock timeout */
		    strcmp(state, "57014") == 0)	/* statement timeout */
			code = TR_EBUSY;
		else if (strcmp(state, "53100") == 0)	/* disk full */
			code = TR_EIO;
		else if (strcmp(state, "42P01") == 0)	/* no such table */
			code = TR_ENOTFOUND;
	}
	if (detail != NULL)
		return tr_err_set(err, code, "%s: %s (%s)", what, prim, detail);
	return tr_err_set(err, code, "%s: %s", what, prim);
}

/* The URI with any password replaced by "***", for messages. */
static void
redact(const char *uri, char *out, size_t len)
{
	const char *p = strstr(uri, "://"), *at, *colon, *slash;

	snprintf(out, len, "%s", uri);
	if (p == NULL)
		return;
	p += 3;
	at = strchr(p, '@');
	colon = strchr(p, ':');
	slash = strchr(p, '/');
	if (at == NULL || colon == NULL || colon > at ||
	    (slash != NULL && slash < at))
		return;
	snprintf(out, len, "%.*s***%s", (int)(colon + 1 - uri), uri, at);
}

static void
ignore_notice(void *arg, const char *msg)
{
	(void)arg;
	(void)msg;
}

static int
pg_exec(struct tr_db *db, const char *sql, struct tr_err *err)
{
	PGresult *res = PQexec(db->conn, sql);
	ExecStatusType s = PQresultStatus(res);
	int rc = 0;

	if (s != PGRES_COMMAND_OK && s != PGRES_TUPLES_OK)
		rc = result_err(db->conn, res, err, "database");
	PQclear(res);
	return rc;
}

static int
pg_open(struct tr_db *db, const char *uri, int flags, struct tr_err *err)
{
	PGconn *conn;
	char shown[sizeof(err->where)];

	/* TR_DB_CREATE needs nothing here: the database is the admin's to
	 * create; 'transreg init' applies the migrations. */
	redact(uri, shown, sizeof(shown));
	if ((conn = PQconnectdb(uri)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	db->conn = conn;
	if (PQstatus(conn) != CONNECTION_OK) {
		result_err(conn, NULL, err, "cannot connect");
		snprintf(err->where, sizeof(err->where), "%s", shown);
		return err->code;
	}
	PQsetNoticeProcessor(conn, ignore_notice, NULL);
	if (pg_exec(db, "SET client_min_messages = warning; "
	    "SET client_encoding = 'UTF8'; "
	    "SET lock_timeout = '" LOCK_TIMEOUT "'", err) < 0 ||
	    ((flags & TR_DB_READONLY) && pg_exec(db, "SET "
	    "default_transaction_read_only = on", err) < 0)) {
		snprintf(err->where, sizeof(err->where), "%s", shown);
		return err->code;
	}
	return 0;
}

static void
pg_close(struct tr_db *db)
{
	PQfinish(db->conn);
	db->conn = NULL;
}

static void
pg_rollback(struct tr_db *db)
{
	PGresult *res;

	if (PQtransactionStatus(db->conn) == PQTRANS_IDLE)
		return;
	res = PQexec(db->conn, "ROLLBACK");
	PQclear(res);
}

static int
pg_begin(struct tr_db *db, struct tr_err *err)
{
	int rc;

	if ((rc = pg_exec(db, "BEGIN ISOLATION LEVEL READ COMMITTED",
	    err)) < 0)
		return rc;
	if ((rc = pg_exec(db, "SELECT pg_advisory_xact_lock("
	    TR_PG_WRITE_LOCK ")", err)) < 0)
		pg_rollback(db);	/* callers do not roll back a failed begin */
	return rc;
}

static int
pg_commit(struct tr_db *db, struct tr_err *err)
{
	PGresult *res = PQexec(db->conn, "COMMIT");
	int rc = 0;

	if (PQresultStatus(res) != PGRES_COMMAND_OK)
		rc = result_err(db->conn, res, err, "database");
	else if (strcmp(PQcmdStatus(res), "COMMIT") != 0)
		/* COMMIT of a failed transaction answers ROLLBACK. */
		rc = tr_err_set(err, TR_EDB, "database: transaction was rolled "
		    "back");
	PQclear(res);
	return rc;
}

/* Rewrite '?' to $1..$n outside quoted strings; *n gets the count. */
static char *
rewrite(const char *sql, int *n)
{
	const char *p;
	char *out, *o, quote = 0;
	size_t cap = strlen(sql) + 1;

	for (p = sql; *p != '\0'; p++)
		if (*p == '?')
			cap += 11;		/* "$" and up to 10 digits */
	if ((out = malloc(cap)) == NULL)
		return NULL;
	*n = 0;
	for (p = sql, o = out; *p != '\0'; p++) {
		if (quote != 0) {
			quote = *p == quote ? 0 : quote;
			*o++ = *p;
		} else if (*p == '\'' || *p == '"') {
			quote = *p;
			*o++ = *p;
		} else if (*p == '?') {
			o += snprintf(o, cap - (size_t)(o - out), "$%d", ++*n);
		} else {
			*o++ = *p;
		}
	}
	*o = '\0';
	return out;
}

static void
clear_bindings(struct tr_stmt *s)
{
	int i;

	for (i = 0; i < s->nparams; i++) {
		free(s->values[i]);
		s->values[i] = NULL;
		s->lengths[i] = 0;
		s->formats[i] = 0;
		s->types[i] = 0;
	}
}

static void
clear_result(struct tr_stmt *s)
{
	PQclear(s->res);
	s->res = NULL;
	s->executed = 0;
	s->row = -1;
	s->nrows = 0;
}

static void
pg_finalize(struct tr_stmt *s)
{
	if (s == NULL)
		return;
	clear_result(s);
	clear_bindings(s);
	free(s->values);
	free(s->lengths);
	free(s->formats);
	free(s->types);
	free(s->scratch);
	free(s->sql);
	free(s);
}

static int
pg_prepare(struct tr_db *db, const char *sql, struct tr_stmt **out,
    struct tr_err *err)
{
	struct tr_stmt *s;
	size_t np;

	if ((s = calloc(1, sizeof(*s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	s->conn = db->conn;
	s->row = -1;
	if ((s->sql = rewrite(sql, &s->nparams)) == NULL)
		goto nomem;
	np = (size_t)s->nparams + 1;
	if ((s->values = calloc(np, sizeof(*s->values))) == NULL ||
	    (s->lengths = calloc(np, sizeof(*s->lengths))) == NULL ||
	    (s->formats = calloc(np, sizeof(*s->formats))) == NULL ||
	    (s->types = calloc(np, sizeof(*s->types))) == NULL)
		goto nomem;
	*out = s;
	return 0;
nomem:
	pg_finalize(s);
	return tr_err_set(err, TR_ENOMEM, "out of memory");
}

/* Store parameter i (from 1) as n bytes of p; p == NULL binds NULL. */
static int
bind(struct tr_stmt *s, int i, const void *p, size_t n, int format, Oid type)
{
	char *v = NULL;

	if (i < 1 || i > s->nparams || n > 0x7fffffff)
		return TR_EDB;
	if (p != NULL) {
		if ((v = malloc(n + 1)) == NULL)
			return TR_ENOMEM;
		if (n > 0)
			memcpy(v, p, n);
		v[n] = '\0';
	}
	free(s->values[i - 1]);
	s->values[i - 1] = v;
	s->lengths[i - 1] = (int)n;
	s->formats[i - 1] = format;
	s->types[i - 1] = p != NULL ? type : 0;
	return 0;
}

static int
pg_bind_null(struct tr_stmt *s, int i)
{
	return bind(s, i, NULL, 0, 0, 0);
}

static int
pg_bind_int(struct tr_stmt *s, int i, int64_t v)
{
	char buf[32];
	int n = snprintf(buf, sizeof(buf), "%lld", (long long)v);

	return bind(s, i, buf, (size_t)n, 0, OID_INT8);
}

static int
pg_bind_real(struct tr_stmt *s, int i, double v)
{
	char buf[40];
	int n;

	if (isnan(v))
		n = snprintf(buf, sizeof(buf), "NaN");
	else if (isinf(v))
		n = snprintf(buf, sizeof(buf), v > 0 ? "Infinity" :
		    "-Infinity");
	else
		n = snprintf(buf, sizeof(buf), "%.17g", v);
	return bind(s, i, buf, (size_t)n, 0, OID_FLOAT8);
}

static int
pg_bind_text(struct tr_stmt *s, int i, const char *v)
{
	return bind(s, i, v, strlen(v), 0, 0);
}

static int
pg_bind_blob(struct tr_stmt *s, int i, const void *p, size_t n)
{
	static const char empty = 0;

	return bind(s, i, p ? p : &empty, n, 1, OID_BYTEA);
}

static int
pg_step(struct tr_stmt *s, struct tr_err *err)
{
	ExecStatusType st;

	if (!s->executed) {
		s->executed = 1;
		s->res = PQexecParams(s->conn, s->sql, s->nparams, s->types,
		    (const char *const *)s->values, s->lengths, s->formats, 1);
		st = PQresultStatus(s->res);
		if (st == PGRES_TUPLES_OK) {
			s->nrows = PQntuples(s->res);
		} else if (st != PGRES_COMMAND_OK) {
			result_err(s->conn, s->res, err, "database");
			clear_result(s);
			s->executed = 1;
			return err->code;
		}
		if (PQnfields(s->res) > s->nscratch) {
			free(s->scratch);
			s->nscratch = 0;
			if ((s->scratch = calloc((size_t)PQnfields(s->res),
			    sizeof(*s->scratch))) == NULL)
				return tr_err_set(err, TR_ENOMEM,
				    "out of memory");
			s->nscratch = PQnfields(s->res);
		}
	}
	if (s->row + 1 < s->nrows) {
		s->row++;
		return 1;
	}
	s->row = s->nrows;
	return 0;
}

static int
pg_reset(struct tr_stmt *s)
{
	clear_result(s);
	clear_bindings(s);
	return 0;
}

/* The current row's column i: its bytes, or NULL for SQL NULL (or no
 * such row or column). */
static const unsigned char *
cell(struct tr_stmt *s, int i, int *len, Oid *type)
{
	if (s->res == NULL || s->row < 0 || s->row >= s->nrows || i < 0 ||
	    i >= PQnfields(s->res) || PQgetisnull(s->res, s->row, i))
		return NULL;
	*len = PQgetlength(s->res, s->row, i);
	*type = PQftype(s->res, i);
	return (const unsigned char *)PQgetvalue(s->res, s->row, i);
}

static uint64_t
be(const unsigned char *p, int n)
{
	uint64_t v = 0;
	int k;

	for (k = 0; k < n; k++)
		v = v << 8 | p[k];
	return v;
}

/* NUMERIC's binary form: ndigits, weight, sign, dscale, then ndigits
 * base-10000 digits, all 16-bit big-endian. */
static double
numeric_value(const unsigned char *p, int len)
{
	int nd, weight, sign, k;
	double v = 0;

	if (len < 8)
		return 0;
	nd = (int16_t)be(p, 2);
	weight = (int16_t)be(p + 2, 2);
	sign = (int)be(p + 4, 2);
	if (sign == 0xC000)
		return NAN;
	if (sign == 0xD000 || sign == 0xF000)
		return sign == 0xD000 ? INFINITY : -INFINITY;
	if (len < 8 + 2 * nd)
		return 0;
	for (k = 0; k < nd; k++)
		v = v * 10000 + (double)be(p + 8 + 2 * k, 2);
	v *= pow(10000, weight - nd + 1);
	return sign == 0x4000 ? -v : v;
}

static enum tr_coltype
pg_column_type(struct tr_stmt *s, int i)
{
	int len;
	Oid t;

	if (cell(s, i, &len, &t) == NULL)
		return TR_COL_NULL;
	switch (t) {
	case OID_BOOL: case OID_INT2: case OID_INT4: case OID_INT8:
	case OID_OID:
		return TR_COL_INT;
	case OID_FLOAT4: case OID_FLOAT8: case OID_NUMERIC:
		return TR_COL_REAL;
	case OID_TEXT: case OID_VARCHAR: case OID_BPCHAR: case OID_NAME:
	case OID_CHAR: case OID_JSON: case OID_UNKNOWN:
		return TR_COL_TEXT;
	default:
		return TR_COL_BLOB;
	}
}

/* A number column as a double; *is_int set when it is an integer type.
 * 0 for anything else. */
static double
number(struct tr_stmt *s, int i, int64_t *iv, int *is_int)
{
	const unsigned char *p;
	int len;
	Oid t;
	union { uint32_t u; float f; } f4;
	union { uint64_t u; double d; } f8;

	*is_int = 0;
	*iv = 0;
	if ((p = cell(s, i, &len, &t)) == NULL)
		return 0;
	*is_int = 1;
	switch (t) {
	case OID_BOOL:
		*iv = len >= 1 && p[0] != 0;
		return (double)*iv;
	case OID_INT2:
		*iv = len == 2 ? (int16_t)be(p, 2) : 0;
		return (double)*iv;
	case OID_INT4:
		*iv = len == 4 ? (int32_t)be(p, 4) : 0;
		return (double)*iv;
	case OID_OID:
		*iv = len == 4 ? (int64_t)be(p, 4) : 0;
		return (double)*iv;
	case OID_INT8:
		*iv = len == 8 ? (int64_t)be(p, 8) : 0;
		return (double)*iv;
	}
	*is_int = 0;
	switch (t) {
	case OID_FLOAT4:
		f4.u = len == 4 ? (uint32_t)be(p, 4) : 0;
		return (double)f4.f;
	case OID_FLOAT8:
		f8.u = len == 8 ? be(p, 8) : 0;
		return f8.d;
	case OID_NUMERIC:
		return numeric_value(p, len);
	case OID_TEXT: case OID_VARCHAR: case OID_BPCHAR: case OID_NAME:
	case OID_CHAR: case OID_JSON: case OID_UNKNOWN:
		/* Text: as SQLite, the leading number of the string. */
		return strtod((const char *)p, NULL);
	default:
		return 0;
	}
}

static int64_t
pg_column_int(struct tr_stmt *s, int i)
{
	int64_t iv;
	int is_int;
	double d = number(s, i, &iv, &is_int);

	if (is_int)
		return iv;
	if (!(d > -9.2e18 && d < 9.2e18))	/* also NaN */
		return 0;
	return (int64_t)d;
}

static double
pg_column_real(struct tr_stmt *s, int i)
{
	int64_t iv;
	int is_int;
	double d = number(s, i, &iv, &is_int);

	return is_int ? (double)iv : d;
}

static const char *
pg_column_text(struct tr_stmt *s, int i)
{
	int64_t iv;
	int is_int, len;
	Oid t;
	const unsigned char *p = cell(s, i, &len, &t);
	double d;

	if (p == NULL)
		return NULL;
	switch (pg_column_type(s, i)) {
	case TR_COL_INT:
		number(s, i, &iv, &is_int);
		snprintf(s->scratch[i], sizeof(s->scratch[i]), "%lld",
		    (long long)iv);
		return s->scratch[i];
	case TR_COL_REAL:
		d = number(s, i, &iv, &is_int);
		snprintf(s->scratch[i], sizeof(s->scratch[i]), "%.17g", d);
		return s->scratch[i];
	default:
		/* libpq ends every value with a NUL byte. */
		return (const char *)p;
	}
}

static const void *
pg_column_blob(struct tr_stmt *s, int i, size_t *n)
{
	int len;
	Oid t;
	const unsigned char *p = cell(s, i, &len, &t);
	const char *text;

	*n = 0;
	if (p == NULL)
		return NULL;
	switch (pg_column_type(s, i)) {
	case TR_COL_INT:
	case TR_COL_REAL:
		text = pg_column_text(s, i);
		*n = strlen(text);
		return text;
	default:
		*n = (size_t)len;
		return p;
	}
}

static int
pg_after_migration(struct tr_db *db, int version, struct tr_err *err)
{
	/* schema_migration is the whole bookkeeping. */
	(void)db;
	(void)version;
	(void)err;
	return 0;
}

static int
pg_bulk_reads(struct tr_db *db, int on, struct tr_err *err)
{
	/* The rows come over the connection, copied once by libpq. */
	(void)db;
	(void)on;
	(void)err;
	return 0;
}

static const struct tr_db_engine pg_engine = {
	"postgresql",
	pg_open, pg_close, pg_exec, pg_begin, pg_commit, pg_rollback,
	pg_prepare, pg_bind_null, pg_bind_int, pg_bind_real, pg_bind_text,
	pg_bind_blob, pg_step, pg_reset, pg_column_type, pg_column_int,
	pg_column_real, pg_column_text, pg_column_blob, pg_finalize,
	pg_after_migration, pg_bulk_reads, NULL
};

int
tr_db_pg_plugin_abi(void)
{
	return TR_DB_PG_PLUGIN_ABI;
}

const struct tr_db_engine *
tr_db_pg_plugin_engine(void)
{
	return &pg_engine;
}
