/* test_ttree.c - the bsdf-ttree export (export/ttree.c), checked on the
 * committed example.
 *
 * The written document is read back with the BSDF XML reader
 * (ingest/bsdfxml.c, which keeps a tree's shape and leaves) and each tree
 * evaluated with num/bsdftree.c, the lookup the reader uses, written
 * apart from the exporter: T(theta) = the integral of the tree over the
 * outgoing hemisphere, cos-weighted, exactly from the leaves (tri() below,
 * x0 computed here as Radiance's bsdf_t.c does) and by lookups (hemi()),
 * against the example's sphere curve as ingested from its CSV. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/model.h"
#include "export/export.h"
#include "export/formats_int.h"
#include "ingest/ingest.h"
#include "num/bsdftree.h"
#include "num/curve.h"
#include "qa/qa.h"
#include "tests/unit/test.h"

#define T(name) void name(void);
#include "tests/unit/list_ttree.h"
#undef T

#define PI	3.14159265358979323846
#define D2R	(PI / 180.0)
#define NQ	128		/* quadrature cells per side: reflection */
#define NQ_FINE	1024		/* the finest cells of the writer */

struct tt {
	struct tr_submission	*sub;
	struct tr_qa_run	 run;
	struct tr_bsdf_doc	 doc;
	struct tr_gonio_set	*sets;
	size_t			 n_sets;
	char			*text;
	int			 rc;
};

/* Export the example (its BRDF set dropped when no_brdf; its sphere
 * curve made 0.24 cos^3 theta, steeper than the finest cells can follow
 * near grazing, when steep) as bsdf-ttree with profile isotropic iso
 * (-1: from QA), read it back. */
static int
tt_load_as(struct tt *t, int no_brdf, int iso, int steep)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_qa_profile prof;
	struct tr_export_ctx ctx;
	struct tr_export_out out;
	const struct tr_export_format *f = tr_export_format_find("bsdf-ttree");
	char path[1024];
	size_t i, k;

	memset(t, 0, sizeof(*t));
	CHECK(f != NULL);
	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &t->sub, &err), 0);
	if (t->sub == NULL || f == NULL)
		return -1;
	if (no_brdf) {
		for (i = 0, k = 0; i < t->sub->n_sets; i++)
			if (t->sub->sets[i].kind == TR_KIND_BRDF)
				tr_gonio_set_release(&t->sub->sets[i]);
			else
				t->sub->sets[k++] = t->sub->sets[i];
		t->sub->n_sets = k;
	}
	for (i = 0; steep && i < t->sub->n_curves; i++)
		if (t->sub->curves[i].quantity == TR_Q_TRANSMITTANCE)
			for (k = 0; k < t->sub->curves[i].n; k++)
				t->sub->curves[i].value[k] = 0.24 * pow(cos(
				    t->sub->curves[i].theta_deg[k] * D2R), 3);
	tr_qa_profile_init(&prof);
	prof.isotropic = iso;
	CHECK_INT(tr_qa_run_checks(t->sub, &prof, &t->run, &err), 0);
	memset(&ctx, 0, sizeof(ctx));
	ctx.sub = t->sub;
	ctx.slug = "lumen-sandwich-70";
	ctx.version = 1;
	ctx.status = "submitted";
	ctx.created_at = "2026-01-01T00:00:00Z";
	ctx.qa = &t->run;
	t->rc = tr_export_run(f, &ctx, &out, &err);
	if (t->rc == 0) {
		CHECK_INT(out.n, 1);
		CHECK_STR(out.file[0].name, "lumen-sandwich-70-v1-ttree.xml");
		t->text = malloc(out.file[0].data.len + 1);
		memcpy(t->text, out.file[0].data.data, out.file[0].data.len);
		t->text[out.file[0].data.len] = '\0';
		CHECK_INT(tr_ingest_bsdf_xml_doc("ttree.xml", (const unsigned
		    char *)t->text, out.file[0].data.len, "Visible", &t->sets,
		    &t->n_sets, &t->doc, &err), 0);
		if (err.code != 0)
			fprintf(stderr, "  read back: %s: %s\n", err.where,
			    err.msg);
	} else {
		fprintf(stderr, "  # export: %s\n", err.msg);
	}
	tr_export_out_release(&out);
	return t->rc;
}

