/* test_search.c - the catalog's product search (db/search.c): filters,
 * visibility per role, the numeric ranges, LIKE escaping, pagination and
 * argument checks, and schema 0005 filling in the numbers of QA runs
 * stored before it.  Runs on SQLite, or on PostgreSQL under
 * $TRANSREG_TEST_PG.  The expected sets are written out by hand from
 * the fixtures below, not taken from a previous run. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "db/db.h"
#include "db/db_int.h"
#include "db/migrate_int.h"
#include "ingest/ingest.h"
#include "common/buf.h"
#include "qa/summary.h"
#include "tests/unit/test.h"
#include "tests/unit/testdb.h"

/* One product of the fixture. */
struct fix {
	const char	*slug, *name, *mfr, *mfr_name, *type;
	double		 t0, tdd;	/* < 0: no QA run */
	const char	*verdict;
	int		 publish;
};

static const struct fix fixtures[] = {
	{ "bare", "Bare Sheet", "alpha", "Alpha Glass", "glazing",
	    -1, -1, NULL, 1 },
	{ "clear-glass", "Clear Glass", "alpha", "Alpha Glass", "glazing",
	    0.8, 0.7, "pass", 1 },
	{ "frit-50", "Frit 50", "alpha", "Alpha Glass", "glazing",
	    0.5, 0.4, "warn", 1 },
	{ "hidden", "Hidden Sheet", "beta", "Beta Works", "panel",
	    0.9, 0.85, "pass", 0 },
	{ "panel-x", "Panel 100% _odd_", "beta", "Beta Works", "panel",
	    0.3, 0.25, "fail", 1 },
};
#define N_FIX (sizeof(fixtures) / sizeof(fixtures[0]))

static void
set_str(char **dst, const char *s)
{
	free(*dst);
	*dst = tr_strdup(s);
}

static void
store_qa(struct tr_db *db, const char *slug, int version, double t0,
    double tdd, const char *verdict)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db_qa_run run;
	char derived[256];

	snprintf(derived, sizeof(derived), "{\"t_normal\": {\"value\": %.17g},"
	    " \"t_dd\": {\"value\": %.17g}}", t0, tdd);
	memset(&run, 0, sizeof(run));
	run.ruleset = "transreg-qa/1";
	run.profile = "test";
	run.params_json = "{}";
	run.derived_json = derived;
	run.verdict = verdict;
	CHECK_INT(tr_db_qa_store(db, slug, version, &run, "test", NULL, &err),
	    0);
}

static void
publish(struct tr_db *db, const struct tr_principal *adm, const char *slug,
    int version, const char *verdict)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_review_req req;

	memset(&req, 0, sizeof(req));
	req.to = "published";
	req.reason = "test";
	if (verdict == NULL || strcmp(verdict, "fail") == 0)
		req.override_reason = "accepted for the test";
	CHECK_INT(tr_db_review(db, adm, slug, version, &req, &err), 0);
	if (err.code != 0)
		fprintf(stderr, "# %s@%d: %s\n", slug, version, err.msg);
}

/* The registry of fixtures[], plus a submitted version 2 of clear-glass
 * with T(0) = 0.1.  NULL when it cannot be built (a failed CHECK). */
static struct tr_db *
build(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_principal adm;
	struct tr_submission *sub = NULL;
	struct tr_db *db = testdb_open("search");
	char path[512];
	size_t i;
	int v;

	if (db == NULL)
		return NULL;
	CHECK_INT(tr_db_migrate(db, NULL, &err), 0);
	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &sub, &err), 0);
	if (sub == NULL) {
		testdb_drop(db);
		return NULL;
	}
	tr_principal_local(&adm, "cli:test");
	for (i = 0; i < N_FIX; i++) {
		const struct fix *f = &fixtures[i];

		set_str(&sub->product_slug, f->slug);
		set_str(&sub->product_name, f->name);
		set_str(&sub->manufacturer_slug, f->mfr);
		set_str(&sub->manufacturer_name, f->mfr_name);
		set_str(&sub->product_type, f->type);
		v = 0;
		CHECK_INT(tr_db_submit_as(db, sub, &adm, &v, &err), 0);
		CHECK_INT(v, 1);
		if (f->verdict != NULL)
			store_qa(db, f->slug, 1, f->t0, f->tdd, f->verdict);
		if (f->publish)
			publish(db, &adm, f->slug, 1, f->verdict);
	}
	set_str(&sub->product_slug, "clear-glass");
	set_str(&sub->product_name, "Clear Glass");
	set_str(&sub->manufacturer_slug, "alpha");
	set_str(&sub->manufacturer_name, "Alpha Glass");
	set_str(&sub->product_type, "glazing");
	CHECK_INT(tr_db_submit_as(db, sub, &adm, &v, &err), 0);
	CHECK_INT(v, 2);
	store_qa(db, "clear-glass", 2, 0.1, 0.05, "pass");
	tr_submission_free(sub);
	return db;
}

