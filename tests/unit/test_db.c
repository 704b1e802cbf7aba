/* test_db.c - the store on plain structs: migrations, a submission
 * stored and loaded back exactly, versions, ownership, atomicity.  On
 * SQLite (a temporary file); also on PostgreSQL when $TRANSREG_TEST_PG
 * names a test database, which each test empties (make check-pg). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app/app.h"
#include "common/hash.h"
#include "db/cache.h"
#include "db/db.h"
#include "db/db_int.h"
#include "db/migrate_int.h"
#include "tests/unit/test.h"
#include "tests/unit/testdb.h"

static int
n_migrations(const struct tr_db__migration *m)
{
	int n = 0;

	while (m[n].name != NULL)
		n++;
	return n;
}

static struct tr_db *
fresh_db(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = testdb_open("db");
	int applied = -1, have = 0, want = 0;

	if (db == NULL)
		return NULL;
	CHECK_STR(tr_db_engine_name(db), testdb_pg_uri() ? "postgresql" :
	    "sqlite");
	CHECK_INT(tr_db_schema_version(db, &have, &want, &err), 0);
	CHECK_INT(have, 0);	/* an empty database: no registry */
	CHECK_INT(tr_db_migrate(db, &applied, &err), 0);
	CHECK_INT(tr_db_schema_version(db, &have, &want, &err), 0);
	CHECK(want >= 3);
	/* Every migration compiled in, once (numbers may have gaps while
	 * branches that each add one are apart). */
	CHECK_INT(applied, n_migrations(testdb_pg_uri() ?
	    tr_db__migrations_pg : tr_db__migrations));
	CHECK_INT(have, want);
	return db;
}

static void
add_raw(struct tr_submission *s, const char *path, const char *text)
{
	struct tr_rawfile *f = &s->raw[s->n_raw++];

	f->path = strdup(path);
	f->size = strlen(text);
	f->data = (unsigned char *)strdup(text);
	tr_sha256_hex(f->data, f->size, f->sha256);
}

/* A small submission built by hand: one BTDF set with two incidences
 * (points and, in a second set, sectors) and one sphere curve. */
static struct tr_submission *
make_sub(const char *mfr, const char *product)
{
	struct tr_submission *s = calloc(1, sizeof(*s));
	struct tr_err err = TR_ERR_INIT;
	struct tr_incidence *inc;
	size_t i;

	tr_submission_init(s);
	s->manufacturer_slug = strdup(mfr);
	s->manufacturer_name = strdup("Maker");
	s->product_slug = strdup(product);
	s->product_name = strdup("Panel");
	s->product_type = strdup("translucent-panel");
	s->thickness_mm = 70;
	s->diffuse_reflectance = 0.21;
	s->manifest_json = strdup("{}");
	s->raw = calloc(3, sizeof(*s->raw));
	add_raw(s, "manifest.json", "{}");
	add_raw(s, "a.txt", "#format: BSDF\n");
	add_raw(s, "s.csv", "theta_deg,value\n0,0.2\n");
	s->sets = calloc(2, sizeof(*s->sets));
	s->n_sets = 2;
	tr_provenance_init(&s->sets[0].prov);
	tr_provenance_init(&s->sets[1].prov);
	s->sets[0].kind = TR_KIND_BTDF;
	s->sets[0].format = strdup("pab-opto");
	s->sets[0].prov.lab = strdup("Lab");
	s->sets[0].prov.relative_uncertainty = 0.15;
	s->sets[0].inc = calloc(2, sizeof(*inc));
	s->sets[0].n_inc = 2;
	for (i = 0; i < 2; i++) {
		inc = &s->sets[0].inc[i];
		CHECK_INT(tr_incidence_alloc(inc, 3 + i, 0, &err), 0);
		inc->theta_in_deg = 30.0 * (double)i;
		inc->phi_in_deg = 90.0 * (double)i;
		inc->theta_deg[0] = 0.1;
		inc->phi_deg[1] = 359.5;
		inc->value[2] = 1.0 / 3.0;
		inc->source = strdup("a.txt");
	}
	s->sets[1].kind = TR_KIND_BRDF;
	s->sets[1].side = TR_SIDE_BACK;
	s->sets[1].layout = TR_LAYOUT_SECTORS;
	s->sets[1].format = strdup("sector-grid");
	s->sets[1].inc = calloc(1, sizeof(*inc));
	s->sets[1].n_inc = 1;
	inc = &s->sets[1].inc[0];
	CHECK_INT(tr_incidence_alloc(inc, 2, 1, &err), 0);
	inc->theta_lo_deg[1] = 15;
	inc->theta_hi_deg[1] = 30;
	inc->phi_lo_deg[1] = 340;
	inc->phi_hi_deg[1] = 380;
	inc->value[1] = 0.07;
	s->curves = calloc(1, sizeof(*s->curves));
	s->n_curves = 1;
	tr_provenance_init(&s->curves[0].prov);
	s->curves[0].format = strdup("csv");
	s->curves[0].source = strdup("s.csv");
	CHECK_INT(tr_sphere_curve_alloc(&s->curves[0], 2, &err), 0);
	s->curves[0].theta_deg[1] = 75;
	s->curves[0].value[0] = 0.24;
	s->curves[0].value[1] = 0.085;
	s->curves[0].uncertainty[0] = 0.012;
	tr_submission_hash(s);
	return s;
}

