/* compare.c - several stored versions side by side (app.h): each one's
 * T_dh(theta_in) curve, T(0), T_dd, R_dh and QA verdict under the
 * default profile, as 'transreg compare' prints them and the catalog's
 * compare page plots them.  The curve is the sphere's T_dh when the
 * version has one, else the goniophotometer's (averaged over the phi_in
 * planes, qa/); never interpolated: an angle a version was not measured
 * at has no value. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/app.h"

static double
qval(const struct tr_qa_quantity *q)
{
	return q->source == TR_QA_SRC_NONE || !isfinite(q->value) ? NAN :
	    q->value;
}

int
tr_app_compare_item(const struct tr_version *v, const char *slug,
    struct tr_app_cmp_item *it, struct tr_err *err)
{
	struct tr_qa_run run;
	const struct tr_qa_curve *c;
	int rc;

	memset(it, 0, sizeof(*it));
	memset(&run, 0, sizeof(run));
	it->t0 = it->tdd = it->rdh = NAN;
	snprintf(it->label, sizeof(it->label), "%s@%d", slug, v->version);
	it->name = v->sub.product_name;
	it->type = v->sub.product_type;
	it->status = v->status;
	if ((rc = tr_qa_run_checks(&v->sub, NULL, &run, err)) < 0)
		goto done;
	it->verdict = tr_qa_verdict_name(tr_qa_run_verdict(&run));
	it->t0 = qval(&run.derived.t0);
	it->tdd = qval(&run.derived.tdd);
	it->rdh = qval(&run.derived.rdh);
	c = run.derived.tdh_sphere.n > 0 ? &run.derived.tdh_sphere :
	    &run.derived.tdh_gonio;
	it->source = c->n == 0 ? NULL : c == &run.derived.tdh_sphere ?
	    "sphere" : "gonio";
	if (c->n > 0) {
		it->theta_deg = malloc(c->n * sizeof(double));
		it->value = malloc(c->n * sizeof(double));
		if (it->theta_deg == NULL || it->value == NULL) {
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
			goto done;
		}
		memcpy(it->theta_deg, c->theta_deg, c->n * sizeof(double));
		memcpy(it->value, c->value, c->n * sizeof(double));
		it->n = c->n;
	}
done:
	tr_qa_run_release(&run);
	if (rc < 0)
		tr_app_compare_item_release(it);
	return rc;
}

void
tr_app_compare_item_release(struct tr_app_cmp_item *it)
{
	if (it == NULL)
		return;
	free(it->theta_deg);
	free(it->value);
	it->theta_deg = it->value = NULL;
	it->n = 0;
}

static int
dbl_cmp(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;

	return a < b ? -1 : a > b;
}

int
tr_app_compare_angles(const struct tr_app_cmp_item *it, size_t n,
    double **theta, size_t *n_theta, struct tr_err *err)
{
	size_t i, k, m = 0, total = 0;
	double *t;

	*theta = NULL;
	*n_theta = 0;
	for (i = 0; i < n; i++)
		total += it[i].n;
	if ((t = malloc((total ? total : 1) * sizeof(double))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < n; i++)
		for (k = 0; k < it[i].n; k++)
			t[m++] = it[i].theta_deg[k];
	qsort(t, m, sizeof(double), dbl_cmp);
	for (i = 0, k = 0; i < m; i++)
		if (k == 0 || t[i] != t[k - 1])
			t[k++] = t[i];
	*theta = t;
	*n_theta = k;
	return 0;
}

double
tr_app_compare_at(const struct tr_app_cmp_item *it, double theta_deg)
{
	size_t k;

	for (k = 0; k < it->n; k++)
		if (it->theta_deg[k] == theta_deg)
			return it->value[k];
	return NAN;
}
