/* test_bsdfxml_export.c - the bsdf-xml writer (export/bsdfxml.c) and the
 * spherical triangulation behind it (export/sphtri.cc).
 *
 * Every document written here is read back with libxml2, validated
 * against shared/formats/BSDF-v1.7.7.xsd (beside the repository) and its
 * matrices parsed; the checks then work on those numbers.  Klems patch
 * geometry comes from num/klems.h; analytic hemispherical values are
 * computed here by brute-force quadrature, independent of the writer. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlschemas.h>

#include "export/export.h"
#include "export/sphtri_int.h"
#include "ingest/ingest.h"
#include "num/curve.h"
#include "num/klems.h"
#include "num/quad.h"
#include "qa/qa.h"
#include "tests/unit/test.h"

#define PI	3.14159265358979323846
#define D2R	(PI / 180.0)
#define NP	145

static const char *const dirs[4] = {
	"Transmission Front", "Transmission Back", "Reflection Front",
	"Reflection Back"
};

/* A document read back: its text and its matrices, M[o * NP + i]. */
struct doc {
	char	*text;
	size_t	 len;
	int	 have[4];
	double	*m[4];
	int	 valid;			/* passed the XSD */
};

static void
doc_release(struct doc *d)
{
	int k;

	free(d->text);
	for (k = 0; k < 4; k++)
		free(d->m[k]);
	memset(d, 0, sizeof(*d));
}

/* --- models: BSDF(theta_in, phi_in, theta_out, phi_out), sr^-1 ------- */

typedef double (*model_fn)(const void *arg, double thi, double phi,
    double tho, double pho);

static void
unitv(double th, double ph, double v[3])
{
	v[0] = sin(th * D2R) * cos(ph * D2R);
	v[1] = sin(th * D2R) * sin(ph * D2R);
	v[2] = cos(th * D2R);
}

/* Angle between outgoing (tho, pho) and the through direction of
 * incidence (thi, phi), degrees. */
static double
off_through(double thi, double phi, double tho, double pho)
{
	double a[3], b[3], c;

	unitv(thi, phi + 180, a);
	unitv(tho, pho, b);
	c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
	return acos(c > 1 ? 1 : c < -1 ? -1 : c) / D2R;
}

static double
m_lambert(const void *arg, double thi, double phi, double tho, double pho)
{
	(void)thi; (void)phi; (void)tho; (void)pho;
	return *(const double *)arg / PI;
}

/* Diffuse d plus a Gaussian of peak a, width sigma around the through
 * direction; with ts > 0 the peak is scaled to carry ts of the flux. */
struct lobe {
	double	d, a, sigma_deg, ts;
};

static double
m_lobe(const void *arg, double thi, double phi, double tho, double pho)
{
	const struct lobe *l = arg;
	double x = off_through(thi, phi, tho, pho) / l->sigma_deg;
	double s = l->sigma_deg * D2R, a = l->a;

	if (l->ts > 0)
		a = l->ts / (2 * PI * s * s * cos(thi * D2R));
	return l->d / PI + a * exp(-x * x / 2);
}

/* Anisotropic: T(theta_in, phi_in) = 0.3 - 0.1 sin^2 cos^2 phi_in,
 * outgoing (1 + 0.5 sin^2 theta_out cos 2 phi_out) in the sample frame
 * (integrates to 1), so T_dh = T. */
static double
aniso_t(double thi, double phi)
{
	double s = sin(thi * D2R), c = cos(phi * D2R);

	return 0.3 - 0.1 * s * s * c * c;
}

static double
m_aniso(const void *arg, double thi, double phi, double tho, double pho)
{
	double s = sin(tho * D2R);

	(void)arg;
	return aniso_t(thi, phi) / PI * (1 + 0.5 * s * s * cos(2 * pho *
	    D2R));
}

/* T_dh of f at an incidence: midpoint rule uniform in sin^2 theta_out
 * (projected solid angle), nu x nphi cells. */
static double
tdh_numeric(model_fn f, const void *arg, double thi, double phi, int nu,
    int nphi)
{
	double s = 0, du = 1.0 / nu, dph = 360.0 / nphi;
	int i, j;

	for (i = 0; i < nu; i++) {
		double th = asin(sqrt((i + 0.5) * du)) / D2R;

		for (j = 0; j < nphi; j++)
			s += f(arg, thi, phi, th, (j + 0.5) * dph);
	}
	return s * du / 2 * dph * D2R;
}

/* --- building submissions -------------------------------------------- */

static struct tr_submission *
sub_new(const char *name)
{
	struct tr_submission *s = malloc(sizeof(*s));

	CHECK(s != NULL);
	tr_submission_init(s);
	s->sets = calloc(8, sizeof(*s->sets));
	s->curves = calloc(4, sizeof(*s->curves));
	CHECK(s->sets != NULL && s->curves != NULL);
	s->manufacturer_slug = tr_strdup("test-co");
	s->manufacturer_name = tr_strdup("Test Co & Sons");
	s->product_slug = tr_strdup("test-panel");
	s->product_name = tr_strdup(name);
	s->product_type = tr_strdup("diffusing-glazing");
	s->thickness_mm = 8;
	memset(s->content_sha256, 'a', 64);
	s->content_sha256[64] = '\0';
	return s;
}

static void
prov(struct tr_provenance *p)
{
	tr_provenance_init(p);
	p->lab = tr_strdup("Test Lab");
	p->relative_uncertainty = 0.1;
	p->detection_limit = 0.001;
}

static struct tr_gonio_set *
add_set(struct tr_submission *s, enum tr_kind k, enum tr_side side,
    enum tr_layout l, size_t n_inc)
{
	struct tr_gonio_set *g = &s->sets[s->n_sets++];

	g->kind = k;
	g->side = side;
	g->layout = l;
	g->format = tr_strdup("test");
	prov(&g->prov);
	g->inc = calloc(n_inc, sizeof(*g->inc));
	CHECK(g->inc != NULL);
	g->n_inc = n_inc;
	return g;
}

