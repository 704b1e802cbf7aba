/* test_report.c - the report writer (export/report.c) and its parts
 * (export/svg.c, export/xmlw.c) on a small hand-built submission: the
 * files, their well-formedness, escaping, determinism, and errors. */
#include <ctype.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/buf.h"
#include "common/xmlw.h"
#include "export/export.h"
#include "export/report.h"
#include "export/svg.h"
#include "qa/qa.h"
#include "common/image.h"
#include "export/btdfmap.h"
#include "tests/unit/test.h"

#define PI	3.14159265358979323846

/* --- a small submission ---------------------------------------------- */

/* A front BTDF set on a lattice (pole + rings 10..80 by 10 degrees, 12
 * azimuths): a near-Lambertian diffuser with tau = t0 cos^0.3. */
static void
fill_lattice(struct tr_incidence *inc, double thi, double phi, double tau)
{
	size_t n = 0;
	int r, k;

	CHECK_INT(tr_incidence_alloc(inc, 1 + 8 * 12, 0, NULL), 0);
	inc->theta_in_deg = thi;
	inc->phi_in_deg = phi;
	inc->theta_deg[n] = 0;
	inc->phi_deg[n] = 0;
	inc->value[n++] = tau / PI;
	for (r = 1; r <= 8; r++)
		for (k = 0; k < 12; k++) {
			inc->theta_deg[n] = 10.0 * r;
			inc->phi_deg[n] = 30.0 * k;
			/* a little structure, so that colours differ */
			inc->value[n++] = tau / PI *
			    (1 + 0.05 * cos(PI * k / 3));
		}
}

/* A back BTDF set of sectors with a strong forward peak (log scale). */
static void
fill_sectors(struct tr_incidence *inc, double thi, double phi)
{
	size_t n = 0;
	int r, k, nk;

	CHECK_INT(tr_incidence_alloc(inc, 1 + 8 + 16 + 16, 1, NULL), 0);
	inc->theta_in_deg = thi;
	inc->phi_in_deg = phi;
	for (r = 0; r < 4; r++) {
		nk = r == 0 ? 1 : r == 1 ? 8 : 16;
		for (k = 0; k < nk; k++, n++) {
			inc->theta_lo_deg[n] = r == 0 ? 0 : 5 + 28.33 * (r - 1);
			inc->theta_hi_deg[n] = r == 0 ? 5 : 5 + 28.33 * r;
			if (r == 3)
				inc->theta_hi_deg[n] = 90;
			inc->phi_lo_deg[n] = 360.0 * k / nk;
			inc->phi_hi_deg[n] = 360.0 * (k + 1) / nk;
			inc->theta_deg[n] = (inc->theta_lo_deg[n] +
			    inc->theta_hi_deg[n]) / 2;
			inc->phi_deg[n] = (inc->phi_lo_deg[n] +
			    inc->phi_hi_deg[n]) / 2;
			inc->value[n] = r == 0 ? 40.0 : 0.02 / r;
		}
	}
}

