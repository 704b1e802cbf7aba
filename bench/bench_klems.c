/* bench_klems.c - building the Klems BSDF XML document (the bsdf-xml
 * export) from a large scattered goniophotometer set, made in memory.
 * Usage: bench-klems N_INCIDENCES [N_SAMPLES]
 *        bench-klems --check FILE
 *   N_INCIDENCES 15: the example's incidences (theta_in 0, and 15, 20,
 *   30, 40, 45, 60, 75 on phi_in 90 and 180); 145: the centres of the
 *   Klems Full patches; any other n: n incidences spread over theta_in
 *   0..75 on phi_in 0.  Each incidence has N_SAMPLES (default 5000)
 *   scattered outgoing directions (a golden-angle spiral, uniform in
 *   solid angle, turned by a different angle per incidence, so not a
 *   lattice) of a Lambertian transmitter T = 0.2: BTDF 0.2/pi.
 * The QA run handed to the writer is built by hand and says rotationally
 * invariant (the writer alone is timed; no sphere curve, so nothing is
 * rescaled).  Prints the best of 3 wall times, the peak resident set
 * size (getrusage), and the accuracy: the largest deviation of a
 * Transmission Front column's T_dh = sum_o Lambda_o M[o][i], read back
 * from the document, from 0.2.
 * With --check, only that accuracy of the BSDF XML file FILE (the
 * Klems-path row of bench/run.sh reads back what 'transreg export' and,
 * when it is there, Radiance's bsdf2klems wrote for the flat sets of
 * 'mkexample klems'): "klems_check_max_rel_err=E" on stdout, exit 0, or
 * 1 when the file has no readable Transmission Front block. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "common/buf.h"
#include "export/export.h"
#include "num/klems.h"
#include "qa/qa.h"

#define NP	145
#define T_FLAT	0.2
#define REPS	3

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

static void
incidence_dir(size_t k, size_t n, double *th, double *ph)
{
	static const double ex_th[] = { 15, 20, 30, 40, 45, 60, 75 };
	struct tr_klems_patch p;

	if (n == 15) {
		*th = k == 0 ? 0 : ex_th[(k - 1) % 7];
		*ph = k == 0 ? 0 : k <= 7 ? 90 : 180;
	} else if (n == NP) {
		tr_klems_patch(tr_klems_full(), (int)k, &p);
		*th = p.theta_deg;
		*ph = fmod(360.0 - p.phi_deg, 360.0);
	} else {
		*th = n > 1 ? 75.0 * (double)k / (double)(n - 1) : 0;
		*ph = 0;
	}
}

static int
make_set(struct tr_submission *s, size_t n_inc, size_t n_samples)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *g;
	const double golden = M_PI * (3 - sqrt(5.0));
	size_t k, j;

	if ((s->sets = calloc(1, sizeof(*s->sets))) == NULL)
		return -1;
	g = &s->sets[0];
	s->n_sets = 1;
	g->kind = TR_KIND_BTDF;
	g->side = TR_SIDE_FRONT;
	g->layout = TR_LAYOUT_POINTS;
	g->format = tr_strdup("synthetic");
	tr_provenance_init(&g->prov);
	if ((g->inc = calloc(n_inc, sizeof(*g->inc))) == NULL)
		return -1;
	g->n_inc = n_inc;
	for (k = 0; k < n_inc; k++) {
		struct tr_incidence *inc = &g->inc[k];
		double turn = 0.7 * (double)k;

		if (tr_incidence_alloc(inc, n_samples, 0, &err) < 0)
			return -1;
		incidence_dir(k, n_inc, &inc->theta_in_deg, &inc->phi_in_deg);
		for (j = 0; j < n_samples; j++) {
			double z = 1 - ((double)j + 0.5) / (double)n_samples;

			inc->theta_deg[j] = acos(z) * 180 / M_PI;
			inc->phi_deg[j] = fmod((golden * (double)j + turn) * 180 /
			    M_PI, 360.0);
			inc->value[j] = T_FLAT / M_PI;
		}
	}
	return 0;
}

/* Largest |T_dh(i) / 0.2 - 1| over the Transmission Front columns of the
 * document, or -1 when it cannot be read. */
static double
accuracy(const char *doc)
{
	const char *p = strstr(doc, "<WavelengthDataDirection>Transmission "
	    "Front<");
	double *m, worst = 0;
	char *end;
	int k, o, i;

	if (p == NULL || (p = strstr(p, "<ScatteringData>")) == NULL)
		return -1;
	p += strlen("<ScatteringData>");
	if ((m = malloc(sizeof(double) * NP * NP)) == NULL)
		return -1;
	for (k = 0; k < NP * NP; k++) {
		while (*p == ',' || *p == ' ' || *p == '\t' || *p == '\n' ||
		    *p == '\r')
			p++;		/* some writers put commas between */
		m[k] = strtod(p, &end);
		if (end == p) {
			free(m);
			return -1;
		}
		p = end;
	}
	for (i = 0; i < NP; i++) {
		double t = 0;

		for (o = 0; o < NP; o++)
			t += tr_klems_lambda(tr_klems_full(), o) * m[o * NP + i];
		if (fabs(t / T_FLAT - 1) > worst)
			worst = fabs(t / T_FLAT - 1);
	}
	free(m);
	return worst;
}