/* Rings theta = 0, dth, ..., max_th (the pole once) by phi = 0, dph, ... */
static void
fill_lattice(struct tr_incidence *inc, double thi, double phi, double dth,
    double max_th, double dph, model_fn f, const void *arg)
{
	struct tr_err err = TR_ERR_INIT;
	int nr = (int)lround(max_th / dth), np = (int)lround(360 / dph);
	size_t k = 0;
	int i, j;

	CHECK_INT(tr_incidence_alloc(inc, 1 + (size_t)nr * (size_t)np, 0,
	    &err), 0);
	inc->theta_in_deg = thi;
	inc->phi_in_deg = phi;
	for (i = 0; i <= nr; i++)
		for (j = 0; j < (i ? np : 1); j++) {
			inc->theta_deg[k] = i * dth;
			inc->phi_deg[k] = j * dph;
			inc->value[k] = f(arg, thi, phi, i * dth, j * dph);
			k++;
		}
}

static void
add_curve(struct tr_submission *s, enum tr_side side, const double *th,
    const double *v, size_t n)
{
	struct tr_sphere_curve *c = &s->curves[s->n_curves++];
	struct tr_err err = TR_ERR_INIT;
	size_t i;

	c->quantity = TR_Q_TRANSMITTANCE;
	c->side = side;
	c->format = tr_strdup("csv");
	prov(&c->prov);
	CHECK_INT(tr_sphere_curve_alloc(c, n, &err), 0);
	for (i = 0; i < n; i++) {
		c->theta_deg[i] = th[i];
		c->value[i] = v[i];
		c->uncertainty[i] = 0.01;
	}
}

/* --- reading a document back ----------------------------------------- */

static int
parse_matrix(const char *text, double *m)
{
	const char *p = text;
	char *end;
	size_t k = 0;

	for (;;) {
		double v;

		while (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r' ||
		    *p == ',')
			p++;
		if (*p == '\0')
			break;
		v = strtod(p, &end);
		if (end == p || k >= (size_t)NP * NP)
			return -1;
		m[k++] = v;
		p = end;
	}
	return k == (size_t)NP * NP ? 0 : -1;
}

static xmlNode *
child(xmlNode *n, const char *name)
{
	for (n = n->children; n != NULL; n = n->next)
		if (n->type == XML_ELEMENT_NODE && strcmp((const char *)n->name,
		    name) == 0)
			return n;
	return NULL;
}

static void
collect(xmlNode *n, struct doc *d)
{
	for (; n != NULL; n = n->next) {
		if (n->type != XML_ELEMENT_NODE)
			continue;
		if (strcmp((const char *)n->name, "WavelengthDataBlock") == 0) {
			xmlNode *dn = child(n, "WavelengthDataDirection");
			xmlNode *sd = child(n, "ScatteringData");
			xmlChar *dt = dn ? xmlNodeGetContent(dn) : NULL;
			xmlChar *st = sd ? xmlNodeGetContent(sd) : NULL;
			int k;

			for (k = 0; k < 4 && dt != NULL; k++)
				if (strcmp((const char *)dt, dirs[k]) == 0) {
					CHECK(!d->have[k]);
					d->m[k] = malloc(sizeof(double) * NP *
					    NP);
					CHECK(st != NULL && parse_matrix(
					    (const char *)st, d->m[k]) == 0);
					d->have[k] = 1;
				}
			xmlFree(dt);
			xmlFree(st);
			continue;
		}
		collect(n->children, d);
	}
}

/* Parse d->text, validate it against the schema, read its matrices. */
static void
read_doc(struct doc *d)
{
	char path[4096];
	xmlSchemaParserCtxtPtr pc;
	xmlSchemaPtr schema = NULL;
	xmlSchemaValidCtxtPtr vc;
	xmlDocPtr x;

	snprintf(path, sizeof(path), "%s/../../shared/formats/BSDF-v1.7.7.xsd",
	    test_srcdir());
	x = xmlReadMemory(d->text, (int)d->len, "export.xml", NULL,
	    XML_PARSE_NONET);
	CHECK(x != NULL);
	if (x == NULL)
		return;
	pc = xmlSchemaNewParserCtxt(path);
	CHECK(pc != NULL);
	if (pc != NULL)
		schema = xmlSchemaParse(pc);
	CHECK(schema != NULL);
	if (schema != NULL) {
		vc = xmlSchemaNewValidCtxt(schema);
		d->valid = xmlSchemaValidateDoc(vc, x) == 0;
		CHECK(d->valid);
		xmlSchemaFreeValidCtxt(vc);
		xmlSchemaFree(schema);
	}
	xmlSchemaFreeParserCtxt(pc);
	collect(xmlDocGetRootElement(x), d);
	xmlFreeDoc(x);
}

/* ctx for an export of s with QA run *run: version 1 of test-panel,
 * submitted, at a fixed time. */
static void
test_ctx(struct tr_export_ctx *ctx, const struct tr_submission *s,
    const struct tr_qa_run *run)
{
	memset(ctx, 0, sizeof(*ctx));
	ctx->sub = s;
	ctx->slug = "test-panel";
	ctx->version = 1;
	ctx->status = "submitted";
	ctx->created_at = "2024-01-01T00:00:00Z";
	ctx->qa = run;
}

/* Run QA (profile isotropic = iso: -1 decided by QA), export s as
 * bsdf-xml and read the document back into d.  Returns the writer's
 * code. */
static int
export_doc(const struct tr_submission *s, int iso, struct doc *d)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_qa_profile prof;
	struct tr_qa_run run;
	struct tr_export_ctx ctx;
	struct tr_export_out out;
	const struct tr_export_format *f = tr_export_format_find("bsdf-xml");
	int rc;

	memset(d, 0, sizeof(*d));
	CHECK(f != NULL);
	if (f == NULL)
		return -1;
	tr_qa_profile_init(&prof);
	prof.isotropic = iso;
	memset(&run, 0, sizeof(run));
	CHECK_INT(tr_qa_run_checks(s, &prof, &run, &err), 0);
	test_ctx(&ctx, s, &run);
	rc = tr_export_run(f, &ctx, &out, &err);
	if (rc < 0 && rc != TR_ENOTFOUND)
		fprintf(stderr, "  export: %s\n", err.msg);
	if (rc == 0) {
		CHECK_INT(out.n, 1);
		CHECK_STR(out.file[0].name, "test-panel-v1.xml");
		d->len = out.file[0].data.len;
		d->text = malloc(d->len + 1);
		memcpy(d->text, out.file[0].data.data, d->len);
		d->text[d->len] = '\0';
		read_doc(d);
	}
	tr_export_out_release(&out);
	tr_qa_run_release(&run);
	return rc;
}