static struct tr_submission *
make_sub(const char *name)
{
	static const double th[] = { 0, 30, 60 };
	struct tr_submission *s = calloc(1, sizeof(*s));
	struct tr_sphere_curve *c;
	size_t i;

	tr_submission_init(s);
	s->manufacturer_slug = tr_strdup("maker");
	s->manufacturer_name = tr_strdup("Maker & Sons <AG>");
	s->product_slug = tr_strdup("panel-1");
	s->product_name = tr_strdup(name);
	s->product_type = tr_strdup("translucent-panel");
	s->n_sets = 2;
	s->sets = calloc(2, sizeof(*s->sets));
	for (i = 0; i < 2; i++)
		tr_provenance_init(&s->sets[i].prov);
	s->sets[0].kind = TR_KIND_BTDF;
	s->sets[0].side = TR_SIDE_FRONT;
	s->sets[0].layout = TR_LAYOUT_POINTS;
	s->sets[0].format = tr_strdup("pab-opto");
	s->sets[0].prov.relative_uncertainty = 0.1;
	s->sets[0].prov.detection_limit = 0.01;
	s->sets[0].n_inc = 3;
	s->sets[0].inc = calloc(3, sizeof(struct tr_incidence));
	for (i = 0; i < 3; i++)
		fill_lattice(&s->sets[0].inc[i], th[i], i ? 90 : 0,
		    0.5 * pow(cos(th[i] * PI / 180), 0.3));
	s->sets[1].kind = TR_KIND_BTDF;
	s->sets[1].side = TR_SIDE_BACK;
	s->sets[1].layout = TR_LAYOUT_SECTORS;
	s->sets[1].format = tr_strdup("sector-grid");
	s->sets[1].n_inc = 1;
	s->sets[1].inc = calloc(1, sizeof(struct tr_incidence));
	fill_sectors(&s->sets[1].inc[0], 0, 0);
	s->n_curves = 1;
	s->curves = calloc(1, sizeof(*s->curves));
	c = &s->curves[0];
	tr_provenance_init(&c->prov);
	c->quantity = TR_Q_TRANSMITTANCE;
	c->side = TR_SIDE_FRONT;
	c->format = tr_strdup("csv");
	CHECK_INT(tr_sphere_curve_alloc(c, 9, NULL), 0);
	for (i = 0; i < 9; i++) {
		c->theta_deg[i] = 10.0 * (double)i;
		/* 60 degrees lies 20% above the gonio value: no overlap */
		c->value[i] = 0.5 * pow(cos(c->theta_deg[i] * PI / 180), 0.3) *
		    (i >= 6 ? 1.2 : 1.0);
		c->uncertainty[i] = 0.03 * c->value[i];
	}
	return s;
}

struct fixture {
	struct tr_submission	*sub;
	struct tr_qa_run	 run;
	struct tr_report_info	 info;
	char			 dir[64];
	int			 n_wrote;
};

static void
count_wrote(const char *path, void *arg)
{
	struct fixture *f = arg;

	(void)path;
	f->n_wrote++;
}

static void
fixture_init(struct fixture *f, const char *name)
{
	struct tr_err err = TR_ERR_INIT;

	memset(f, 0, sizeof(*f));
	f->sub = make_sub(name);
	CHECK_INT(tr_qa_run_checks(f->sub, NULL, &f->run, &err), 0);
	f->info.product = "panel-1";
	f->info.version = 3;
	f->info.created_at = "2024-01-02T03:04:05Z";
	f->info.profile = "default";
	snprintf(f->dir, sizeof(f->dir), "/tmp/tr-report-XXXXXX");
	CHECK(mkdtemp(f->dir) != NULL);
}

static void
rm_tree(const char *dir)
{
	char path[512];
	struct dirent *e;
	struct stat st;
	DIR *d;

	if ((d = opendir(dir)) == NULL)
		return;
	while ((e = readdir(d)) != NULL) {
		if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
			continue;
		snprintf(path, sizeof(path), "%s/%s", dir, e->d_name);
		if (lstat(path, &st) == 0 && S_ISDIR(st.st_mode))
			rm_tree(path);
		else
			unlink(path);
	}
	closedir(d);
	rmdir(dir);
}

static void
fixture_release(struct fixture *f)
{
	tr_qa_run_release(&f->run);
	tr_submission_free(f->sub);
	rm_tree(f->dir);
}

static int
write_report(struct fixture *f, const char *dir)
{
	struct tr_err err = TR_ERR_INIT;
	int rc;

	rc = tr_report_write(dir, f->sub, &f->run, &f->info, count_wrote, f,
	    &err);
	if (rc < 0)
		fprintf(stderr, "  report: %s: %s\n", err.where, err.msg);
	return rc;
}

/* The contents of dir/name (caller releases b); 0 or -1. */
static int
slurp(const char *dir, const char *name, struct tr_buf *b)
{
	struct tr_err err = TR_ERR_INIT;
	char path[512];

	snprintf(path, sizeof(path), "%s/%s", dir, name);
	tr_buf_init(b, 0);
	return tr_file_read(path, 64UL << 20, b, &err) < 0 ? -1 : 0;
}

/* --- a small XML well-formedness check ------------------------------- */

