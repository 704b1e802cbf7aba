/* bench_audit.c - audit throughput over a registry, against reading the
 * same BLOBs without checking, in the same process.
 * Usage: bench-audit DB [THREADS]
 * Phase "read": load every version (tr_db_load_version, no raw files)
 * and touch every sample, on one thread.  Phase "audit": what `transreg
 * audit` does (tr_app_audit: load every version, run all QA checks under
 * the default profile, store each run), on THREADS threads (default:
 * TRANSREG_THREADS, else the online processors, as `transreg audit`),
 * then the same on one thread.  DB is written to (a run per version per
 * audit): give it a copy.  Prints products/s and samples/s, the ratios to
 * the read, the CPU time of each audit (every thread; over the wall time,
 * the cores it had on average: on a machine shared with other work the
 * threads may get less than a core each), and the peak resident set
 * size. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "app/app.h"
#include "common/num.h"
#include "db/db.h"
#include "qa/json.h"
#include "qa/qa.h"

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU seconds (user + system) of every thread of the process so far. */
static double
cpu_s(void)
{
	struct rusage ru;

	getrusage(RUSAGE_SELF, &ru);
	return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
	    (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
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

/* Read every version of refs and touch every sample. */
static int
read_pass(struct tr_db *db, const struct tr_version_ref *refs, size_t n,
    size_t *samples, double *secs, double *cpu, double *sink)
{
	struct tr_err err = TR_ERR_INIT;
	double t0 = now_s(), c0 = cpu_s();
	size_t i;

	*samples = 0;
	for (i = 0; i < n; i++) {
		struct tr_version *v = NULL;

		if (tr_db_load_version(db, refs[i].slug, refs[i].version, 0, &v,
		    &err) < 0) {
			fprintf(stderr, "bench-audit: %s\n", err.msg);
			return -1;
		}
		*samples += count_samples(&v->sub, sink);
		tr_version_free(v);
	}
	*secs = now_s() - t0;
	*cpu = cpu_s() - c0;
	return 0;
}

static int
row(void *arg, size_t i, const struct tr_version_ref *ref,
    const struct tr_qa_run *run, struct tr_err *err)
{
	double *sink = arg;

	(void)i;
	(void)ref;
	(void)err;
	*sink += (double)tr_qa_run_verdict(run);
	return 0;
}

/* transreg audit's work: tr_app_audit on threads threads. */
static int
audit_pass(struct tr_db *db, const struct tr_version_ref *refs, size_t n,
    int threads, double *secs, double *cpu, double *sink)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_qa_profile prof;
	char label[80];
	double t0 = now_s(), c0 = cpu_s();

	if (tr_qa_profile_load("default", &prof, label, sizeof(label),
	    &err) < 0 || tr_app_audit(db, refs, n, &prof, label,
	    "bench-audit", threads, row, sink, &err) < 0) {
		fprintf(stderr, "bench-audit: %s\n", err.msg);
		return -1;
	}
	*secs = now_s() - t0;
	*cpu = cpu_s() - c0;
	return 0;
}

int
main(int argc, char **argv)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = NULL;
	struct tr_version_ref *refs = NULL;
	const char *targ = argc > 2 ? argv[2] : getenv("TRANSREG_THREADS");
	const char *why;
	size_t n = 0, s_read;
	double t_read, t_audit, t_audit1, c_read, c_audit, c_audit1, sink = 0;
	long rss_read, rss_audit, v;
	int threads = tr_app_audit_threads_default();

	if (argc < 2 || argc > 3) {
		fprintf(stderr, "usage: bench-audit DB [THREADS]\n");
		return 2;
	}
	if (targ != NULL && *targ != '\0') {
		if (tr_parse_long(targ, 1, TR_APP_AUDIT_THREADS_MAX, &v,
		    &why) < 0) {
			fprintf(stderr, "bench-audit: threads '%s' is %s\n",
			    targ, why);
			return 2;
		}
		threads = (int)v;
	}
	if (tr_db_open(&db, argv[1], 0, &err) < 0 ||
	    tr_db_list_versions(db, &refs, &n, &err) < 0) {
		fprintf(stderr, "bench-audit: %s: %s\n", err.where, err.msg);
		tr_db_close(db);
		return 1;
	}
	if (read_pass(db, refs, n, &s_read, &t_read, &c_read, &sink) < 0)
		return 1;
	rss_read = peak_rss_kib();
	if (audit_pass(db, refs, n, threads, &t_audit, &c_audit, &sink) < 0)
		return 1;
	rss_audit = peak_rss_kib();
	if (audit_pass(db, refs, n, 1, &t_audit1, &c_audit1, &sink) < 0)
		return 1;
	printf("audit %zu products, %d threads: %.1f products/s, %.3g "
	    "samples/s (%.1fx the time of reading the same BLOBs: %.1f "
	    "products/s; 1 thread %.1fx); peak RSS %ld KiB (read pass %ld "
	    "KiB)\n", n, threads, (double)n / t_audit,
	    (double)s_read / t_audit, t_audit / t_read, (double)n / t_read,
	    t_audit1 / t_read, rss_audit, rss_read);
	printf("audit CPU time: %.3f s on %d threads (%.2f cores busy on "
	    "average), %.3f s on 1; reading %.3f s (the work: %.1fx the "
	    "read's)\n", c_audit, threads, c_audit / t_audit, c_audit1,
	    c_read, c_audit1 / c_read);
	printf("audit_n=%zu\naudit_threads=%d\naudit_s=%.6f\naudit_1_s=%.6f\n"
	    "audit_cpu_s=%.6f\naudit_1_cpu_s=%.6f\nread_s=%.6f\n"
	    "read_cpu_s=%.6f\npeak_rss_kib=%ld\nsink=%g\n", n, threads,
	    t_audit, t_audit1, c_audit, c_audit1, t_read, c_read, rss_audit,
	    sink > 0 ? 1.0 : 0.0);
	tr_version_refs_free(refs, n);
	tr_db_close(db);
	return 0;
}