/* Run q as p and compare the slugs of the page with want (a
 * space-separated list, "" for none) and the total. */
static void
expect(struct tr_db *db, const struct tr_search *q,
    const struct tr_principal *p, long total, const char *want, int line)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_search_result r;
	char got[512] = "";
	size_t i, len = 0;
	int rc;

	rc = tr_db_search_products(db, q, p, &r, &err);
	if (rc != 0)
		test_fail(__FILE__, line, "search failed: %s", err.msg);
	for (i = 0; i < r.n; i++)
		len += (size_t)snprintf(got + len, sizeof(got) - len, "%s%s",
		    i ? " " : "", r.rows[i].slug);
	if (strcmp(got, want) != 0)
		test_fail(__FILE__, line, "got \"%s\", expected \"%s\"", got,
		    want);
	if (r.total != total)
		test_fail(__FILE__, line, "total %ld, expected %ld", r.total,
		    total);
	tr_search_result_release(&r);
}

#define EXPECT(q, p, total, want) expect(db, q, p, total, want, __LINE__)

void
search_filters(void)
{
	struct tr_principal anon;
	struct tr_search q;
	struct tr_db *db = build();

	if (db == NULL)
		return;
	tr_principal_anonymous(&anon);

	tr_search_init(&q);
	EXPECT(&q, &anon, 4, "bare clear-glass frit-50 panel-x");
	q.manufacturer = "alpha";
	EXPECT(&q, &anon, 3, "bare clear-glass frit-50");
	q.manufacturer = "nobody";
	EXPECT(&q, &anon, 0, "");
	tr_search_init(&q);
	q.type = "panel";
	EXPECT(&q, &anon, 1, "panel-x");

	/* T(0) and T_dd ranges, inclusive; a product without a QA run has
	 * no value and matches no bound. */
	tr_search_init(&q);
	q.t0_min = 0.4;
	EXPECT(&q, &anon, 2, "clear-glass frit-50");
	q.t0_max = 0.6;
	EXPECT(&q, &anon, 1, "frit-50");
	tr_search_init(&q);
	q.t0_min = 0.5;
	q.t0_max = 0.5;
	EXPECT(&q, &anon, 1, "frit-50");
	tr_search_init(&q);
	q.tdd_max = 0.3;
	EXPECT(&q, &anon, 1, "panel-x");
	q.tdd_min = 0.26;
	EXPECT(&q, &anon, 0, "");

	tr_search_init(&q);
	q.qa = "warn";
	EXPECT(&q, &anon, 1, "frit-50");
	q.qa = "fail";
	EXPECT(&q, &anon, 1, "panel-x");
	q.qa = "none";
	EXPECT(&q, &anon, 1, "bare");
	testdb_drop(db);
}

void
search_text(void)
{
	struct tr_principal anon;
	struct tr_search q;
	struct tr_db *db = build();

	if (db == NULL)
		return;
	tr_principal_anonymous(&anon);
	tr_search_init(&q);
	q.text = "GLASS";			/* name and manufacturer */
	EXPECT(&q, &anon, 3, "bare clear-glass frit-50");
	q.text = "frit";
	EXPECT(&q, &anon, 1, "frit-50");
	q.text = "beta work";			/* manufacturer name */
	EXPECT(&q, &anon, 1, "panel-x");
	/* LIKE's wildcards are literal characters. */
	q.text = "%";
	EXPECT(&q, &anon, 1, "panel-x");
	q.text = "_";
	EXPECT(&q, &anon, 1, "panel-x");
	q.text = "100%";
	EXPECT(&q, &anon, 1, "panel-x");
	q.text = "1_0";
	EXPECT(&q, &anon, 0, "");
	q.text = "\\";
	EXPECT(&q, &anon, 0, "");
	/* SQL in the text is text. */
	q.text = "' OR 1=1 --";
	EXPECT(&q, &anon, 0, "");
	q.text = "x'); DROP TABLE product; --";
	EXPECT(&q, &anon, 0, "");
	tr_search_init(&q);
	EXPECT(&q, &anon, 4, "bare clear-glass frit-50 panel-x");
	testdb_drop(db);
}