static double
lambda(int p)
{
	return tr_klems_lambda(tr_klems_full(), p);
}

static double
colsum(const double *m, int i)
{
	double s = 0;
	int o;

	for (o = 0; o < NP; o++)
		s += lambda(o) * m[o * NP + i];
	return s;
}

/* Registry incidence of column i. */
static void
column_dir(int i, double *th, double *ph)
{
	struct tr_klems_patch p;

	tr_klems_patch(tr_klems_full(), i, &p);
	*th = p.theta_deg;
	*ph = fmod(360.0 - p.phi_deg, 360.0);
}

static int
rho(int p)
{
	struct tr_klems_patch P;
	int n;

	tr_klems_patch(tr_klems_full(), p, &P);
	n = tr_klems_full()->band[P.band].nphi;
	return p - P.k + (P.k + n / 2) % n;
}

/* TB must be exactly TF's reciprocal. */
static void
check_reciprocal(const struct doc *d)
{
	int o, i, bad = 0;

	CHECK(d->have[0] && d->have[1]);
	if (!d->have[0] || !d->have[1])
		return;
	for (o = 0; o < NP; o++)
		for (i = 0; i < NP; i++)
			if (d->m[1][o * NP + i] != d->m[0][rho(i) * NP + rho(o)])
				bad++;
	CHECK_INT(bad, 0);
}

/* A set of lattice incidences at (thi[k], phi[k]). */
static void
lattice_set(struct tr_submission *s, const double *thi, const double *phi,
    size_t n, double dth, double max_th, double dph, model_fn f,
    const void *arg)
{
	struct tr_gonio_set *g = add_set(s, TR_KIND_BTDF, TR_SIDE_FRONT,
	    TR_LAYOUT_POINTS, n);
	size_t k;

	for (k = 0; k < n; k++)
		fill_lattice(&g->inc[k], thi[k], phi[k], dth, max_th, dph, f,
		    arg);
}

/* --- the triangulation ----------------------------------------------- */

void
bxe_sphtri_basic(void)
{
	static const double oct[] = {
		1, 0, 0,  0, 1, 0,  -1, 0, 0,  0, -1, 0,  0, 0, 1,  0, 0, -1,
		0, 0, 2			/* same direction as +z, merged */
	};
	static const double ring[] = {
		1, 0, 0.2,  0, 1, 0.2,  -1, 0, 0.2,  0, -1, 0.2,  0, 0, 1
	};
	static const double circle[] = { 1, 0, 0,  0, 1, 0,  -1, 0, 0,  0, -1, 0 };
	static const double bad[] = { 1, 0, 0,  0, 0, 0,  0, 1, 0,  0, 0, 1 };
	struct tr_export__sphtri *t;
	char why[128];
	size_t idx[3], hint = 999999;
	double b[3];
	unsigned long r = 12345;
	int i, k;

	CHECK_INT(tr_export__sphtri_build(&t, oct, 7, why, sizeof(why)), 0);
	CHECK_INT(tr_export__sphtri_nvertices(t), 6);
	CHECK_INT(tr_export__sphtri_ntriangles(t), 8);
	/* The centre of an octant: equal weights on its three corners. */
	CHECK_INT(tr_export__sphtri_locate(t, (const double[]){ 1, 1, 1 }, idx, b), 0);
	CHECK_INT(idx[0] + idx[1] + idx[2], 0 + 1 + 4);
	for (k = 0; k < 3; k++)
		CHECK_NEAR(b[k], 1.0 / 3, 1e-12);
	/* At a vertex: all the weight on it; the merged duplicate reports
	 * the earlier index. */
	CHECK_INT(tr_export__sphtri_locate(t, (const double[]){ 0, 0, 5 }, idx, b), 0);
	for (k = 0; k < 3; k++)
		if (b[k] > 0.5) {
			CHECK_INT(idx[k], 4);
			CHECK_NEAR(b[k], 1, 1e-12);
		}
	/* Random directions: weights >= 0, summing to 1, reproducing the
	 * direction (the interpolant is exact for linear functions of the
	 * ray's hit point). */
	for (i = 0; i < 200; i++) {
		double p[3], q[3] = { 0, 0, 0 }, n;

		for (k = 0; k < 3; k++) {
			r = r * 1103515245UL + 12345UL;
			p[k] = (double)((r >> 8) % 20001) / 10000.0 - 1;
		}
		CHECK_INT(tr_export__sphtri_locate_from(t, p, &hint, idx, b), 0);
		CHECK_NEAR(b[0] + b[1] + b[2], 1, 1e-12);
		for (k = 0; k < 3; k++) {
			CHECK(b[k] >= 0);
			q[0] += b[k] * oct[3 * idx[k]];
			q[1] += b[k] * oct[3 * idx[k] + 1];
			q[2] += b[k] * oct[3 * idx[k] + 2];
		}
		n = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) /
		    sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
		for (k = 0; k < 3; k++)
			CHECK_NEAR(q[k] * n, p[k], 1e-12);
	}
	CHECK_INT(tr_export__sphtri_locate(t, (const double[]){ 0, 0, 0 }, idx, b), -1);
	tr_export__sphtri_free(t);

	/* Points on one hemisphere: below them there is no triangle; the
	 * nearest vertex is returned. */
	CHECK_INT(tr_export__sphtri_build(&t, ring, 5, why, sizeof(why)), 0);
	CHECK_INT(tr_export__sphtri_locate(t, (const double[]){ 0, 0.1, 1 }, idx, b),
	    0);
	CHECK_INT(tr_export__sphtri_locate(t, (const double[]){ 0.1, 0, -1 }, idx, b),
	    1);
	CHECK_INT(idx[0], 0);
	CHECK_NEAR(b[0], 1, 0);
	tr_export__sphtri_free(t);

	CHECK_INT(tr_export__sphtri_build(&t, oct, 2, why, sizeof(why)), -1);
	CHECK_CONTAINS(why, "fewer than 3");
	CHECK_INT(tr_export__sphtri_build(&t, circle, 4, why, sizeof(why)), -1);
	CHECK_CONTAINS(why, "great circle");
	CHECK_INT(tr_export__sphtri_build(&t, bad, 4, why, sizeof(why)), -1);
	CHECK_CONTAINS(why, "zero");
	CHECK(t == NULL);
	tr_export__sphtri_free(NULL);
}