/* bench-klems --check FILE. */
static int
check_file(const char *path)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_buf b;
	double acc;

	tr_buf_init(&b, TR_MAX_FILE_BYTES);
	if (tr_file_read(path, TR_MAX_FILE_BYTES, &b, &err) < 0 ||
	    tr_buf_add(&b, "", 1, &err) < 0) {
		fprintf(stderr, "bench-klems: '%s': %s\n", path, err.msg);
		tr_buf_release(&b);
		return 1;
	}
	acc = accuracy((const char *)b.data);
	tr_buf_release(&b);
	if (acc < 0) {
		fprintf(stderr, "bench-klems: '%s': no Transmission Front "
		    "matrix of 145 x 145 numbers\n", path);
		return 1;
	}
	printf("klems_check_max_rel_err=%.6g\n", acc);
	return 0;
}

int
main(int argc, char **argv)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission sub;
	struct tr_qa_run run;
	struct tr_export_ctx ctx;
	const struct tr_export_format *fmt;
	size_t n_inc, n_samples = 5000;
	double best = -1, acc = -1;
	long rss_data;
	int r;

	if (argc == 3 && strcmp(argv[1], "--check") == 0)
		return check_file(argv[2]);
	if (argc < 2 || argc > 3 || (n_inc = strtoul(argv[1], NULL, 10)) == 0 ||
	    n_inc > TR_MAX_INCIDENCES || (argc == 3 && ((n_samples =
	    strtoul(argv[2], NULL, 10)) < 10 || n_samples > TR_MAX_SAMPLES))) {
		fprintf(stderr, "usage: bench-klems N_INCIDENCES [N_SAMPLES]\n"
		    "       bench-klems --check FILE\n");
		return 2;
	}
	if ((fmt = tr_export_format_find("bsdf-xml")) == NULL) {
		fprintf(stderr, "bench-klems: no bsdf-xml format\n");
		return 1;
	}
	tr_submission_init(&sub);
	sub.product_name = tr_strdup("Bench flat 0.2");
	sub.manufacturer_name = tr_strdup("Bench");
	sub.thickness_mm = 1;
	memset(sub.content_sha256, '0', 64);
	if (make_set(&sub, n_inc, n_samples) < 0) {
		fprintf(stderr, "bench-klems: out of memory\n");
		return 1;
	}
	rss_data = peak_rss_kib();

	memset(&run, 0, sizeof(run));
	tr_qa_profile_init(&run.profile);
	run.ruleset_version = TR_QA_RULESET_VERSION;
	run.n_results = TR_QA_N_RULES;
	for (r = 0; r < TR_QA_N_RULES; r++)
		run.results[r].verdict = TR_QA_NA;
	run.results[TR_QA_ROTATIONAL_INVARIANCE].verdict = TR_QA_PASS;
	memset(&ctx, 0, sizeof(ctx));
	ctx.sub = &sub;
	ctx.slug = "bench-flat";
	ctx.version = 1;
	ctx.status = "submitted";
	ctx.created_at = "2024-01-01T00:00:00Z";
	ctx.qa = &run;

	for (r = 0; r < REPS; r++) {
		struct tr_export_out out;
		double t0 = now_s(), t;

		if (tr_export_run(fmt, &ctx, &out, &err) < 0) {
			fprintf(stderr, "bench-klems: %s\n", err.msg);
			tr_export_out_release(&out);
			return 1;
		}
		t = now_s() - t0;
		if (best < 0 || t < best)
			best = t;
		if (r == 0)
			acc = accuracy((const char *)out.file[0].data.data);
		tr_export_out_release(&out);
	}
	printf("klems %zu incidences x %zu samples: %.3f s (best of %d), "
	    "peak RSS %ld KiB (%ld KiB with the data alone), flat T = 0.2: "
	    "largest column error %.3f %%\n", n_inc, n_samples, best, REPS,
	    peak_rss_kib(), rss_data, acc * 100);
	printf("klems_n=%zu\nklems_s=%.6f\nklems_peak_rss_kib=%ld\n"
	    "klems_max_rel_err=%.3g\n", n_inc, best, peak_rss_kib(), acc);
	tr_submission_release(&sub);
	return acc >= 0 && acc <= 0.005 ? 0 : 1;
}
