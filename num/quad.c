/* quad.c - quadrature over outgoing hemispheres.
 *
 * Sector grids are integrated with the exact projected solid angle of each
 * sector.  Scattered points on a regular (theta, phi) lattice get cells
 * bounded by the midpoints between neighbouring rings and azimuths, also
 * integrated exactly; the outer cells stop half a ring step beyond the
 * outermost rings (clamped at 0 and 90 degrees) and what lies beyond is
 * reported as uncovered, never extrapolated.  Other point sets fall back
 * to 1 x 1 degree cells that each take the value of the nearest sample
 * within a radius (a discretised Voronoi rule).  docs/qa.md has the
 * details and the error bounds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "num/angle.h"
#include "num/num_int.h"
#include "num/quad.h"

#define THETA_EPS	1e-4		/* degrees: same ring */
#define PHI_TOL		0.01		/* degrees: regular ring spacing */

double
tr_num_sector_lambda_sr(double theta1_deg, double theta2_deg, double dphi_deg)
{
	double c1 = cos(theta1_deg * TR_NUM_D2R);
	double c2 = cos(theta2_deg * TR_NUM_D2R);

	return 0.5 * dphi_deg * TR_NUM_D2R * (c1 * c1 - c2 * c2);
}

double
tr_num_sector_omega_sr(double theta1_deg, double theta2_deg, double dphi_deg)
{
	return dphi_deg * TR_NUM_D2R * (cos(theta1_deg * TR_NUM_D2R) -
	    cos(theta2_deg * TR_NUM_D2R));
}

static int
check_values(const struct tr_incidence *inc, enum tr_layout layout,
    struct tr_err *err)
{
	size_t i;

	if (inc->n > 0 && (inc->theta_deg == NULL || inc->phi_deg == NULL ||
	    inc->value == NULL || (layout == TR_LAYOUT_SECTORS &&
	    (inc->theta_lo_deg == NULL || inc->theta_hi_deg == NULL ||
	    inc->phi_lo_deg == NULL || inc->phi_hi_deg == NULL))))
		return tr_err_set(err, TR_ERANGE, "incidence theta_in %g "
		    "phi_in %g: %s without %s", inc->theta_in_deg,
		    inc->phi_in_deg, layout == TR_LAYOUT_SECTORS ? "sectors" :
		    "samples", layout == TR_LAYOUT_SECTORS ? "bounds" :
		    "arrays");
	for (i = 0; i < inc->n; i++) {
		if (!isfinite(inc->theta_deg[i]) ||
		    !isfinite(inc->phi_deg[i]) || !isfinite(inc->value[i]) ||
		    inc->theta_deg[i] < 0 || inc->theta_deg[i] > 90)
			return tr_err_set(err, TR_ERANGE, "incidence theta_in "
			    "%g phi_in %g: sample %zu has a non-finite value "
			    "or theta outside 0..90", inc->theta_in_deg,
			    inc->phi_in_deg, i);
		if (layout != TR_LAYOUT_SECTORS)
			continue;
		if (!(inc->theta_lo_deg[i] >= 0 && inc->theta_hi_deg[i] <= 90 &&
		    inc->theta_lo_deg[i] < inc->theta_hi_deg[i] &&
		    inc->phi_hi_deg[i] > inc->phi_lo_deg[i] &&
		    inc->phi_hi_deg[i] - inc->phi_lo_deg[i] <= 360 + 1e-9))
			return tr_err_set(err, TR_ERANGE, "incidence theta_in "
			    "%g phi_in %g: sector %zu has bad bounds",
			    inc->theta_in_deg, inc->phi_in_deg, i);
	}
	return 0;
}

/* Is ring r (its samples in keys[start..start+n)) regular? */
static void
ring_regular(struct tr_num_ring *r, const struct tr_num_dirkey *keys,
    const struct tr_incidence *inc, enum tr_layout layout)
{
	size_t j;

	r->phi0_deg = keys[r->start].phi_deg;
	r->dphi_deg = 360.0 / (double)r->n;
	r->regular = 1;
	if (r->n == 1) {
		size_t i = keys[r->start].index;

		if (layout == TR_LAYOUT_SECTORS)
			r->regular = inc->phi_hi_deg[i] - inc->phi_lo_deg[i] >=
			    360 - 1e-9 || r->theta_deg < THETA_EPS;
		else
			r->regular = r->theta_deg < THETA_EPS;
		return;
	}
	if (r->theta_deg < THETA_EPS && layout != TR_LAYOUT_SECTORS) {
		r->regular = 0;		/* several samples on the pole */
		return;
	}
	for (j = 1; j < r->n; j++) {
		double want = r->phi0_deg + (double)j * r->dphi_deg;

		if (fabs(keys[r->start + j].phi_deg - want) > PHI_TOL)
			r->regular = 0;
	}
}