static int
name_char(int c, int first)
{
	return isalpha(c) || c == '_' || c == ':' || c >= 0x80 ||
	    (!first && (isdigit(c) || c == '-' || c == '.'));
}

/* An entity or character reference at p ('&'); its length, or 0. */
static size_t
reference(const char *p)
{
	static const char *const names[] = { "amp;", "lt;", "gt;", "quot;",
	    "apos;" };
	size_t i, n;

	for (i = 0; i < 5; i++)
		if (strncmp(p + 1, names[i], strlen(names[i])) == 0)
			return 1 + strlen(names[i]);
	if (p[1] != '#')
		return 0;
	n = 2;
	if (p[2] == 'x') {
		for (n = 3; isxdigit((unsigned char)p[n]); n++)
			;
		return n > 3 && p[n] == ';' ? n + 1 : 0;
	}
	for (; isdigit((unsigned char)p[n]); n++)
		;
	return n > 2 && p[n] == ';' ? n + 1 : 0;
}

/* 1 if s is a well-formed XML document (one root, nested tags, quoted
 * attributes, valid references, no stray '<' or '&'); else 0, with a
 * reason in why. */
static int
well_formed(const char *s, const char **why)
{
	char stack[64][64];
	const char *p = s, *q;
	int depth = 0, roots = 0;
	size_t n;

	if (strncmp(p, "<?xml", 5) == 0) {
		if ((q = strstr(p, "?>")) == NULL)
			return *why = "unclosed prolog", 0;
		p = q + 2;
	}
	while (*p != '\0') {
		if (*p == '&') {
			if ((n = reference(p)) == 0)
				return *why = "bad reference", 0;
			p += n;
			continue;
		}
		if (*p != '<') {
			if (depth == 0 && !isspace((unsigned char)*p))
				return *why = "text outside the root", 0;
			p++;
			continue;
		}
		if (strncmp(p, "<!--", 4) == 0) {
			if ((q = strstr(p + 4, "-->")) == NULL)
				return *why = "unclosed comment", 0;
			p = q + 3;
			continue;
		}
		if (p[1] == '/') {
			p += 2;
			for (n = 0; name_char((unsigned char)p[n], n == 0); n++)
				;
			if (depth == 0 || n != strlen(stack[depth - 1]) ||
			    strncmp(p, stack[depth - 1], n) != 0)
				return *why = "mismatched end tag", 0;
			p += n;
			while (isspace((unsigned char)*p))
				p++;
			if (*p++ != '>')
				return *why = "bad end tag", 0;
			depth--;
			continue;
		}
		p++;
		for (n = 0; name_char((unsigned char)p[n], n == 0); n++)
			;
		if (n == 0 || n >= sizeof(stack[0]))
			return *why = "bad tag name", 0;
		if (depth == 0 && roots++ > 0)
			return *why = "two root elements", 0;
		if (depth >= 64)
			return *why = "too deep", 0;
		memcpy(stack[depth], p, n);
		stack[depth][n] = '\0';
		p += n;
		for (;;) {
			char quote;

			while (isspace((unsigned char)*p))
				p++;
			if (*p == '>' || (p[0] == '/' && p[1] == '>'))
				break;
			for (n = 0; name_char((unsigned char)p[n], n == 0); n++)
				;
			if (n == 0)
				return *why = "bad attribute name", 0;
			p += n;
			if (*p++ != '=')
				return *why = "attribute without '='", 0;
			quote = *p++;
			if (quote != '"' && quote != '\'')
				return *why = "unquoted attribute", 0;
			while (*p != quote) {
				if (*p == '\0' || *p == '<')
					return *why = "bad attribute value", 0;
				if (*p == '&') {
					if ((n = reference(p)) == 0)
						return *why = "bad reference "
						    "in attribute", 0;
					p += n;
				} else
					p++;
			}
			p++;
		}
		if (*p == '/')
			p += 2;
		else {
			p++;
			depth++;
		}
	}
	if (depth != 0)
		return *why = "unclosed element", 0;
	if (roots != 1)
		return *why = "no root element", 0;
	return 1;
}

/* --- tests ----------------------------------------------------------- */

