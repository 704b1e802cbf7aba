/* sector.c - sector grid files (docs/formats.md, "Sector grid"): CSV
 * rows of an incidence, a sector's bounds and its sector-averaged BSDF,
 * already in the registry convention.  Consecutive rows with the same
 * incidence form one block; each block becomes one tr_incidence. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "ingest/lex_int.h"
#include "num/angle.h"

#define N_COLS		7
#define BSDF_MAX	1e7			/* sr^-1 */

enum { C_TH_IN, C_PH_IN, C_TH_LO, C_TH_HI, C_PH_LO, C_PH_HI, C_BSDF };

static const char *const col_names[N_COLS] = {
	"theta_in_deg", "phi_in_deg", "theta_lo_deg", "theta_hi_deg",
	"phi_lo_deg", "phi_hi_deg", "bsdf"
};

static const double col_range[N_COLS][2] = {
	{ 0, 90 }, { 0, 360 }, { 0, 90 }, { 0, 90 },
	{ 0, 360 }, { 0, 720 }, { 0, BSDF_MAX }
};

struct row {
	double	th_lo, th_hi, ph_lo, ph_hi, value;
	long	line, col;			/* col of theta_lo_deg */
};

/* A finished block: its incidence and the line it started on. */
struct blk {
	struct tr_incidence inc;
	long	line;
};

struct sg {
	struct tr_ingest__lex lx;
	size_t		 room;			/* incidences set can take */
	struct blk	*b;
	size_t		 nb, capb;
	struct row	*r;			/* rows of the open block */
	size_t		 nr, capr;
	double		 th_in, ph_in;		/* the open block's incidence */
	long		 blk_line;		/* 0 when no block is open */
};

static int
below(const struct sg *s, const struct tr_ingest__field *f, double v,
    double lim, const char *what, struct tr_err *err)
{
	if (v < lim)
		return 0;
	return tr_err_at(err, TR_ERANGE, s->lx.name, s->lx.line, f->col,
	    "%s '%.32s' must be below %g", what, f->s, lim);
}

/* The ordering rules between the fields of a row. */
static int
check_row(const struct sg *s, const struct tr_ingest__field *f,
    const double *v, struct tr_err *err)
{
	int rc;

	if ((rc = below(s, &f[C_TH_IN], v[C_TH_IN], 90, "theta_in_deg",
	    err)) < 0 ||
	    (rc = below(s, &f[C_PH_IN], v[C_PH_IN], 360, "phi_in_deg",
	    err)) < 0 ||
	    (rc = below(s, &f[C_PH_LO], v[C_PH_LO], 360, "phi_lo_deg",
	    err)) < 0)
		return rc;
	if (v[C_TH_HI] <= v[C_TH_LO])
		return tr_err_at(err, TR_ERANGE, s->lx.name, s->lx.line,
		    f[C_TH_HI].col, "theta_hi_deg '%.32s' must be above "
		    "theta_lo_deg (%g)", f[C_TH_HI].s, v[C_TH_LO]);
	if (v[C_PH_HI] <= v[C_PH_LO])
		return tr_err_at(err, TR_ERANGE, s->lx.name, s->lx.line,
		    f[C_PH_HI].col, "phi_hi_deg '%.32s' must be above "
		    "phi_lo_deg (%g)", f[C_PH_HI].s, v[C_PH_LO]);
	if (v[C_PH_HI] > v[C_PH_LO] + 360)
		return tr_err_at(err, TR_ERANGE, s->lx.name, s->lx.line,
		    f[C_PH_HI].col, "phi_hi_deg '%.32s' must be at most "
		    "phi_lo_deg + 360 (%g)", f[C_PH_HI].s, v[C_PH_LO] + 360);
	return 0;
}

/* Do a and b overlap in phi with positive length, modulo 360? */
static int
phi_overlap(const struct row *a, const struct row *b)
{
	double lo, hi;
	int k;

	if (a->ph_hi - a->ph_lo >= 360 || b->ph_hi - b->ph_lo >= 360)
		return 1;
	for (k = -1; k <= 1; k++) {
		lo = b->ph_lo + 360.0 * k;
		hi = b->ph_hi + 360.0 * k;
		if (fmax(a->ph_lo, lo) < fmin(a->ph_hi, hi))
			return 1;
	}
	return 0;
}

static int
overlap(const struct sg *s, const struct row *a, const struct row *b,
    struct tr_err *err)
{
	const struct row *late = a->line > b->line ? a : b;
	const struct row *early = late == a ? b : a;

	return tr_err_at(err, TR_EPARSE, s->lx.name, late->line, late->col,
	    "sector overlaps the sector on line %ld", early->line);
}

