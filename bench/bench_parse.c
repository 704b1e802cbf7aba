/* bench_parse.c - PAB-Opto parse throughput, as a ratio to bare strtod.
 *
 *	bench-parse [-r REPS] DIR
 *
 * Reads every *.txt file in DIR/btdf (or in DIR when it has no btdf
 * directory; `mkexample large DIR 30 5000` writes such a set) into memory,
 * then times, REPS times each (default 5), keeping the best:
 *   (a) a bare strtod loop over the same bytes: '#' lines skipped, every
 *       whitespace-separated token through strtod, the values summed;
 *   (b) tr_ingest_pabopto() on every file (btdf, front), each result
 *       released.
 * Prints one human line per pass, then key=value lines for scripts
 * (bench/run.sh reads strtod_mbps).  MB is 10^6 bytes. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/buf.h"
#include "common/err.h"
#include "common/model.h"
#include "ingest/ingest.h"

#define DEFAULT_REPS	5
#define MAX_REPS	1000
#define PATH_CAP	4096

struct file {
	char		*path;
	struct tr_buf	 buf;
};

struct fileset {
	struct file	*f;
	size_t		 n, cap;
	size_t		 bytes;
};

static volatile double sink;		/* keeps the loops' results alive */

static void
die_err(const struct tr_err *err)
{
	char msg[1024];

	tr_err_format(err, msg, sizeof(msg));
	fprintf(stderr, "bench-parse: %s\n", msg);
	exit(1);
}

static void
usage(void)
{
	fprintf(stderr, "usage: bench-parse [-r REPS] DIR\n");
	exit(2);
}

static double
now_s(void)
{
	struct timespec ts;

	if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) {
		perror("bench-parse: clock_gettime");
		exit(1);
	}
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int
cmp_file(const void *a, const void *b)
{
	const struct file *fa = a, *fb = b;

	return strcmp(fa->path, fb->path);
}

static int
is_txt(const char *name)
{
	size_t n = strlen(name);

	return n > 4 && strcmp(name + n - 4, ".txt") == 0;
}

