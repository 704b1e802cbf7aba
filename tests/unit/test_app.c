/* test_app.c - the submit path's two threads: PAB-Opto files hashed and
 * parsed two at a time (ingest/manifest.c) give what one file after the
 * other gives, and the QA run made beside the store
 * (tr_app_submit_drop_raw) is the run tr_qa_run_checks makes alone. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "app/app.h"
#include "common/buf.h"
#include "common/hash.h"
#include "ingest/ingest.h"
#include "num/harmonic.h"
#include "tests/unit/test.h"
#include "tests/unit/testdb.h"

#define NFILES	40		/* more than one batch of the reader's 32 */

static int
same_doubles(const double *a, const double *b, size_t n)
{
	return n == 0 || (a != NULL && b != NULL &&
	    memcmp(a, b, n * sizeof(*a)) == 0);
}

/* The example's normal-incidence file with its #intheta line made k. */
static int
write_variant(const char *dir, const struct tr_buf *tpl, int k)
{
	const char *t = (const char *)tpl->data, *line;
	char path[1200];
	FILE *f;
	size_t before;

	if ((line = strstr(t, "#intheta 0\n")) == NULL)
		return -1;
	before = (size_t)(line - t);
	snprintf(path, sizeof(path), "%s/btdf/f%02d.txt", dir, k);
	if ((f = fopen(path, "w")) == NULL)
		return -1;
	fwrite(t, 1, before, f);
	fprintf(f, "#intheta %d\n", 2 * k);
	fwrite(line + 11, 1, tpl->len - before - 11, f);
	return fclose(f);
}

void
app_pab_batches_as_one_by_one(void)
{
	static const char manifest[] =
	    "{ \"format\": \"transreg-submission/1\",\n"
	    "  \"manufacturer\": {\"slug\": \"lumen-panels\", "
	    "\"name\": \"Lumen Panels AG\"},\n"
	    "  \"product\": {\"slug\": \"forty\", \"name\": \"Forty\", "
	    "\"type\": \"translucent-panel\", \"thickness_mm\": 70},\n"
	    "  \"measurements\": [ {\"kind\": \"btdf\", \"side\": \"front\", "
	    "\"format\": \"pab-opto\", \"files\": [\"btdf/f*.txt\"],\n"
	    "    \"provenance\": {\"lab\": \"Synthetic Goniophotometry Lab\", "
	    "\"measured_on\": \"2005-03-01\", "
	    "\"relative_uncertainty\": 0.15}} ] }\n";
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *s = NULL;
	struct tr_buf tpl = TR_BUF_INIT;
	char dir[] = "/tmp/tr-test-app-XXXXXX", path[1200];
	const struct tr_gonio_set *set;
	int k, written = 1;

	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/btdf/"
	    "t00-c0.txt", test_srcdir());
	CHECK_INT(tr_file_read(path, 1 << 20, &tpl, &err), 0);
	CHECK(mkdtemp(dir) != NULL);
	snprintf(path, sizeof(path), "%s/btdf", dir);
	CHECK_INT(mkdir(path, 0700), 0);
	for (k = 0; k < NFILES; k++)
		if (write_variant(dir, &tpl, k) != 0)
			written = 0;
	CHECK(written);
	CHECK_INT(tr_ingest_manifest_mem("manifest.json", dir,
	    (const unsigned char *)manifest, sizeof(manifest) - 1, &s, &err),
	    0);
	if (s == NULL) {
		fprintf(stderr, "  %s: %s\n", err.where, err.msg);
		goto done;
	}
	CHECK_INT(s->n_sets, 1);
	CHECK_INT(s->n_raw, NFILES + 1);	/* raw[0] is the manifest */
	CHECK_STR(s->n_raw > 0 ? s->raw[0].path : "", "manifest.json");
	set = &s->sets[0];
	CHECK_INT(set->n_inc, NFILES);
	for (k = 0; k < NFILES && (size_t)k < set->n_inc &&
	    (size_t)k + 1 < s->n_raw; k++) {
		const struct tr_incidence *a = &set->inc[k];
		struct tr_incidence b;
		struct tr_buf bytes = TR_BUF_INIT;
		struct tr_err e2 = TR_ERR_INIT;
		char rel[64], hex[TR_SHA256_HEX];

		/* The files' order, each file's own hash and parse. */
		snprintf(rel, sizeof(rel), "btdf/f%02d.txt", k);
		CHECK_STR(s->raw[k + 1].path, rel);
		CHECK_STR(a->source, rel);
		snprintf(path, sizeof(path), "%s/%s", dir, rel);
		CHECK_INT(tr_file_read(path, 1 << 20, &bytes, &e2), 0);
		tr_sha256_hex(bytes.data, bytes.len, hex);
		CHECK_STR(s->raw[k + 1].sha256, hex);
		memset(&b, 0, sizeof(b));
		CHECK_INT(tr_ingest_pabopto(rel, bytes.data, bytes.len,
		    TR_KIND_BTDF, TR_SIDE_FRONT, &b, NULL, &e2), 0);
		CHECK_NEAR(a->theta_in_deg, 2 * k, 0);
		CHECK(a->theta_in_deg == b.theta_in_deg &&
		    a->phi_in_deg == b.phi_in_deg);
		CHECK_INT(a->n, b.n);
		CHECK(a->n == b.n && same_doubles(a->theta_deg, b.theta_deg,
		    a->n) && same_doubles(a->phi_deg, b.phi_deg, a->n) &&
		    same_doubles(a->value, b.value, a->n));
		tr_incidence_release(&b);
		tr_buf_release(&bytes);
	}