static int
tt_load(struct tt *t, int no_brdf, int iso)
{
	return tt_load_as(t, no_brdf, iso, 0);
}

static void
tt_release(struct tt *t)
{
	size_t i;

	for (i = 0; i < t->n_sets; i++)
		tr_gonio_set_release(&t->sets[i]);
	free(t->sets);
	tr_bsdf_doc_release(&t->doc);
	tr_qa_run_release(&t->run);
	tr_submission_free(t->sub);
	free(t->text);
}

/* T (or R) of tree at incidence theta, azimuth alpha of the vector
 * toward the source (a multiple of 90 degrees): the mean of f over the
 * centres of nq x nq equal cells of the unit square carried onto the
 * unit disk by the concentric (Shirley-Chiu) map, which keeps area, so
 * each point stands for pi / nq^2 of projected solid angle.  When no
 * leaf is smaller than 1 / nq (reflection: 1/32, nq = 128; transmission:
 * 1/1024, nq = 1024), every point is a leaf cell's centre after the
 * lookup's turn by a multiple of 90 degrees, and the sum is the tree's
 * exact integral. */
static double
hemi_n(const void *tree, double theta_deg, double alpha_deg, int nq)
{
	double ix = -sin(theta_deg * D2R) * cos(alpha_deg * D2R);
	double iy = -sin(theta_deg * D2R) * sin(alpha_deg * D2R), s = 0;
	int i, j;

	if (fabs(ix) < 1e-15)
		ix = 0;
	if (fabs(iy) < 1e-15)
		iy = 0;
	for (i = 0; i < nq; i++)
		for (j = 0; j < nq; j++) {
			double a = 2 * (i + 0.5) / nq - 1;
			double b = 2 * (j + 0.5) / nq - 1, r, ph;

			if (fabs(a) > fabs(b)) {
				r = a;
				ph = PI / 4 * b / a;
			} else {
				r = b;
				ph = PI / 2 - PI / 4 * a / b;
			}
			s += tr_tree_eval(tree, ix, iy, r * cos(ph),
			    r * sin(ph));
		}
	return s * PI / ((double)nq * nq);
}

static double
hemi(const void *tree, double theta_deg, double alpha_deg)
{
	return hemi_n(tree, theta_deg, alpha_deg, NQ);
}

/* T (or R) at incidence theta from the leaves: pi times the tree's
 * integral over the outgoing square at x0 = (0.5 - 1e-6) - 0.5 sin theta
 * (Radiance's bsdf_t.c; the square keeps projected solid angle). */
static double
tri(const void *tree, double theta_deg)
{
	return PI * tr_tree_slice_integral(tree, (0.5 - 1e-6) - 0.5 *
	    sin(theta_deg * D2R));
}

static const struct tr_sphere_curve *
sphere(const struct tr_submission *s)
{
	size_t i;

	for (i = 0; i < s->n_curves; i++)
		if (s->curves[i].quantity == TR_Q_TRANSMITTANCE)
			return &s->curves[i];
	return NULL;
}

/* The row of the comment's fidelity table for theta: its T column. */
static double
table_t(const char *text, double theta_deg)
{
	const char *p = strstr(text, "  theta  measured  cell");
	char want[48];

	if (p == NULL)
		return NAN;
	snprintf(want, sizeof(want), "\n  %5g  ", theta_deg);
	if ((p = strstr(p, want)) == NULL)
		return NAN;
	p += strlen(want);
	{
		char *q;

		(void)strtod(p, &q);		/* measured */
		while (*q == ' ')
			q++;
		while (*q != ' ' && *q != '\0')	/* cell */
			q++;
		(void)strtod(q, &q);		/* rep */
		p = q;
	}
	return strtod(p, NULL);			/* T */
}