void
search_visibility(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_principal anon, rev, beta, alpha;
	struct tr_search_result r;
	struct tr_search q;
	struct tr_db *db = build();

	if (db == NULL)
		return;
	tr_principal_anonymous(&anon);
	memset(&rev, 0, sizeof(rev));
	rev.role = TR_ROLE_REVIEWER;
	snprintf(rev.label, sizeof(rev.label), "rev");
	memset(&beta, 0, sizeof(beta));
	beta.role = TR_ROLE_MANUFACTURER;
	snprintf(beta.label, sizeof(beta.label), "beta-lab");
	snprintf(beta.manufacturer, sizeof(beta.manufacturer), "beta");
	alpha = beta;
	snprintf(alpha.manufacturer, sizeof(alpha.manufacturer), "alpha");

	tr_search_init(&q);
	EXPECT(&q, &rev, 5, "bare clear-glass frit-50 hidden panel-x");
	EXPECT(&q, &beta, 5, "bare clear-glass frit-50 hidden panel-x");
	EXPECT(&q, &alpha, 4, "bare clear-glass frit-50 panel-x");

	/* The listed version is the latest one the reader may see: v1 (T(0)
	 * 0.8) for readers, the submitted v2 (0.1) for its owner and for
	 * reviewers. */
	q.t0_max = 0.2;
	EXPECT(&q, &anon, 0, "");
	EXPECT(&q, &beta, 0, "");
	EXPECT(&q, &alpha, 1, "clear-glass");
	EXPECT(&q, &rev, 1, "clear-glass");

	tr_search_init(&q);
	q.text = "clear";
	CHECK_INT(tr_db_search_products(db, &q, &anon, &r, &err), 0);
	CHECK_INT(r.n, 1);
	if (r.n == 1) {
		CHECK_INT(r.rows[0].version, 1);
		CHECK_STR(r.rows[0].status, "published");
		CHECK_STR(r.rows[0].qa_verdict, "pass");
		CHECK_STR(r.rows[0].manufacturer, "alpha");
		CHECK_STR(r.rows[0].manufacturer_name, "Alpha Glass");
		CHECK_STR(r.rows[0].name, "Clear Glass");
		CHECK_NEAR(r.rows[0].t0, 0.8, 1e-12);
		CHECK_NEAR(r.rows[0].tdd, 0.7, 1e-12);
	}
	tr_search_result_release(&r);
	CHECK_INT(tr_db_search_products(db, &q, &rev, &r, &err), 0);
	CHECK_INT(r.n, 1);
	if (r.n == 1) {
		CHECK_INT(r.rows[0].version, 2);
		CHECK_STR(r.rows[0].status, "submitted");
		CHECK_NEAR(r.rows[0].t0, 0.1, 1e-12);
	}
	tr_search_result_release(&r);
	q.text = "bare";
	CHECK_INT(tr_db_search_products(db, &q, &anon, &r, &err), 0);
	CHECK_INT(r.n, 1);
	if (r.n == 1) {
		CHECK(r.rows[0].qa_verdict == NULL);
		CHECK(isnan(r.rows[0].t0) && isnan(r.rows[0].tdd));
	}
	tr_search_result_release(&r);
	testdb_drop(db);
}