/* What store.c relies on from an engine: '?' rewritten only outside
 * quotes, values back with their types, BLOBs byte for byte. */
static void
check_engine_basics(struct tr_db *db)
{
	static const unsigned char bytes[5] = { 0, 'a', 0, 0xff, '\n' };
	struct tr_err err = TR_ERR_INIT;
	struct tr_stmt *st = NULL;
	const void *p;
	size_t n = 99;
	int64_t id = -1;

	CHECK_INT(tr_db__run(db, &err, &id, "SELECT count(*) FROM audit_log "
	    "WHERE actor = '?' OR action = ?", "tt", "x", "y"),
	    TR_EUSAGE);		/* the quoted '?' is not a parameter */
	CHECK_INT(tr_db__run(db, &err, &id, "SELECT count(*) + 7 FROM "
	    "audit_log WHERE actor <> '?' AND action = ?", "t", "x"), 0);
	CHECK_INT(id, 7);
	if (tr_db__prepare(db, "SELECT ?, ?, ?, ?, ?, ?", &st, &err) < 0) {
		CHECK_STR(err.msg, "");
		return;
	}
	CHECK_INT(tr_db__bind(db, st, &err, "irtbbn", (int64_t)-5000000000,
	    0.1, "\xc3\xa9t\xc3\xa9", (const void *)bytes, sizeof(bytes),
	    (const void *)NULL, (size_t)0), 0);
	CHECK_INT(tr_db__step(db, st, &err), 1);
	CHECK_INT(db->eng->column_type(st, 0), TR_COL_INT);
	CHECK_INT(db->eng->column_int(st, 0), -5000000000);
	CHECK_INT(db->eng->column_type(st, 1), TR_COL_REAL);
	CHECK(db->eng->column_real(st, 1) == 0.1);
	CHECK_INT(db->eng->column_type(st, 2), TR_COL_TEXT);
	CHECK_STR(db->eng->column_text(st, 2), "\xc3\xa9t\xc3\xa9");
	CHECK_INT(db->eng->column_type(st, 3), TR_COL_BLOB);
	p = db->eng->column_blob(st, 3, &n);
	CHECK_INT(n, sizeof(bytes));
	CHECK(p != NULL && memcmp(p, bytes, sizeof(bytes)) == 0);
	CHECK_INT(db->eng->column_type(st, 4), TR_COL_BLOB);
	p = db->eng->column_blob(st, 4, &n);
	CHECK_INT(n, 0);
	CHECK_INT(db->eng->column_type(st, 5), TR_COL_NULL);
	CHECK_INT(tr_db__step(db, st, &err), 0);
	tr_db__finalize(db, st);
}

