/* sphere.c - integrating-sphere curves as CSV: "theta_deg,value" with an
 * optional "uncertainty" column (docs/formats.md, "Sphere curve CSV"). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/num.h"
#include "ingest/ingest.h"
#include "ingest/lex_int.h"

static const char *const col_names[] = { "theta_deg", "value", "uncertainty" };

struct pt {
	double	theta, value, unc;
};

struct sph {
	struct tr_ingest__lex lx;
	double		 rel_unc;		/* < 0: none */
	size_t		 cols;			/* 0 before the header */
	struct pt	*pt;			/* room for the cap */
	size_t		 n;
	long		 prev_line;
};

static int
header(struct sph *s, const struct tr_ingest__field *f, size_t n,
    struct tr_err *err)
{
	int rc;

	/* Two columns or three: the message lists what three would be. */
	if ((rc = tr_ingest__lex_header(&s->lx, f, n, col_names, n == 2 ? 2 :
	    3, err)) < 0)
		return rc;
	if (n == 2 && !(s->rel_unc >= 0 && tr_isfinite(s->rel_unc)))
		return tr_err_at(err, TR_EPARSE, s->lx.name, s->lx.line, 1,
		    "no 'uncertainty' column and no relative_uncertainty in "
		    "the provenance");
	s->cols = n;
	return 0;
}

static int
row(struct sph *s, const struct tr_ingest__field *f, size_t n,
    struct tr_err *err)
{
	struct pt p;
	int rc;

	if ((rc = tr_ingest__lex_fields(&s->lx, f, n, s->cols, err)) < 0 ||
	    (rc = tr_ingest__lex_number(&s->lx, &f[0], "theta_deg", 0, 90,
	    &p.theta, err)) < 0 ||
	    (rc = tr_ingest__lex_number(&s->lx, &f[1], "value", 0, 1,
	    &p.value, err)) < 0)
		return rc;
	if (s->cols == 3 && (rc = tr_ingest__lex_number(&s->lx, &f[2],
	    "uncertainty", 0, 1, &p.unc, err)) < 0)
		return rc;
	if (s->cols == 2)
		p.unc = s->rel_unc * p.value;
	if (s->n > 0 && p.theta <= s->pt[s->n - 1].theta)
		return tr_err_at(err, TR_EPARSE, s->lx.name, s->lx.line,
		    f[0].col, "theta_deg '%.32s' is not above the previous "
		    "value %g (line %ld)", f[0].s, s->pt[s->n - 1].theta,
		    s->prev_line);
	if (s->n == TR_MAX_SPHERE_POINTS)
		return tr_err_at(err, TR_ETOOBIG, s->lx.name, s->lx.line, 1,
		    "more than %d rows", TR_MAX_SPHERE_POINTS);
	s->pt[s->n++] = p;
	s->prev_line = s->lx.line;
	return 0;
}

static int
parse(struct sph *s, struct tr_err *err)
{
	struct tr_ingest__field f[4];
	size_t n;
	int rc;

	while ((rc = tr_ingest__lex_next(&s->lx, err)) > 0) {
		if (tr_ingest__lex_blank(&s->lx) ||
		    tr_ingest__lex_comment(&s->lx))
			continue;
		n = tr_ingest__lex_csv(&s->lx, f, 4);
		rc = s->cols == 0 ? header(s, f, n, err) : row(s, f, n, err);
		if (rc < 0)
			return rc;
	}
	if (rc < 0)
		return rc;
	if (s->n == 0)
		return tr_err_at(err, TR_EPARSE, s->lx.name, 0, 0,
		    s->cols ? "no data rows" : "no header and no data rows");
	return 0;
}

int
tr_ingest_sphere_csv(const char *name, const unsigned char *data,
    size_t len, double default_rel_unc, struct tr_sphere_curve *out,
    struct tr_err *err)
{
	struct sph *s;
	size_t i;
	int rc;

	if ((s = calloc(1, sizeof(*s))) == NULL ||
	    (s->pt = malloc(TR_MAX_SPHERE_POINTS * sizeof(*s->pt))) == NULL) {
		free(s);
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	s->rel_unc = default_rel_unc;
	if ((rc = tr_ingest__lex_init(&s->lx, name, data, len, err)) == 0 &&
	    (rc = parse(s, err)) == 0 &&
	    (rc = tr_sphere_curve_alloc(out, s->n, err)) == 0) {
		for (i = 0; i < s->n; i++) {
			out->theta_deg[i] = s->pt[i].theta;
			out->value[i] = s->pt[i].value;
			out->uncertainty[i] = s->pt[i].unc;
		}
		out->quantity = TR_Q_TRANSMITTANCE;
	}
	free(s->pt);
	free(s);
	return rc;
}
