/* test_bsdfxml.c - the BSDF XML reader, on the real WINDOW files in
 * ../shared/fixtures/bsdf-xml/ (beside the repository) and on documents
 * written in memory.  Projected solid angles are the table values of
 * shared/formats/bsdf-xml.md section 3.2, typed in here, not taken from
 * common/klems.c; expected angles are worked out by hand from
 * docs/conventions.md and bsdf-xml.md section 2 (see ingest/bsdfxml.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/buf.h"
#include "ingest/ingest.h"
#include "tests/unit/test.h"

#define PI	3.14159265358979323846
#define D2R	(PI / 180.0)

/* A basis as bsdf-xml.md section 3.2 tabulates it. */
struct band {
	double	theta, lo, hi;
	int	nphi;
	double	lambda;			/* sr, per patch, 6 digits */
};

struct basis {
	const char	*name;
	int		 nbands, np;
	struct band	 b[9];
};

static const struct basis full = { "LBNL/Klems Full", 9, 145, {
	{ 0,    0,  5,  1,  0.023864 }, { 10,   5,  15, 8,  0.023323 },
	{ 20,   15, 25, 16, 0.021916 }, { 30,   25, 35, 20, 0.023622 },
	{ 40,   35, 45, 24, 0.022385 }, { 50,   45, 55, 24, 0.022385 },
	{ 60,   55, 65, 24, 0.019685 }, { 70,   65, 75, 16, 0.021916 },
	{ 82.5, 75, 90, 12, 0.017537 } } };

static const struct basis half = { "LBNL/Klems Half", 7, 77, {
	{ 0,     0,    6.5,  1,  0.040259 }, { 13,    6.5,  19.5, 8,  0.038725 },
	{ 26,    19.5, 32.5, 12, 0.046408 }, { 39,    32.5, 45.5, 16, 0.043204 },
	{ 52,    45.5, 58.5, 20, 0.034286 }, { 65,    58.5, 71.5, 12, 0.045114 },
	{ 80.75, 71.5, 90,   8,  0.039538 } } };

static const struct basis quarter = { "LBNL/Klems Quarter", 5, 41, {
	{ 0,    0,  9,  1,  0.076880 }, { 18,   9,  27, 8,  0.071328 },
	{ 36,   27, 45, 12, 0.076941 }, { 54,   45, 63, 12, 0.076941 },
	{ 76.5, 63, 90, 8,  0.080938 } } };

/* Band of patch p. */
static const struct band *
band_of(const struct basis *bs, size_t p)
{
	int i;

	for (i = 0; i < bs->nbands; i++) {
		if (p < (size_t)bs->b[i].nphi)
			return &bs->b[i];
		p -= (size_t)bs->b[i].nphi;
	}
	return NULL;
}

static double
lambda(const struct basis *bs, size_t p)
{
	const struct band *b = band_of(bs, p);

	return b != NULL ? b->lambda : 0;
}

/* Directional-hemispherical: T_dh(i) = sum_o Lambda_o M[o][i], where
 * M[o][i] is incidence i's sector o. */
static double
dh(const struct tr_gonio_set *s, const struct basis *bs, size_t i)
{
	double t = 0;
	size_t o;

	for (o = 0; o < s->inc[i].n; o++)
		t += lambda(bs, o) * s->inc[i].value[o];
	return t;
}

/* Diffuse-diffuse: (1/pi) sum_i Lambda_i T_dh(i). */
static double
dd(const struct tr_gonio_set *s, const struct basis *bs)
{
	double t = 0;
	size_t i;

	for (i = 0; i < s->n_inc; i++)
		t += lambda(bs, i) * dh(s, bs, i);
	return t / PI;
}

/* The projected solid angle of a sector, from its bounds. */
static double
sector_lambda(const struct tr_incidence *inc, size_t o)
{
	double s1 = sin(inc->theta_lo_deg[o] * D2R);
	double s2 = sin(inc->theta_hi_deg[o] * D2R);

	return 0.5 * (inc->phi_hi_deg[o] - inc->phi_lo_deg[o]) * D2R *
	    (s2 * s2 - s1 * s1);
}

static void
free_sets(struct tr_gonio_set *sets, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		tr_gonio_set_release(&sets[i]);
	free(sets);
}

static int
rd(const char *name, const char *text, size_t len, const char *wl,
    struct tr_gonio_set **sets, size_t *n, struct tr_err *err)
{
	return tr_ingest_bsdf_xml(name, (const unsigned char *)text, len, wl,
	    sets, n, err);
}

/* --- the fixtures ------------------------------------------------------- */

/* Read fixture file into b; a missing fixture fails the test. */
static int
fixture(const char *file, struct tr_buf *b)
{
	struct tr_err err = TR_ERR_INIT;
	char path[1024];

	snprintf(path, sizeof(path), "%s/../../shared/fixtures/bsdf-xml/%s",
	    test_srcdir(), file);
	if (tr_file_read(path, 0, b, &err) == 0)
		return 0;
	test_fail(__FILE__, __LINE__, "cannot read the fixture '%s' (%s: %s); "
	    "the shared folder must sit beside the repository, as "
	    "../shared", path, err.where, err.msg);
	return -1;
}

/* Every set of a fixture: layout, grid shape, sector bounds. */
static void
check_grid(const struct tr_gonio_set *s, const struct basis *bs)
{
	size_t i, o;
	double sum;

	CHECK_INT(s->layout, TR_LAYOUT_SECTORS);
	CHECK_STR(s->format, "bsdf-xml");
	CHECK_INT(s->n_inc, bs->np);
	for (i = 0; i < s->n_inc; i++) {
		const struct tr_incidence *inc = &s->inc[i];

		CHECK_INT(inc->n, bs->np);
		CHECK(inc->source == NULL);
		CHECK_NEAR(inc->theta_in_deg, band_of(bs, i)->theta, 1e-12);
		CHECK(inc->phi_in_deg >= 0 && inc->phi_in_deg < 360);
		for (o = 0, sum = 0; o < inc->n; o++) {
			const struct band *b = band_of(bs, o);

			CHECK_NEAR(inc->theta_lo_deg[o], b->lo, 1e-12);
			CHECK_NEAR(inc->theta_hi_deg[o], b->hi, 1e-12);
			/* the sector format's rule (docs/formats.md) */
			CHECK(inc->phi_lo_deg[o] >= 0 &&
			    inc->phi_lo_deg[o] < 360 &&
			    inc->phi_lo_deg[o] < inc->phi_hi_deg[o] &&
			    inc->phi_hi_deg[o] <= inc->phi_lo_deg[o] + 360);
			CHECK_NEAR(inc->phi_hi_deg[o] - inc->phi_lo_deg[o],
			    360.0 / b->nphi, 1e-9);
			CHECK_NEAR(sector_lambda(inc, o), b->lambda, 1e-6);
			sum += sector_lambda(inc, o);
		}
		CHECK_NEAR(sum, PI, 1e-9);	/* the sectors tile it */
		if (test_failures > 0)
			return;			/* one report is enough */
	}
}