void
db_migrate_is_idempotent(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = fresh_db();
	int applied = -1, have = 0, want = 0;

	CHECK_INT(tr_db_migrate(db, &applied, &err), 0);
	CHECK_INT(applied, 0);
	CHECK_INT(tr_db_schema_version(db, &have, &want, &err), 0);
	CHECK_INT(have, want);
	CHECK_INT(tr_db_check_schema(db, &err), 0);
	check_engine_basics(db);
	testdb_drop(db);
}

void
db_roundtrip_exact(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = fresh_db();
	struct tr_submission *s = make_sub("maker", "panel");
	struct tr_version *v = NULL;
	const struct tr_incidence *a, *b;
	int version = 0;
	size_t i;

	CHECK_INT(tr_db_submit(db, s, "test", &version, &err), 0);
	CHECK_INT(version, 1);
	CHECK_INT(tr_db_load_version(db, "panel", 0, TR_DB_LOAD_RAW, &v, &err),
	    0);
	if (v == NULL)
		goto done;
	CHECK_INT(v->version, 1);
	CHECK_STR(v->status, "submitted");
	CHECK_STR(v->sub.content_sha256, s->content_sha256);
	CHECK_INT(v->sub.n_sets, 2);
	CHECK_INT(v->sub.sets[0].n_inc, 2);
	for (i = 0; i < 2; i++) {
		a = &s->sets[0].inc[i];
		b = &v->sub.sets[0].inc[i];
		CHECK_INT(b->n, a->n);
		CHECK(memcmp(a->theta_deg, b->theta_deg, a->n * 8) == 0);
		CHECK(memcmp(a->phi_deg, b->phi_deg, a->n * 8) == 0);
		CHECK(memcmp(a->value, b->value, a->n * 8) == 0);
		CHECK_STR(b->source, "a.txt");
	}
	CHECK_NEAR(v->sub.sets[0].inc[1].theta_in_deg, 30, 0);
	CHECK_STR(v->sub.sets[0].prov.lab, "Lab");
	CHECK_NEAR(v->sub.sets[0].prov.relative_uncertainty, 0.15, 0);
	CHECK_NEAR(v->sub.sets[0].prov.illuminated_diameter_mm, -1, 0);
	b = &v->sub.sets[1].inc[0];
	CHECK_INT(v->sub.sets[1].layout, TR_LAYOUT_SECTORS);
	CHECK_INT(v->sub.sets[1].side, TR_SIDE_BACK);
	CHECK_INT(v->sub.sets[1].kind, TR_KIND_BRDF);
	CHECK(b->theta_lo_deg != NULL);
	if (b->theta_lo_deg != NULL) {
		CHECK_NEAR(b->theta_hi_deg[1], 30, 0);
		CHECK_NEAR(b->phi_hi_deg[1], 380, 0);
		CHECK_NEAR(b->value[1], 0.07, 0);
	}
	CHECK_INT(v->sub.n_curves, 1);
	CHECK_NEAR(v->sub.curves[0].value[1], 0.085, 0);
	CHECK_NEAR(v->sub.curves[0].uncertainty[0], 0.012, 0);
	CHECK_STR(v->sub.curves[0].source, "s.csv");
	CHECK_INT(v->sub.n_raw, 3);
	CHECK_STR(v->sub.raw[1].path, "a.txt");
	CHECK_INT(v->sub.raw[1].size, 14);
	CHECK(memcmp(v->sub.raw[1].data, "#format: BSDF\n", 14) == 0);
	CHECK_NEAR(v->sub.thickness_mm, 70, 0);
	CHECK_NEAR(v->sub.diffuse_reflectance, 0.21, 0);
	CHECK_NEAR(v->sub.specular_reflectance, -1, 0);
done:
	tr_version_free(v);
	tr_submission_free(s);
	testdb_drop(db);
}

/* Without TR_DB_LOAD_RAW the raw files come with their names, sizes and
 * hashes (what the JSON record lists) but no bytes; the samples are the
 * same either way, and a load with the bytes after one without (the
 * bulk reads switched off and on again) still gives them. */