done:
	tr_submission_free(s);
	tr_buf_release(&tpl);
	for (k = 0; k < NFILES; k++) {
		snprintf(path, sizeof(path), "%s/btdf/f%02d.txt", dir, k);
		unlink(path);
	}
	snprintf(path, sizeof(path), "%s/btdf", dir);
	rmdir(path);
	rmdir(dir);
}

static void
check_same_result(const struct tr_qa_result *a, const struct tr_qa_result *b)
{
	size_t i, nv;

	CHECK_STR(a->name, b->name);
	CHECK_INT(a->verdict, b->verdict);
	CHECK_STR(a->reason, b->reason);
	CHECK_INT(a->n_metrics, b->n_metrics);
	for (i = 0; i < a->n_metrics && i < b->n_metrics; i++) {
		CHECK_STR(a->metrics[i].name, b->metrics[i].name);
		CHECK(memcmp(&a->metrics[i].value, &b->metrics[i].value,
		    sizeof(double)) == 0);
	}
	CHECK_INT(a->table.ncols, b->table.ncols);
	CHECK_INT(a->table.nrows, b->table.nrows);
	nv = a->table.ncols * a->table.nrows;
	CHECK(a->table.ncols != b->table.ncols ||
	    a->table.nrows != b->table.nrows ||
	    same_doubles(a->table.v, b->table.v, nv));
}

void
app_qa_beside_the_store_is_the_run(void)
{
	struct tr_err err = TR_ERR_INIT, qa_err = TR_ERR_INIT;
	struct tr_submission *s = NULL, *alone = NULL;
	struct tr_qa_run run, ref;
	struct tr_principal who;
	struct tr_db *db = testdb_open("app");
	char path[1024];
	int applied = 0, version = 0;
	size_t i;

	memset(&run, 0, sizeof(run));
	memset(&ref, 0, sizeof(ref));
	if (db == NULL)
		return;
	CHECK_INT(tr_db_migrate(db, &applied, &err), 0);
	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &s, &err), 0);
	CHECK_INT(tr_ingest_manifest(path, &alone, &err), 0);
	if (s == NULL || alone == NULL)
		goto done;
	/* The example's raw bytes are below the limit: the checks run on
	 * the second thread. */
	CHECK(s->n_raw > 0);
	tr_principal_local(&who, "test");
	CHECK_INT(tr_app_submit_drop_raw(db, s, &who, "test", 1, &version,
	    &run, &qa_err, &err), 0);
	CHECK_INT(version, 1);
	CHECK_INT(qa_err.code, 0);
	for (i = 0; i < s->n_raw; i++)
		CHECK(s->raw[i].data == NULL);
	CHECK_INT(tr_qa_run_checks(alone, NULL, &ref, &err), 0);
	CHECK_INT(run.n_results, ref.n_results);
	CHECK(run.n_results > 0);
	for (i = 0; i < run.n_results && i < ref.n_results; i++)
		check_same_result(&run.results[i], &ref.results[i]);
	CHECK(memcmp(&run.derived.t0.value, &ref.derived.t0.value,
	    sizeof(double)) == 0);
	CHECK(memcmp(&run.derived.tdd.value, &ref.derived.tdd.value,
	    sizeof(double)) == 0);
	CHECK_INT(run.derived.tdh_gonio.n, ref.derived.tdh_gonio.n);
	CHECK(run.derived.tdh_gonio.n != ref.derived.tdh_gonio.n ||
	    same_doubles(run.derived.tdh_gonio.value,
	    ref.derived.tdh_gonio.value, run.derived.tdh_gonio.n));