void
ttree_example(void)
{
	static const double alpha[] = { 0, 90, 180 };
	struct tr_err err = TR_ERR_INIT;
	const struct tr_bsdf_block *tf, *tb, *rf, *rb;
	const struct tr_sphere_curve *c;
	struct tt t;
	void *ttf = NULL, *ttb = NULL, *trf = NULL;
	double worst = 0, worst_th = 0, tdd_f = 0, tdd_b = 0, rmin = 1,
	    rmax = 0;
	size_t i, a;

	if (tt_load(&t, 0, -1) < 0)
		goto done;
	CHECK_CONTAINS(t.text, "export: bsdf-ttree/2");
	CHECK_CONTAINS(t.text, "<IncidentDataStructure>TensorTree3"
	    "</IncidentDataStructure>");
	CHECK_CONTAINS(t.text, "Reflection Back: no BRDF set; ASSUMED equal "
	    "to Reflection Front");
	tf = tr_bsdf_doc_find(&t.doc, "Visible", "Transmission Front");
	tb = tr_bsdf_doc_find(&t.doc, "Visible", "Transmission Back");
	rf = tr_bsdf_doc_find(&t.doc, "Visible", "Reflection Front");
	rb = tr_bsdf_doc_find(&t.doc, "Visible", "Reflection Back");
	CHECK(tf != NULL && tb != NULL && rf != NULL && rb != NULL);
	c = sphere(t.sub);
	CHECK(c != NULL);
	if (tf == NULL || tb == NULL || rf == NULL || rb == NULL || c == NULL)
		goto done;
	CHECK_INT(tf->tree, 3);
	/* The header's count of Transmission Front's values is the tree's,
	 * but for the four { 0 } of the root's children at x0 >= 0.5. */
	{
		const char *p = strstr(t.text, " cells split, ");

		CHECK(p != NULL);
		if (p != NULL)
			CHECK_INT((long)strtol(p + strlen(" cells split, "),
			    NULL, 10) + 4, (long)tf->n);
	}
	/* Reflection Back is Reflection Front, value for value. */
	CHECK(rf->n == rb->n && memcmp(rf->value, rb->value, rf->n *
	    sizeof(double)) == 0);
	ttf = tr_tree_open(tf, &err);
	ttb = tr_tree_open(tb, &err);
	trf = tr_tree_open(rf, &err);
	CHECK(ttf != NULL && ttb != NULL && trf != NULL);
	if (ttf == NULL || ttb == NULL || trf == NULL)
		goto done;
	/* T(theta) within 1 % of the sphere curve at every angle of it to
	 * 75 degrees, and the comment's table says the same number (%.4f);
	 * the leaves' integral is the lookups' at three azimuths
	 * (isotropic) at 0, 42.2 and 72.3 degrees. */
	for (i = 0; i < c->n; i++) {
		double th = c->theta_deg[i], tab, v, e;

		if (th > 75)
			continue;
		v = tri(ttf, th);
		e = fabs(v / c->value[i] - 1);
		if (e > worst) {
			worst = e;
			worst_th = th;
		}
		CHECK(e < 0.01);
		tab = table_t(t.text, th);
		CHECK_NEAR(tab, v, 0.00006);
	}
	{
		static const double at3[] = { 0, 42.2, 72.3 };

		for (i = 0; i < 3; i++)
			for (a = 0; a < sizeof(alpha) / sizeof(alpha[0]); a++)
				CHECK_NEAR(hemi_n(ttf, at3[i], alpha[a],
				    NQ_FINE), tri(ttf, at3[i]), 1e-9);
	}
	printf("# ttree_example: T(theta) vs the sphere CSV, worst %.3f%% "
	    "at %g deg\n", worst * 100, worst_th);
	/* Between the angles: every 0.1 degree of 0..75 within 1 % of the
	 * curve linear between its angles, and the comment's worst
	 * deviation is this scan's. */
	{
		const char *p = strstr(t.text, "the worst deviation is ");
		double stated = NAN, at = NAN, scan = 0, scan_at = -1;
		char *q;
		int k;

		CHECK(p != NULL);
		if (p != NULL) {
			stated = fabs(strtod(p + strlen("the worst deviation "
			    "is "), &q)) / 100;
			if ((p = strstr(q, ", at ")) != NULL)
				at = strtod(p + 5, NULL);
		}
		CHECK(isfinite(stated) && isfinite(at));
		for (k = 0; k <= 750; k++) {
			double th = k / 10.0, e = fabs(tri(ttf, th) /
			    tr_num_interp(c->theta_deg, c->value, c->n, th,
			    1) - 1);

			if (e > scan) {
				scan = e;
				scan_at = th;
			}
		}
		CHECK(scan < 0.01);
		CHECK_NEAR(scan, stated, 0.00006);
		CHECK_NEAR(scan_at, at, 1e-9);
		printf("# ttree_example: between the angles, stated %.2f%% at "
		    "%g deg, a 0.1-degree scan %.3f%% at %g deg\n",
		    stated * 100, at, scan * 100, scan_at);
	}
	/* Reciprocity: the back tree's hemispherical-hemispherical
	 * transmittance is the front's (0.5-degree steps in theta). */
	for (i = 0; i < 90; i++) {
		double th = i + 0.5, w = sin(2 * th * D2R) * D2R;

		tdd_f += w * tri(ttf, th);
		tdd_b += w * tri(ttb, th);
		if (i % 10 == 0) {
			double r = hemi(trf, th, 0);

			rmin = r < rmin ? r : rmin;
			rmax = r > rmax ? r : rmax;
		}
	}
	printf("# ttree_example: T_dd front %.4f back %.4f; R %.4f..%.4f\n",
	    tdd_f, tdd_b, rmin, rmax);
	CHECK(fabs(tdd_b / tdd_f - 1) <= 0.02);
	CHECK(fabs(tdd_f / 0.1621 - 1) <= 0.02);	/* the example's T_dd */
	/* The BRDF set's reflectance, Rd + Rs = 0.29 declared and split. */
	CHECK(rmin > 0.27 && rmax < 0.31);
done:
	tr_tree_close(ttf);
	tr_tree_close(ttb);
	tr_tree_close(trf);
	tt_release(&t);
}