void
db_load_without_raw(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = fresh_db();
	struct tr_submission *s = make_sub("maker", "panel");
	struct tr_version *v = NULL, *w = NULL;
	const struct tr_incidence *a, *b;
	int version = 0;
	size_t i;

	CHECK_INT(tr_db_submit(db, s, "test", &version, &err), 0);
	CHECK_INT(tr_db_load_version(db, "panel", 0, 0, &v, &err), 0);
	CHECK_INT(tr_db_load_version(db, "panel", 0, TR_DB_LOAD_RAW, &w,
	    &err), 0);
	if (v == NULL || w == NULL)
		goto done;
	CHECK_INT(v->sub.n_raw, 3);
	for (i = 0; i < v->sub.n_raw && i < 3; i++) {
		CHECK_STR(v->sub.raw[i].path, s->raw[i].path);
		CHECK_INT(v->sub.raw[i].size, s->raw[i].size);
		CHECK_STR(v->sub.raw[i].sha256, s->raw[i].sha256);
		CHECK(v->sub.raw[i].data == NULL);
		CHECK(w->sub.raw[i].data != NULL);
		if (w->sub.raw[i].data != NULL)
			CHECK(memcmp(w->sub.raw[i].data, s->raw[i].data,
			    s->raw[i].size) == 0);
	}
	CHECK_INT(v->sub.n_sets, 2);
	CHECK_INT(v->sub.sets[0].n_inc, 2);
	for (i = 0; i < 2; i++) {
		a = &s->sets[0].inc[i];
		b = &v->sub.sets[0].inc[i];
		CHECK_INT(b->n, a->n);
		if (b->n != a->n)
			continue;
		CHECK(memcmp(a->theta_deg, b->theta_deg, a->n * 8) == 0);
		CHECK(memcmp(a->phi_deg, b->phi_deg, a->n * 8) == 0);
		CHECK(memcmp(a->value, b->value, a->n * 8) == 0);
	}
	CHECK_INT(v->sub.n_curves, 1);
done:
	tr_version_free(w);
	tr_version_free(v);
	tr_submission_free(s);
	testdb_drop(db);
}

void
db_versions_count_up(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = fresh_db();
	struct tr_submission *s = make_sub("maker", "panel");
	struct tr_product_list l;
	struct tr_version *v = NULL;
	int version = 0, i;

	for (i = 1; i <= 3; i++) {
		CHECK_INT(tr_db_submit(db, s, "test", &version, &err), 0);
		CHECK_INT(version, i);
	}
	CHECK_INT(tr_db_load_version(db, "panel", 2, 0, &v, &err), 0);
	if (v != NULL) {
		CHECK_INT(v->version, 2);
		CHECK_INT(v->n_versions, 3);
		CHECK(v->sub.raw[0].data == NULL);	/* not asked for */
	}
	tr_version_free(v);
	CHECK_INT(tr_db_list_products(db, &l, &err), 0);
	CHECK_INT(l.n, 1);
	if (l.n == 1) {
		CHECK_INT(l.rows[0].latest_version, 3);
		CHECK_INT(l.rows[0].n_versions, 3);
	}
	tr_product_list_release(&l);
	CHECK_INT(tr_db_load_version(db, "panel", 4, 0, &v, &err),
	    TR_ENOTFOUND);
	CHECK_INT(tr_db_load_version(db, "other", 0, 0, &v, &err),
	    TR_ENOTFOUND);
	tr_submission_free(s);
	testdb_drop(db);
}

static int
count_audit(const struct tr_audit_row *row, void *arg)
{
	(void)row;
	++*(int *)arg;
	return 0;
}

void
db_refuses_foreign_product(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = fresh_db();
	struct tr_submission *a = make_sub("maker", "panel");
	struct tr_submission *b = make_sub("rival", "panel");
	int version = 0, before = 0, after = 0;

	CHECK_INT(tr_db_submit(db, a, "test", &version, &err), 0);
	CHECK_INT(tr_db_audit_each(db, count_audit, &before, &err), 0);
	CHECK_INT(tr_db_submit(db, b, "test", &version, &err), TR_EPERM);
	CHECK_CONTAINS(err.msg, "product 'panel' is taken by another "
	    "manufacturer, not 'rival'");
	CHECK(strstr(err.msg, "maker'") == NULL);	/* the owner is not told */
	CHECK_INT(tr_db_audit_each(db, count_audit, &after, &err), 0);
	CHECK_INT(after, before);	/* rival's manufacturer row rolled back */
	tr_submission_free(a);
	tr_submission_free(b);
	testdb_drop(db);
}