static const char *const expected_files[] = {
	"transmittance.svg", "btdf-0-0.svg", "btdf-0-0.png", "btdf-0-0.exr",
	"btdf-30-90.svg", "btdf-30-90.png", "btdf-30-90.exr",
	"btdf-60-90.svg", "btdf-60-90.png", "btdf-60-90.exr",
	"btdf-back-0-0.svg", "btdf-back-0-0.png", "btdf-back-0-0.exr",
	"btdf-scale.svg", "qa.md", "index.html"
};
#define N_EXPECTED	(sizeof(expected_files) / sizeof(expected_files[0]))

void
report_writes_files(void)
{
	struct fixture f;
	struct tr_buf b;
	size_t i;

	fixture_init(&f, "Panel One");
	CHECK_INT(write_report(&f, f.dir), 0);
	CHECK_INT(f.n_wrote, N_EXPECTED);
	for (i = 0; i < N_EXPECTED; i++) {
		CHECK(slurp(f.dir, expected_files[i], &b) == 0);
		CHECK(b.len > 200);
		tr_buf_release(&b);
	}
	CHECK(slurp(f.dir, "qa.md", &b) == 0);
	CHECK_CONTAINS((char *)b.data, "| gonio-sphere-agreement | 1 | ");
	CHECK_CONTAINS((char *)b.data, "(btdf-back-0-0.svg)");
	CHECK_CONTAINS((char *)b.data, "created 2024-01-02T03:04:05Z");
	CHECK_CONTAINS((char *)b.data, "version 3");
	/* 60 degrees: the sphere lies 20% above, bars of 10% and 3% */
	CHECK_CONTAINS((char *)b.data, "| 0 | 60 | 90 | ");
	CHECK_CONTAINS((char *)b.data, "**no**");
	tr_buf_release(&b);
	CHECK(slurp(f.dir, "index.html", &b) == 0);
	CHECK_CONTAINS((char *)b.data, "<img src=\"transmittance.svg\"");
	CHECK_CONTAINS((char *)b.data, "<img src=\"btdf-30-90.svg\"");
	tr_buf_release(&b);
	CHECK(slurp(f.dir, "transmittance.svg", &b) == 0);
	/* the angle without overlap is shaded */
	CHECK_CONTAINS((char *)b.data, "fill=\"#e03030\" fill-opacity");
	tr_buf_release(&b);
	CHECK(slurp(f.dir, "btdf-back-0-0.svg", &b) == 0);
	CHECK_CONTAINS((char *)b.data, "log scale");
	tr_buf_release(&b);
	/* The maps decode; the PNG's bar tops out at the ramp's end, the
	 * EXR holds the BTDF inside the disk and NaN in the corners. */
	CHECK(slurp(f.dir, "btdf-30-90.png", &b) == 0);
	{
		struct tr_err err = TR_ERR_INIT;
		struct tr_image im;

		CHECK_INT(tr_image_decode("btdf-30-90.png", b.data, b.len, 0,
		    0, &im, &err), 0);
		CHECK_INT(im.width, TR_BTDFMAP_SIDE);	/* the map alone */
		CHECK_INT(im.height, TR_BTDFMAP_SIDE);
		if (im.pix != NULL)
			CHECK_NEAR(im.pix[0], 1, 1e-6);	/* white corner */
		tr_image_release(&im);
		tr_buf_release(&b);
		CHECK(slurp(f.dir, "btdf-30-90.exr", &b) == 0);
		CHECK_INT(tr_image_decode("btdf-30-90.exr", b.data, b.len, 0,
		    TR_IMAGE_FLOAT, &im, &err), 0);
		CHECK_INT(im.width, TR_BTDFMAP_SIDE);
		if (im.pix != NULL) {
			CHECK(isnan(im.pix[0]));
			CHECK(im.pix[128 * im.width + 128] > 0);
		}
		tr_image_release(&im);
	}
	tr_buf_release(&b);
	fixture_release(&f);
}

/* The colour bar of a polar plot: from its gradient to the end of its
 * tick labels, into out (NUL-terminated); "" when missing. */
