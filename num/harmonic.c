/* harmonic.c - least-squares azimuthal harmonics of scattered samples
 * (harmonic.h): normal equations, columns scaled to a unit diagonal,
 * Cholesky with a pivot test for ill-conditioning. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "num/angle.h"
#include "num/harmonic.h"
#include "num/num_int.h"

#define PIVOT_MIN	1e-9	/* of a unit-diagonal normal matrix */
#define KEEP_MAX	((size_t)1 << 18)	/* doubles of kept basis rows */

static int
dbl_cmp(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;

	return a < b ? -1 : a > b;
}

/* Largest gap between consecutive azimuths on the circle, degrees, of
 * ph[0..n-1] (each in [0, 360)), with 2 n doubles of scratch in lo, hi.
 * The azimuths are put into n buckets of 360 / n degrees (a bucket's
 * index is monotone in the azimuth, so the buckets' order is the sorted
 * order); a gap between azimuths of one bucket is at most that bucket's
 * spread, so when the largest gap between neighbouring non-empty buckets
 * is at least every spread it is the largest gap of all, the very
 * difference of the same two azimuths that sorting would find.  Else
 * (azimuths bunched into few buckets) the azimuths are sorted. */
static double
max_gap(double *ph, size_t n, double *lo, double *hi)
{
	double g, spread = 0, last;
	size_t k, b;

	if (n == 0)
		return 360;
	for (k = 1; k < n && ph[k - 1] <= ph[k]; k++)
		;
	if (k < n) {		/* not in order already */
		for (b = 0; b < n; b++) {
			lo[b] = INFINITY;
			hi[b] = -INFINITY;
		}
		for (k = 0; k < n; k++) {
			b = (size_t)(ph[k] * (double)n / 360);
			if (b > n - 1)
				b = n - 1;
			if (ph[k] < lo[b])
				lo[b] = ph[k];
			if (ph[k] > hi[b])
				hi[b] = ph[k];
		}
		for (b = 0; !(lo[b] <= hi[b]); b++)
			;
		g = 0;
		last = hi[b];
		spread = hi[b] - lo[b];
		for (b++; b < n; b++) {
			if (!(lo[b] <= hi[b]))
				continue;
			if (hi[b] - lo[b] > spread)
				spread = hi[b] - lo[b];
			if (lo[b] - last > g)
				g = lo[b] - last;
			last = hi[b];
		}
		for (b = 0; !(lo[b] <= hi[b]); b++)
			;
		if (lo[b] + 360 - last > g)
			g = lo[b] + 360 - last;
		if (g >= spread)
			return g;
		qsort(ph, n, sizeof(double), dbl_cmp);
	}
	g = ph[0] + 360 - ph[n - 1];
	for (k = 1; k < n; k++)
		if (ph[k] - ph[k - 1] > g)
			g = ph[k] - ph[k - 1];
	return g;
}

/* The basis row of one sample: cos(m phi), sin(m phi) for m = 0..M
 * (no sin 0), then the same times t when radial.  Returns its length. */
static size_t
basis(double c1, double s1, double t, int M, int radial, double *row)
{
	size_t p = 0, h = 2 * (size_t)M + 1, k;
	double c = 1, s = 0, cn;
	int m;

	row[p++] = 1;
	for (m = 1; m <= M; m++) {
		cn = c * c1 - s * s1;	/* angle addition: cos, sin of m phi */
		s = s * c1 + c * s1;
		c = cn;
		row[p++] = c;
		row[p++] = s;
	}
	if (radial)
		for (k = 0; k < h; k++)
			row[p++] = row[k] * t;
	return p;
}