void
db_failed_submit_stores_nothing(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = fresh_db();
	struct tr_submission *s = make_sub("maker", "panel");
	struct tr_product_list l;
	int version = 0;

	/* The second raw file gets the first one's path: UNIQUE fails late,
	 * after manufacturer, product and version rows went in. */
	free(s->raw[2].path);
	s->raw[2].path = strdup("a.txt");
	CHECK(tr_db_submit(db, s, "test", &version, &err) < 0);
	CHECK_CONTAINS(err.msg, testdb_pg_uri() ? "unique constraint" : "UNIQUE");
	CHECK(strchr(err.msg, '\n') == NULL);
	CHECK_INT(tr_db_list_products(db, &l, &err), 0);
	CHECK_INT(l.n, 0);
	tr_product_list_release(&l);
	tr_submission_free(s);
	testdb_drop(db);
}

static void
on_item(const struct tr_verify_item *it, void *arg)
{
	if (!it->ok)
		++*(int *)arg;
}

void
db_verify_counts(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = fresh_db();
	struct tr_submission *s = make_sub("maker", "panel");
	long checked = 0, bad = -1;
	int version, badcb = 0;

	CHECK_INT(tr_db_submit(db, s, "test", &version, &err), 0);
	CHECK_INT(tr_db_verify(db, on_item, &badcb, &checked, &bad, &err), 0);
	CHECK_INT(checked, 3);
	CHECK_INT(bad, 0);
	CHECK_INT(badcb, 0);
	/* The schema's triggers, whichever client tries (same messages in
	 * both dialects); only a version's status may change. */
	CHECK(tr_db__exec(db, "UPDATE raw_file SET size = 1", &err) < 0);
	CHECK_CONTAINS(err.msg, "raw files are immutable");
	CHECK(tr_db__exec(db, "DELETE FROM audit_log", &err) < 0);
	CHECK_CONTAINS(err.msg, "the audit log is append-only");
	CHECK(tr_db__exec(db, "UPDATE product_version SET note = 'x'", &err)
	    < 0);
	CHECK_CONTAINS(err.msg, "product versions are immutable");
	CHECK_INT(tr_db__exec(db, "UPDATE product_version SET status = "
	    "'published'", &err), 0);
	tr_submission_free(s);
	testdb_drop(db);
}

/* The audit chain's hash: a vector computed outside transreg (printf
 * and sha256sum over the layout docs/trust.md gives), the empty prefix,
 * and a NULL detail hashed apart from an empty one. */
void
db_audit_hash_vector(void)
{
	char hex[TR_SHA256_HEX], h2[TR_SHA256_HEX];

	tr_sha256_hex(TR_AUDIT_PREFIX_TAG, strlen(TR_AUDIT_PREFIX_TAG), hex);
	CHECK_STR(hex, "cf71ef73550f54a30beb0bd39f2a4b28f82a997afe6f88d1a95b"
	    "9dbc9ad41d4e");
	tr_db_audit_hash(1, "2026-12-19T21:45:07Z", "cli:root",
	    "manufacturer.create", "lumen-panels", "Lumen Panels AG", hex, h2);
	CHECK_STR(h2, "f29b68709fd7a954e19181895afba672668022c74a8723f88f0f5d"
	    "4d8acc2171");
	tr_db_audit_hash(1, "t", "a", "b", "c", NULL, hex, h2);
	tr_db_audit_hash(1, "t", "a", "b", "c", "", hex, hex);
	CHECK(strcmp(h2, hex) != 0);
}

/* Entries written through tr_db__audit chain onto one another, with
 * consecutive ids; tr_db_verify_log accepts them and names the entry
 * edited behind its back (the append-only trigger dropped). */