/* --- Lambertian ------------------------------------------------------ */

static const double lam_thi[] = { 0, 15, 30, 45, 60, 75, 15, 30, 45, 60, 75 };
static const double lam_phi[] = { 0, 0, 0, 0, 0, 0, 90, 90, 90, 90, 90 };

static struct tr_submission *
lambertian(const char *name, double t)
{
	static double tt;
	struct tr_submission *s = sub_new(name);

	tt = t;
	lattice_set(s, lam_thi, lam_phi, 11, 5, 85, 15, m_lambert, &tt);
	return s;
}

void
bxe_lambertian(void)
{
	struct tr_submission *s = lambertian("Flat 0.2", 0.2);
	struct doc d;
	double worst = 0;
	int i, k;

	CHECK_INT(export_doc(s, -1, &d), 0);
	CHECK(d.have[0] && d.have[1] && !d.have[2] && !d.have[3]);
	CHECK_CONTAINS(d.text, "rotationally invariant (QA");
	for (k = 0; k < 2 && d.have[k]; k++)
		for (i = 0; i < NP; i++) {
			double e = fabs(colsum(d.m[k], i) / 0.2 - 1);

			worst = e > worst ? e : worst;
			CHECK(e <= 0.005);
		}
	printf("# bxe_lambertian: T = 0.2, worst column %.2e\n", worst);
	check_reciprocal(&d);
	doc_release(&d);
	tr_submission_free(s);
}

void
bxe_lambertian_sphere(void)
{
	static const double th[] = { 0, 15, 30, 45, 60, 75 };
	static const double flat[] = { 0.2, 0.2, 0.2, 0.2, 0.2, 0.2 };
	static const double th90[] = { 0, 30, 60, 90 };
	static const double v90[] = { 0.25, 0.25, 0.25, 0.25 };
	struct tr_submission *s = lambertian("Flat 0.2, sphere", 0.2);
	struct doc d;
	double worst = 0;
	int i;

	/* A flat sphere curve to 75 degrees: unchanged there; the T_dd
	 * model takes 82.5 degrees to half of it. */
	add_curve(s, TR_SIDE_FRONT, th, flat, 6);
	CHECK_INT(export_doc(s, -1, &d), 0);
	CHECK_CONTAINS(d.text, "scaled to the sphere transmittance curve");
	for (i = 0; d.have[0] && i < NP; i++) {
		double t, ph, want, e;

		column_dir(i, &t, &ph);
		want = t > 75 ? 0.2 * (90 - t) / 15 : 0.2;
		e = fabs(colsum(d.m[0], i) / want - 1);
		worst = e > worst ? e : worst;
		CHECK(e <= 1e-5);
	}
	printf("# bxe_lambertian_sphere: worst column %.2e\n", worst);
	check_reciprocal(&d);
	doc_release(&d);
	tr_submission_free(s);

	/* A curve above the gonio data, measured to 90: every column
	 * becomes 0.25. */
	s = lambertian("Flat 0.2, sphere 0.25", 0.2);
	add_curve(s, TR_SIDE_FRONT, th90, v90, 4);
	CHECK_INT(export_doc(s, -1, &d), 0);
	for (i = 0; d.have[0] && i < NP; i++)
		CHECK_NEAR(colsum(d.m[0], i), 0.25, 0.25e-5);
	CHECK_CONTAINS(d.text, "1.2500");	/* the factors are listed */
	doc_release(&d);
	tr_submission_free(s);
}

/* --- lobes ----------------------------------------------------------- */

void
bxe_lobe(void)
{
	static const double thi[] = { 0, 15, 30, 45, 60, 75, 85,
	    15, 30, 45, 60, 75, 85 };
	static const double phi[] = { 0, 0, 0, 0, 0, 0, 0,
	    90, 90, 90, 90, 90, 90 };
	static const struct lobe l = { 0.1, 0.78, 10, 0 };
	struct tr_submission *s = sub_new("Gaussian lobe");
	struct doc d;
	double want[10], worst = 0;
	int i, b;

	lattice_set(s, thi, phi, 13, 2.5, 87.5, 7.5, m_lobe, &l);
	for (b = 0; b < tr_klems_full()->nbands; b++)
		want[b] = tdh_numeric(m_lobe, &l, tr_klems_full()->band[b].
		    theta_deg, 0, 600, 720);
	CHECK_INT(export_doc(s, -1, &d), 0);
	CHECK_CONTAINS(d.text, "rotationally invariant (QA");
	CHECK_CONTAINS(d.text, "no through peak");
	for (i = 0; d.have[0] && i < NP; i++) {
		struct tr_klems_patch p;
		double e;

		tr_klems_patch(tr_klems_full(), i, &p);
		e = fabs(colsum(d.m[0], i) / want[p.band] - 1);
		worst = e > worst ? e : worst;
		CHECK(e <= 0.01);
	}
	printf("# bxe_lobe: sigma 10 deg, T_dh %.4f..%.4f, worst column "
	    "%.2e\n", want[8], want[0], worst);
	/* The lobe sits on the diagonal. */
	for (i = 1; d.have[0] && i < NP; i += 7) {
		int o, best = 0;

		for (o = 1; o < NP; o++)
			if (d.m[0][o * NP + i] > d.m[0][best * NP + i])
				best = o;
		CHECK_INT(best, i);
	}
	doc_release(&d);
	tr_submission_free(s);
}

