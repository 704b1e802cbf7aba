/* test_bsdfdoc.c - real BSDF XML files in, the same files out: every
 * fixture of ../shared/fixtures/bsdf-xml/ (beside the repository) goes
 * through the manifest, the store (SQLite, or PostgreSQL with
 * $TRANSREG_TEST_PG) and the bsdf-xml export; the original and the
 * export are then both read here with libxml2, independently of
 * transreg's reader and writer, and compared block by block, number by
 * number (each token read with strtod).  What this proves: every band and
 * direction block of the original is in the export with the same values
 * in the same places, the Material's thermal data survive, the Klems
 * exports validate against BSDF-v1.7.7.xsd (the schema Radiance's and
 * WINDOW's files follow; a tensor tree has no schema and is checked by
 * its token sequence), and the export parses with a reader that is not
 * ours.  It does not run Radiance (not installed here).
 *
 * T(0) is checked against the file's own column sum
 * sum_o TF[o][0] Lambda_o, with Lambda from the basis table computed here
 * (pi (sin^2 hi - sin^2 lo) / nphi), not from common/klems.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlschemas.h>

#include "num/bsdftree.h"
#include "num/klems.h"
#include "common/buf.h"
#include "db/db.h"
#include "export/export.h"
#include "ingest/ingest.h"
#include "qa/qa.h"
#include "qa/summary.h"
#include "tests/unit/test.h"
#include "tests/unit/testdb.h"

#define MAXB	64

/* One block as read here: band, direction, numbers in file order. */
struct xblock {
	char	 wl[64], dir[64];
	size_t	 n;
	double	*v;
};

struct xdoc {
	size_t		n;
	struct xblock	b[MAXB];
	char		structure[32];
	int		valid;		/* passed the XSD */
	double		conductivity, emis_front;	/* -1: absent */
};

static void
xdoc_release(struct xdoc *d)
{
	size_t i;

	for (i = 0; i < d->n; i++)
		free(d->b[i].v);
	memset(d, 0, sizeof(*d));
}

static xmlNode *
child(xmlNode *p, const char *name)
{
	xmlNode *c;

	for (c = p ? p->children : NULL; c != NULL; c = c->next)
		if (c->type == XML_ELEMENT_NODE &&
		    strcmp((const char *)c->name, name) == 0)
			return c;
	return NULL;
}

static void
text(xmlNode *n, char *buf, size_t len)
{
	xmlChar *t = n ? xmlNodeGetContent(n) : NULL;
	const char *p = t ? (const char *)t : "";
	size_t k;

	while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
		p++;
	snprintf(buf, len, "%s", p);
	k = strlen(buf);
	while (k > 0 && strchr(" \t\r\n", buf[k - 1]) != NULL)
		buf[--k] = '\0';
	xmlFree(t);
}

/* The numbers of s, braces and commas as separators. */
static size_t
numbers(const char *s, double **out)
{
	size_t n = 0, cap = 1024;
	double *v = malloc(cap * sizeof(*v));
	char *end;

	while (v != NULL && *s != '\0') {
		if (strchr(" \t\r\n,{}", *s) != NULL) {
			s++;
			continue;
		}
		if (n == cap) {
			cap *= 2;
			v = realloc(v, cap * sizeof(*v));
			if (v == NULL)
				break;
		}
		v[n++] = strtod(s, &end);
		if (end == s) {
			test_fail(__FILE__, __LINE__, "not a number: '%.20s'", s);
			break;
		}
		s = end;
	}
	*out = v;
	return n;
}