/* No BRDF set: both reflection trees from the declared 0.21 + 0.08. */
void
ttree_declared(void)
{
	struct tr_err err = TR_ERR_INIT;
	const struct tr_bsdf_block *rf, *rb;
	struct tt t;
	void *tr = NULL;
	double th;

	if (tt_load(&t, 1, -1) < 0)
		goto done;
	CHECK_CONTAINS(t.text, "from the declared surface reflectances");
	rf = tr_bsdf_doc_find(&t.doc, "Visible", "Reflection Front");
	rb = tr_bsdf_doc_find(&t.doc, "Visible", "Reflection Back");
	CHECK(rf != NULL && rb != NULL);
	if (rf == NULL || (tr = tr_tree_open(rf, &err)) == NULL)
		goto done;
	for (th = 0; th <= 75; th += 15)
		CHECK_NEAR(hemi(tr, th, 0), 0.29, 0.0002);
done:
	tr_tree_close(tr);
	tt_release(&t);
}

/* Not rotationally invariant (the profile says so): no TensorTree3. */
void
ttree_anisotropic(void)
{
	struct tt t;

	CHECK_INT(tt_load(&t, 0, 0), TR_ENOTFOUND);
	tt_release(&t);
}

/* A curve steeper than the finest cells (1/1024 in x0) and the cap on
 * refined cells let the tree follow near grazing: the tree stays bounded,
 * refined from normal incidence on (within 1 % to 50 degrees), and the
 * comment's worst deviation between the angles is what the tree renders
 * there, found by a 0.1-degree scan here (the tree does not claim what it
 * cannot do). */