/* One plane of incidences, rotationally invariant by profile: every
 * column is a rotated copy.  The same lobe as BTDF and as BRDF (mirror)
 * gives the same raw matrix; the BRDF's is made reciprocal, which must
 * change it little if the frames and rotations are right. */
void
bxe_single_plane(void)
{
	static const double thi[] = { 0, 10, 20, 30, 40, 50, 60, 70, 82.5 };
	static const double phi[] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };
	static const struct lobe l = { 0.1, 0.78, 10, 0 };
	struct tr_submission *s = sub_new("One plane");
	struct tr_gonio_set *r;
	struct doc d;
	double mx = 0, dev = 0;
	size_t j;
	int i, o;

	lattice_set(s, thi, phi, 9, 2.5, 87.5, 7.5, m_lobe, &l);
	r = add_set(s, TR_KIND_BRDF, TR_SIDE_FRONT, TR_LAYOUT_POINTS, 9);
	for (j = 0; j < 9; j++)
		fill_lattice(&r->inc[j], thi[j], 0, 2.5, 87.5, 7.5, m_lobe, &l);
	CHECK_INT(export_doc(s, 1, &d), 0);
	CHECK(d.have[0] && d.have[2]);
	for (i = 0; d.have[0] && d.have[2] && i < NP; i++) {
		int best = 0;

		for (o = 0; o < NP; o++) {
			double a = d.m[0][o * NP + i], b = d.m[2][o * NP + i];

			if (a > d.m[0][best * NP + i])
				best = o;
			mx = a > mx ? a : mx;
			dev = fabs(a - b) > dev ? fabs(a - b) : dev;
		}
		CHECK_INT(best, i);
	}
	/* What is left is interpolation error of the lattice (7.5 degrees
	 * in phi) near the horizon; a frame error would halve the
	 * diagonal. */
	CHECK(dev <= 0.05 * mx);
	printf("# bxe_single_plane: RF vs TF largest difference %.2e of "
	    "%.3f\n", dev, mx);
	doc_release(&d);
	tr_submission_free(s);
}

void
bxe_aniso(void)
{
	static const double ths[] = { 15, 30, 45, 60, 75, 85 };
	double thi[1 + 6 * 24], phi[1 + 6 * 24];
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *s = sub_new("Anisotropic");
	struct tr_gonio_set *sets = NULL;
	struct doc d;
	size_t n = 1, n_sets = 0, k;
	double worst = 0, worst_tdh = 0;
	int i, j;

	thi[0] = 0;
	phi[0] = 0;
	for (i = 0; i < 6; i++)
		for (j = 0; j < 24; j++, n++) {
			thi[n] = ths[i];
			phi[n] = 15 * j;
		}
	lattice_set(s, thi, phi, n, 5, 85, 15, m_aniso, NULL);
	CHECK_INT(export_doc(s, -1, &d), 0);
	CHECK_CONTAINS(d.text, "not rotationally invariant");
	for (i = 0; d.have[0] && i < NP; i++) {
		double t, ph, e, w;

		column_dir(i, &t, &ph);
		w = aniso_t(t, ph);
		e = fabs(colsum(d.m[0], i) / w - 1);
		worst = e > worst ? e : worst;
		CHECK(e <= 0.01);
		if (i % 29 == 0) {	/* the quadrature agrees */
			e = fabs(tdh_numeric(m_aniso, NULL, t, ph, 200, 360) /
			    w - 1);
			worst_tdh = e > worst_tdh ? e : worst_tdh;
		}
	}
	CHECK(worst_tdh < 1e-4);
	printf("# bxe_aniso: cos^2 phi_in, worst column %.2e\n", worst);
	check_reciprocal(&d);

	/* Re-imported (ingest/bsdfxml.c), the hemispherical values stay
	 * within 1 % of the analytic ones. */
	worst = 0;
	CHECK_INT(tr_ingest_bsdf_xml("aniso.xml", (const unsigned char *)
	    d.text, d.len, NULL, &sets, &n_sets, &err), 0);
	CHECK(n_sets >= 1 && sets[0].kind == TR_KIND_BTDF &&
	    sets[0].side == TR_SIDE_FRONT && sets[0].n_inc == NP);
	for (k = 0; n_sets > 0 && k < sets[0].n_inc; k++) {
		const struct tr_incidence *inc = &sets[0].inc[k];
		double t, e;

		CHECK_INT(tr_qa_hemispherical(inc, sets[0].layout, &t, NULL,
		    &err), 0);
		e = fabs(t / aniso_t(inc->theta_in_deg, inc->phi_in_deg) - 1);
		worst = e > worst ? e : worst;
	}
	CHECK(worst <= 0.01);
	printf("# bxe_aniso: re-imported T_dh worst %.2e\n", worst);
	for (k = 0; k < n_sets; k++)
		tr_gonio_set_release(&sets[k]);
	free(sets);
	doc_release(&d);
	tr_submission_free(s);
}

/* A narrow through peak (sigma 1.5 degrees) carrying 0.1 of the flux,
 * over a diffuse 0.1: entered on the diagonal, also for the columns
 * interpolated between measured theta_in. */
void
bxe_peak(void)
{
	static const double thi[] = { 0, 20, 40, 60 };
	static const double phi[] = { 0, 0, 0, 0 };
	static const struct lobe l = { 0.1, 0, 1.5, 0.1 };
	struct tr_submission *s = sub_new("Clear peak");
	struct doc d;
	double worst = 0, least = 1;
	int i;

	lattice_set(s, thi, phi, 4, 1, 89, 2, m_lobe, &l);
	CHECK_INT(export_doc(s, 1, &d), 0);
	CHECK_CONTAINS(d.text, "through peaks in 4 incidences");
	for (i = 0; d.have[0] && i < NP; i++) {
		double t, ph, peak, e;
		int o;

		column_dir(i, &t, &ph);
		if (t > 60)
			continue;
		peak = lambda(i) * (d.m[0][i * NP + i] - 0.1 / PI);
		least = peak < least ? peak : least;
		CHECK(peak >= 0.095 && peak <= 0.105);
		e = fabs(colsum(d.m[0], i) / 0.2 - 1);
		worst = e > worst ? e : worst;
		CHECK(e <= 0.02);
		for (o = 0; o < NP; o++)	/* nothing left off it */
			if (o != i)
				CHECK(d.m[0][o * NP + i] < 1.5 * 0.1 / PI);
	}
	printf("# bxe_peak: least diagonal peak %.4f of 0.1, worst column "
	    "%.2e\n", least, worst);
	doc_release(&d);
	tr_submission_free(s);
}