/* Solve the normal equations of the samples with p unknowns into x.
 * 0, 1 when ill-conditioned.  mat's rows are ps = p rounded up to 4
 * apart and row holds 4 ps values (four samples' rows), so that every
 * row of the lower triangle is summed in whole fours (the slots past the
 * diagonal get products nothing reads).  keep (NULL, or n rows of ps)
 * keeps every sample's basis row for the residuals, which then read the
 * very values the sums did instead of making them again. */
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define SOLVE_BODY	static inline __attribute__((always_inline)) int
#else
#define SOLVE_BODY	static inline int
#endif
SOLVE_BODY
solve_body(const double *th, const double *cph, const double *sph,
    const double *v, const size_t *idx, size_t n, double thc, int M,
    int radial, size_t p, double *restrict mat, double *restrict rhs,
    double *restrict row, double *restrict keep, double *x, double *rms)
{
	size_t i, j, k, ps = (p + 3) & ~(size_t)3;
	double ss = 0, *sc = x;		/* x holds the scales until solved */

	memset(mat, 0, p * ps * sizeof(double));
	memset(rhs, 0, p * sizeof(double));
	for (i = p; i < ps; i++)
		row[i] = row[ps + i] = row[2 * ps + i] = row[3 * ps + i] = 0;
	/* Four samples at a time: each element gets the first's product,
	 * then the second's, and so on, the very sums of one sample at a
	 * time; the rows' products no longer wait for a store that might
	 * have changed a row (restrict). */
	for (k = 0; k + 3 < n; k += 4) {
		double *b0 = keep != NULL ? keep + k * ps : row;
		const double *r0 = b0, *r1 = b0 + ps, *r2 = b0 + 2 * ps;
		const double *r3 = b0 + 3 * ps;
		double vk[4];
		int q;

		for (q = 0; q < 4; q++) {
			size_t s = idx ? idx[k + (size_t)q] : k + (size_t)q;
			double *bq = b0 + (size_t)q * ps;

			vk[q] = v[s];
			basis(cph[k + (size_t)q], sph[k + (size_t)q], th[s] - thc,
			    M, radial, bq);
			for (i = p; keep != NULL && i < ps; i++)
				bq[i] = 0;
		}
		for (i = 0; i < p; i++) {
			double a0 = r0[i], a1 = r1[i], a2 = r2[i], a3 = r3[i];
			double *mi = mat + i * ps;

			rhs[i] += a0 * vk[0];
			rhs[i] += a1 * vk[1];
			rhs[i] += a2 * vk[2];
			rhs[i] += a3 * vk[3];
			for (j = 0; j <= i; j += 4) {
				double e0 = mi[j], e1 = mi[j + 1];
				double e2 = mi[j + 2], e3 = mi[j + 3];

				e0 += a0 * r0[j];
				e1 += a0 * r0[j + 1];
				e2 += a0 * r0[j + 2];
				e3 += a0 * r0[j + 3];
				e0 += a1 * r1[j];
				e1 += a1 * r1[j + 1];
				e2 += a1 * r1[j + 2];
				e3 += a1 * r1[j + 3];
				e0 += a2 * r2[j];
				e1 += a2 * r2[j + 1];
				e2 += a2 * r2[j + 2];
				e3 += a2 * r2[j + 3];
				e0 += a3 * r3[j];
				e1 += a3 * r3[j + 1];
				e2 += a3 * r3[j + 2];
				e3 += a3 * r3[j + 3];
				mi[j] = e0;
				mi[j + 1] = e1;
				mi[j + 2] = e2;
				mi[j + 3] = e3;
			}
		}
	}
	for (; k < n; k++) {
		size_t s = idx ? idx[k] : k;
		double vs = v[s], *rr = keep != NULL ? keep + k * ps : row;

		basis(cph[k], sph[k], th[s] - thc, M, radial, rr);
		for (i = p; keep != NULL && i < ps; i++)
			rr[i] = 0;
		for (i = 0; i < p; i++) {
			double ri = rr[i], *mi = mat + i * ps;

			rhs[i] += ri * vs;
			for (j = 0; j <= i; j += 4) {
				mi[j] += ri * rr[j];
				mi[j + 1] += ri * rr[j + 1];
				mi[j + 2] += ri * rr[j + 2];
				mi[j + 3] += ri * rr[j + 3];
			}
		}
	}
	for (i = 0; i < p; i++) {
		if (!(mat[i * ps + i] > 0))
			return 1;
		sc[i] = 1 / sqrt(mat[i * ps + i]);
	}
	for (i = 0; i < p; i++) {
		for (j = 0; j <= i; j++)
			mat[i * ps + j] *= sc[i] * sc[j];
		rhs[i] *= sc[i];
	}
	/* Cholesky L L^T of the lower triangle, in place. */
	for (j = 0; j < p; j++) {
		double d = mat[j * ps + j];

		for (k = 0; k < j; k++)
			d -= mat[j * ps + k] * mat[j * ps + k];
		if (!(d > PIVOT_MIN))
			return 1;
		d = sqrt(d);
		mat[j * ps + j] = d;
		for (i = j + 1; i < p; i++) {
			double e = mat[i * ps + j];

			for (k = 0; k < j; k++)
				e -= mat[i * ps + k] * mat[j * ps + k];
			mat[i * ps + j] = e / d;
		}
	}
	/* L y = rhs, then L^T z = y, x = sc z. */
	for (i = 0; i < p; i++) {
		double e = rhs[i];

		for (k = 0; k < i; k++)
			e -= mat[i * ps + k] * rhs[k];
		rhs[i] = e / mat[i * ps + i];
	}
	for (i = p; i-- > 0;) {
		double e = rhs[i];

		for (k = i + 1; k < p; k++)
			e -= mat[k * ps + i] * rhs[k];
		rhs[i] = e / mat[i * ps + i];
	}
	for (i = 0; i < p; i++)
		x[i] = rhs[i] * sc[i];
	for (k = 0; k < n; k++) {
		size_t s = idx ? idx[k] : k;
		const double *rr = keep != NULL ? keep + k * ps : row;
		double f = 0;

		if (keep == NULL)
			basis(cph[k], sph[k], th[s] - thc, M, radial, row);
		for (i = 0; i < p; i++)
			f += rr[i] * x[i];
		ss += (v[s] - f) * (v[s] - f);
	}
	*rms = n ? sqrt(ss / (double)n) : 0;
	return 0;
}

