/* bench_audit.c - audit throughput over a registry, against reading the
 * same BLOBs without checking, in the same process.
 * Usage: bench-audit DB
 * Phase "read": load every version (tr_db_load_version, no raw files)
 * and touch every sample.  Phase "audit": load every version and run all
 * QA checks (tr_qa_run_checks; nothing stored).  Prints products/s and
 * samples/s of each, their ratio, and the peak resident set size. */
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include "db/db.h"
#include "qa/qa.h"

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static long
peak_rss_kib(void)
{
	struct rusage ru;

	getrusage(RUSAGE_SELF, &ru);
	return ru.ru_maxrss;
}

static size_t
count_samples(const struct tr_submission *s, double *sum)
{
	size_t i, j, k, n = 0;

	for (i = 0; i < s->n_sets; i++)
		for (j = 0; j < s->sets[i].n_inc; j++) {
			for (k = 0; k < s->sets[i].inc[j].n; k++)
				*sum += s->sets[i].inc[j].value[k];
			n += s->sets[i].inc[j].n;
		}
	for (i = 0; i < s->n_curves; i++)
		n += s->curves[i].n;
	return n;
}

/* One pass over refs; with check != 0 also run the QA checks. */
static int
pass(struct tr_db *db, const struct tr_version_ref *refs, size_t n,
    int check, size_t *samples, double *secs, double *sink)
{
	struct tr_err err = TR_ERR_INIT;
	double t0 = now_s();
	size_t i;

	*samples = 0;
	for (i = 0; i < n; i++) {
		struct tr_version *v = NULL;
		struct tr_qa_run run = { 0 };

		if (tr_db_load_version(db, refs[i].slug, refs[i].version, 0, &v,
		    &err) < 0) {
			fprintf(stderr, "bench-audit: %s\n", err.msg);
			return -1;
		}
		*samples += count_samples(&v->sub, sink);
		if (check) {
			if (tr_qa_run_checks(&v->sub, NULL, &run, &err) < 0) {
				fprintf(stderr, "bench-audit: %s\n", err.msg);
				tr_qa_run_release(&run);
				tr_version_free(v);
				return -1;
			}
			*sink += (double)tr_qa_run_verdict(&run);
			tr_qa_run_release(&run);
		}
		tr_version_free(v);
	}
	*secs = now_s() - t0;
	return 0;
}

int
main(int argc, char **argv)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = NULL;
	struct tr_version_ref *refs = NULL;
	size_t n = 0, s_read, s_audit;
	double t_read, t_audit, sink = 0;
	long rss_read, rss_audit;

	if (argc != 2) {
		fprintf(stderr, "usage: bench-audit DB\n");
		return 2;
	}
	if (tr_db_open(&db, argv[1], TR_DB_READONLY, &err) < 0 ||
	    tr_db_list_versions(db, &refs, &n, &err) < 0) {
		fprintf(stderr, "bench-audit: %s: %s\n", err.where, err.msg);
		tr_db_close(db);
		return 1;
	}
	if (pass(db, refs, n, 0, &s_read, &t_read, &sink) < 0)
		return 1;
	rss_read = peak_rss_kib();
	if (pass(db, refs, n, 1, &s_audit, &t_audit, &sink) < 0)
		return 1;
	rss_audit = peak_rss_kib();
	printf("audit %zu products: %.1f products/s, %.3g samples/s "
	    "(%.1fx the time of reading the same BLOBs: %.1f products/s); "
	    "peak RSS %ld KiB (read pass %ld KiB)\n", n,
	    (double)n / t_audit, (double)s_audit / t_audit,
	    t_audit / t_read, (double)n / t_read, rss_audit, rss_read);
	printf("audit_n=%zu\naudit_s=%.6f\nread_s=%.6f\npeak_rss_kib=%ld\n"
	    "sink=%g\n", n, t_audit, t_read, rss_audit, sink > 0 ? 1.0 : 0.0);
	tr_version_refs_free(refs, n);
	tr_db_close(db);
	return 0;
}