void
search_pages(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_principal anon;
	struct tr_search_result r;
	struct tr_search q;
	struct tr_db *db = build();

	if (db == NULL)
		return;
	tr_principal_anonymous(&anon);
	tr_search_init(&q);
	q.limit = 2;
	EXPECT(&q, &anon, 4, "bare clear-glass");
	q.offset = 2;
	EXPECT(&q, &anon, 4, "frit-50 panel-x");
	q.offset = 3;
	EXPECT(&q, &anon, 4, "panel-x");
	q.offset = 4;
	EXPECT(&q, &anon, 4, "");
	q.limit = 1;
	q.offset = 1;
	q.manufacturer = "alpha";
	EXPECT(&q, &anon, 3, "clear-glass");

	/* Bad arguments name the field; nothing is returned. */
	tr_search_init(&q);
	q.limit = TR_SEARCH_LIMIT_MAX + 1;
	CHECK_INT(tr_db_search_products(db, &q, &anon, &r, &err), TR_EUSAGE);
	CHECK_CONTAINS(err.where, "limit");
	CHECK_INT(r.n, 0);
	q.limit = -1;
	CHECK_INT(tr_db_search_products(db, &q, &anon, &r, &err), TR_EUSAGE);
	tr_search_init(&q);
	q.offset = -1;
	CHECK_INT(tr_db_search_products(db, &q, &anon, &r, &err), TR_EUSAGE);
	CHECK_CONTAINS(err.where, "offset");
	tr_search_init(&q);
	q.t0_min = 1.5;
	CHECK_INT(tr_db_search_products(db, &q, &anon, &r, &err), TR_EUSAGE);
	CHECK_CONTAINS(err.where, "t0_min");
	tr_search_init(&q);
	q.tdd_min = 0.6;
	q.tdd_max = 0.5;
	CHECK_INT(tr_db_search_products(db, &q, &anon, &r, &err), TR_EUSAGE);
	CHECK_CONTAINS(err.where, "tdd_min");
	tr_search_init(&q);
	q.qa = "great";
	CHECK_INT(tr_db_search_products(db, &q, &anon, &r, &err), TR_EUSAGE);
	CHECK_CONTAINS(err.where, "qa");
	tr_search_init(&q);
	{
		char big[TR_SEARCH_TEXT_MAX + 2];

		memset(big, 'a', sizeof(big) - 1);
		big[sizeof(big) - 1] = '\0';
		q.text = big;
		CHECK_INT(tr_db_search_products(db, &q, &anon, &r, &err),
		    TR_EUSAGE);
		CHECK_CONTAINS(err.where, "q");
	}
	tr_search_result_release(&r);
	testdb_drop(db);
}

/* A registry at schema 4 with QA runs (stored as before 0005: no
 * qa_derived row), then migrated: 0005 takes T(0) and T_dd from each
 * run's derived_json, NULL where the run has none, and the search uses
 * the latest run's. */