done:
	tr_qa_run_release(&run);
	tr_qa_run_release(&ref);
	tr_submission_free(s);
	tr_submission_free(alone);
	testdb_drop(db);
}

/* The whole run of one thread and of two (the noise check beside the
 * others) are compared result by result, bit for bit, with the derived
 * quantities; then runs that stop with an error: the noise check's own
 * (a ripple order above what a harmonic fit takes, so that the error
 * comes from the second thread), and a NaN sample found before any
 * check runs: the same return code, error message and place. */
static void
compare_threads(const struct tr_submission *s,
    const struct tr_qa_profile *prof)
{
	struct tr_err e1 = TR_ERR_INIT, e2 = TR_ERR_INIT;
	struct tr_qa_run one, two;
	int rc1, rc2;
	size_t i;

	memset(&one, 0, sizeof(one));
	memset(&two, 0, sizeof(two));
	rc1 = tr_qa_run_checks(s, prof, &one, &e1);
	rc2 = tr_qa_run_checks_threads(s, prof, 2, &two, &e2);
	CHECK_INT(rc2, rc1);
	CHECK_STR(e2.msg, e1.msg);
	CHECK_STR(e2.where, e1.where);
	if (rc1 == 0 && rc2 == 0) {
		CHECK_INT(two.n_results, one.n_results);
		CHECK(one.n_results > 0);
		for (i = 0; i < one.n_results && i < two.n_results; i++)
			check_same_result(&two.results[i], &one.results[i]);
		CHECK_INT(two.derived.side, one.derived.side);
		CHECK(memcmp(&two.derived.t0, &one.derived.t0,
		    sizeof(struct tr_qa_derived) -
		    offsetof(struct tr_qa_derived, t0)) == 0);
		CHECK_INT(two.derived.tdh_sphere.n, one.derived.tdh_sphere.n);
		CHECK(two.derived.tdh_sphere.n != one.derived.tdh_sphere.n ||
		    same_doubles(two.derived.tdh_sphere.value,
		    one.derived.tdh_sphere.value, one.derived.tdh_sphere.n));
		CHECK_INT(two.derived.tdh_gonio.n, one.derived.tdh_gonio.n);
		CHECK(two.derived.tdh_gonio.n != one.derived.tdh_gonio.n ||
		    same_doubles(two.derived.tdh_gonio.value,
		    one.derived.tdh_gonio.value, one.derived.tdh_gonio.n));
	}
	tr_qa_run_release(&one);
	tr_qa_run_release(&two);
}

void
app_qa_on_two_threads_is_the_run(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *s = NULL;
	struct tr_qa_profile prof;
	struct tr_qa_run run;
	char path[1024];
	size_t i;

	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &s, &err), 0);
	if (s == NULL)
		return;
	CHECK(s->n_sets > 0);
	compare_threads(s, NULL);
	/* One thread asked for: the run of tr_qa_run_checks too. */
	memset(&run, 0, sizeof(run));
	CHECK_INT(tr_qa_run_checks_threads(s, NULL, 1, &run, &err), 0);
	tr_qa_run_release(&run);
	/* The noise check fails, on the second thread. */
	tr_qa_profile_init(&prof);
	prof.ripple_order = TR_NUM_HARM_MAX;
	memset(&run, 0, sizeof(run));
	CHECK_INT(tr_qa_run_checks_threads(s, &prof, 2, &run, &err),
	    TR_ERANGE);
	CHECK(strstr(err.msg, "harmonic order") != NULL);
	tr_qa_run_release(&run);
	compare_threads(s, &prof);
	/* A NaN in every set's first sample: a run that stops with an
	 * error (a non-finite value) where one thread's run stops. */
	for (i = 0; i < s->n_sets; i++)
		if (s->sets[i].n_inc > 0 && s->sets[i].inc[0].n > 0)
			s->sets[i].inc[0].value[0] = NAN;
	memset(&run, 0, sizeof(run));
	err = (struct tr_err)TR_ERR_INIT;
	CHECK(tr_qa_run_checks(s, NULL, &run, &err) < 0);
	CHECK(strstr(err.msg, "non-finite") != NULL);
	tr_qa_run_release(&run);
	compare_threads(s, NULL);
	tr_submission_free(s);
}