/* Bands of the rings: sector bounds, or midpoints between rings. */
static void
ring_bands(struct tr_num_quad *q, const struct tr_incidence *inc,
    enum tr_layout layout)
{
	size_t r, k;

	for (r = 0; r < q->n_ring; r++) {
		struct tr_num_ring *g = &q->ring[r];
		double prev, next;

		if (layout == TR_LAYOUT_SECTORS) {
			g->lo_deg = 90;
			g->hi_deg = 0;
			for (k = g->start; k < g->start + g->n; k++) {
				size_t i = q->order[k];

				g->lo_deg = fmin(g->lo_deg,
				    inc->theta_lo_deg[i]);
				g->hi_deg = fmax(g->hi_deg,
				    inc->theta_hi_deg[i]);
			}
			continue;
		}
		if (q->n_ring < 2) {
			g->lo_deg = g->hi_deg = g->theta_deg;
			continue;
		}
		prev = r > 0 ? q->ring[r - 1].theta_deg : 0;
		next = r + 1 < q->n_ring ? q->ring[r + 1].theta_deg : 0;
		if (r == 0)
			g->lo_deg = g->theta_deg - (next - g->theta_deg) / 2;
		else
			g->lo_deg = (prev + g->theta_deg) / 2;
		if (r + 1 == q->n_ring)
			g->hi_deg = g->theta_deg + (g->theta_deg - prev) / 2;
		else
			g->hi_deg = (g->theta_deg + next) / 2;
		if (g->lo_deg < 0 || g->theta_deg < THETA_EPS)
			g->lo_deg = 0;
		if (g->hi_deg > 90)
			g->hi_deg = 90;
	}
}

static int
nearest_weights(struct tr_num_quad *q, const struct tr_incidence *inc,
    struct tr_err *err)
{
	struct tr_num_nn nn;
	double v[3], rad = q->nn_radius_deg * TR_NUM_D2R;
	double cp[TR_NUM__NPH], sp[TR_NUM__NPH];
	size_t s, guess = TR_NUM_NONE;
	int i, j, rc;

	if ((rc = tr_num_nn_build(&nn, inc, err)) < 0)
		return rc;
	/* The cells' centres as tr_num_dir(i + 0.5, j + 0.5) gives them, with
	 * the same products of the same sines and cosines, computed once per
	 * row and column rather than per cell. */
	for (j = 0; j < TR_NUM__NPH; j++) {
		cp[j] = cos((j + 0.5) * TR_NUM_D2R);
		sp[j] = sin((j + 0.5) * TR_NUM_D2R);
	}
	for (i = 0; i < TR_NUM__NTH; i++) {
		double lam = tr_num_sector_lambda_sr(i, i + 1, 1.0);
		double st = sin((i + 0.5) * TR_NUM_D2R);
		double ct = cos((i + 0.5) * TR_NUM_D2R);

		for (j = 0; j < TR_NUM__NPH; j++) {
			v[0] = st * cp[j];
			v[1] = st * sp[j];
			v[2] = ct;
			if ((s = tr_num_nn_find_near(&nn, v, rad, guess,
			    NULL)) != TR_NUM_NONE) {
				q->weight_sr[s] += lam;
				guess = s;
			}
		}
	}
	tr_num_nn_release(&nn);
	return 0;
}

int
tr_num_quad_build(struct tr_num_quad *q, const struct tr_incidence *inc,
    enum tr_layout layout, double max_hole_deg, struct tr_err *err)
{
	struct tr_num_dirkey *keys = NULL;
	size_t i, n = inc->n, nr;
	int rc;