void
search_migration_backfill(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_principal adm;
	struct tr_submission *sub = NULL;
	struct tr_search_result r;
	struct tr_search q;
	struct tr_stmt *st = NULL;
	const struct tr_db__migration *m;
	struct tr_db *db = testdb_open("backfill");
	char path[512];
	int v = 0, applied = 0, row = 0;

	if (db == NULL)
		return;
	m = strcmp(tr_db_engine_name(db), "sqlite") == 0 ? tr_db__migrations :
	    tr_db__migrations_pg;
	CHECK_INT(tr_db__exec(db, "CREATE TABLE schema_migration (version "
	    "INTEGER PRIMARY KEY, name TEXT NOT NULL, sha256 TEXT NOT NULL, "
	    "applied_at TEXT NOT NULL)", &err), 0);
	for (; m->name != NULL && m->version <= 4; m++) {
		CHECK_INT(tr_db__exec(db, m->sql, &err), 0);
		CHECK_INT(tr_db__run(db, &err, NULL, "INSERT INTO schema_migration "
		    "(version, name, sha256, applied_at) VALUES (?, ?, 'test', "
		    "'2026-01-01T00:00:00Z')", "it", (int64_t)m->version,
		    m->name), 0);
	}
	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &sub, &err), 0);
	tr_principal_local(&adm, "cli:test");
	if (sub != NULL)
		CHECK_INT(tr_db_submit_as(db, sub, &adm, &v, &err), 0);
	tr_submission_free(sub);
	CHECK_INT(v, 1);
	CHECK_INT(tr_db__run(db, &err, NULL, "INSERT INTO qa_run (version_id, "
	    "ruleset, profile, params_json, derived_json, verdict, actor, "
	    "created_at) SELECT id, 'transreg-qa/1', 'default', '{}', ?, "
	    "'warn', 'test', '2026-01-01T00:00:00Z' FROM product_version", "t",
	    "{\"t_normal\": {\"value\": 0.375, \"source\": \"sphere\"}, "
	    "\"t_dd\": {\"value\": 0.25}}"), 0);
	CHECK_INT(tr_db__run(db, &err, NULL, "INSERT INTO qa_run (version_id, "
	    "ruleset, profile, params_json, derived_json, verdict, actor, "
	    "created_at) SELECT id, 'transreg-qa/1', 'default', '{}', ?, "
	    "'pass', 'test', '2026-01-02T00:00:00Z' FROM product_version", "t",
	    "{\"t_normal\": {\"value\": null}, \"t_dd\": {\"value\": "
	    "0.125}}"), 0);

	CHECK_INT(tr_db_migrate(db, &applied, &err), 0);
	CHECK(applied >= 1);
	CHECK_INT(tr_db_check_schema(db, &err), 0);
	CHECK_INT(tr_db__prepare(db, "SELECT t0, tdd FROM qa_derived ORDER BY "
	    "run_id", &st, &err), 0);
	while (st != NULL && tr_db__step(db, st, &err) == 1) {
		if (row == 0) {
			CHECK_NEAR(db->eng->column_real(st, 0), 0.375, 0);
			CHECK_NEAR(db->eng->column_real(st, 1), 0.25, 0);
		} else {
			CHECK_INT(db->eng->column_type(st, 0), TR_COL_NULL);
			CHECK_NEAR(db->eng->column_real(st, 1), 0.125, 0);
		}
		row++;
	}
	tr_db__finalize(db, st);
	CHECK_INT(row, 2);

	/* The latest run counts: no T(0), T_dd 0.125. */
	tr_search_init(&q);
	q.t0_min = 0.3;
	CHECK_INT(tr_db_search_products(db, &q, &adm, &r, &err), 0);
	CHECK_INT(r.total, 0);
	tr_search_result_release(&r);
	tr_search_init(&q);
	q.tdd_max = 0.2;
	q.qa = "pass";
	CHECK_INT(tr_db_search_products(db, &q, &adm, &r, &err), 0);
	CHECK_INT(r.total, 1);
	if (r.n == 1) {
		CHECK(isnan(r.rows[0].t0));
		CHECK_NEAR(r.rows[0].tdd, 0.125, 0);
	}
	tr_search_result_release(&r);
	testdb_drop(db);
}

/* A registry at schema 5 (before BSDF XML documents were kept) holding a
 * version submitted from 2011-SA1.XML as transreg stored it then: its
 * sets and raw files, no document.  Migrating it to the latest schema
 * reads the raw file again (0011): the version gets its document, every
 * block of both bands, and its bsdf_summary row, whose numbers are those
 * of the file (T_vis front 0.0959, T_sol front 0.1179: the column sums
 * test_bsdfdoc.c checks against the file) and the same as a version
 * submitted today. */