/* Both transmission sides measured: Front is the mean of the front data
 * and the reciprocal of the back data, Back its reciprocal.  A front
 * BRDF with a sphere reflectance curve: reciprocal, and every column at
 * the curve. */
void
bxe_both_sides(void)
{
	static const double thi[] = { 0, 20, 40, 60, 80, 20, 40, 60, 80 };
	static const double phi[] = { 0, 0, 0, 0, 0, 90, 90, 90, 90 };
	static const double rth[] = { 0, 30, 60, 90 };
	static const double rv[] = { 0.30, 0.28, 0.24, 0.20 };
	static const double tf = 0.2, tb = 0.3;
	static const struct lobe l = { 0.2, 0.5, 10, 0 };
	struct tr_submission *s = sub_new("Two sides");
	struct tr_gonio_set *g;
	struct tr_sphere_curve *c;
	struct doc d;
	size_t i;
	int o, k, bad = 0;

	lattice_set(s, thi, phi, 9, 5, 85, 15, m_lambert, &tf);
	g = add_set(s, TR_KIND_BTDF, TR_SIDE_BACK, TR_LAYOUT_POINTS, 9);
	for (i = 0; i < 9; i++)
		fill_lattice(&g->inc[i], thi[i], phi[i], 5, 85, 15, m_lambert,
		    &tb);
	g = add_set(s, TR_KIND_BRDF, TR_SIDE_FRONT, TR_LAYOUT_POINTS, 9);
	for (i = 0; i < 9; i++)
		fill_lattice(&g->inc[i], thi[i], phi[i], 5, 85, 15, m_lobe, &l);
	add_curve(s, TR_SIDE_FRONT, rth, rv, 4);
	c = &s->curves[s->n_curves - 1];
	c->quantity = TR_Q_REFLECTANCE;
	CHECK_INT(export_doc(s, -1, &d), 0);
	CHECK(d.have[0] && d.have[1] && d.have[2] && d.have[3]);
	CHECK_CONTAINS(d.text, "Reflection Back: no BRDF set; ASSUMED equal "
	    "to Reflection Front");
	for (k = 0; d.have[2] && d.have[3] && k < NP * NP; k++)
		if (d.m[3][k] != d.m[2][k])
			bad++;
	CHECK_INT(bad, 0);		/* index for index */
	CHECK_CONTAINS(d.text, "the mean of these data and the reciprocal");
	for (k = 0; d.have[0] && k < NP * NP; k++)
		CHECK_NEAR(d.m[0][k], 0.25 / PI, 1e-6);
	check_reciprocal(&d);
	CHECK_CONTAINS(d.text, "which keeps it reciprocal");
	for (k = 0; d.have[2] && k < NP; k++) {
		double t, ph;

		column_dir(k, &t, &ph);
		CHECK_NEAR(colsum(d.m[2], k), tr_num_interp(rth, rv, 4, t, 1),
		    2e-5);
		for (o = 0; o < NP; o++)
			if (d.m[2][o * NP + k] != d.m[2][rho(k) * NP + rho(o)])
				bad++;
	}
	CHECK_INT(bad, 0);
	doc_release(&d);
	tr_submission_free(s);
}

/* Both reflection blocks whenever the data allow.  A back BRDF alone:
 * Reflection Front is its copy, scaled to a front sphere reflectance
 * curve (every column at the curve, still reciprocal).  No BRDF, a
 * declared surface: both blocks Rd / pi plus Rs on the mirror patch, so
 * every column's R_dh is Rd + Rs and a patch's off-diagonal value is
 * Rd / pi.  No BRDF and nothing declared: no reflection block. */
void
bxe_reflection_filled(void)
{
	static const double thi[] = { 0, 20, 40, 60, 80, 20, 40, 60, 80 };
	static const double phi[] = { 0, 0, 0, 0, 0, 90, 90, 90, 90 };
	static const double rth[] = { 0, 30, 60, 90 };
	static const double rv[] = { 0.30, 0.28, 0.24, 0.20 };
	static const double tf = 0.2;
	static const struct lobe l = { 0.2, 0.5, 10, 0 };
	struct tr_submission *s = sub_new("Back BRDF");
	struct tr_gonio_set *g;
	struct doc d;
	size_t i;
	int o, k, bad = 0;

	lattice_set(s, thi, phi, 9, 5, 85, 15, m_lambert, &tf);
	g = add_set(s, TR_KIND_BRDF, TR_SIDE_BACK, TR_LAYOUT_POINTS, 9);
	for (i = 0; i < 9; i++)
		fill_lattice(&g->inc[i], thi[i], phi[i], 5, 85, 15, m_lobe, &l);
	add_curve(s, TR_SIDE_FRONT, rth, rv, 4);
	s->curves[s->n_curves - 1].quantity = TR_Q_REFLECTANCE;
	CHECK_INT(export_doc(s, -1, &d), 0);
	CHECK(d.have[2] && d.have[3]);
	CHECK_CONTAINS(d.text, "Reflection Front: no BRDF set; ASSUMED equal "
	    "to Reflection Back");
	CHECK_CONTAINS(d.text, "reflectance curve (front side)");
	for (k = 0; d.have[2] && k < NP; k++) {
		double t, ph;

		column_dir(k, &t, &ph);
		CHECK_NEAR(colsum(d.m[2], k), tr_num_interp(rth, rv, 4, t, 1),
		    2e-5);
		for (o = 0; o < NP; o++)
			if (fabs(d.m[2][o * NP + k] - d.m[2][rho(k) * NP +
			    rho(o)]) > 1e-5 * d.m[2][o * NP + k])
				bad++;
	}
	CHECK_INT(bad, 0);
	doc_release(&d);
	tr_submission_free(s);

	s = sub_new("Declared surface");
	lattice_set(s, thi, phi, 9, 5, 85, 15, m_lambert, &tf);
	s->diffuse_reflectance = 0.21;
	s->specular_reflectance = 0.08;
	CHECK_INT(export_doc(s, -1, &d), 0);
	CHECK(d.have[2] && d.have[3]);
	CHECK_CONTAINS(d.text, "from the declared surface reflectances");
	for (k = 2; k < 4 && d.have[k]; k++)
		for (i = 0; i < NP; i++) {
			CHECK_NEAR(colsum(d.m[k], (int)i), 0.29, 1e-5);
			CHECK_NEAR(d.m[k][((i + 1) % NP) * NP + i], 0.21 / PI,
			    1e-6);
			CHECK_NEAR(d.m[k][i * NP + i], 0.21 / PI + 0.08 /
			    lambda((int)i), 1e-5 * d.m[k][i * NP + i]);
		}
	doc_release(&d);
	tr_submission_free(s);

	s = sub_new("No reflectance");
	lattice_set(s, thi, phi, 9, 5, 85, 15, m_lambert, &tf);
	CHECK_INT(export_doc(s, -1, &d), 0);
	CHECK(d.have[0] && d.have[1] && !d.have[2] && !d.have[3]);
	CHECK_CONTAINS(d.text, "Reflection Back: not measured, not written");
	doc_release(&d);
	tr_submission_free(s);
}