#define SOLVE_ARGS	const double *th, const double *cph, \
    const double *sph, const double *v, const size_t *idx, size_t n, \
    double thc, int M, int radial, size_t p, double *restrict mat, \
    double *restrict rhs, double *restrict row, double *restrict keep, \
    double *x, double *rms
#define SOLVE_PASS	th, cph, sph, v, idx, n, thc, M, radial, p, mat, rhs, \
    row, keep, x, rms

static int
solve_base(SOLVE_ARGS)
{
	return solve_body(SOLVE_PASS);
}

/* The same code for processors with AVX: the same IEEE operations on
 * each element in the same order (four lanes to a register instead of
 * two; AVX has no fused multiply-add, and ISO C mode contracts nothing),
 * so the same bits; tr_num__harm_fit_isa compares the two. */
#if defined(__GNUC__) && defined(__x86_64__)
#define HAVE_AVX_SOLVE	1
__attribute__((target("avx"))) static int
solve_avx(SOLVE_ARGS)
{
	return solve_body(SOLVE_PASS);
}
#endif

static int
solve(int isa, SOLVE_ARGS)
{
#ifdef HAVE_AVX_SOLVE
	if ((isa & TR_NUM__HARM_AVX) && __builtin_cpu_supports("avx"))
		return solve_avx(SOLVE_PASS);
#endif
	(void)isa;
	return solve_base(SOLVE_PASS);
}

/* Doubles of solve()'s matrix for p unknowns. */
static size_t
buf_mat_len(size_t p)
{
	return p * ((p + 3) & ~(size_t)3);
}

int
tr_num_harm_fit(const double *theta_deg, const double *phi_deg,
    const double *value, const size_t *idx, size_t n, int m_max,
    struct tr_num_harm *out, struct tr_err *err)
{
	return tr_num__harm_fit_isa(theta_deg, phi_deg, value, idx, n, m_max,
	    TR_NUM__HARM_AVX | TR_NUM__HARM_KEEP, out, err);
}