/* Sort order: theta_lo, theta_hi, phi_lo, line.  A ring is a run of
 * sectors with the same theta bounds. */
static int
row_cmp(const void *a, const void *b)
{
	const struct row *x = *(const struct row *const *)a;
	const struct row *y = *(const struct row *const *)b;

	if (x->th_lo != y->th_lo)
		return x->th_lo < y->th_lo ? -1 : 1;
	if (x->th_hi != y->th_hi)
		return x->th_hi < y->th_hi ? -1 : 1;
	if (x->ph_lo != y->ph_lo)
		return x->ph_lo < y->ph_lo ? -1 : 1;
	return (x->line > y->line) - (x->line < y->line);
}

/* Within a ring sorted by phi_lo, disjoint neighbours leave only the
 * last sector able to wrap past 360 onto the first. */
static int
check_ring(const struct sg *s, const struct row **p, size_t i, size_t e,
    struct tr_err *err)
{
	size_t k;

	for (k = i; k + 1 < e; k++)
		if (phi_overlap(p[k], p[k + 1]))
			return overlap(s, p[k], p[k + 1], err);
	if (e - i > 1 && phi_overlap(p[e - 1], p[i]))
		return overlap(s, p[e - 1], p[i], err);
	return 0;
}

/* Sector p[j] against later rings that start inside its theta range. */
static int
check_across(const struct sg *s, const struct row **p, size_t n, size_t j,
    size_t e, struct tr_err *err)
{
	size_t k;

	for (k = e; k < n && p[k]->th_lo < p[j]->th_hi; k++)
		if (phi_overlap(p[j], p[k]))
			return overlap(s, p[j], p[k], err);
	return 0;
}