/* --- bytes ----------------------------------------------------------- */

void
bxe_deterministic(void)
{
	struct tr_submission *s = lambertian("Odd -- name -", 0.2);
	struct doc a, b;
	const char *c0, *c1, *p;

	CHECK_INT(export_doc(s, -1, &a), 0);
	CHECK_INT(export_doc(s, -1, &b), 0);
	CHECK(a.len == b.len && a.len > 0 && memcmp(a.text, b.text, a.len) ==
	    0);
	CHECK(strncmp(a.text, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
	    "<!--\n", 44) == 0);
	/* The identification block, inside a comment without "--". */
	c0 = strstr(a.text, "<!--");
	c1 = c0 ? strstr(c0 + 4, "-->") : NULL;
	CHECK(c0 != NULL && c1 != NULL);
	for (p = c0 + 4; c0 && c1 && p + 1 < c1; p++)
		CHECK(!(p[0] == '-' && p[1] == '-'));
	CHECK(c1 && c1[-1] != '-');
	CHECK_CONTAINS(a.text, "export: bsdf-xml/2");
	CHECK_CONTAINS(a.text, "product: test-panel@1 (submitted)");
	CHECK_CONTAINS(a.text, "content-sha256: aaaaaaaa");
	CHECK_CONTAINS(a.text, "transreg: ");
	CHECK_CONTAINS(a.text, "<Name>Odd -- name -</Name>");
	CHECK_CONTAINS(a.text, "<Manufacturer>Test Co &amp; Sons</Manufacturer>");
	CHECK_CONTAINS(a.text, "<Thickness unit=\"Millimeter\">8</Thickness>");
	CHECK_CONTAINS(a.text, "<DeviceType>Diffusing glass</DeviceType>");
	CHECK_CONTAINS(a.text, "0.063662 0.063662");	/* 0.2 / pi, %.6g */
	doc_release(&a);
	doc_release(&b);
	tr_submission_free(s);
}

void
bxe_no_btdf(void)
{
	struct tr_submission *s = sub_new("Nothing");
	struct doc d;

	CHECK_INT(export_doc(s, -1, &d), TR_ENOTFOUND);
	doc_release(&d);
	tr_submission_free(s);
}

/* --- import, export -------------------------------------------------- */

/* The ScatteringData text of direction k, or NULL. */
static const char *
block_text(const char *doc, int k, size_t *len)
{
	const char *p = strstr(doc, dirs[k]), *a, *b;

	if (p == NULL || (a = strstr(p, "<ScatteringData>")) == NULL ||
	    (b = strstr(a, "</ScatteringData>")) == NULL)
		return NULL;
	*len = (size_t)(b - a);
	return a;
}

void
bxe_roundtrip(void)
{
	static const double thi[] = { 0, 15, 30, 45, 60, 75, 85,
	    15, 30, 45, 60, 75, 85 };
	static const double phi[] = { 0, 0, 0, 0, 0, 0, 0,
	    90, 90, 90, 90, 90, 90 };
	static const struct lobe l = { 0.1, 0.78, 10, 0 };
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *s = sub_new("Lobe, round trip"), *s2;
	struct tr_gonio_set *sets = NULL, *r;
	struct doc d, d2;
	size_t n_sets = 0, i, la, lb;
	double worst = 0, want[TR_KLEMS_MAX_BANDS];
	int k;

	/* A lobe with a front BRDF too, so that all four blocks travel
	 * (Reflection Back assumed equal to the front). */
	lattice_set(s, thi, phi, 13, 2.5, 87.5, 7.5, m_lobe, &l);
	r = add_set(s, TR_KIND_BRDF, TR_SIDE_FRONT, TR_LAYOUT_POINTS, 7);
	for (i = 0; i < 7; i++)
		fill_lattice(&r->inc[i], thi[i], 0, 2.5, 87.5, 7.5, m_lobe, &l);
	CHECK_INT(export_doc(s, -1, &d), 0);
	CHECK(d.have[0] && d.have[1] && d.have[2] && d.have[3]);

	CHECK_INT(tr_ingest_bsdf_xml("export.xml", (const unsigned char *)
	    d.text, d.len, NULL, &sets, &n_sets, &err), 0);
	CHECK_INT(n_sets, 4);
	/* The re-imported front transmission keeps its hemispherical values
	 * (exact sector quadrature) within 1 % of the analytic ones. */
	for (k = 0; k < tr_klems_full()->nbands; k++)
		want[k] = tdh_numeric(m_lobe, &l, tr_klems_full()->band[k].
		    theta_deg, 0, 600, 720);
	for (i = 0; n_sets > 0 && i < sets[0].n_inc; i++) {
		const struct tr_incidence *inc = &sets[0].inc[i];
		double t;

		CHECK_INT(tr_qa_hemispherical(inc, sets[0].layout, &t, NULL,
		    &err), 0);
		for (k = 0; k < tr_klems_full()->nbands; k++)
			if (fabs(inc->theta_in_deg - tr_klems_full()->band[k].
			    theta_deg) < 1e-9 && fabs(t / want[k] - 1) > worst)
				worst = fabs(t / want[k] - 1);
	}
	CHECK(worst <= 0.01);
	printf("# bxe_roundtrip: re-imported T_dh worst %.2e\n", worst);

	/* Export the imported sets again: every value as it was. */
	s2 = sub_new("Lobe, round trip");
	for (i = 0; i < n_sets; i++)
		s2->sets[s2->n_sets++] = sets[i];
	free(sets);
	CHECK_INT(export_doc(s2, -1, &d2), 0);
	for (k = 0; k < 4; k++) {
		const char *a = block_text(d.text, k, &la);
		const char *b = block_text(d2.text, k, &lb);

		CHECK(d.have[k] == d2.have[k]);
		if (a != NULL && b != NULL)
			CHECK(la == lb && memcmp(a, b, la) == 0);
	}
	doc_release(&d);
	doc_release(&d2);
	tr_submission_free(s);
	tr_submission_free(s2);
}