void
db_audit_chain_walk(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = fresh_db();
	struct tr_log_check c;
	int i;

	for (i = 0; i < 5; i++)
		CHECK_INT(tr_db__audit(db, "2026-01-01T00:00:00Z", "test",
		    "x", "y", i == 2 ? NULL : "d", &err), 0);
	CHECK_INT(tr_db_verify_log(db, &c, &err), 0);
	CHECK_INT(c.ok, 1);
	CHECK_INT(c.n_chained, 5);
	CHECK_INT(c.head_id, 5);
	CHECK_INT(c.n_prefix, 0);
	if (strcmp(tr_db_engine_name(db), "postgresql") == 0)
		CHECK_INT(tr_db__exec(db, "ALTER TABLE audit_log DISABLE "
		    "TRIGGER USER; UPDATE audit_log SET target = 'z' WHERE "
		    "id = 3; ALTER TABLE audit_log ENABLE TRIGGER USER",
		    &err), 0);
	else
		CHECK_INT(tr_db__exec(db, "DROP TRIGGER audit_log_noupdate; "
		    "UPDATE audit_log SET target = 'z' WHERE id = 3", &err), 0);
	CHECK_INT(tr_db_verify_log(db, &c, &err), 0);
	CHECK_INT(c.ok, 0);
	CHECK_INT(c.bad_id, 3);
	CHECK_CONTAINS(c.reason, "does not match its hash");
	testdb_drop(db);
}

/* The download key's row (tr_db_export_key_row): the head it gives is
 * tr_db_load_version's, field for field; read again unchanged it says
 * so and keeps the same head; a new QA run or a changed column of the
 * head (the manufacturer's name) is a change; a missing version is TR_ENOTFOUND and leaves the
 * last row.  And the server's key made from it (tr_app_key_memo) is the
 * one the CLI's exporter makes from the loaded head. */
