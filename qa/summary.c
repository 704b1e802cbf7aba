/* summary.c - the IGSDB-style summary of a BSDF XML document: front and
 * back T_vis and R_vis at normal incidence, T_dd and R_dd, the direct
 * part, T_sol and R_sol (summary.h).  The numbers come from the blocks
 * as the file had them, nothing averaged between sides. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "num/bsdftree.h"
#include "num/klems.h"
#include "qa/summary.h"

static const struct {
	const char	*name, *label;
	const char	*band, *dir;
	int		 what;		/* 0 normal, 1 hemispherical, 2 direct */
} cols[TR_SUM_N] = {
	{ "t_vis_front", "T_vis front", "Visible", "Transmission Front", 0 },
	{ "t_vis_back", "T_vis back", "Visible", "Transmission Back", 0 },
	{ "r_vis_front", "R_vis front", "Visible", "Reflection Front", 0 },
	{ "r_vis_back", "R_vis back", "Visible", "Reflection Back", 0 },
	{ "tdd_front", "T_dd front", "Visible", "Transmission Front", 1 },
	{ "tdd_back", "T_dd back", "Visible", "Transmission Back", 1 },
	{ "rdd_front", "R_dd front", "Visible", "Reflection Front", 1 },
	{ "rdd_back", "R_dd back", "Visible", "Reflection Back", 1 },
	{ "tdir_front", "T_direct front", "Visible", "Transmission Front", 2 },
	{ "tdir_back", "T_direct back", "Visible", "Transmission Back", 2 },
	{ "t_sol_front", "T_sol front", "Solar", "Transmission Front", 0 },
	{ "t_sol_back", "T_sol back", "Solar", "Transmission Back", 0 },
	{ "r_sol_front", "R_sol front", "Solar", "Reflection Front", 0 },
	{ "r_sol_back", "R_sol back", "Solar", "Reflection Back", 0 },
};

const char *
tr_summary_name(enum tr_summary_col c)
{
	return (unsigned)c < TR_SUM_N ? cols[c].name : "?";
}

const char *
tr_summary_label(enum tr_summary_col c)
{
	return (unsigned)c < TR_SUM_N ? cols[c].label : "?";
}

int
tr_summary_find(const char *name)
{
	int c;

	for (c = 0; name != NULL && c < TR_SUM_N; c++)
		if (strcmp(cols[c].name, name) == 0)
			return c;
	return -1;
}

/* The three figures of one square Klems block m (N x N). */
static void
figures(const struct tr_klems_basis *kb, const double *m, double out[3])
{
	int n = kb->npatches, i, o;
	double hh = 0;

	out[0] = 0;
	for (o = 0; o < n; o++)
		out[0] += m[o * n] * tr_klems_lambda(kb, o);
	for (i = 0; i < n; i++) {
		double s = 0;

		for (o = 0; o < n; o++)
			s += m[o * n + i] * tr_klems_lambda(kb, o);
		hh += tr_klems_lambda(kb, i) * s;
	}
	out[1] = hh / M_PI;
	out[2] = m[0] * tr_klems_lambda(kb, 0);
}

int
tr_summary_of(const struct tr_bsdf_doc *d, struct tr_summary *out,
    struct tr_err *err)
{
	double f[3], *m = NULL;
	int c, rc = 0;

	for (c = 0; c < TR_SUM_N; c++)
		out->v[c] = NAN;
	for (c = 0; c < TR_SUM_N && rc == 0; c++) {
		const struct tr_bsdf_block *b = tr_bsdf_doc_find(d,
		    cols[c].band, cols[c].dir);
		const struct tr_klems_basis *kb;

		if (b == NULL)
			continue;
		if (b->tree != 0) {
			kb = tr_klems_full();
			free(m);
			if ((m = malloc((size_t)kb->npatches *
			    (size_t)kb->npatches * sizeof(*m))) == NULL) {
				rc = tr_err_set(err, TR_ENOMEM,
				    "out of memory");
				break;
			}
			if ((rc = tr_tree_klems(b, kb, m, err)) < 0)
				break;
			figures(kb, m, f);
		} else {
			kb = tr_klems_find(b->column_basis);
			if (kb == NULL || b->n_rows != (size_t)kb->npatches ||
			    b->n_cols != (size_t)kb->npatches)
				continue;
			figures(kb, b->value, f);
		}
		out->v[c] = f[cols[c].what];
	}
	free(m);
	return rc;
}