static int
is_dir(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* Read every *.txt file of dir into fs, sorted by name. */
static void
load_dir(const char *dir, struct fileset *fs)
{
	struct tr_err err = TR_ERR_INIT;
	struct dirent *de;
	DIR *d;
	size_t i;

	if ((d = opendir(dir)) == NULL) {
		tr_err_sys(&err, TR_EIO, dir, "cannot open directory");
		die_err(&err);
	}
	while ((de = readdir(d)) != NULL) {
		char path[PATH_CAP];
		struct file *f;
		int n;

		if (!is_txt(de->d_name))
			continue;
		n = snprintf(path, sizeof(path), "%s/%s", dir, de->d_name);
		if (n < 0 || (size_t)n >= sizeof(path)) {
			fprintf(stderr, "bench-parse: '%s/%s': path too long\n",
			    dir, de->d_name);
			exit(1);
		}
		if (fs->n == fs->cap) {
			size_t cap = fs->cap ? 2 * fs->cap : 64;
			struct file *nf = realloc(fs->f, cap * sizeof(*nf));

			if (nf == NULL) {
				fprintf(stderr, "bench-parse: out of memory\n");
				exit(1);
			}
			fs->f = nf;
			fs->cap = cap;
		}
		f = &fs->f[fs->n];
		if ((f->path = tr_strdup(path)) == NULL) {
			fprintf(stderr, "bench-parse: out of memory\n");
			exit(1);
		}
		tr_buf_init(&f->buf, TR_MAX_FILE_BYTES);
		fs->n++;
	}
	closedir(d);
	if (fs->n == 0) {
		fprintf(stderr, "bench-parse: '%s': no *.txt files\n", dir);
		exit(1);
	}
	qsort(fs->f, fs->n, sizeof(*fs->f), cmp_file);
	for (i = 0; i < fs->n; i++) {
		if (tr_file_read(fs->f[i].path, TR_MAX_FILE_BYTES,
		    &fs->f[i].buf, &err) < 0)
			die_err(&err);
		fs->bytes += fs->f[i].buf.len;
	}
}

/* The baseline: every number token of every file through strtod. */
static size_t
pass_strtod(const struct fileset *fs)
{
	size_t i, ntok = 0;
	double sum = 0.0;

	for (i = 0; i < fs->n; i++) {
		const char *s = (const char *)fs->f[i].buf.data;
		const char *p = s, *e = s + fs->f[i].buf.len;

		while (p < e) {
			char *q;
			double v;

			if (*p == '#' && (p == s || p[-1] == '\n')) {
				p = memchr(p, '\n', (size_t)(e - p));
				if (p == NULL)
					break;
				continue;
			}
			if (*p == ' ' || *p == '\t' || *p == '\n' ||
			    *p == '\r') {
				p++;
				continue;
			}
			v = strtod(p, &q);
			if (q == p) {		/* not a number: skip it */
				while (p < e && *p != ' ' && *p != '\t' &&
				    *p != '\n' && *p != '\r')
					p++;
				continue;
			}
			sum += v;
			ntok++;
			p = q;
		}
	}
	sink = sum;
	return ntok;
}

/* The reader under test. */
static size_t
pass_pabopto(const struct fileset *fs)
{
	size_t i, nsamples = 0;
	double sum = 0.0;

	for (i = 0; i < fs->n; i++) {
		struct tr_err err = TR_ERR_INIT;
		struct tr_incidence inc;
		struct tr_pab_info info;

		memset(&inc, 0, sizeof(inc));
		memset(&info, 0, sizeof(info));
		if (tr_ingest_pabopto(fs->f[i].path, fs->f[i].buf.data,
		    fs->f[i].buf.len, TR_KIND_BTDF, TR_SIDE_FRONT, &inc,
		    &info, &err) < 0)
			die_err(&err);
		nsamples += inc.n;
		if (inc.n > 0)
			sum += inc.value[0];
		tr_incidence_release(&inc);
	}
	sink = sum;
	return nsamples;
}

static long
parse_reps(const char *s)
{
	char *end;
	long v = strtol(s, &end, 10);

	if (end == s || *end != '\0' || v < 1 || v > MAX_REPS) {
		fprintf(stderr, "bench-parse: -r '%s': expected 1..%d\n", s,
		    MAX_REPS);
		exit(2);
	}
	return v;
}

/* Best wall time of reps runs of pass; *count gets what it returned. */
static double
best_of(size_t (*pass)(const struct fileset *), const struct fileset *fs,
    long reps, size_t *count)
{
	double best = -1.0;
	long r;

	for (r = 0; r < reps; r++) {
		double t0 = now_s(), t;

		*count = pass(fs);
		t = now_s() - t0;
		if (best < 0 || t < best)
			best = t;
	}
	if (best < 1e-9)
		best = 1e-9;
	return best;
}

int
main(int argc, char **argv)
{
	struct fileset fs = { NULL, 0, 0, 0 };
	char sub[PATH_CAP];
	const char *dir;
	size_t ntok, nsamp, i;
	double t_strtod, t_pab, mb, mbps_strtod, mbps_pab;
	long reps = DEFAULT_REPS;
	int c, n;

	while ((c = getopt(argc, argv, "r:")) != -1) {
		switch (c) {
		case 'r':
			reps = parse_reps(optarg);
			break;
		default:
			usage();
		}
	}
	if (argc - optind != 1)
		usage();
	dir = argv[optind];
	n = snprintf(sub, sizeof(sub), "%s/btdf", dir);
	if (n > 0 && (size_t)n < sizeof(sub) && is_dir(sub))
		dir = sub;

	load_dir(dir, &fs);
	mb = (double)fs.bytes / 1e6;

	/* One untimed run of each warms the caches and the allocator. */
	(void)pass_strtod(&fs);
	(void)pass_pabopto(&fs);
	t_strtod = best_of(pass_strtod, &fs, reps, &ntok);
	t_pab = best_of(pass_pabopto, &fs, reps, &nsamp);
	mbps_strtod = mb / t_strtod;
	mbps_pab = mb / t_pab;

	printf("parse strtod: %.1f MB/s, %zu numbers, best of %ld\n",
	    mbps_strtod, ntok, reps);
	printf("parse pab-opto: %.1f MB/s (%.2fx strtod at %.1f MB/s), "
	    "%zu files, %.1f MB\n", mbps_pab, mbps_pab / mbps_strtod,
	    mbps_strtod, fs.n, mb);
	printf("strtod_mbps=%.3f\n", mbps_strtod);
	printf("pabopto_mbps=%.3f\n", mbps_pab);
	printf("pabopto_ratio=%.4f\n", mbps_pab / mbps_strtod);
	printf("parse_bytes=%zu\n", fs.bytes);
	printf("parse_files=%zu\n", fs.n);
	printf("parse_samples=%zu\n", nsamp);

	for (i = 0; i < fs.n; i++) {
		tr_buf_release(&fs.f[i].buf);
		free(fs.f[i].path);
	}
	free(fs.f);
	if (fflush(stdout) != 0 || ferror(stdout)) {
		perror("bench-parse: stdout");
		return 1;
	}
	return 0;
}
