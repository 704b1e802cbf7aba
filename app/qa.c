/* qa.c - running the QA checks on a submission and storing the run: the
 * one path that 'submit', 'check', 'audit' and the server's uploads
 * share, so that a run stored over HTTP is the same as one stored by the
 * CLI; and submit-then-QA. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "app/app.h"
#include "app/app_int.h"
#include "qa/json.h"

/* Dump j as compact JSON and drop the reference; NULL when out of memory. */
static char *
dump_new(json_t *j)
{
	char *s = j ? json_dumps(j, JSON_COMPACT | JSON_SORT_KEYS |
	    JSON_REAL_PRECISION(10)) : NULL;

	json_decref(j);
	return s;
}

void
tr_app__qa_rec_release(struct tr_app__qa_rec *q)
{
	size_t i;

	for (i = 0; i < q->nt; i++)
		free(q->texts[i]);
	memset(q, 0, sizeof(*q));
}

int
tr_app__qa_rec_make(struct tr_app__qa_rec *q, const struct tr_qa_run *run,
    const char *label, struct tr_err *err)
{
	size_t i;
	int rc = 0;

	memset(q, 0, sizeof(*q));
	snprintf(q->ruleset, sizeof(q->ruleset), "%s/%d", TR_QA_RULESET_NAME,
	    run->ruleset_version);
	q->rec.ruleset = q->ruleset;
	q->rec.profile = label;
	q->rec.verdict = tr_qa_verdict_name(tr_qa_run_verdict(run));
	q->rec.params_json = q->texts[q->nt++] = dump_new(tr_qa_profile_json(
	    &run->profile));
	q->rec.derived_json = q->texts[q->nt++] = dump_new(tr_qa_derived_json(
	    &run->derived));
	q->rec.n_results = run->n_results;
	q->rec.results = q->res;
	for (i = 0; i < run->n_results && i < TR_QA_N_RULES; i++) {
		const struct tr_qa_result *r = &run->results[i];

		q->res[i].check = r->name;
		q->res[i].rule_version = r->version;
		q->res[i].verdict = tr_qa_verdict_name(r->verdict);
		q->res[i].reason = r->reason;
		q->res[i].metrics_json = q->texts[q->nt++] = dump_new(
		    tr_qa_result_metrics_json(r));
	}
	for (i = 0; i < q->nt; i++)
		if (q->texts[i] == NULL)
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
	return rc;
}

static int
store(struct tr_db *db, const struct tr_qa_run *run, const char *label,
    const char *slug, int version, const char *actor, struct tr_err *err)
{
	struct tr_app__qa_rec q;
	int rc;

	if ((rc = tr_app__qa_rec_make(&q, run, label, err)) == 0)
		rc = tr_db_qa_store(db, slug, version, &q.rec, actor, NULL, err);
	tr_app__qa_rec_release(&q);
	return rc;
}

int
tr_app_qa_store(struct tr_db *db, const struct tr_submission *sub,
    const struct tr_qa_profile *prof, const char *label, const char *slug,
    int version, const char *actor, struct tr_qa_run *run,
    struct tr_err *err)
{
	int rc;

	if ((rc = tr_qa_run_checks(sub, prof, run, err)) < 0)
		return rc;
	return store(db, run, label, slug, version, actor, err);
}

/* The default profile's run of a new version, on threads
 * (tr_qa_run_checks_threads), stored. */
static int
after_submit(struct tr_db *db, const struct tr_submission *sub,
    int version, const char *actor, int threads, struct tr_qa_run *run,
    struct tr_err *err)
{
	struct tr_qa_profile prof;
	int rc;

	tr_qa_profile_init(&prof);
	if ((rc = tr_qa_run_checks_threads(sub, &prof, threads, run, err)) < 0)
		return rc;
	return store(db, run, "default", sub->product_slug, version, actor,
	    err);
}

int
tr_app_qa_after_submit(struct tr_db *db, const struct tr_submission *sub,
    int version, const char *actor, struct tr_qa_run *run,
    struct tr_err *err)
{
	return after_submit(db, sub, version, actor, 1, run, err);
}

int
tr_app_submit(struct tr_db *db, const struct tr_submission *sub,
    const struct tr_principal *who, const char *actor, int qa,
    int *version, struct tr_qa_run *run, struct tr_err *qa_err,
    struct tr_err *err)
{
	int rc;

	if ((rc = tr_db_submit_as(db, sub, who, version, err)) < 0)
		return rc;
	if (qa)
		(void)tr_app_qa_after_submit(db, sub, *version, actor, run,
		    qa_err);
	return 0;
}

/* The QA checks of a submission on a thread of their own while the
 * caller's thread stores it: the checks read the submission and write
 * only *run and err (no global state), the store only reads the
 * submission, so the run is the one tr_qa_run_checks makes on one
 * thread, bit for bit.  The checks themselves take two threads (the
 * noise check beside the others, tr_qa_run_checks_threads): on two
 * cores the store and the checks' two halves share them, and the
 * longest of the three, the checks but the noise check, is shorter than
 * the whole run was. */
#define SUBMIT_QA_THREADS	2

struct qa_job {
	const struct tr_submission *sub;
	struct tr_qa_profile	 prof;
	struct tr_qa_run	*run;
	struct tr_err		 err;
	int			 rc;
};

static void *
qa_job_run(void *arg)
{
	struct qa_job *j = arg;

	j->rc = tr_qa_run_checks_threads(j->sub, &j->prof, SUBMIT_QA_THREADS,
	    j->run, &j->err);
	return NULL;
}

int
tr_app_submit_drop_raw(struct tr_db *db, struct tr_submission *sub,
    const struct tr_principal *who, const char *actor, int qa,
    int *version, struct tr_qa_run *run, struct tr_err *qa_err,
    struct tr_err *err)
{
	struct qa_job job;
	pthread_t th;
	size_t i, raw_bytes = 0;
	int rc, overlap = 0;

	/* The checks run beside the store when the raw bytes they would
	 * keep company in memory are few; a larger submission is checked
	 * after its raw bytes are dropped, as before, so that its peak
	 * memory does not hold the files and the QA's arrays at once. */
	for (i = 0; i < sub->n_raw; i++)
		raw_bytes += sub->raw[i].size;
	if (qa && raw_bytes <= TR_APP_QA_OVERLAP_BYTES) {
		memset(&job, 0, sizeof(job));
		job.sub = sub;
		job.run = run;
		tr_qa_profile_init(&job.prof);
		overlap = pthread_create(&th, NULL, qa_job_run, &job) == 0;
	}
	rc = tr_db_submit_as(db, sub, who, version, err);
	if (overlap)
		pthread_join(th, NULL);
	if (rc < 0) {
		tr_qa_run_release(run);	/* nothing stored, no run */
		return rc;
	}
	for (i = 0; i < sub->n_raw; i++) {
		free(sub->raw[i].data);
		sub->raw[i].data = NULL;
	}
	if (!qa)
		return 0;
	if (!overlap)
		(void)after_submit(db, sub, *version, actor,
		    SUBMIT_QA_THREADS, run, qa_err);
	else if (job.rc < 0)
		*qa_err = job.err;
	else
		(void)store(db, run, "default", sub->product_slug, *version,
		    actor, qa_err);
	return 0;
}