static void
bar_of(const char *svg, char *out, size_t len)
{
	const char *a = strstr(svg, "<defs><linearGradient"), *b;

	out[0] = '\0';
	if (a == NULL || (b = strstr(a, "</text>\n</g>\n")) == NULL ||
	    (size_t)(b - a) >= len)
		return;
	memcpy(out, a, (size_t)(b - a));
	out[b - a] = '\0';
}

/* One colour scale for the product: every polar plot has the same bar,
 * the maps one bar file with its ticks and unit; per incidence, each
 * plot its own scale and each map its own bar file. */
void
report_one_scale_per_product(void)
{
	static const char *const polar[] = { "btdf-0-0.svg", "btdf-30-90.svg",
	    "btdf-60-90.svg", "btdf-back-0-0.svg" };
	struct fixture f;
	struct tr_buf b;
	char first[8192], bar[8192];
	size_t i;
	int differ = 0;

	fixture_init(&f, "Panel One");
	CHECK_INT(write_report(&f, f.dir), 0);
	for (i = 0; i < 4; i++) {
		CHECK(slurp(f.dir, polar[i], &b) == 0);
		bar_of((const char *)b.data, i ? bar : first, sizeof(bar));
		tr_buf_release(&b);
		if (i > 0)
			CHECK_STR(bar, first);
	}
	CHECK(first[0] != '\0');
	CHECK(slurp(f.dir, "btdf-scale.svg", &b) == 0);
	CHECK_CONTAINS((char *)b.data, "BTDF (sr\xe2\x81\xbb\xc2\xb9)");
	bar_of((const char *)b.data, bar, sizeof(bar));
	tr_buf_release(&b);
	/* the same ticks as the plots' bars (which sit elsewhere) */
	{
		const char *p = strstr(first, "<g font-size=\"12\""), *q =
		    strstr(bar, "<g font-size=\"12\"");
		size_t nt = 0;

		CHECK(p != NULL && q != NULL);
		for (; p != NULL && (p = strstr(p, "<text")) != NULL; p++)
			nt++;
		CHECK(nt >= 3);		/* labelled ticks */
	}
	CHECK(slurp(f.dir, "btdf-0-0-scale.svg", &b) != 0);
	fixture_release(&f);

	fixture_init(&f, "Panel One");
	f.info.per_incidence_scale = 1;
	CHECK_INT(write_report(&f, f.dir), 0);
	for (i = 0; i < 4; i++) {
		char name[64];

		CHECK(slurp(f.dir, polar[i], &b) == 0);
		bar_of((const char *)b.data, i ? bar : first, sizeof(bar));
		tr_buf_release(&b);
		if (i > 0 && strcmp(bar, first) != 0)
			differ = 1;
		snprintf(name, sizeof(name), "%.*s-scale.svg",
		    (int)strlen(polar[i]) - 4, polar[i]);
		CHECK(slurp(f.dir, name, &b) == 0);
		CHECK_CONTAINS((char *)b.data, "BTDF (sr");
		tr_buf_release(&b);
	}
	CHECK(differ);		/* the fixture's incidences differ */
	CHECK(slurp(f.dir, "btdf-scale.svg", &b) != 0);
	fixture_release(&f);
}

void
report_svg_well_formed(void)
{
	struct fixture f;
	struct tr_buf b;
	const char *why = "";
	size_t i;

	fixture_init(&f, "Panel <One> & \"Two\" 'x'");
	CHECK_INT(write_report(&f, f.dir), 0);
	for (i = 0; i < N_EXPECTED; i++) {
		if (strstr(expected_files[i], ".svg") == NULL)
			continue;
		CHECK(slurp(f.dir, expected_files[i], &b) == 0);
		if (!well_formed((char *)b.data, &why))
			test_fail(__FILE__, __LINE__, "%s: %s",
			    expected_files[i], why);
		tr_buf_release(&b);
	}
	/* the checker itself */
	CHECK(well_formed("<a x=\"1\"><b/>t &amp; u</a>", &why));
	CHECK(!well_formed("<a><b></a></b>", &why));
	CHECK(!well_formed("<a>x & y</a>", &why));
	CHECK(!well_formed("<a x=1/>", &why));
	CHECK(!well_formed("<a/><b/>", &why));
	CHECK(!well_formed("<a x=\"<\"/>", &why));
	fixture_release(&f);
}