static void
xread(const char *data, size_t len, int validate, struct xdoc *d)
{
	char path[4096], t[64];
	xmlDocPtr x;
	xmlNode *layer, *c, *m;

	memset(d, 0, sizeof(*d));
	d->conductivity = d->emis_front = -1;
	x = xmlReadMemory(data, (int)len, "doc.xml", NULL, XML_PARSE_NONET |
	    XML_PARSE_HUGE);
	CHECK(x != NULL);
	if (x == NULL)
		return;
	if (validate) {
		xmlSchemaParserCtxtPtr pc;
		xmlSchemaPtr schema = NULL;

		snprintf(path, sizeof(path), "%s/../../shared/formats/"
		    "BSDF-v1.7.7.xsd", test_srcdir());
		pc = xmlSchemaNewParserCtxt(path);
		if (pc != NULL)
			schema = xmlSchemaParse(pc);
		CHECK(schema != NULL);
		if (schema != NULL) {
			xmlSchemaValidCtxtPtr vc = xmlSchemaNewValidCtxt(schema);

			d->valid = xmlSchemaValidateDoc(vc, x) == 0;
			xmlSchemaFreeValidCtxt(vc);
			xmlSchemaFree(schema);
		}
		xmlSchemaFreeParserCtxt(pc);
	}
	layer = child(child(xmlDocGetRootElement(x), "Optical"), "Layer");
	text(child(child(layer, "DataDefinition"), "IncidentDataStructure"),
	    d->structure, sizeof(d->structure));
	m = child(layer, "Material");
	if (child(m, "ThermalConductivity") != NULL) {
		text(child(m, "ThermalConductivity"), t, sizeof(t));
		d->conductivity = strtod(t, NULL);
	}
	if (child(m, "EmissivityFront") != NULL) {
		text(child(m, "EmissivityFront"), t, sizeof(t));
		d->emis_front = strtod(t, NULL);
	}
	for (c = layer ? layer->children : NULL; c != NULL; c = c->next) {
		xmlNode *k;

		if (c->type != XML_ELEMENT_NODE ||
		    strcmp((const char *)c->name, "WavelengthData") != 0)
			continue;
		for (k = c->children; k != NULL && d->n < MAXB; k = k->next) {
			struct xblock *b;
			xmlChar *sd;

			if (k->type != XML_ELEMENT_NODE || strcmp((const char *)
			    k->name, "WavelengthDataBlock") != 0)
				continue;
			b = &d->b[d->n++];
			text(child(c, "Wavelength"), b->wl, sizeof(b->wl));
			text(child(k, "WavelengthDataDirection"), b->dir,
			    sizeof(b->dir));
			sd = xmlNodeGetContent(child(k, "ScatteringData"));
			b->n = numbers(sd ? (const char *)sd : "", &b->v);
			xmlFree(sd);
		}
	}
	xmlFreeDoc(x);
}

static const struct xblock *
xfind(const struct xdoc *d, const char *wl, const char *dir)
{
	size_t i;

	for (i = 0; i < d->n; i++)
		if (strcmp(d->b[i].wl, wl) == 0 && strcmp(d->b[i].dir, dir) == 0)
			return &d->b[i];
	return NULL;
}

/* Klems Full from bsdf-xml.md section 3.2, typed in. */
static double
lambda_full(size_t p)
{
	static const double lo[] = { 0, 5, 15, 25, 35, 45, 55, 65, 75 },
	    hi[] = { 5, 15, 25, 35, 45, 55, 65, 75, 90 };
	static const int nphi[] = { 1, 8, 16, 20, 24, 24, 24, 16, 12 };
	int k;

	for (k = 0; k < 9; k++) {
		if (p < (size_t)nphi[k]) {
			double a = sin(lo[k] * M_PI / 180), b = sin(hi[k] *
			    M_PI / 180);

			return M_PI * (b * b - a * a) / nphi[k];
		}
		p -= (size_t)nphi[k];
	}
	return NAN;
}

/* Submit fixture file through a minimal manifest, store, load, QA,
 * export; compare.  t0_dir: the direction whose column 0 T(0) is (NULL:
 * no transmission check). */