void
ttree_steep(void)
{
	struct tr_err err = TR_ERR_INIT;
	const struct tr_bsdf_block *tf;
	const struct tr_sphere_curve *c;
	struct tt t;
	void *ttf = NULL;
	const char *p;
	double stated = NAN, at = NAN, scan = 0, scan_at = -1, upto50 = 0;
	char *q;
	int k;

	if (tt_load_as(&t, 0, -1, 1) < 0)
		goto done;
	tf = tr_bsdf_doc_find(&t.doc, "Visible", "Transmission Front");
	c = sphere(t.sub);
	CHECK(tf != NULL && c != NULL);
	if (tf == NULL || c == NULL || (ttf = tr_tree_open(tf, &err)) == NULL)
		goto done;
	CHECK(tf->n < 2000000 + 102400);
	if ((p = strstr(t.text, "the worst deviation is ")) != NULL) {
		stated = fabs(strtod(p + strlen("the worst deviation is "),
		    &q)) / 100;
		if ((p = strstr(q, ", at ")) != NULL)
			at = strtod(p + 5, NULL);
	}
	for (k = 0; k <= 750; k++) {
		double th = k / 10.0, e = fabs(tri(ttf, th) / tr_num_interp(
		    c->theta_deg, c->value, c->n, th, 1) - 1);

		if (e > scan) {
			scan = e;
			scan_at = th;
		}
		if (th <= 50 && e > upto50)
			upto50 = e;
	}
	printf("# ttree_steep: %zu values; stated %.2f%% at %g deg, scan "
	    "%.3f%% at %g deg; to 50 deg %.3f%%\n", tf->n, stated * 100, at,
	    scan * 100, scan_at, upto50 * 100);
	CHECK_NEAR(scan, stated, 0.00006);
	CHECK_NEAR(scan_at, at, 1e-9);
	CHECK(upto50 < 0.01);
done:
	tr_tree_close(ttf);
	tt_release(&t);
}

/* The writer's group values kept per grid cell (ttree.c's memo) are the
 * bits computing them afresh gives: every measured set of the example,
 * one incidence of it alone (a single group), none, and the fine grids'
 * table capped small (full: computed again); random grids, cells (half
 * asked for again: read back), incidences (the groups' own angles,
 * midpoints, beyond the range). */
void
ttree_memo_same_bits(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *sub = NULL;
	struct tr_qa_profile prof;
	char path[1024];
	size_t i, diff, kept, total = 0;

	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &sub, &err), 0);
	if (sub == NULL)
		return;
	tr_qa_profile_init(&prof);
	CHECK(sub->n_sets >= 2);
	for (i = 0; i < sub->n_sets; i++) {
		struct tr_gonio_set one = sub->sets[i];
		unsigned long seed;

		for (seed = 1; seed <= 3; seed++) {
			CHECK_INT(tr_export__ttree_memo_check(&sub->sets[i],
			    prof.theta_match_deg, prof.max_hole_deg, 0, seed +
			    10 * i, 100000, &diff, &kept, &err), 0);
			CHECK_INT(diff, 0);
			CHECK(kept > 1000);
			total += kept;
			CHECK_INT(tr_export__ttree_memo_check(&sub->sets[i],
			    prof.theta_match_deg, prof.max_hole_deg, 64, seed,
			    50000, &diff, &kept, &err), 0);
			CHECK_INT(diff, 0);
		}
		one.n_inc = 1;
		CHECK_INT(tr_export__ttree_memo_check(&one,
		    prof.theta_match_deg, prof.max_hole_deg, 0, 7, 50000,
		    &diff, &kept, &err), 0);
		CHECK_INT(diff, 0);
		CHECK(kept > 0);
		one.n_inc = 0;
		CHECK_INT(tr_export__ttree_memo_check(&one,
		    prof.theta_match_deg, prof.max_hole_deg, 0, 8, 1000,
		    &diff, &kept, &err), 0);
		CHECK_INT(diff, 0);
		CHECK_INT(kept, 0);
	}
	CHECK(total > 0);
	tr_submission_free(sub);
}