void
report_escapes_names(void)
{
	struct fixture f;
	struct tr_buf b;

	fixture_init(&f, "A<&>\"B | *c*");
	CHECK_INT(write_report(&f, f.dir), 0);
	CHECK(slurp(f.dir, "index.html", &b) == 0);
	CHECK_CONTAINS((char *)b.data, "<title>QA report: A&lt;&amp;&gt;"
	    "&quot;B | *c*</title>");
	CHECK_CONTAINS((char *)b.data, "<h1>QA report: A&lt;&amp;&gt;&quot;B");
	CHECK_CONTAINS((char *)b.data, "Maker &amp; Sons &lt;AG&gt;");
	CHECK(strstr((char *)b.data, "A<&>") == NULL);
	CHECK(strstr((char *)b.data, "<AG>") == NULL);
	tr_buf_release(&b);
	CHECK(slurp(f.dir, "qa.md", &b) == 0);
	CHECK_CONTAINS((char *)b.data, "# QA report: A&lt;&amp;&gt;&quot;B "
	    "&#124; &#42;c&#42;\n");
	tr_buf_release(&b);
	CHECK(slurp(f.dir, "btdf-30-90.svg", &b) == 0);
	CHECK_CONTAINS((char *)b.data, "A&lt;&amp;&gt;&quot;B");
	CHECK(strstr((char *)b.data, "A<&>") == NULL);
	tr_buf_release(&b);
	fixture_release(&f);
}

void
report_is_deterministic(void)
{
	struct fixture f;
	struct tr_buf a, b;
	char dir2[128];
	size_t i;

	fixture_init(&f, "Panel One");
	snprintf(dir2, sizeof(dir2), "%s/again/and/again", f.dir);
	CHECK_INT(write_report(&f, f.dir), 0);
	CHECK_INT(write_report(&f, dir2), 0);	/* also: mkdir -p */
	for (i = 0; i < N_EXPECTED; i++) {
		CHECK(slurp(f.dir, expected_files[i], &a) == 0);
		CHECK(slurp(dir2, expected_files[i], &b) == 0);
		if (a.len != b.len || memcmp(a.data, b.data, a.len) != 0)
			test_fail(__FILE__, __LINE__, "%s differs",
			    expected_files[i]);
		tr_buf_release(&a);
		tr_buf_release(&b);
	}
	/* writing over an existing report gives the same bytes again */
	CHECK_INT(write_report(&f, f.dir), 0);
	CHECK(slurp(f.dir, "qa.md", &a) == 0);
	CHECK(slurp(dir2, "qa.md", &b) == 0);
	CHECK(a.len == b.len && memcmp(a.data, b.data, a.len) == 0);
	tr_buf_release(&a);
	tr_buf_release(&b);
	fixture_release(&f);
}

static int
is_image(const char *name)
{
	size_t n = strlen(name);

	return n > 4 && (strcmp(name + n - 4, ".png") == 0 ||
	    strcmp(name + n - 4, ".exr") == 0);
}

/* The catalog's plan of a report (no_images): the PNG and EXR maps are
 * named, with the same captions and scales, but not encoded; every
 * other file is there with the bytes of the full report's, on both
 * colour scales. */