static void
roundtrip(const char *file, const char *slug, const char *t0_dir,
    int klems)
{
	char dir[4096], path[4200], text_m[1024];
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *s = NULL;
	struct tr_version *v = NULL;
	struct tr_buf raw = TR_BUF_INIT;
	struct tr_db *db;
	struct tr_qa_run run;
	struct tr_export_ctx ctx;
	struct tr_export_out out;
	struct xdoc orig, exp;
	size_t i, j;
	int ver = 0;

	memset(&out, 0, sizeof(out));
	memset(&run, 0, sizeof(run));
	snprintf(dir, sizeof(dir), "%s/../../shared/fixtures/bsdf-xml",
	    test_srcdir());
	snprintf(path, sizeof(path), "%s/%s", dir, file);
	CHECK_INT(tr_file_read(path, 64UL << 20, &raw, &err), 0);
	snprintf(text_m, sizeof(text_m), "{\"format\": "
	    "\"transreg-submission/1\", \"manufacturer\": {\"slug\": \"lbnl\", "
	    "\"name\": \"LBNL\"}, \"product\": {\"slug\": \"%s\", \"name\": "
	    "\"%s\", \"type\": \"fabric\"}, \"measurements\": [{\"kind\": "
	    "\"bsdf\", \"format\": \"bsdf-xml\", \"file\": \"%s\", "
	    "\"provenance\": {\"lab\": \"LBNL\"}}]}", slug, slug, file);
	CHECK_INT(tr_ingest_manifest_mem("m.json", dir, (const unsigned char *)
	    text_m, strlen(text_m), &s, &err), 0);
	CHECK_STR(err.msg, "");
	if ((db = testdb_open("bsdfdoc")) == NULL || s == NULL)
		goto done;
	CHECK_INT(tr_db_migrate(db, &ver, &err), 0);
	CHECK_INT(tr_db_submit(db, s, "test", &ver, &err), 0);
	CHECK_INT(tr_db_load_version(db, slug, ver, 0, &v, &err), 0);
	CHECK_STR(err.msg, "");
	if (v == NULL)
		goto done;
	CHECK_INT(v->sub.n_docs, 1);
	CHECK_INT(tr_qa_run_checks(&v->sub, NULL, &run, &err), 0);
	memset(&ctx, 0, sizeof(ctx));
	ctx.sub = &v->sub;
	ctx.slug = slug;
	ctx.version = ver;
	ctx.status = "submitted";
	ctx.created_at = "2026-01-01T00:00:00Z";
	ctx.qa = &run;
	CHECK_INT(tr_export_run(tr_export_format_find("bsdf-xml"), &ctx, &out,
	    &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(out.n, 1);
	if (out.n != 1)
		goto done;
	xread((const char *)raw.data, raw.len, 0, &orig);
	xread((const char *)out.file[0].data.data, out.file[0].data.len, klems,
	    &exp);
	if (klems)
		CHECK(exp.valid);
	CHECK(orig.n > 0);
	CHECK_INT(exp.n, orig.n);
	for (i = 0; i < orig.n; i++) {
		const struct xblock *a = &orig.b[i], *b = xfind(&exp, a->wl,
		    a->dir);
		size_t bad = 0;

		CHECK(b != NULL);
		if (b == NULL) {
			test_fail(__FILE__, __LINE__, "%s: no %s %s in the "
			    "export", file, a->wl, a->dir);
			continue;
		}
		CHECK_INT(b->n, a->n);
		for (j = 0; j < a->n && j < b->n; j++)
			if (a->v[j] != b->v[j])
				bad++;
		if (bad != 0)
			test_fail(__FILE__, __LINE__, "%s %s %s: %zu of %zu "
			    "values differ", file, a->wl, a->dir, bad, a->n);
	}
	if (orig.conductivity >= 0)
		CHECK(exp.conductivity == orig.conductivity);
	if (orig.emis_front >= 0)
		CHECK(exp.emis_front == orig.emis_front);
	if (t0_dir != NULL) {
		const struct xblock *tf = xfind(&orig, "Visible", t0_dir);
		double sum = 0;

		CHECK(tf != NULL && tf->n == 145 * 145);
		if (tf != NULL && tf->n == 145 * 145) {
			for (j = 0; j < 145; j++)
				sum += tf->v[j * 145] * lambda_full(j);
			CHECK(run.derived.t0.source != TR_QA_SRC_NONE);
			if (fabs(run.derived.t0.value - sum) > 0.005 * sum)
				test_fail(__FILE__, __LINE__, "%s: T(0) %.6g, "
				    "the file's column sum %.6g", file,
				    run.derived.t0.value, sum);
		}
	}
	/* The summary (qa/summary.c) against the file's own sums, computed
	 * here: T or R at normal incidence, the hemispherical value and the
	 * direct part, for every Klems Full block of Visible and Solar. */
	if (klems) {
		struct tr_summary sm;
		static const struct {
			int	col;
			const char *wl, *dir;
			int	what;
		} want[] = {
			{ TR_SUM_T_VIS_FRONT, "Visible", "Transmission Front", 0 },
			{ TR_SUM_T_VIS_BACK, "Visible", "Transmission Back", 0 },
			{ TR_SUM_R_VIS_FRONT, "Visible", "Reflection Front", 0 },
			{ TR_SUM_R_VIS_BACK, "Visible", "Reflection Back", 0 },
			{ TR_SUM_TDD_FRONT, "Visible", "Transmission Front", 1 },
			{ TR_SUM_RDD_BACK, "Visible", "Reflection Back", 1 },
			{ TR_SUM_TDIR_FRONT, "Visible", "Transmission Front", 2 },
			{ TR_SUM_T_SOL_FRONT, "Solar", "Transmission Front", 0 },
			{ TR_SUM_R_SOL_BACK, "Solar", "Reflection Back", 0 },
		};
		size_t w, o;

		CHECK_INT(tr_summary_of(&v->sub.docs[0], &sm, &err), 0);
		for (w = 0; w < sizeof(want) / sizeof(want[0]); w++) {
			const struct xblock *a = xfind(&orig, want[w].wl,
			    want[w].dir);
			double x = 0;

			if (a == NULL || a->n != 145 * 145) {
				CHECK(isnan(sm.v[want[w].col]));
				continue;
			}
			if (want[w].what == 0)
				for (o = 0; o < 145; o++)
					x += a->v[o * 145] * lambda_full(o);
			else if (want[w].what == 1)
				for (j = 0; j < 145; j++)
					for (o = 0; o < 145; o++)
						x += a->v[o * 145 + j] *
						    lambda_full(o) *
						    lambda_full(j) / M_PI;
			else
				x = a->v[0] * lambda_full(0);
			if (!(fabs(sm.v[want[w].col] - x) <= 1e-6 * x + 1e-12))
				test_fail(__FILE__, __LINE__, "%s: %s %.7g, "
				    "the file's %.7g", file,
				    tr_summary_name(want[w].col),
				    sm.v[want[w].col], x);
		}
	}
	xdoc_release(&orig);
	xdoc_release(&exp);
done:
	tr_export_out_release(&out);
	tr_qa_run_release(&run);
	tr_version_free(v);
	tr_submission_free(s);
	tr_buf_release(&raw);
	if (db != NULL)
		testdb_drop(db);
}

void
bsdfdoc_sa1(void)
{
	roundtrip("2011-SA1.XML", "satine-5500", "Transmission Front", 1);
}

void
bsdfdoc_ec60(void)
{
	roundtrip("ec60.xml", "ec60", "Transmission Front", 1);
}

void
bsdfdoc_blinds30(void)
{
	/* Back-side blocks only: T(0) is that of the back side. */
	roundtrip("blinds30.xml", "blinds30", "Transmission Back", 1);
}

void
bsdfdoc_tensortree3(void)
{
	roundtrip("testBSDF-TensorTree3.xml", "testbsdf-tt3", NULL, 0);
}

/* A TensorTree4 document with one Transmission Front block. */
static void
tt4_doc(struct tr_buf *b, const char *tree)
{
	tr_buf_printf(b, NULL, "<?xml version=\"1.0\"?>\n<WindowElement "
	    "xmlns=\"http://windows.lbl.gov\"><WindowElementType>System"
	    "</WindowElementType><Optical><Layer><Material><Name>t</Name>"
	    "</Material><DataDefinition><IncidentDataStructure>TensorTree4"
	    "</IncidentDataStructure></DataDefinition><WavelengthData>"
	    "<Wavelength unit=\"Integral\">Visible</Wavelength>"
	    "<WavelengthDataBlock><WavelengthDataDirection>Transmission Front"
	    "</WavelengthDataDirection><AngleBasis>LBNL/Shirley-Chiu"
	    "</AngleBasis><ScatteringDataType>BTDF</ScatteringDataType>"
	    "<ScatteringData>%s</ScatteringData></WavelengthDataBlock>"
	    "</WavelengthData></Layer></Optical></WindowElement>\n", tree);
}

/* Tensor trees: a constant tree gives T_dh = pi v at every incidence
 * (the Klems means of a constant are the constant, sum Lambda = pi);
 * the child order and the Shirley-Chiu map against two lookups worked
 * out by hand (bsdf-xml.md section 7); the caps. */
void
bsdfdoc_tree(void)
{
	struct tr_buf b = TR_BUF_INIT, t = TR_BUF_INIT;
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *sets = NULL;
	struct tr_bsdf_doc doc;
	size_t n = 0, i, k;
	void *tree;
	int d;

	tt4_doc(&b, "{ 0.1 }");
	CHECK_INT(tr_ingest_bsdf_xml_doc("t.xml", b.data, b.len, NULL, &sets,
	    &n, &doc, &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(n, 1);
	if (n == 1) {
		for (i = 0; i < sets[0].n_inc; i++) {
			double s = 0;

			for (k = 0; k < sets[0].inc[i].n; k++)
				s += sets[0].inc[i].value[k] * lambda_full(k);
			if (fabs(s - 0.1 * M_PI) > 1e-9)
				test_fail(__FILE__, __LINE__, "incidence %zu: "
				    "T_dh %.9g, expected %.9g", i, s,
				    0.1 * M_PI);
		}
		tr_gonio_set_release(&sets[0]);
	}
	free(sets);
	CHECK_INT(doc.n_blocks, 1);
	CHECK_STR(doc.structure, "TensorTree4");
	tr_bsdf_doc_release(&doc);

	/* 16 children valued 0..15: child n has bit d set when x_d is in
	 * the upper half. */
	b.len = 0;
	tr_buf_puts(&t, "{", NULL);
	for (k = 0; k < 16; k++)
		tr_buf_printf(&t, NULL, " { %zu }", k);
	tr_buf_puts(&t, " }", NULL);
	tt4_doc(&b, (const char *)t.data);
	sets = NULL;
	CHECK_INT(tr_ingest_bsdf_xml_doc("t.xml", b.data, b.len, NULL, &sets,
	    &n, &doc, &err), 0);
	CHECK_STR(err.msg, "");
	for (i = 0; i < n; i++)
		tr_gonio_set_release(&sets[i]);
	free(sets);
	if (doc.n_blocks == 1 && (tree = tr_tree_open(&doc.blocks[0],
	    &err)) != NULL) {
		/* in (-0.5, 0): SC(0.5, 0) = (0.75, 0.5), bits 0 and 1;
		 * out (0, 0): (0.5, 0.5), bits 2 and 3: child 15. */
		CHECK(tr_tree_eval(tree, -0.5, 0, 0, 0) == 15);
		/* out (-0.5, -0.1): psi in [3pi/4, 5pi/4), a = -r, so
		 * (0.245, 0.436): bits 2, 3 clear: child 3. */
		CHECK(tr_tree_eval(tree, -0.5, 0, -0.5, -0.1) == 3);
		/* in (0.5, 0): SC(-0.5, 0) = (0.25, 0.5): bit 1 only, with
		 * out (0, 0): child 2 + 4 + 8 = 14. */
		CHECK(tr_tree_eval(tree, 0.5, 0, 0, 0) == 14);
		tr_tree_close(tree);
	}
	tr_bsdf_doc_release(&doc);

	/* Refused: a wrong child count, too deep, a value outside. */
	for (d = 0; d < 3; d++) {
		static const char *const bad[][2] = {
			{ "{ { 1 } { 2 } }", "is not a TensorTree4" },
			{ NULL, "tensor tree nested deeper than 24" },
			{ "{ 1 } 2", "a tensor tree's value outside its braces" },
		};

		b.len = 0;
		t.len = 0;
		if (bad[d][0] != NULL) {
			tt4_doc(&b, bad[d][0]);
		} else {
			for (k = 0; k < 30; k++)
				tr_buf_puts(&t, "{", NULL);
			tr_buf_puts(&t, "1", NULL);
			for (k = 0; k < 30; k++)
				tr_buf_puts(&t, "}", NULL);
			tt4_doc(&b, (const char *)t.data);
		}
		sets = NULL;
		n = 0;
		tr_err_clear(&err);
		CHECK(tr_ingest_bsdf_xml_doc("t.xml", b.data, b.len, NULL,
		    &sets, &n, &doc, &err) < 0);
		CHECK_CONTAINS(err.msg, bad[d][1]);
		CHECK(sets == NULL && n == 0);
	}
	tr_buf_release(&b);
	tr_buf_release(&t);
}

/* The summary of a product without a BSDF XML document, on data whose
 * answers are known in closed form: a front sphere curve T(theta) =
 * 0.5 cos(theta) (T at 0 is 0.5; T_dd = 2 int 0.5 cos^2 sin = 1/3) and
 * a back BTDF sector grid at normal incidence on the Klems Quarter
 * patches, Lambertian at 0.1 sr^-1 (T = 0.1 pi exactly; its polar cap,
 * 0-9 deg, holds 0.1 pi sin^2 9 deg).  Every other column says why it
 * cannot be derived. */
void
bsdfdoc_summary_of_data(void)
{
	const struct tr_klems_basis *kb = tr_klems_find("LBNL/Klems Quarter");
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission s;
	struct tr_sphere_curve cv;
	struct tr_gonio_set gs;
	struct tr_klems_patch p;
	struct tr_summary sm;
	double th[10], v[10], s9;
	size_t k;
	int o;

	memset(&s, 0, sizeof(s));
	memset(&cv, 0, sizeof(cv));
	memset(&gs, 0, sizeof(gs));
	for (k = 0; k < 10; k++) {
		th[k] = 10.0 * (double)k;
		v[k] = 0.5 * cos(th[k] * M_PI / 180);
	}
	cv.quantity = TR_Q_TRANSMITTANCE;
	cv.side = TR_SIDE_FRONT;
	cv.n = 10;
	cv.theta_deg = th;
	cv.value = v;
	gs.kind = TR_KIND_BTDF;
	gs.side = TR_SIDE_BACK;
	gs.layout = TR_LAYOUT_SECTORS;
	gs.n_inc = 1;
	CHECK((gs.inc = calloc(1, sizeof(*gs.inc))) != NULL);
	if (kb == NULL || gs.inc == NULL)
		return;
	CHECK_INT(tr_incidence_alloc(gs.inc, (size_t)kb->npatches, 1, &err),
	    0);
	for (o = 0; o < kb->npatches; o++) {
		tr_klems_patch(kb, o, &p);
		gs.inc->theta_deg[o] = p.theta_deg;
		gs.inc->phi_deg[o] = p.phi_deg;
		gs.inc->theta_lo_deg[o] = p.theta_lo_deg;
		gs.inc->theta_hi_deg[o] = p.theta_hi_deg;
		gs.inc->phi_lo_deg[o] = o == 0 ? 0 : p.phi_lo_deg;
		gs.inc->phi_hi_deg[o] = o == 0 ? 360 : p.phi_hi_deg;
		if (gs.inc->phi_lo_deg[o] < 0) {
			gs.inc->phi_lo_deg[o] += 360;
			gs.inc->phi_hi_deg[o] += 360;
		}
		gs.inc->value[o] = 0.1;
	}
	s.n_curves = 1;
	s.curves = &cv;
	s.n_sets = 1;
	s.sets = &gs;
	CHECK_INT(tr_summary_of_sub(&s, &sm, &err), 0);
	CHECK_NEAR(sm.v[TR_SUM_T_VIS_FRONT], 0.5, 1e-12);
	CHECK_STR(sm.from[TR_SUM_T_VIS_FRONT], "sphere curve");
	CHECK_NEAR(sm.v[TR_SUM_TDD_FRONT], 1.0 / 3, 5e-3);
	CHECK_NEAR(sm.v[TR_SUM_T_VIS_BACK], 0.1 * M_PI, 1e-9);
	CHECK_STR(sm.from[TR_SUM_T_VIS_BACK], "gonio");
	s9 = sin(9 * M_PI / 180);
	CHECK_NEAR(sm.v[TR_SUM_TDIR_BACK], 0.1 * M_PI * s9 * s9, 1e-12);
	CHECK(isnan(sm.v[TR_SUM_TDD_BACK]));
	CHECK_CONTAINS(sm.why[TR_SUM_TDD_BACK], "fewer than two angles");
	CHECK(isnan(sm.v[TR_SUM_R_VIS_FRONT]));
	CHECK_STR(sm.why[TR_SUM_R_VIS_FRONT], "no reflectance measured on "
	    "this side");
	CHECK(isnan(sm.v[TR_SUM_TDIR_FRONT]));
	CHECK_CONTAINS(sm.why[TR_SUM_TDIR_FRONT], "the direct part cannot "
	    "be told");
	CHECK(isnan(sm.v[TR_SUM_T_SOL_FRONT]));
	CHECK_CONTAINS(sm.why[TR_SUM_T_SOL_FRONT], "no Solar band");
	for (o = 0; o < TR_SUM_N; o++)
		CHECK(!isnan(sm.v[o]) || sm.why[o] != NULL);
	tr_gonio_set_release(&gs);
}
