/* harmonic.c - least-squares azimuthal harmonics of scattered samples
 * (harmonic.h): normal equations, columns scaled to a unit diagonal,
 * Cholesky with a pivot test for ill-conditioning. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "num/angle.h"
#include "num/harmonic.h"

#define PIVOT_MIN	1e-9	/* of a unit-diagonal normal matrix */

static int
dbl_cmp(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;

	return a < b ? -1 : a > b;
}

/* Largest gap between consecutive azimuths on the circle, degrees. */
static double
max_gap(double *ph, size_t n)
{
	double g;
	size_t k;

	if (n == 0)
		return 360;
	for (k = 1; k < n && ph[k - 1] <= ph[k]; k++)
		;
	if (k < n)		/* not in order already */
		qsort(ph, n, sizeof(double), dbl_cmp);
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
 * 0, 1 when ill-conditioned. */
static int
solve(const double *th, const double *cph, const double *sph,
    const double *v, const size_t *idx, size_t n, double thc, int M,
    int radial, size_t p, double *mat, double *rhs, double *row, double *x,
    double *rms)
{
	size_t i, j, k;
	double ss = 0, *sc = x;		/* x holds the scales until solved */

	memset(mat, 0, p * p * sizeof(double));
	memset(rhs, 0, p * sizeof(double));
	for (k = 0; k < n; k++) {
		size_t s = idx ? idx[k] : k;

		basis(cph[k], sph[k], th[s] - thc, M, radial, row);
		for (i = 0; i < p; i++) {
			rhs[i] += row[i] * v[s];
			for (j = 0; j <= i; j++)
				mat[i * p + j] += row[i] * row[j];
		}
	}
	for (i = 0; i < p; i++) {
		if (!(mat[i * p + i] > 0))
			return 1;
		sc[i] = 1 / sqrt(mat[i * p + i]);
	}
	for (i = 0; i < p; i++) {
		for (j = 0; j <= i; j++)
			mat[i * p + j] *= sc[i] * sc[j];
		rhs[i] *= sc[i];
	}
	/* Cholesky L L^T of the lower triangle, in place. */
	for (j = 0; j < p; j++) {
		double d = mat[j * p + j];

		for (k = 0; k < j; k++)
			d -= mat[j * p + k] * mat[j * p + k];
		if (!(d > PIVOT_MIN))
			return 1;
		d = sqrt(d);
		mat[j * p + j] = d;
		for (i = j + 1; i < p; i++) {
			double e = mat[i * p + j];

			for (k = 0; k < j; k++)
				e -= mat[i * p + k] * mat[j * p + k];
			mat[i * p + j] = e / d;
		}
	}
	/* L y = rhs, then L^T z = y, x = sc z. */
	for (i = 0; i < p; i++) {
		double e = rhs[i];

		for (k = 0; k < i; k++)
			e -= mat[i * p + k] * rhs[k];
		rhs[i] = e / mat[i * p + i];
	}
	for (i = p; i-- > 0;) {
		double e = rhs[i];

		for (k = i + 1; k < p; k++)
			e -= mat[k * p + i] * rhs[k];
		rhs[i] = e / mat[i * p + i];
	}
	for (i = 0; i < p; i++)
		x[i] = rhs[i] * sc[i];
	for (k = 0; k < n; k++) {
		size_t s = idx ? idx[k] : k;
		double f = 0;

		basis(cph[k], sph[k], th[s] - thc, M, radial, row);
		for (i = 0; i < p; i++)
			f += row[i] * x[i];
		ss += (v[s] - f) * (v[s] - f);
	}
	*rms = n ? sqrt(ss / (double)n) : 0;
	return 0;
}

int
tr_num_harm_fit(const double *theta_deg, const double *phi_deg,
    const double *value, const size_t *idx, size_t n, int m_max,
    struct tr_num_harm *out, struct tr_err *err)
{
	size_t k, h, p, need;
	double *buf = NULL, *ph, *cph, *sph, thc = 0, rms = 0;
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
	/* phases (n), matrix (p p), rhs, row, x (p each), then each
	 * sample's cos and sin of phi (n each), worked out once for every
	 * pass of every fit */
	if ((buf = malloc((n + p * p + 3 * p + 2 * n) * sizeof(double))) ==
	    NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	ph = buf;
	cph = buf + n + p * p + 3 * p;
	sph = cph + n;
	for (k = 0; k < n; k++)
		ph[k] = tr_num_wrap360(phi_deg[idx ? idx[k] : k]);
	out->max_gap_deg = max_gap(ph, n);
	if (out->max_gap_deg > 360.0 / (double)h + 1e-9) {
		rc = 1;
		goto done;
	}
	for (k = 0; k < n; k++) {
		double a = phi_deg[idx ? idx[k] : k] * TR_NUM_D2R;

		cph[k] = cos(a);
		sph[k] = sin(a);
	}
	rc = 1;
	for (radial = 1; radial >= 0 && rc == 1; radial--) {
		p = radial ? 2 * h : h;
		need = radial ? 2 * p : h;
		if (n < need)
			continue;
		rc = solve(theta_deg, cph, sph, value, idx, n, thc, m_max,
		    radial, p, buf + n, buf + n + p * p, buf + n + p * p + p,
		    buf + n + p * p + 2 * p, &rms);
		if (rc == 0)
			out->radial = radial;
	}
	if (rc == 0) {
		const double *x = buf + n + p * p + 2 * p;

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