void
report_plan_without_images(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_export_out *full, *plan;
	struct tr_report_map *fm = NULL, *pm = NULL;
	struct fixture f;
	size_t nf = 0, np = 0, i, j, images;
	int per_inc;

	fixture_init(&f, "Panel One");
	CHECK((full = calloc(1, sizeof(*full))) != NULL);
	CHECK((plan = calloc(1, sizeof(*plan))) != NULL);
	for (per_inc = 0; full != NULL && plan != NULL && per_inc <= 1;
	    per_inc++) {
		f.info.per_incidence_scale = per_inc;
		f.info.no_images = 0;
		CHECK_INT(tr_report_build_maps(full, &fm, &nf, f.sub, &f.run,
		    &f.info, &err), 0);
		f.info.no_images = 1;
		CHECK_INT(tr_report_build_maps(plan, &pm, &np, f.sub, &f.run,
		    &f.info, &err), 0);
		for (images = 0, i = 0; i < full->n; i++) {
			if (is_image(full->file[i].name)) {
				images++;
				continue;
			}
			for (j = 0; j < plan->n; j++)
				if (strcmp(plan->file[j].name,
				    full->file[i].name) == 0)
					break;
			if (j == plan->n) {
				test_fail(__FILE__, __LINE__, "%s missing",
				    full->file[i].name);
				continue;
			}
			if (plan->file[j].data.len != full->file[i].data.len ||
			    memcmp(plan->file[j].data.data,
			    full->file[i].data.data,
			    full->file[i].data.len) != 0)
				test_fail(__FILE__, __LINE__, "%s differs",
				    full->file[i].name);
		}
		/* 4 BTDF incidences, a PNG and an EXR each */
		CHECK_INT(images, 8);
		CHECK_INT(plan->n, full->n - images);
		for (j = 0; j < plan->n; j++)
			CHECK(!is_image(plan->file[j].name));
		CHECK_INT(np, nf);
		CHECK_INT(nf, 4);
		for (i = 0; i < nf && i < np; i++) {
			CHECK_STR(pm[i].svg, fm[i].svg);
			CHECK_STR(pm[i].png, fm[i].png);
			CHECK_STR(pm[i].exr, fm[i].exr);
			CHECK_STR(pm[i].bar, fm[i].bar);
			CHECK_STR(pm[i].caption, fm[i].caption);
			CHECK_STR(pm[i].scale, fm[i].scale);
			CHECK(pm[i].png[0] != '\0' && pm[i].scale[0] != '\0');
		}
		tr_export_out_release(full);
		tr_export_out_release(plan);
		full->n = plan->n = 0;
		free(fm);
		free(pm);
		fm = pm = NULL;
	}
	free(full);
	free(plan);
	fixture_release(&f);
}

void
report_dir_is_a_file(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct fixture f;
	char path[128], below[160];
	FILE *fp;

	fixture_init(&f, "Panel One");
	snprintf(path, sizeof(path), "%s/plain", f.dir);
	CHECK((fp = fopen(path, "w")) != NULL);
	if (fp != NULL)
		fclose(fp);
	CHECK_INT(tr_report_write(path, f.sub, &f.run, &f.info, NULL, NULL,
	    &err), TR_EIO);
	CHECK_STR(err.where, path);
	CHECK_STR(err.msg, "not a directory");
	snprintf(below, sizeof(below), "%s/sub", path);
	CHECK_INT(tr_report_write(below, f.sub, &f.run, &f.info, NULL, NULL,
	    &err), TR_EIO);
	fixture_release(&f);
}

void
xmlw_escapes(void)
{
	struct tr_buf b = TR_BUF_INIT;
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(tr_xmlw_escape(&b, "a<b>&\"'c", 0, &err), 0);
	CHECK_STR((char *)b.data, "a&lt;b&gt;&amp;&quot;&#39;c");
	b.len = 0;
	CHECK_INT(tr_xmlw_escape(&b, "caf\xc3\xa9 \xe2\x81\xbb", 0, &err), 0);
	CHECK_STR((char *)b.data, "caf\xc3\xa9 \xe2\x81\xbb");
	b.len = 0;
	/* a stray byte, an overlong form, a control character, a surrogate */
	CHECK_INT(tr_xmlw_escape(&b, "x\xffy\xc0\xaf\x01z\xed\xa0\x80", 0,
	    &err), 0);
	CHECK_STR((char *)b.data, "x\xef\xbf\xbdy\xef\xbf\xbd\xef\xbf\xbd"
	    "\xef\xbf\xbdz\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd");
	b.len = 0;
	CHECK_INT(tr_xmlw_escape(&b, "a|b*c\nd_e", TR_XMLW_MD, &err), 0);
	CHECK_STR((char *)b.data, "a&#124;b&#42;c d_e");
	b.len = 0;
	CHECK_INT(tr_xmlw_escape(&b, NULL, 0, &err), 0);
	CHECK_STR((char *)b.data, "");
	tr_buf_release(&b);
}