/* The roller shade, Visible: four matrices, Klems Full. */
void
bsdfxml_fixture_visible(void)
{
	static const struct {
		enum tr_kind	 kind;
		enum tr_side	 side;
		const char	*dir;
		double		 dh0, dd;
	} want[4] = {
		{ TR_KIND_BTDF, TR_SIDE_FRONT, "'Transmission Front'", 0.09587,
		    0.08532 },
		{ TR_KIND_BTDF, TR_SIDE_BACK, "'Transmission Back'", 0.09432,
		    0.06485 },
		{ TR_KIND_BRDF, TR_SIDE_FRONT, "'Reflection Front'", 0.48245,
		    0.53508 },
		{ TR_KIND_BRDF, TR_SIDE_BACK, "'Reflection Back'", 0.56000,
		    0.60972 },
	};
	struct tr_buf b = TR_BUF_INIT;
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *sets = NULL;
	size_t n = 0, k, i, o;

	if (fixture("2011-SA1.XML", &b) < 0)
		return;
	CHECK_INT(rd("2011-SA1.XML", (const char *)b.data, b.len, NULL, &sets,
	    &n, &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(n, 4);
	for (k = 0; k < n && k < 4; k++) {
		const struct tr_gonio_set *s = &sets[k];

		CHECK_INT(s->kind, want[k].kind);
		CHECK_INT(s->side, want[k].side);
		CHECK_CONTAINS(s->prov.orientation, want[k].dir);
		CHECK_CONTAINS(s->prov.orientation, "Visible");
		CHECK_CONTAINS(s->prov.orientation, "LBNL/Klems Full");
		CHECK_CONTAINS(s->prov.orientation, "Satine 5500 5%, White "
		    "Pearl");
		check_grid(s, &full);
		CHECK_NEAR(dh(s, &full, 0), want[k].dh0, 5e-5);
		CHECK_NEAR(dd(s, &full), want[k].dd, 5e-5);
	}
	if (n == 4) {
		/* Row 0 of Transmission Front is "2.063833, 0.014938, ...",
		 * row 1 "0.014954, 2.027935, ...": value[o] of incidence i
		 * is M[o][i]. */
		CHECK_NEAR(sets[0].inc[0].value[0], 2.063833, 0);
		CHECK_NEAR(sets[0].inc[1].value[0], 0.014938, 0);
		CHECK_NEAR(sets[0].inc[0].value[1], 0.014954, 0);
		CHECK_NEAR(sets[0].inc[1].value[1], 2.027935, 0);
		/* The through peak: 2.06 sr^-1 x Lambda_0 = the 5 % openness */
		CHECK_NEAR(sets[0].inc[0].value[0] * lambda(&full, 0), 0.04925,
		    5e-5);
		/* Reflection Front: every column constant (Lambertian out),
		 * so R_dh varies with incidence, 0.48 .. 0.64, and R_dd is
		 * 0.5351 (bsdf-xml.md section 3.3). */
		for (i = 0; i < sets[2].n_inc; i++)
			for (o = 1; o < sets[2].inc[i].n; o++)
				if (sets[2].inc[i].value[o] !=
				    sets[2].inc[i].value[0]) {
					test_fail(__FILE__, __LINE__, "Reflection "
					    "Front column %zu is not constant", i);
					i = sets[2].n_inc;
					break;
				}
		CHECK_NEAR(dd(&sets[2], &full), 0.5351, 5e-5);
		CHECK_NEAR(dh(&sets[2], &full, 0), 0.4825, 5e-5);
		CHECK_NEAR(dh(&sets[2], &full, 144), 0.6414, 5e-5);
	}
	free_sets(sets, n);
	tr_buf_release(&b);
}

/* The same file's Solar matrices, asked for in any case. */
void
bsdfxml_fixture_solar(void)
{
	static const double want[4][2] = {
		{ 0.11791, 0.10554 }, { 0.11634, 0.08201 },
		{ 0.46544, 0.51767 }, { 0.52579, 0.57603 },
	};
	struct tr_buf b = TR_BUF_INIT;
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *sets = NULL;
	size_t n = 0, k;

	if (fixture("2011-SA1.XML", &b) < 0)
		return;
	CHECK_INT(rd("f.xml", (const char *)b.data, b.len, "solar", &sets, &n,
	    &err), 0);
	CHECK_INT(n, 4);
	for (k = 0; k < n && k < 4; k++) {
		CHECK_CONTAINS(sets[k].prov.orientation, "Solar");
		check_grid(&sets[k], &full);
		CHECK_NEAR(dh(&sets[k], &full, 0), want[k][0], 5e-5);
		CHECK_NEAR(dd(&sets[k], &full), want[k][1], 5e-5);
	}
	free_sets(sets, n);
	CHECK_INT(rd("f.xml", (const char *)b.data, b.len, "NIR", &sets, &n,
	    &err), TR_EPARSE);
	CHECK(sets == NULL && n == 0);
	CHECK_STR(err.where, "f.xml");
	CHECK_STR(err.msg, "no 'NIR' transmission or reflection matrix in the "
	    "file (it has: Visible, Solar)");
	tr_buf_release(&b);
}

/* The small variants hold a 2 x 2 matrix under the name LBNL/Klems Full
 * (145 patches), so both are refused, and identically: commas and tabs
 * count alike. */
void
bsdfxml_fixture_small(void)
{
	struct tr_buf c = TR_BUF_INIT, t = TR_BUF_INIT;
	struct tr_err ec = TR_ERR_INIT, et = TR_ERR_INIT;
	struct tr_gonio_set *sets = NULL;
	size_t n = 0;

	if (fixture("2011-SA1-Small-CommaSeparated.XML", &c) < 0 ||
	    fixture("2011-SA1-Small-TabSeparated.XML", &t) < 0)
		goto done;
	CHECK_INT(rd("small.xml", (const char *)c.data, c.len, NULL, &sets,
	    &n, &ec), TR_EPARSE);
	CHECK(sets == NULL && n == 0);
	CHECK_INT(rd("small.xml", (const char *)t.data, t.len, NULL, &sets,
	    &n, &et), TR_EPARSE);
	CHECK(sets == NULL && n == 0);
	/* where the closing tag of the first ScatteringData stands */
	CHECK_STR(ec.where, "small.xml:110:6");
	CHECK_STR(ec.msg, "'ScatteringData' ends after 4 values, expected "
	    "21025 (145 x 145 for LBNL/Klems Full)");
	CHECK_STR(et.where, ec.where);
	CHECK_STR(et.msg, ec.msg);
done:
	tr_buf_release(&c);
	tr_buf_release(&t);
}

/* --- documents written here --------------------------------------------- */

/* Separator styles: WINDOW's (a comma after every value), tabs, spaces
 * across lines. */
enum style { S_WINDOW, S_TABS, S_SPACES };

/* M[o][i] of the made-up matrices: all different, o and i readable. */
static double
made_value(size_t o, size_t i)
{
	return 0.001 * (double)(o * 1000 + i) + 0.0005;
}

static void
put_basis(struct tr_buf *b, const struct basis *bs)
{
	int i;

	tr_buf_printf(b, NULL, "<AngleBasis>\n<AngleBasisName>%s"
	    "</AngleBasisName>\n", bs->name);
	for (i = 0; i < bs->nbands; i++)
		tr_buf_printf(b, NULL, "<AngleBasisBlock><Theta>%g</Theta>"
		    "<ThetaBounds><LowerTheta>%g</LowerTheta><UpperTheta>%g"
		    "</UpperTheta></ThetaBounds><nPhis>%d</nPhis>"
		    "</AngleBasisBlock>\n", bs->b[i].theta, bs->b[i].lo,
		    bs->b[i].hi, bs->b[i].nphi);
	tr_buf_puts(b, "</AngleBasis>\n", NULL);
}

static void
put_head(struct tr_buf *b, const struct basis *bs)
{
	tr_buf_puts(b, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
	    "<WindowElement xmlns=\"http://windows.lbl.gov\">\n"
	    "<WindowElementType>System</WindowElementType>\n"
	    "<FileType>BSDF</FileType>\n"
	    "<Optical>\n<Layer>\n"
	    "<Material><Name>Test fabric</Name></Material>\n"
	    "<DataDefinition>\n"
	    "<IncidentDataStructure>Columns</IncidentDataStructure>\n", NULL);
	if (bs != NULL)
		put_basis(b, bs);
	tr_buf_puts(b, "</DataDefinition>\n", NULL);
}

static void
put_matrix(struct tr_buf *b, size_t np, enum style st)
{
	size_t o, i;

	for (o = 0; o < np; o++) {
		for (i = 0; i < np; i++) {
			double v = made_value(o, i);

			if (st == S_WINDOW)
				tr_buf_printf(b, NULL, " %10.6f,", v);
			else if (st == S_TABS)
				tr_buf_printf(b, NULL, "%s%.6f", i ? "\t" : "",
				    v);
			else
				tr_buf_printf(b, NULL, "%.6f%s", v,
				    i % 7 == 3 ? "\n  " : "   ");
		}
		tr_buf_puts(b, "\n", NULL);
	}
}

/* One WavelengthData with one block; data NULL: the made-up matrix. */
static void
put_block(struct tr_buf *b, const char *wl, const char *dir,
    const char *basis, const char *data, size_t np, enum style st)
{
	tr_buf_printf(b, NULL, "<WavelengthData>\n<LayerNumber>System"
	    "</LayerNumber>\n<Wavelength unit=\"Integral\">%s</Wavelength>\n"
	    "<WavelengthDataBlock>\n<WavelengthDataDirection>%s"
	    "</WavelengthDataDirection>\n<ColumnAngleBasis>%s"
	    "</ColumnAngleBasis>\n<RowAngleBasis>%s</RowAngleBasis>\n"
	    "<ScatteringDataType>BTDF</ScatteringDataType>\n"
	    "<ScatteringData>\n", wl, dir, basis, basis);
	if (data != NULL)
		tr_buf_puts(b, data, NULL);
	else
		put_matrix(b, np, st);
	tr_buf_puts(b, "</ScatteringData>\n</WavelengthDataBlock>\n"
	    "</WavelengthData>\n", NULL);
}

static void
put_tail(struct tr_buf *b)
{
	tr_buf_puts(b, "</Layer>\n</Optical>\n</WindowElement>\n", NULL);
}

/* A Klems Quarter document with one Visible block per direction named. */
static void
quarter_doc(struct tr_buf *b, const char *const *dirs, size_t n,
    enum style st)
{
	size_t k;

	put_head(b, &quarter);
	for (k = 0; k < n; k++)
		put_block(b, "Visible", dirs[k], quarter.name, NULL, quarter.np,
		    st);
	put_tail(b);
}

/* "name:line:col" of the byte skip bytes into the first occurrence of
 * what in text (line and column 1-based). */
static void
where_is(const char *name, const char *text, const char *what, size_t skip,
    char *buf, size_t len)
{
	const char *p = strstr(text, what), *q, *bol = text;
	long line = 1;

	if (p == NULL) {
		snprintf(buf, len, "(no '%s')", what);
		return;
	}
	p += skip;
	for (q = text; q < p; q++)
		if (*q == '\n') {
			line++;
			bol = q + 1;
		}
	snprintf(buf, len, "%s:%ld:%ld", name, line, (long)(p - bol) + 1);
}

/* The mapping of bsdf-xml.md section 2 onto docs/conventions.md. */
void
bsdfxml_mapping(void)
{
	static const char *const dirs[] = { "Reflection Back",
	    "Transmission Front", "Reflection Front", "Transmission Back" };
	struct tr_buf b = TR_BUF_INIT;
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *sets = NULL;
	const struct tr_incidence *inc;
	size_t n = 0, i, o, k;

	quarter_doc(&b, dirs, 4, S_WINDOW);
	CHECK_INT(rd("q.xml", (const char *)b.data, b.len, "Visible", &sets,
	    &n, &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(n, 4);
	if (n != 4)
		goto done;
	/* In the registry's order, whatever the file's. */
	CHECK_INT(sets[0].kind, TR_KIND_BTDF);
	CHECK_INT(sets[0].side, TR_SIDE_FRONT);
	CHECK_INT(sets[1].kind, TR_KIND_BTDF);
	CHECK_INT(sets[1].side, TR_SIDE_BACK);
	CHECK_INT(sets[2].kind, TR_KIND_BRDF);
	CHECK_INT(sets[2].side, TR_SIDE_FRONT);
	CHECK_INT(sets[3].kind, TR_KIND_BRDF);
	CHECK_INT(sets[3].side, TR_SIDE_BACK);
	for (k = 0; k < 4; k++) {
		check_grid(&sets[k], &quarter);
		for (i = 0; i < sets[k].n_inc; i++)
			for (o = 0; o < sets[k].inc[i].n; o++)
				if (fabs(sets[k].inc[i].value[o] -
				    made_value(o, i)) > 1e-9)
					test_fail(__FILE__, __LINE__, "set %zu "
					    "inc %zu sector %zu: %g, expected "
					    "M[o][i] = %g", k, i, o,
					    sets[k].inc[i].value[o],
					    made_value(o, i));
	}
	/* Transmission Front, column 1: the patch at WINDOW phi 0, theta
	 * 18.  WINDOW's phi is where the light goes, toward +X of a frame
	 * seen from the interior, i.e. toward the registry's -X: the
	 * source lies at registry phi_in 0. */
	inc = &sets[0].inc[1];
	CHECK_NEAR(inc->theta_in_deg, 18, 0);
	CHECK_NEAR(inc->phi_in_deg, 0, 1e-12);
	/* Column 3, WINDOW phi 90 (light going up): the source is below,
	 * registry phi_in 270. */
	CHECK_NEAR(sets[0].inc[3].phi_in_deg, 270, 1e-12);
	CHECK_NEAR(sets[0].inc[7].phi_in_deg, 90, 1e-12);
	/* Normal incidence and the polar cap. */
	CHECK_NEAR(sets[0].inc[0].theta_in_deg, 0, 0);
	CHECK_NEAR(sets[0].inc[0].phi_in_deg, 0, 0);
	CHECK_NEAR(inc->theta_deg[0], 0, 0);
	CHECK_NEAR(inc->phi_lo_deg[0], 0, 0);
	CHECK_NEAR(inc->phi_hi_deg[0], 360, 0);
	CHECK_NEAR(inc->theta_hi_deg[0], 9, 0);
	/* Row 1 (WINDOW outgoing phi 0, toward its +X = registry -X): the
	 * registry sector centred on 180, 157.5 .. 202.5; it holds
	 * M[1][1], the undeviated light of column 1, at phi_in + 180. */
	CHECK_NEAR(inc->theta_deg[1], 18, 0);
	CHECK_NEAR(inc->phi_deg[1], 180, 1e-12);
	CHECK_NEAR(inc->phi_lo_deg[1], 157.5, 1e-12);
	CHECK_NEAR(inc->phi_hi_deg[1], 202.5, 1e-12);
	CHECK_NEAR(inc->value[1], made_value(1, 1), 1e-9);
	/* Row 3 (WINDOW phi 90, up): registry phi 90. */
	CHECK_NEAR(inc->phi_deg[3], 90, 1e-12);
	CHECK_NEAR(inc->phi_lo_deg[3], 67.5, 1e-12);
	CHECK_NEAR(inc->phi_hi_deg[3], 112.5, 1e-12);
	/* Row 5 (WINDOW phi 180): registry phi 0, the sector straddling 0,
	 * written 337.5 .. 382.5. */
	CHECK_NEAR(inc->phi_deg[5], 0, 1e-12);
	CHECK_NEAR(inc->phi_lo_deg[5], 337.5, 1e-12);
	CHECK_NEAR(inc->phi_hi_deg[5], 382.5, 1e-12);
	/* Band 2 (12 patches, 30 degrees): WINDOW phi 30 -> 150. */
	CHECK_NEAR(inc->phi_deg[10], 150, 1e-12);
	CHECK_NEAR(inc->phi_lo_deg[10], 135, 1e-12);
	CHECK_NEAR(inc->phi_hi_deg[10], 165, 1e-12);
	CHECK_NEAR(sets[0].inc[10].phi_in_deg, 330, 1e-12);
	/* In all four, element [p][p] (through or mirror) is the registry's
	 * (theta, phi_in + 180) of incidence p. */
	for (k = 0; k < 4; k++)
		for (i = 1; i < sets[k].n_inc; i++) {
			double want = fmod(sets[k].inc[i].phi_in_deg + 180,
			    360);

			CHECK_NEAR(sets[k].inc[i].phi_deg[i], want, 1e-9);
			CHECK_NEAR(sets[k].inc[i].theta_deg[i],
			    sets[k].inc[i].theta_in_deg, 0);
		}
done:
	free_sets(sets, n);
	tr_buf_release(&b);
}

/* The three bases, each with its own separators; the same matrix with
 * commas, tabs or spaces and line breaks reads the same. */
void
bsdfxml_bases_and_separators(void)
{
	static const struct basis *const bases[] = { &full, &half, &quarter };
	static const char *const tf[] = { "Transmission Front" };
	struct tr_gonio_set *sets[3] = { NULL, NULL, NULL };
	struct tr_err err = TR_ERR_INIT;
	size_t n[3] = { 0, 0, 0 }, k, i, o;
	enum style st;

	for (k = 0; k < 3; k++) {
		struct tr_buf b = TR_BUF_INIT;
		struct tr_gonio_set *s = NULL;
		size_t ns = 0;

		put_head(&b, bases[k]);
		put_block(&b, "Visible", "Transmission Front", bases[k]->name,
		    NULL, (size_t)bases[k]->np, S_WINDOW);
		put_tail(&b);
		CHECK_INT(rd("b.xml", (const char *)b.data, b.len, NULL, &s, &ns,
		    &err), 0);
		CHECK_STR(err.msg, "");
		CHECK_INT(ns, 1);
		if (ns == 1)
			check_grid(&s[0], bases[k]);
		free_sets(s, ns);
		tr_buf_release(&b);
	}
	for (st = S_WINDOW; st <= S_SPACES; st++) {
		struct tr_buf b = TR_BUF_INIT;

		quarter_doc(&b, tf, 1, st);
		CHECK_INT(rd("s.xml", (const char *)b.data, b.len, NULL,
		    &sets[st], &n[st], &err), 0);
		CHECK_STR(err.msg, "");
		CHECK_INT(n[st], 1);
		tr_buf_release(&b);
	}
	for (st = S_TABS; st <= S_SPACES; st++) {
		if (n[st] != 1 || n[S_WINDOW] != 1)
			break;
		for (i = 0; i < 41; i++)
			for (o = 0; o < 41; o++)
				CHECK(sets[st][0].inc[i].value[o] ==
				    sets[S_WINDOW][0].inc[i].value[o]);
	}
	for (k = 0; k < 3; k++)
		free_sets(sets[k], n[k]);
}

/* What is not a set: absorptance blocks and other wavelengths (kept in
 * the document, not made sets), a missing AngleBasis definition (the
 * name is enough).  Every band is read, so junk in another band is an
 * error now (it used to be skipped unread: a file is taken whole or not
 * at all). */
void
bsdfxml_skips(void)
{
	struct tr_buf b = TR_BUF_INIT;
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *sets = NULL;
	size_t n = 0;

	put_head(&b, NULL);
	put_block(&b, "Solar", "Transmission Front", quarter.name, "junk",
	    0, S_WINDOW);
	put_tail(&b);
	CHECK_INT(rd("k.xml", (const char *)b.data, b.len, "Solar", &sets,
	    &n, &err), TR_EPARSE);
	CHECK_CONTAINS(err.msg, "value 'junk' is not a number");
	free_sets(sets, n);
	sets = NULL;
	n = 0;
	tr_err_clear(&err);
	b.len = 0;
	put_head(&b, NULL);
	put_block(&b, "Visible", "Absorbed Front", quarter.name, "0.1 0.2",
	    0, S_WINDOW);
	put_block(&b, "Solar", "Transmission Front", quarter.name, NULL,
	    41, S_WINDOW);
	put_block(&b, " visible ", "Reflection Back", quarter.name, NULL,
	    41, S_TABS);
	put_tail(&b);
	CHECK_INT(rd("k.xml", (const char *)b.data, b.len, NULL, &sets, &n,
	    &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(n, 1);
	if (n == 1) {
		CHECK_INT(sets[0].kind, TR_KIND_BRDF);
		CHECK_INT(sets[0].side, TR_SIDE_BACK);
		CHECK_CONTAINS(sets[0].prov.orientation, "'Reflection Back' "
		    "visible matrix, LBNL/Klems Quarter");
	}
	free_sets(sets, n);
	tr_buf_release(&b);
}

/* A document that must fail with code, where (NULL: not checked;
 * "@what": the place of what in the text, skip bytes on) and msg. */
static void
fails_at(int line, const char *text, size_t len, int code, const char *where,
    size_t skip, const char *msg)
{
	static struct tr_gonio_set dummy;
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *sets = &dummy;	/* must come back NULL */
	size_t n = 7;
	char want[256];
	int rc = rd("e.xml", text, len, NULL, &sets, &n, &err);

	if (rc != code || err.code != code)
		test_fail(__FILE__, line, "rc %d, err.code %d, expected %d "
		    "(%s: %s)", rc, err.code, code, err.where, err.msg);
	if (sets != NULL || n != 0)
		test_fail(__FILE__, line, "sets not NULL and 0 after an error");
	if (where != NULL && where[0] == '@')
		where_is("e.xml", text, where + 1, skip, want, sizeof(want));
	else
		snprintf(want, sizeof(want), "%s", where ? where : "");
	if (where != NULL && strcmp(err.where, want) != 0)
		test_fail(__FILE__, line, "where '%s', expected '%s' (%s)",
		    err.where, want, err.msg);
	if (strstr(err.msg, msg) == NULL)
		test_fail(__FILE__, line, "message '%s' lacks '%s'", err.msg,
		    msg);
}

static void
fails(int line, const char *text, size_t len, int code, const char *where,
    const char *msg)
{
	fails_at(line, text, len, code, where, 0, msg);
}

#define FAILS(text, code, where, msg) \
	fails(__LINE__, text, strlen(text), code, where, msg)

/* A Quarter document whose one Transmission Front block holds data. */
static void
one_block(struct tr_buf *b, const char *data)
{
	put_head(b, &quarter);
	put_block(b, "Visible", "Transmission Front", quarter.name, data, 0,
	    S_WINDOW);
	put_tail(b);
}

/* The matrix text with its k-th value (0-based) replaced by what. */
static void
matrix_with(struct tr_buf *b, size_t np, size_t k, const char *what,
    size_t count)
{
	size_t j;

	for (j = 0; j < count; j++) {
		if (j == k)
			tr_buf_printf(b, NULL, "%s,", what);
		else
			tr_buf_printf(b, NULL, "%.6f,", made_value(j / np,
			    j % np));
		tr_buf_puts(b, j % np == np - 1 ? "\n" : " ", NULL);
	}
}

void
bsdfxml_err_values(void)
{
	static const struct {
		const char	*value, *msg;
		int		 code;
	} bad[] = {
		{ "nan",	"value 'nan' is not finite",	TR_ERANGE },
		{ "-inf",	"value '-inf' is not finite",	TR_ERANGE },
		{ "-0.25",	"value '-0.25' is negative",	TR_ERANGE },
		{ "1e8",	"value '1e8' is above 1e7",	TR_ERANGE },
		{ "0x1p3",	"value '0x1p3' is not a number", TR_EPARSE },
		{ "1.5.",	"value '1.5.' is not a number",	TR_EPARSE },
		{ "0;5",	"value '0;5' is not a number",	TR_EPARSE },
	};
	size_t k;
	char mark[64];

	for (k = 0; k < sizeof(bad) / sizeof(bad[0]); k++) {
		struct tr_buf m = TR_BUF_INIT, b = TR_BUF_INIT;

		/* row 3, column 7; " value," is unique in the text */
		matrix_with(&m, 41, 3 * 41 + 7, bad[k].value, 41 * 41);
		one_block(&b, (const char *)m.data);
		snprintf(mark, sizeof(mark), "@ %s,", bad[k].value);
		fails_at(__LINE__, (const char *)b.data, b.len, bad[k].code,
		    mark, 1, bad[k].msg);
		tr_buf_release(&m);
		tr_buf_release(&b);
	}
}

void
bsdfxml_err_count(void)
{
	struct tr_buf m = TR_BUF_INIT, b = TR_BUF_INIT;
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *sets = NULL;
	size_t n = 0;
	char want[64];

	/* One short: the error stands where the data end. */
	matrix_with(&m, 41, (size_t)-1, "", 41 * 41 - 1);
	one_block(&b, (const char *)m.data);
	CHECK_INT(rd("e.xml", (const char *)b.data, b.len, NULL, &sets, &n,
	    &err), TR_EPARSE);
	where_is("e.xml", (const char *)b.data, "</ScatteringData>", 0, want,
	    sizeof(want));
	CHECK_STR(err.where, want);
	CHECK_STR(err.msg, "'ScatteringData' ends after 1680 values, expected "
	    "1681 (41 x 41 for LBNL/Klems Quarter)");
	tr_buf_release(&m);
	tr_buf_release(&b);
	/* One too many: the error names the first extra value. */
	tr_buf_release(&m);
	matrix_with(&m, 41, 1681, "7.125", 41 * 41 + 1);
	one_block(&b, (const char *)m.data);
	fails(__LINE__, (const char *)b.data, b.len, TR_EPARSE, "@7.125",
	    "'ScatteringData' has more than 1681 values (41 x 41 for "
	    "LBNL/Klems Quarter)");
	tr_buf_release(&b);
	/* Empty, and stray commas. */
	one_block(&b, "");
	fails(__LINE__, (const char *)b.data, b.len, TR_EPARSE,
	    "@</ScatteringData>", "'ScatteringData' ends after 0 values");
	tr_buf_release(&b);
	one_block(&b, "0.5,, 0.5");
	fails(__LINE__, (const char *)b.data, b.len, TR_EPARSE, "@, 0.5",
	    "comma without a value before it in 'ScatteringData'");
	tr_buf_release(&b);
	one_block(&b, ",0.5");
	fails(__LINE__, (const char *)b.data, b.len, TR_EPARSE, "@,0.5",
	    "comma without a value before it");
	tr_buf_release(&b);
	/* Markup inside. */
	one_block(&b, "0.5 <b>1</b>");
	fails(__LINE__, (const char *)b.data, b.len, TR_EPARSE, NULL,
	    "'ScatteringData' may hold only numbers, not an element 'b'");
	tr_buf_release(&b);
	/* A comment is skipped, and places after it stay right. */
	one_block(&b, "<!-- two\nlines --> 0.5 x");
	fails(__LINE__, (const char *)b.data, b.len, TR_EPARSE, "@x</",
	    "value 'x' is not a number");
	tr_buf_release(&b);
	tr_buf_release(&m);
}

/* One changed piece of an otherwise good Quarter document. */
static void
doc_with(struct tr_buf *b, const char *from, const char *to)
{
	struct tr_buf g = TR_BUF_INIT;
	const char *p;

	one_block(&g, "0.1");
	p = strstr((const char *)g.data, from);
	if (p == NULL) {
		test_fail(__FILE__, __LINE__, "no '%s' in the document", from);
		tr_buf_puts(b, (const char *)g.data, NULL);
	} else {
		tr_buf_add(b, g.data, (size_t)(p - (const char *)g.data), NULL);
		tr_buf_puts(b, to, NULL);
		tr_buf_puts(b, p + strlen(from), NULL);
	}
	tr_buf_release(&g);
}

#define DOC_FAILS(from, to, code, where, msg) do { \
	struct tr_buf b_ = TR_BUF_INIT; \
	doc_with(&b_, from, to); \
	fails(__LINE__, (const char *)b_.data, b_.len, code, where, msg); \
	tr_buf_release(&b_); \
	} while (0)

void
bsdfxml_err_structure(void)
{
	DOC_FAILS("<ColumnAngleBasis>LBNL/Klems Quarter",
	    "<ColumnAngleBasis>LBNL/Klems Eighth", TR_EPARSE, NULL,
	    "unknown angle basis 'LBNL/Klems Eighth' (transreg reads "
	    "LBNL/Klems Full, LBNL/Klems Half, LBNL/Klems Quarter)");
	DOC_FAILS("<AngleBasisName>LBNL/Klems Quarter",
	    "<AngleBasisName>Example/Tiny9", TR_EPARSE, NULL,
	    "unknown angle basis 'Example/Tiny9'");
	DOC_FAILS("<RowAngleBasis>LBNL/Klems Quarter",
	    "<RowAngleBasis>LBNL/Klems Half", TR_EPARSE, NULL,
	    "RowAngleBasis 'LBNL/Klems Half' differs from ColumnAngleBasis "
	    "'LBNL/Klems Quarter' (transreg reads square matrices)");
	DOC_FAILS("<UpperTheta>27<", "<UpperTheta>28<", TR_EPARSE, NULL,
	    "angle basis 'LBNL/Klems Quarter', band 1: 'UpperTheta' is 28, "
	    "the standard basis has 27");
	DOC_FAILS("<nPhis>12</nPhis>", "<nPhis>16</nPhis>", TR_EPARSE, NULL,
	    "band 2: 'nPhis' is 16, the standard basis has 12");
	DOC_FAILS("<Theta>76.5</Theta>", "<Theta>77</Theta>", TR_EPARSE,
	    NULL, "band 4: 'Theta' is 77");
	DOC_FAILS("<LowerTheta>63</LowerTheta>", "<LowerTheta>6x</LowerTheta>",
	    TR_EPARSE, NULL, "'LowerTheta' '6x' is not a number");
	DOC_FAILS("<AngleBasisBlock><Theta>76.5", "<AngleBasisBlock><Theta>"
	    "76.5</Theta><nPhis>8</nPhis></AngleBasisBlock><AngleBasisBlock>"
	    "<Theta>76.5", TR_EPARSE, NULL, "'AngleBasisBlock' has no "
	    "'ThetaBounds'");
	DOC_FAILS("</AngleBasis>", "<AngleBasisBlock/></AngleBasis>",
	    TR_EPARSE, NULL, "angle basis 'LBNL/Klems Quarter' has more than "
	    "5 'AngleBasisBlock's");
	DOC_FAILS("<WavelengthDataDirection>Transmission Front"
	    "</WavelengthDataDirection>", "", TR_EPARSE, NULL,
	    "'WavelengthDataBlock' has no 'WavelengthDataDirection'");
	DOC_FAILS("Transmission Front", "Transmission Sideways", TR_EPARSE,
	    NULL, "unknown WavelengthDataDirection 'Transmission Sideways'");
	DOC_FAILS("<ScatteringDataType>BTDF", "<ScatteringDataType>"
	    "Fractional Diffuse", TR_EPARSE, NULL, "ScatteringDataType "
	    "'Fractional Diffuse' is not supported");
	/* A tensor tree's blocks name the Shirley-Chiu basis instead. */
	DOC_FAILS("Columns<", "TensorTree3<", TR_EPARSE, NULL,
	    "'WavelengthDataBlock' has no 'AngleBasis'");
	DOC_FAILS("Columns<", "Diagonal<", TR_EPARSE, NULL,
	    "IncidentDataStructure 'Diagonal' is not supported (Columns, "
	    "Rows, TensorTree3, TensorTree4)");
	DOC_FAILS("<FileType>BSDF<", "<FileType>Non-BSDF<", TR_EPARSE, NULL,
	    "FileType is 'Non-BSDF', expected 'BSDF'");
	DOC_FAILS("<Wavelength unit=\"Integral\">Visible</Wavelength>", "",
	    TR_EPARSE, NULL, "'WavelengthData' has no 'Wavelength'");
	/* A second Layer is read (Radiance reads the first): it must be
	 * one too. */
	DOC_FAILS("<Layer>", "<Layer></Layer><Layer>", TR_EPARSE, NULL,
	    "'Layer' has no 'DataDefinition'");
	DOC_FAILS("</Layer>", "</Layer><Layer><DataDefinition>"
	    "<IncidentDataStructure>TensorTree3</IncidentDataStructure>"
	    "</DataDefinition></Layer>", TR_EPARSE, NULL, "Layer 2's "
	    "IncidentDataStructure 'TensorTree3' differs from the first "
	    "Layer's 'Columns' (transreg keeps one per file)");
	DOC_FAILS("<ScatteringData>", "<ScatteringData>1</ScatteringData>"
	    "<ScatteringData>", TR_EPARSE, NULL, "second 'ScatteringData' in "
	    "'WavelengthDataBlock'");
	DOC_FAILS("</Layer>", "<WavelengthData><Wavelength>Visible"
	    "</Wavelength></WavelengthData></Layer>", TR_EPARSE, NULL,
	    "'WavelengthData' has no 'WavelengthDataBlock'");
	DOC_FAILS("</Layer>", "<WavelengthData><Wavelength>Visible"
	    "</Wavelength><WavelengthDataBlock><WavelengthDataDirection>"
	    "Transmission Front</WavelengthDataDirection>"
	    "</WavelengthDataBlock></WavelengthData></Layer>", TR_EPARSE,
	    NULL, "second 'Transmission Front' matrix for 'Visible' (the "
	    "first is on line");
	DOC_FAILS("<Wavelength unit=\"Integral\">Visible<",
	    "<Wavelength unit=\"Integral\">Vis<b/>ible<", TR_EPARSE, NULL,
	    "'Wavelength' holds an element 'b', expected text");
	DOC_FAILS("<DataDefinition>", "<DataDefinitio>", TR_EPARSE, NULL,
	    "invalid XML: Opening and ending tag mismatch");
	FAILS("<?xml version=\"1.0\"?>\n<Window/>\n", TR_EPARSE, "e.xml:2",
	    "root element is 'Window', expected 'WindowElement'");
	FAILS("<WindowElement><Optical/></WindowElement>", TR_EPARSE,
	    "e.xml:1", "'Optical' has no 'Layer'");
}

/* Input checks shared with every reader, and XML that is not. */
void
bsdfxml_err_input(void)
{
	static const char nul[] = "<WindowElement>\n <x>\0</x>";
	struct tr_buf b = TR_BUF_INIT, t = TR_BUF_INIT;
	char want[64];
	long lines = 1;
	size_t i;

	FAILS("", TR_EPARSE, "e.xml", "empty file");
	fails(__LINE__, nul, sizeof(nul) - 1, TR_EPARSE, "e.xml:2:5",
	    "NUL byte in a text file");
	FAILS("just text", TR_EPARSE, "e.xml:1:1", "invalid XML: Start tag "
	    "expected");
	/* Truncated: libxml2 names the line where the data stop. */
	one_block(&b, "0.1 0.2\n0.3\n");
	tr_buf_add(&t, b.data, b.len / 2, NULL);
	for (i = 0; i < t.len; i++)
		lines += t.data[i] == '\n';
	snprintf(want, sizeof(want), "e.xml:%ld:", lines);
	{
		struct tr_err err = TR_ERR_INIT;
		struct tr_gonio_set *sets = NULL;
		size_t n = 0;

		CHECK_INT(rd("e.xml", (const char *)t.data, t.len, NULL, &sets,
		    &n, &err), TR_EPARSE);
		CHECK(strncmp(err.where, want, strlen(want)) == 0);
		CHECK_CONTAINS(err.msg, "invalid XML: ");
		if (strncmp(err.where, want, strlen(want)) != 0)
			fprintf(stderr, "  where '%s', expected '%s...'\n",
			    err.where, want);
	}
	tr_buf_release(&t);
	tr_buf_release(&b);
	/* Above the size cap (checked before libxml2 sees it). */
	{
		struct tr_err err = TR_ERR_INIT;
		struct tr_gonio_set *sets = NULL;
		size_t n = 0;
		static const char tiny[] = "<a/>";

		CHECK_INT(tr_ingest_bsdf_xml("e.xml", (const unsigned char *)tiny,
		    TR_MAX_FILE_BYTES + 1, NULL, &sets, &n, &err), TR_ETOOBIG);
		CHECK_CONTAINS(err.msg, "above the cap");
	}
}

/* A DOCTYPE is refused before its subset is read: no entity is expanded
 * and nothing is fetched, from a file or the network. */
void
bsdfxml_err_doctype(void)
{
	static const char *const docs[] = {
	    "<?xml version=\"1.0\"?>\n"
	    "<!DOCTYPE WindowElement [\n"
	    "<!ENTITY x SYSTEM \"file:///etc/passwd\">\n]>\n"
	    "<WindowElement><FileType>&x;</FileType></WindowElement>\n",
	    "<?xml version=\"1.0\"?>\n\n"
	    "<!DOCTYPE WindowElement SYSTEM \"http://192.0.2.1/bsdf.dtd\">\n"
	    "<WindowElement/>\n",
	    "<!DOCTYPE a [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;"
	    "&a;&a;&a;&a;&a;&a;\"><!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;"
	    "&b;\">]><WindowElement>&c;</WindowElement>",
	};
	static const char *const at[] = { "e.xml:2", "e.xml:3", "e.xml:1" };
	size_t k;

	for (k = 0; k < 3; k++) {
		struct tr_err err = TR_ERR_INIT;
		struct tr_gonio_set *sets = NULL;
		size_t n = 0;

		CHECK_INT(rd("e.xml", docs[k], strlen(docs[k]), NULL, &sets, &n,
		    &err), TR_EPARSE);
		CHECK_STR(err.where, at[k]);
		CHECK_STR(err.msg, "DOCTYPE declarations are not accepted (a "
		    "BSDF XML file has none; entities are never expanded)");
		CHECK(strstr(err.msg, "root:") == NULL);
		CHECK(sets == NULL && n == 0);
	}
	/* An undeclared entity is an XML error, not expanded either. */
	FAILS("<WindowElement><FileType>&x;</FileType></WindowElement>",
	    TR_EPARSE, "e.xml:1:29", "invalid XML: Entity 'x' not defined");
}

/* A manifest around one measurement's keys (besides its provenance). */
static void
manifest_text(char *buf, size_t len, const char *keys)
{
	snprintf(buf, len, "{\"format\": \"transreg-submission/1\","
	    " \"manufacturer\": {\"slug\": \"nysan\", \"name\": \"Nysan\"},"
	    " \"product\": {\"slug\": \"satine-5500\", \"name\": \"Satine\","
	    " \"type\": \"fabric\"}, \"measurements\": [{%s, \"provenance\":"
	    " {\"lab\": \"LBNL\", \"orientation\": \"as exported by "
	    "WINDOW\"}}]}", keys);
}

/* Through the manifest: kind "bsdf", one file, all matrices kept. */
void
bsdfxml_manifest(void)
{
	static const char *const bad[][2] = {
		{ "\"kind\": \"btdf\", \"format\": \"bsdf-xml\"",
		    "measurements[0].kind: format 'bsdf-xml' takes kind 'bsdf' "
		    "(every matrix of the file), not 'btdf'" },
		{ "\"kind\": \"bsdf\", \"format\": \"pab-opto\"",
		    "measurements[0].format: unknown format 'pab-opto' for bsdf "
		    "data (bsdf-xml)" },
		{ "\"kind\": \"bsdf\", \"side\": \"front\", \"format\": "
		    "\"bsdf-xml\"", "measurements[0].side: 'side' does not "
		    "apply to kind 'bsdf'" },
		/* Any band name is taken (a file may hold NIR, CIE-u or
		 * spectral bands); one the file lacks is named with the
		 * bands it has. */
		{ "\"kind\": \"bsdf\", \"wavelength\": \"NIR\", \"format\": "
		    "\"bsdf-xml\"", "2011-SA1.XML: no 'NIR' transmission or "
		    "reflection matrix in the file (it has: Visible, Solar)" },
		{ "\"kind\": \"bsdf\", \"wavelength\": \"Vis<ible\", "
		    "\"format\": \"bsdf-xml\"", "measurements[0].wavelength: "
		    "wavelength 'Vis<ible' is not a band name" },
		{ "\"kind\": \"btdf\", \"wavelength\": \"Solar\", \"format\": "
		    "\"sector-grid\"", "measurements[0].wavelength: "
		    "'wavelength' applies only to format 'bsdf-xml'" },
		{ "\"kind\": \"bsdf\", \"format\": \"bsdf-xml\", \"files\": "
		    "[\"*.XML\"], \"wavelength\": \"Visible\"",
		    "measurements[0].files: this kind takes one 'file'" },
	};
	char dir[1024], text[2048], keys[512], msg[1024];
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *s = NULL;
	struct tr_buf b = TR_BUF_INIT;
	size_t k, i;

	if (fixture("2011-SA1.XML", &b) < 0)
		return;
	snprintf(dir, sizeof(dir), "%s/../../shared/fixtures/bsdf-xml",
	    test_srcdir());
	manifest_text(text, sizeof(text), "\"kind\": \"bsdf\", \"format\": "
	    "\"bsdf-xml\", \"file\": \"2011-SA1.XML\", \"wavelength\": "
	    "\"Solar\"");
	CHECK_INT(tr_ingest_manifest_mem("m.json", dir,
	    (const unsigned char *)text, strlen(text), &s, &err), 0);
	CHECK_STR(err.msg, "");
	if (s != NULL) {
		CHECK_INT(s->n_sets, 4);
		CHECK_INT(s->n_raw, 2);
		CHECK_STR(s->raw[1].path, "2011-SA1.XML");
		CHECK_INT(s->raw[1].size, b.len);
		CHECK(s->raw[1].size == b.len &&
		    memcmp(s->raw[1].data, b.data, b.len) == 0);
		for (k = 0; k < s->n_sets; k++) {
			CHECK_STR(s->sets[k].format, "bsdf-xml");
			CHECK_STR(s->sets[k].prov.lab, "LBNL");
			CHECK_CONTAINS(s->sets[k].prov.orientation, "as exported "
			    "by WINDOW; bsdf-xml: '");
			CHECK_CONTAINS(s->sets[k].prov.orientation, "Solar");
			CHECK_INT(s->sets[k].n_inc, 145);
			for (i = 0; i < s->sets[k].n_inc; i++)
				CHECK_STR(s->sets[k].inc[i].source,
				    "2011-SA1.XML");
		}
		if (s->n_sets == 4)
			CHECK_NEAR(dd(&s->sets[0], &full), 0.10554, 5e-5);
	}
	tr_submission_free(s);
	for (k = 0; k < sizeof(bad) / sizeof(bad[0]); k++) {
		snprintf(keys, sizeof(keys), "%s%s", bad[k][0],
		    strstr(bad[k][0], "\"files\"") ? "" :
		    ", \"file\": \"2011-SA1.XML\"");
		manifest_text(text, sizeof(text), keys);
		s = NULL;
		CHECK_INT(tr_ingest_manifest_mem("m.json", dir,
		    (const unsigned char *)text, strlen(text), &s, &err),
		    TR_EPARSE);
		CHECK(s == NULL);
		snprintf(msg, sizeof(msg), "%s: %s", err.where, err.msg);
		CHECK_CONTAINS(msg, bad[k][1]);
		tr_submission_free(s);
	}
	tr_buf_release(&b);
}

/* IncidentDataStructure Rows (Radiance's transposed layout: the file's row
 * k is incident patch k) gives the transposed sets of the same text read
 * as Columns, for Klems Half; and the document keeps the values in the
 * registry's outgoing-row order either way. */
void
bsdfxml_rows(void)
{
	struct tr_buf c = TR_BUF_INIT, r = TR_BUF_INIT;
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *sc = NULL, *sr = NULL;
	struct tr_bsdf_doc dc, dr;
	size_t nc = 0, nr = 0, i, o, bad = 0;
	const char *p;

	put_head(&c, &half);
	put_block(&c, "Visible", "Transmission Front", half.name, NULL, 77,
	    S_SPACES);
	put_tail(&c);
	p = strstr((const char *)c.data, "Columns<");
	CHECK(p != NULL);
	if (p == NULL)
		return;
	tr_buf_add(&r, c.data, (size_t)(p - (const char *)c.data), NULL);
	tr_buf_puts(&r, "Rows<", NULL);
	tr_buf_puts(&r, p + strlen("Columns<"), NULL);
	CHECK_INT(tr_ingest_bsdf_xml_doc("c.xml", c.data, c.len, NULL, &sc,
	    &nc, &dc, &err), 0);
	CHECK_INT(tr_ingest_bsdf_xml_doc("r.xml", r.data, r.len, NULL, &sr,
	    &nr, &dr, &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(nc, 1);
	CHECK_INT(nr, 1);
	if (nc == 1 && nr == 1) {
		CHECK_INT(sr[0].n_inc, 77);
		for (i = 0; i < 77; i++)
			for (o = 0; o < 77; o++)
				if (sr[0].inc[i].value[o] !=
				    sc[0].inc[o].value[i])
					bad++;
		CHECK_INT(bad, 0);
		/* Columns: the text's element [o][i] is made_value(o, i). */
		CHECK(sc[0].inc[3].value[5] == made_value(5, 3));
		CHECK_STR(dr.structure, "Rows");
		CHECK(dr.n_blocks == 1 && dr.blocks[0].value[5 * 77 + 3] ==
		    made_value(3, 5));
	}
	if (nc == 1)
		tr_bsdf_doc_release(&dc);
	if (nr == 1)
		tr_bsdf_doc_release(&dr);
	free_sets(sc, nc);
	free_sets(sr, nr);
	tr_buf_release(&c);
	tr_buf_release(&r);
}

/* A system's absorptance per layer: Absorbed Front and Back of layers 1
 * and 2 (WavelengthData LayerNumber), with a ScatteringDataType after the
 * direction (which used to overwrite the direction's text, so that every
 * absorbed block became "Absorbed Back").  Each block keeps its
 * direction and LayerNumber; a second Absorbed Front of the same layer is
 * refused naming it. */
void
bsdfxml_absorbed_layers(void)
{
	static const char *const want[4][2] = {
		{ "Absorbed Front", "1" }, { "Absorbed Back", "1" },
		{ "Absorbed Front", "2" }, { "Absorbed Back", "2" },
	};
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *sets = NULL;
	struct tr_bsdf_doc doc;
	struct tr_buf ab = TR_BUF_INIT, d = TR_BUF_INIT, m = TR_BUF_INIT,
	    g = TR_BUF_INIT;
	size_t n = 0, i, k = 0;
	const char *p;

	for (i = 0; i < 41 * 41; i++)
		tr_buf_puts(&m, "0.1 ", NULL);
	tr_buf_add(&m, "", 1, NULL);
	one_block(&g, (const char *)m.data);

	for (i = 0; i < 4; i++)
		tr_buf_printf(&ab, NULL, "<WavelengthData><LayerNumber>%s"
		    "</LayerNumber><Wavelength unit=\"Integral\">Solar"
		    "</Wavelength><WavelengthDataBlock><WavelengthDataDirection>"
		    "%s</WavelengthDataDirection><ColumnAngleBasis>LBNL/Klems "
		    "Quarter</ColumnAngleBasis><RowAngleBasis>LBNL/Klems Quarter"
		    "</RowAngleBasis><ScatteringDataType>Fractional Diffuse"
		    "</ScatteringDataType><ScatteringData>0.1 0.2 0.3"
		    "</ScatteringData></WavelengthDataBlock></WavelengthData>",
		    want[i][1], want[i][0]);
	tr_buf_puts(&ab, "</Layer>", NULL);
	p = strstr((const char *)g.data, "</Layer>");
	CHECK(p != NULL);
	if (p == NULL)
		return;
	tr_buf_add(&d, g.data, (size_t)(p - (const char *)g.data), NULL);
	tr_buf_add(&d, ab.data, ab.len, NULL);
	tr_buf_puts(&d, p + strlen("</Layer>"), NULL);
	CHECK_INT(tr_ingest_bsdf_xml_doc("a.xml", d.data, d.len, NULL, &sets,
	    &n, &doc, &err), 0);
	if (err.code != 0)
		test_fail(__FILE__, __LINE__, "%s: %s", err.where, err.msg);
	for (i = 0; i < doc.n_blocks; i++) {
		if (strncmp(doc.blocks[i].direction, "Absorbed", 8) != 0)
			continue;
		CHECK(k < 4);
		if (k < 4) {
			CHECK_STR(doc.blocks[i].direction, want[k][0]);
			CHECK_STR(doc.blocks[i].layer_number, want[k][1]);
			CHECK_INT(doc.blocks[i].n, 3);
		}
		k++;
	}
	CHECK_INT(k, 4);
	for (i = 0; i < n; i++)
		tr_gonio_set_release(&sets[i]);
	free(sets);
	tr_bsdf_doc_release(&doc);
	/* The same layer twice. */
	ab.len = 0;
	for (i = 0; i < 2; i++)
		tr_buf_printf(&ab, NULL, "<WavelengthData><LayerNumber>1"
		    "</LayerNumber><Wavelength unit=\"Integral\">Solar"
		    "</Wavelength><WavelengthDataBlock><WavelengthDataDirection>"
		    "Absorbed Front</WavelengthDataDirection><ColumnAngleBasis>"
		    "LBNL/Klems Quarter</ColumnAngleBasis><RowAngleBasis>"
		    "LBNL/Klems Quarter</RowAngleBasis><ScatteringData>0.1"
		    "</ScatteringData></WavelengthDataBlock></WavelengthData>");
	tr_buf_puts(&ab, "</Layer>", NULL);
	d.len = 0;
	tr_buf_add(&d, g.data, (size_t)(p - (const char *)g.data), NULL);
	tr_buf_add(&d, ab.data, ab.len, NULL);
	tr_buf_puts(&d, p + strlen("</Layer>"), NULL);
	fails(__LINE__, (const char *)d.data, d.len, TR_EPARSE, NULL,
	    "second 'Absorbed Front' matrix for 'Solar', LayerNumber '1' (the "
	    "first is on line");
	tr_buf_release(&d);
	tr_buf_release(&ab);
	tr_buf_release(&g);
	tr_buf_release(&m);
}