static int
check_overlaps(const struct sg *s, struct tr_err *err)
{
	const struct row **p;
	size_t i, j, e, n = s->nr;
	int rc = 0;

	if ((p = malloc(n * sizeof(*p))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < n; i++)
		p[i] = &s->r[i];
	qsort(p, n, sizeof(*p), row_cmp);
	for (i = 0; i < n && rc == 0; i = e) {
		for (e = i + 1; e < n && p[e]->th_lo == p[i]->th_lo &&
		    p[e]->th_hi == p[i]->th_hi; e++)
			;
		rc = check_ring(s, p, i, e, err);
		for (j = i; j < e && rc == 0; j++)
			rc = check_across(s, p, n, j, e, err);
	}
	free(p);
	return rc;
}

/* Turn the open block into an incidence. */
static int
close_block(struct sg *s, struct tr_err *err)
{
	struct tr_incidence inc;
	const struct row *r;
	struct blk *b;
	size_t i;
	int rc;

	if (s->blk_line == 0)
		return 0;
	memset(&inc, 0, sizeof(inc));
	if ((rc = check_overlaps(s, err)) < 0)
		return rc;
	if ((b = tr_ingest__grow(s->b, &s->capb, s->nb + 1, sizeof(*b),
	    s->room)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	s->b = b;
	if ((rc = tr_incidence_alloc(&inc, s->nr, 1, err)) < 0)
		return rc;
	inc.theta_in_deg = s->th_in;
	inc.phi_in_deg = s->ph_in;
	for (i = 0; i < s->nr; i++) {
		r = &s->r[i];
		inc.theta_deg[i] = (r->th_lo + r->th_hi) / 2;
		inc.phi_deg[i] = tr_num_wrap360((r->ph_lo + r->ph_hi) / 2);
		inc.value[i] = r->value;
		inc.theta_lo_deg[i] = r->th_lo;
		inc.theta_hi_deg[i] = r->th_hi;
		inc.phi_lo_deg[i] = r->ph_lo;
		inc.phi_hi_deg[i] = r->ph_hi;
	}
	s->b[s->nb].inc = inc;
	s->b[s->nb++].line = s->blk_line;
	s->nr = 0;
	s->blk_line = 0;
	return 0;
}

/* A row with a new incidence: close the open block, start another. */
static int
open_block(struct sg *s, double th_in, double ph_in, struct tr_err *err)
{
	size_t i;
	int rc;

	if ((rc = close_block(s, err)) < 0)
		return rc;
	for (i = 0; i < s->nb; i++)
		if (s->b[i].inc.theta_in_deg == th_in &&
		    s->b[i].inc.phi_in_deg == ph_in)
			return tr_err_at(err, TR_EPARSE, s->lx.name, s->lx.line,
			    1, "incidence (%g, %g) reappears after another "
			    "block (its block starts on line %ld)", th_in,
			    ph_in, s->b[i].line);
	if (s->nb >= s->room)
		return tr_err_at(err, TR_ETOOBIG, s->lx.name, s->lx.line, 1,
		    "more than %d incidences in the set", TR_MAX_INCIDENCES);
	s->th_in = th_in;
	s->ph_in = ph_in;
	s->blk_line = s->lx.line;
	return 0;
}

static int
data_row(struct sg *s, struct tr_err *err)
{
	struct tr_ingest__field f[N_COLS + 1];
	double v[N_COLS];
	struct row *r;
	size_t i, n = tr_ingest__lex_csv(&s->lx, f, N_COLS + 1);
	int rc;

	if ((rc = tr_ingest__lex_fields(&s->lx, f, n, N_COLS, err)) < 0)
		return rc;
	for (i = 0; i < N_COLS; i++)
		if ((rc = tr_ingest__lex_number(&s->lx, &f[i], col_names[i],
		    col_range[i][0], col_range[i][1], &v[i], err)) < 0)
			return rc;
	if ((rc = check_row(s, f, v, err)) < 0)
		return rc;
	if (v[C_TH_IN] == 0)		/* normal incidence: no azimuth */
		v[C_PH_IN] = 0;
	if ((s->blk_line == 0 || v[C_TH_IN] != s->th_in ||
	    v[C_PH_IN] != s->ph_in) &&
	    (rc = open_block(s, v[C_TH_IN], v[C_PH_IN], err)) < 0)
		return rc;
	if (s->nr == TR_MAX_SAMPLES)
		return tr_err_at(err, TR_ETOOBIG, s->lx.name, s->lx.line, 1,
		    "more than %d sectors in one incidence", TR_MAX_SAMPLES);
	if ((r = tr_ingest__grow(s->r, &s->capr, s->nr + 1, sizeof(*r),
	    TR_MAX_SAMPLES)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	s->r = r;
	s->r[s->nr++] = (struct row){ v[C_TH_LO], v[C_TH_HI], v[C_PH_LO],
	    v[C_PH_HI], v[C_BSDF], s->lx.line, f[C_TH_LO].col };
	return 0;
}

static int
parse(struct sg *s, struct tr_err *err)
{
	struct tr_ingest__field f[N_COLS + 1];
	int rc, have_header = 0;
	size_t n;

	while ((rc = tr_ingest__lex_next(&s->lx, err)) > 0) {
		if (tr_ingest__lex_blank(&s->lx) ||
		    tr_ingest__lex_comment(&s->lx))
			continue;
		if (have_header) {
			rc = data_row(s, err);
		} else {
			n = tr_ingest__lex_csv(&s->lx, f, N_COLS + 1);
			rc = tr_ingest__lex_header(&s->lx, f, n, col_names,
			    N_COLS, err);
			have_header = 1;
		}
		if (rc < 0)
			return rc;
	}
	if (rc < 0)
		return rc;
	if (s->blk_line == 0)
		return tr_err_at(err, TR_EPARSE, s->lx.name, 0, 0,
		    have_header ? "no data rows" :
		    "no header and no data rows");
	return close_block(s, err);
}

/* Move the finished incidences to the end of set->inc. */
static int
append(struct sg *s, struct tr_gonio_set *set, struct tr_err *err)
{
	struct tr_incidence *inc;
	size_t i;

	inc = realloc(set->inc, (set->n_inc + s->nb) * sizeof(*inc));
	if (inc == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	set->inc = inc;
	for (i = 0; i < s->nb; i++)
		set->inc[set->n_inc + i] = s->b[i].inc;
	set->n_inc += s->nb;
	set->layout = TR_LAYOUT_SECTORS;
	s->nb = 0;
	return 0;
}

int
tr_ingest_sector_grid(const char *name, const unsigned char *data,
    size_t len, enum tr_kind kind, struct tr_gonio_set *set,
    struct tr_err *err)
{
	struct sg *s;
	size_t i;
	int rc;

	if (kind != TR_KIND_BTDF && kind != TR_KIND_BRDF)
		return tr_err_set(err, TR_EUSAGE, "bad kind");
	if (set->n_inc > 0 && set->layout != TR_LAYOUT_SECTORS)
		return tr_err_field(err, TR_EUSAGE, name, NULL,
		    "sectors cannot join a set of point samples");
	if ((s = calloc(1, sizeof(*s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	s->room = set->n_inc < TR_MAX_INCIDENCES ?
	    TR_MAX_INCIDENCES - set->n_inc : 0;
	if ((rc = tr_ingest__lex_init(&s->lx, name, data, len, err)) == 0 &&
	    (rc = parse(s, err)) == 0)
		rc = append(s, set, err);
	for (i = 0; i < s->nb; i++)
		tr_incidence_release(&s->b[i].inc);
	free(s->b);
	free(s->r);
	free(s);
	return rc;
}