void
xmlw_fixed_numbers(void)
{
	char s[TR_XMLW_NUM_MAX];

	tr_xmlw_fixed(s, 0.125, 2);
	CHECK_STR(s, "0.13");
	tr_xmlw_fixed(s, -0.0004, 3);
	CHECK_STR(s, "0.000");
	tr_xmlw_fixed(s, -1.5, 0);
	CHECK_STR(s, "-2");
	tr_xmlw_fixed(s, 1234.5678, 2);
	CHECK_STR(s, "1234.57");
	tr_xmlw_fixed(s, -0.05, 3);
	CHECK_STR(s, "-0.050");
	tr_xmlw_fixed(s, 7, 0);
	CHECK_STR(s, "7");
	tr_xmlw_fixed_trim(s, 12.50, 2);
	CHECK_STR(s, "12.5");
	tr_xmlw_fixed_trim(s, 30.001, 2);
	CHECK_STR(s, "30");
	tr_xmlw_fixed_trim(s, 100, 0);
	CHECK_STR(s, "100");
	tr_xmlw_fixed(s, NAN, 2);
	CHECK_STR(s, "nan");
	tr_xmlw_fixed(s, 1e300, 4);	/* clamped, not overflowed */
	CHECK(strlen(s) > 0 && strchr(s, '.') == NULL);
}

void
xmlw_printf_directives(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_xmlw w;

	tr_xmlw_init(&w, &err);
	tr_xmlw_printf(&w, "<a n=\"%d\" z=\"%zu\" x=\"%.2f\">%s 100%%</a>",
	    -3, (size_t)42, 2.0 / 3, "<b/>");
	tr_xmlw_text(&w, "&", 0);
	CHECK_INT(w.rc, 0);
	CHECK_STR((char *)w.buf.data, "<a n=\"-3\" z=\"42\" x=\"0.67\"><b/> "
	    "100%</a>&amp;");
	tr_xmlw_release(&w);
}

void
svg_ramp_is_ordered(void)
{
	double prev = -1, y;
	struct tr_svg_rgb c;
	int i;

	/* relative luminance (sRGB, Rec. 709 weights) rises with t */
	for (i = 0; i <= 64; i++) {
		double lin[3];
		unsigned char ch[3];
		int k;

		c = tr_svg_ramp(i / 64.0);
		ch[0] = c.r;
		ch[1] = c.g;
		ch[2] = c.b;
		for (k = 0; k < 3; k++) {
			double v = ch[k] / 255.0;

			lin[k] = v <= 0.04045 ? v / 12.92 :
			    pow((v + 0.055) / 1.055, 2.4);
		}
		y = 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2];
		if (!(y > prev))
			test_fail(__FILE__, __LINE__, "luminance falls at t %g",
			    i / 64.0);
		prev = y;
	}
	c = tr_svg_ramp(-1);
	CHECK(c.r == tr_svg_ramp(0).r && c.g == tr_svg_ramp(0).g);
	c = tr_svg_ramp(NAN);
	CHECK(c.b == tr_svg_ramp(0).b);
	c = tr_svg_ramp(2);
	CHECK(c.r == tr_svg_ramp(1).r && c.b == tr_svg_ramp(1).b);
}

void
svg_nice_axis_steps(void)
{
	struct tr_svg_axis a;

	tr_svg_nice_axis(0, 0.2628, 6, &a);
	CHECK_NEAR(a.step, 0.05, 1e-12);
	CHECK_NEAR(a.hi, 0.3, 1e-12);
	CHECK_INT(a.decimals, 2);
	tr_svg_nice_axis(0, 0.08, 6, &a);
	CHECK_NEAR(a.step, 0.02, 1e-12);
	CHECK_NEAR(a.hi, 0.08, 1e-12);
	tr_svg_nice_axis(0, 0.15, 6, &a);
	CHECK_NEAR(a.step, 0.025, 1e-12);
	CHECK_INT(a.decimals, 3);
	tr_svg_nice_axis(0, 0, 6, &a);		/* empty: 0..1 */
	CHECK_NEAR(a.hi, 1, 1e-12);
}