void
db_key_row_compares(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = fresh_db();
	struct tr_submission *s = make_sub("maker", "panel");
	struct tr_db_key_row k;
	struct tr_app_key_memo m;
	struct tr_app_exporter *x = NULL;
	struct tr_version *v = NULL;
	const struct tr_version *h = NULL, *first;
	const struct tr_export_format *fmt = tr_export_format_find("json");
	struct tr_db_qa_run run;
	char a[TR_SHA256_HEX], b[TR_SHA256_HEX], c[TR_SHA256_HEX];
	int version = 0, changed = -1;
	int64_t qa;

	tr_db_key_row_init(&k);
	tr_app_key_memo_init(&m);
	CHECK(fmt != NULL);
	CHECK_INT(tr_db_submit(db, s, "test", &version, &err), 0);
	CHECK_INT(tr_db_export_key_row(db, "panel", 1, &k, &changed, &err), 0);
	CHECK_INT(changed, 1);
	CHECK_INT(tr_db_load_version(db, "panel", 1, TR_DB_LOAD_HEAD |
	    TR_DB_LOAD_NO_VERSIONS, &v, &err), 0);
	if (v == NULL || k.head == NULL || fmt == NULL)
		goto done;
	CHECK_INT(k.head->id, v->id);
	CHECK_INT(k.head->version, v->version);
	CHECK_STR(k.head->status, v->status);
	CHECK_STR(k.head->created_at, v->created_at);
	CHECK_STR(k.head->sub.manifest_json, v->sub.manifest_json);
	CHECK_STR(k.head->sub.manufacturer_slug, "maker");
	CHECK_STR(k.head->sub.content_sha256, v->sub.content_sha256);
	CHECK_NEAR(k.head->sub.thickness_mm, v->sub.thickness_mm, 0);
	CHECK_INT(k.in.qa_run_id, 0);
	CHECK_STR(k.in.key_id, "none");
	first = k.head;
	CHECK_INT(tr_db_export_key_row(db, "panel", 1, &k, &changed, &err), 0);
	CHECK_INT(changed, 0);
	CHECK(k.head == first);
	CHECK_INT(tr_db_export_key_row(db, "panel", 2, &k, &changed, &err),
	    TR_ENOTFOUND);
	CHECK(k.head == first);
	memset(&run, 0, sizeof(run));
	run.ruleset = "transreg-qa/1";
	run.profile = "test";
	run.params_json = "{}";
	run.derived_json = "{}";
	run.verdict = "pass";
	CHECK_INT(tr_db_qa_store(db, "panel", 1, &run, "test", &qa, &err), 0);
	CHECK_INT(tr_db_export_key_row(db, "panel", 1, &k, &changed, &err), 0);
	CHECK_INT(changed, 1);
	CHECK_INT(k.in.qa_run_id, qa);
	CHECK_INT(tr_db_export_key_row(db, "panel", 1, &k, &changed, &err), 0);
	CHECK_INT(changed, 0);
	CHECK_INT(tr_db__exec(db, "UPDATE manufacturer SET name = 'Maker 2'",
	    &err), 0);
	CHECK_INT(tr_db_export_key_row(db, "panel", 1, &k, &changed, &err), 0);
	CHECK_INT(changed, 1);
	CHECK_STR(k.head->sub.manufacturer_name, "Maker 2");
	CHECK_INT(tr_db_export_key_row(db, "panel", 1, &k, &changed, &err), 0);
	CHECK_INT(changed, 0);

	/* The memo's key is the CLI exporter's, made again when an input
	 * changed, and not otherwise. */
	tr_version_free(v);
	v = NULL;
	CHECK_INT(tr_db_load_version(db, "panel", 1, TR_DB_LOAD_HEAD, &v,
	    &err), 0);
	CHECK_INT(tr_app_exporter_open(&x, db, v, TR_DB_LOAD_HEAD, "panel", 0,
	    &fmt, 1, 0, &err), 0);
	if (x == NULL)
		goto done;
	tr_app_exporter_key(x, fmt, a);
	CHECK_INT(tr_app_key_memo_get(&m, db, "panel", 1, &h, &err), 0);
	tr_app_key_memo_key(&m, fmt, 0, b);
	CHECK_STR(b, a);
	CHECK_INT(tr_app_key_memo_get(&m, db, "panel", 1, &h, &err), 0);
	CHECK_INT((int)m.n_made, 1);
	CHECK_INT((int)m.n_same, 1);
	tr_app_key_memo_key(&m, fmt, TR_EXPORT_LOW, c);
	CHECK(strcmp(c, a) != 0);
	CHECK_INT(tr_db_qa_store(db, "panel", 1, &run, "test", &qa, &err), 0);
	CHECK_INT(tr_app_key_memo_get(&m, db, "panel", 1, &h, &err), 0);
	CHECK_INT((int)m.n_made, 2);
	tr_app_key_memo_key(&m, fmt, 0, c);
	CHECK(strcmp(c, a) != 0);
	/* Two versions in turn: each keyed once, then held (the memo keeps
	 * several); each its own key. */
	CHECK_INT(tr_db_submit(db, s, "test", &version, &err), 0);
	CHECK_INT(version, 2);
	CHECK_INT(tr_app_key_memo_get(&m, db, "panel", 2, &h, &err), 0);
	CHECK(h != NULL && h->version == 2);
	tr_app_key_memo_key(&m, fmt, 0, b);
	CHECK(strcmp(b, c) != 0);
	CHECK_INT((int)m.n_made, 3);
	CHECK_INT(tr_app_key_memo_get(&m, db, "panel", 1, &h, &err), 0);
	CHECK(h != NULL && h->version == 1);
	tr_app_key_memo_key(&m, fmt, 0, a);
	CHECK_STR(a, c);
	CHECK_INT(tr_app_key_memo_get(&m, db, "panel", 2, &h, &err), 0);
	tr_app_key_memo_key(&m, fmt, 0, a);
	CHECK_STR(a, b);
	CHECK_INT((int)m.n_made, 3);
	CHECK_INT((int)m.n_same, 3);
	CHECK_INT(tr_app_key_memo_get(&m, db, "panel", 3, &h, &err),
	    TR_ENOTFOUND);
done:
	tr_app_exporter_free(x);
	tr_app_key_memo_release(&m);
	tr_db_key_row_release(&k);
	tr_version_free(v);
	tr_submission_free(s);
	testdb_drop(db);
}