int
tr_num__harm_fit_isa(const double *theta_deg, const double *phi_deg,
    const double *value, const size_t *idx, size_t n, int m_max, int isa,
    struct tr_num_harm *out, struct tr_err *err)
{
	size_t k, h, p, ps, mat, need, nkeep;
	double *buf = NULL, *ph, *cph, *sph, *keep, thc = 0, rms = 0;
	int rc, radial, m;

	memset(out, 0, sizeof(*out));
	out->m_max = m_max;
	out->n = n;
	out->theta_c_deg = NAN;
	out->max_gap_deg = 360;
	out->rms = NAN;
	if (m_max < 0 || m_max > TR_NUM_HARM_MAX)
		return tr_err_set(err, TR_ERANGE, "harmonic order %d outside "
		    "0..%d", m_max, TR_NUM_HARM_MAX);
	for (k = 0; k < n; k++) {
		size_t s = idx ? idx[k] : k;

		if (!isfinite(theta_deg[s]) || !isfinite(phi_deg[s]) ||
		    !isfinite(value[s]))
			return tr_err_set(err, TR_ERANGE, "non-finite sample "
			    "%zu in a harmonic fit", s);
		thc += theta_deg[s];
	}
	h = 2 * (size_t)m_max + 1;
	if (n < h)
		return 1;
	thc /= (double)n;
	out->theta_c_deg = thc;
	p = 2 * h;
	ps = (p + 3) & ~(size_t)3;
	/* phases (n), matrix (p rows of ps), rhs (p), rows (4 ps), x (p), then
	 * each sample's cos and sin of phi (n each), worked out once for
	 * every pass of every fit (the azimuths' buckets first, in the same
	 * space), then, unless that is more than KEEP_MAX doubles, every
	 * sample's basis row (n rows of ps) */
	mat = buf_mat_len(p);
	nkeep = (isa & TR_NUM__HARM_KEEP) && n <= KEEP_MAX / ps ? n * ps : 0;
	if ((buf = malloc((n + mat + 6 * ps + 2 * n + nkeep) *
	    sizeof(double))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	ph = buf;
	cph = buf + n + mat + 6 * ps;
	sph = cph + n;
	keep = nkeep ? sph + n : NULL;
	for (k = 0; k < n; k++)
		ph[k] = tr_num_wrap360(phi_deg[idx ? idx[k] : k]);
	out->max_gap_deg = max_gap(ph, n, cph, sph);
	if (out->max_gap_deg > 360.0 / (double)h + 1e-9) {
		rc = 1;
		goto done;
	}
	for (k = 0; k < n; k++) {
		double a = phi_deg[idx ? idx[k] : k] * TR_NUM_D2R;

		cph[k] = cos(a);
		sph[k] = sin(a);
	}
	/* Samples all at theta_c (one ring) make every t term 0, so the
	 * radial system's first t column has a zero diagonal and solve()
	 * would refuse it after summing it: skip to the plain fit. */
	for (k = 0; k < n && theta_deg[idx ? idx[k] : k] - thc == 0; k++)
		;
	rc = 1;
	for (radial = k < n; radial >= 0 && rc == 1; radial--) {
		p = radial ? 2 * h : h;
		need = radial ? 2 * p : h;
		if (n < need)
			continue;
		rc = solve(isa, theta_deg, cph, sph, value, idx, n, thc, m_max,
		    radial, p, buf + n, buf + n + mat, buf + n + mat + ps, keep,
		    buf + n + mat + 5 * ps, &rms);
		if (rc == 0)
			out->radial = radial;
	}
	if (rc == 0) {
		const double *x = buf + n + mat + 5 * ps;

		out->a[0] = x[0];
		for (m = 1; m <= m_max; m++) {
			out->a[m] = x[2 * m - 1];
			out->b[m] = x[2 * m];
		}
		out->rms = rms;
	}
done:
	free(buf);
	return rc;
}