	memset(q, 0, sizeof(*q));
	q->n = n;
	q->nn_radius_deg = max_hole_deg / 2;
	if ((rc = check_values(inc, layout, err)) < 0)
		return rc;
	q->weight_sr = calloc(n ? n : 1, sizeof(double));
	q->order = malloc((n ? n : 1) * sizeof(size_t));
	q->ring_of = malloc((n ? n : 1) * sizeof(size_t));
	q->ring = malloc((n ? n : 1) * sizeof(*q->ring));
	keys = malloc((n ? n : 1) * sizeof(*keys));
	if (q->weight_sr == NULL || q->order == NULL || q->ring_of == NULL ||
	    q->ring == NULL || keys == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	for (i = 0; i < n; i++) {
		keys[i].theta_deg = inc->theta_deg[i];
		keys[i].phi_deg = tr_num_wrap360(inc->phi_deg[i]);
		keys[i].index = i;
	}
	/* Often already in order (a file of rings): then no sort, the same
	 * order (the comparison is total: the index breaks ties). */
	for (i = 1; i < n && tr_num_dirkey_cmp(&keys[i - 1], &keys[i]) < 0;
	    i++)
		;
	if (i < n)
		(void)tr_num_dirkey_sort(keys, n);	/* qsort's order */
	nr = 0;
	for (i = 0; i < n; i++) {
		if (i == 0 || keys[i].theta_deg - q->ring[nr - 1].theta_deg >
		    THETA_EPS) {
			q->ring[nr].theta_deg = keys[i].theta_deg;
			q->ring[nr].start = i;
			q->ring[nr].n = 0;
			nr++;
		}
		q->ring[nr - 1].n++;
		q->order[i] = keys[i].index;
		q->ring_of[keys[i].index] = nr - 1;
	}
	q->n_ring = nr;
	q->lattice = nr >= (layout == TR_LAYOUT_SECTORS ? 1u : 2u);
	for (i = 0; i < nr; i++) {
		ring_regular(&q->ring[i], keys, inc, layout);
		if (!q->ring[i].regular)
			q->lattice = 0;
	}
	ring_bands(q, inc, layout);
	if (layout == TR_LAYOUT_SECTORS) {
		q->method = TR_NUM_QUAD_SECTORS;
		for (i = 0; i < n; i++)
			q->weight_sr[i] = tr_num_sector_lambda_sr(
			    inc->theta_lo_deg[i], inc->theta_hi_deg[i],
			    inc->phi_hi_deg[i] - inc->phi_lo_deg[i]);
	} else if (q->lattice) {
		/* Every sample of a ring has its ring's weight: worked out
		 * once a ring (the same call, the same value). */
		q->method = TR_NUM_QUAD_LATTICE;
		for (i = 0; i < nr; i++) {
			const struct tr_num_ring *g = &q->ring[i];
			double w = tr_num_sector_lambda_sr(g->lo_deg, g->hi_deg,
			    g->n == 1 ? 360.0 : g->dphi_deg);
			size_t k;

			for (k = g->start; k < g->start + g->n; k++)
				q->weight_sr[q->order[k]] = w;
		}
	} else {
		q->method = TR_NUM_QUAD_NEAREST;
		if ((rc = nearest_weights(q, inc, err)) < 0)
			goto done;
	}
	q->covered_sr = 0;
	for (i = 0; i < n; i++)
		q->covered_sr += q->weight_sr[i];
	q->uncovered_frac = fmax(0.0, 1.0 - q->covered_sr / TR_NUM_PI);
	rc = 0;
done:
	free(keys);
	if (rc < 0)
		tr_num_quad_release(q);
	return rc;
}

void
tr_num_quad_release(struct tr_num_quad *q)
{
	if (q == NULL)
		return;
	free(q->weight_sr);
	free(q->order);
	free(q->ring_of);
	free(q->ring);
	memset(q, 0, sizeof(*q));
}

void
tr_num_quad_drop_rings(struct tr_num_quad *q)
{
	if (q == NULL || q->method != TR_NUM_QUAD_NEAREST)
		return;
	free(q->ring);
	free(q->order);
	free(q->ring_of);
	q->ring = NULL;
	q->order = NULL;
	q->ring_of = NULL;
	q->n_ring = 0;
}

double
tr_num_quad_integrate(const struct tr_num_quad *q, const double *value)
{
	double s = 0;
	size_t i;

	for (i = 0; i < q->n; i++)
		s += q->weight_sr[i] * value[i];
	return s;
}