void
search_bsdf_backfill(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_principal adm;
	struct tr_submission *sub = NULL;
	struct tr_summary sm;
	struct tr_stmt *st = NULL;
	const struct tr_db__migration *m;
	struct tr_db *db = testdb_open("bsdfback");
	struct tr_buf fx;
	char dir[64], path[1200];
	const char *man = "{ \"format\": \"transreg-submission/1\", "
	    "\"manufacturer\": {\"slug\": \"lbnl\", \"name\": \"LBNL\"}, "
	    "\"product\": {\"slug\": \"sa1\", \"name\": \"sa1\", \"type\": "
	    "\"other\"}, \"measurements\": [ {\"kind\": \"bsdf\", \"format\": "
	    "\"bsdf-xml\", \"file\": \"2011-SA1.XML\", \"provenance\": "
	    "{\"lab\": \"LBNL\"}} ] }";
	int64_t n = -1;
	size_t i;
	int v = 0, applied = 0, row = 0;

	if (db == NULL)
		return;
	tr_buf_init(&fx, 0);
	snprintf(dir, sizeof(dir), "/tmp/tr-backfill-XXXXXX");
	CHECK(mkdtemp(dir) != NULL);
	snprintf(path, sizeof(path), "%s/../../shared/fixtures/bsdf-xml/"
	    "2011-SA1.XML", test_srcdir());
	CHECK_INT(tr_file_read(path, 0, &fx, &err), 0);
	snprintf(path, sizeof(path), "%s/2011-SA1.XML", dir);
	CHECK_INT(tr_file_write_atomic(path, fx.data, fx.len, &err), 0);
	snprintf(path, sizeof(path), "%s/manifest.json", dir);
	CHECK_INT(tr_file_write_atomic(path, man, strlen(man), &err), 0);

	m = strcmp(tr_db_engine_name(db), "sqlite") == 0 ? tr_db__migrations :
	    tr_db__migrations_pg;
	CHECK_INT(tr_db__exec(db, "CREATE TABLE schema_migration (version "
	    "INTEGER PRIMARY KEY, name TEXT NOT NULL, sha256 TEXT NOT NULL, "
	    "applied_at TEXT NOT NULL)", &err), 0);
	for (; m->name != NULL && m->version <= 5; m++) {
		CHECK_INT(tr_db__exec(db, m->sql, &err), 0);
		CHECK_INT(tr_db__run(db, &err, NULL, "INSERT INTO schema_migration "
		    "(version, name, sha256, applied_at) VALUES (?, ?, 'test', "
		    "'2026-01-01T00:00:00Z')", "it", (int64_t)m->version,
		    m->name), 0);
	}
	CHECK_INT(tr_ingest_manifest(path, &sub, &err), 0);
	if (sub != NULL) {
		/* What transreg stored before 0006: no document. */
		for (i = 0; i < sub->n_docs; i++)
			tr_bsdf_doc_release(&sub->docs[i]);
		free(sub->docs);
		sub->docs = NULL;
		sub->n_docs = 0;
		tr_principal_local(&adm, "cli:test");
		CHECK_INT(tr_db_submit_as(db, sub, &adm, &v, &err), 0);
	}
	tr_submission_free(sub);
	CHECK_INT(v, 1);

	CHECK_INT(tr_db_migrate(db, &applied, &err), 0);
	CHECK(applied >= 5);
	CHECK_INT(tr_db_check_schema(db, &err), 0);
	CHECK_INT(tr_db__run(db, &err, &n, "SELECT count(*) FROM bsdf_block",
	    ""), 0);
	CHECK_INT(n, 8);
	/* The summary of the file read today, to compare with. */
	{
		struct tr_gonio_set *sets = NULL;
		struct tr_bsdf_doc doc;
		size_t ns = 0;

		CHECK_INT(tr_ingest_bsdf_xml_doc("2011-SA1.XML", fx.data, fx.len,
		    NULL, &sets, &ns, &doc, &err), 0);
		CHECK_INT(tr_summary_of(&doc, &sm, &err), 0);
		for (i = 0; i < ns; i++)
			tr_gonio_set_release(&sets[i]);
		free(sets);
		tr_bsdf_doc_release(&doc);
	}
	CHECK_INT(tr_db__prepare(db, "SELECT t_vis_front, t_vis_back, "
	    "tdd_front, t_sol_front FROM bsdf_summary", &st, &err), 0);
	while (st != NULL && tr_db__step(db, st, &err) == 1) {
		CHECK_NEAR(db->eng->column_real(st, 0), 0.0959, 5e-5);
		CHECK_NEAR(db->eng->column_real(st, 0),
		    sm.v[TR_SUM_T_VIS_FRONT], 0);
		CHECK_NEAR(db->eng->column_real(st, 1),
		    sm.v[TR_SUM_T_VIS_BACK], 0);
		CHECK_NEAR(db->eng->column_real(st, 2),
		    sm.v[TR_SUM_TDD_FRONT], 0);
		CHECK_NEAR(db->eng->column_real(st, 3), 0.1179, 5e-5);
		row++;
	}
	tr_db__finalize(db, st);
	CHECK_INT(row, 1);
	/* Migrating again finds nothing to do. */
	CHECK_INT(tr_db_migrate(db, &applied, &err), 0);
	CHECK_INT(applied, 0);
	CHECK_INT(tr_db__run(db, &err, &n, "SELECT count(*) FROM bsdf_doc",
	    ""), 0);
	CHECK_INT(n, 1);
	unlink(path);
	snprintf(path, sizeof(path), "%s/2011-SA1.XML", dir);
	unlink(path);
	rmdir(dir);
	tr_buf_release(&fx);
	testdb_drop(db);
}