/* --- one thread or two ----------------------------------------------- */

/* Format fmt of s (QA default profile), all its files' bytes in order,
 * made with ctx.serial = serial, into *text (freed by the caller). */
static int
export_bytes(const struct tr_submission *s, const char *fmt, int serial,
    char **text, size_t *len)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_qa_run run;
	struct tr_export_ctx ctx;
	struct tr_export_out out;
	const struct tr_export_format *f = tr_export_format_find(fmt);
	size_t i, at = 0;
	int rc;

	*text = NULL;
	*len = 0;
	CHECK(f != NULL);
	if (f == NULL)
		return -1;
	memset(&run, 0, sizeof(run));
	CHECK_INT(tr_qa_run_checks(s, NULL, &run, &err), 0);
	test_ctx(&ctx, s, &run);
	ctx.serial = serial;
	memset(&out, 0, sizeof(out));
	rc = tr_export_run(f, &ctx, &out, &err);
	if (rc < 0)
		fprintf(stderr, "  export %s: %s\n", fmt, err.msg);
	for (i = 0; rc == 0 && i < out.n; i++)
		*len += strlen(out.file[i].name) + 1 + out.file[i].data.len;
	if (rc == 0 && (*text = malloc(*len + 1)) != NULL)
		for (i = 0; i < out.n; i++) {
			size_t ln = strlen(out.file[i].name) + 1;

			memcpy(*text + at, out.file[i].name, ln);
			at += ln;
			memcpy(*text + at, out.file[i].data.data,
			    out.file[i].data.len);
			at += out.file[i].data.len;
		}
	tr_export_out_release(&out);
	tr_qa_run_release(&run);
	return rc;
}

static void
same_both_ways(const struct tr_submission *s, const char *fmt)
{
	char *a, *b;
	size_t la, lb;

	CHECK_INT(export_bytes(s, fmt, 1, &a, &la), 0);
	CHECK_INT(export_bytes(s, fmt, 0, &b, &lb), 0);
	CHECK(la > 0 && la == lb && a != NULL && b != NULL &&
	    memcmp(a, b, la) == 0);
	free(a);
	free(b);
}

/* bsdf-xml's incidences made on two threads and the bundle's archive
 * written on a second thread give the bytes of one thread: synthetic
 * sets of one and of many incidences, and the example product (points,
 * lattices, reflection, a bundle with every format, its report and raw
 * files). */
void
bxe_threads_same_bytes(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *s = lambertian("Threads", 0.2), *ex = NULL;
	char path[1024];

	same_both_ways(s, "bsdf-xml");
	tr_submission_free(s);
	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &ex, &err), 0);
	if (ex == NULL)
		return;
	same_both_ways(ex, "bsdf-xml");
	same_both_ways(ex, "bundle");
	tr_submission_free(ex);
}

/* A bundle entry the archive refuses (a raw file's name too long for a
 * tar header), written by the writer thread: the same error as on one
 * thread, and no bundle. */
void
bxe_threads_same_error(void)
{
	struct tr_err err = TR_ERR_INIT, e1 = TR_ERR_INIT, e0 = TR_ERR_INIT;
	struct tr_submission *ex = NULL;
	struct tr_qa_run run;
	struct tr_export_ctx ctx;
	struct tr_export_out o1, o0;
	const struct tr_export_format *f = tr_export_format_find("bundle");
	char path[1024], *longname;
	int r1, r0;

	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &ex, &err), 0);
	CHECK(f != NULL);
	if (ex == NULL || f == NULL || ex->n_raw < 2)
		return;
	if ((longname = malloc(301)) == NULL)
		return;
	memset(longname, 'x', 300);
	longname[300] = '\0';
	free(ex->raw[1].path);
	ex->raw[1].path = longname;
	memset(&run, 0, sizeof(run));
	CHECK_INT(tr_qa_run_checks(ex, NULL, &run, &err), 0);
	test_ctx(&ctx, ex, &run);
	memset(&o1, 0, sizeof(o1));
	memset(&o0, 0, sizeof(o0));
	ctx.serial = 1;
	r1 = tr_export_run(f, &ctx, &o1, &e1);
	ctx.serial = 0;
	r0 = tr_export_run(f, &ctx, &o0, &e0);
	CHECK_INT(r1, TR_ETOOBIG);
	CHECK_INT(r0, r1);
	CHECK_CONTAINS(e1.msg, "too long for a tar header");
	CHECK_STR(e0.msg, e1.msg);
	tr_export_out_release(&o1);
	tr_export_out_release(&o0);
	tr_qa_run_release(&run);
	tr_submission_free(ex);
}
