/* test_scene.c - the reference-room export (export/scene.c).
 *
 * The scene is exported for the committed example and read back with a
 * small primitive parser of this file's own (radiance-materials.md 0):
 * argument counts per primitive type, every modifier defined before use,
 * every referenced file (xform'ed .rad, transdata .dat and .cal, BSDF
 * .xml) present in the same export, polygons planar, the room closed by
 * the product pane with inward normals, the sensors inside, and the sun
 * against a solar position computed here independently (Cooper's
 * declination; the hand value at solar noon on the equinox at 45.32 N is
 * 90 - 45.32 = 44.68 degrees). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/model.h"
#include "export/export.h"
#include "ingest/ingest.h"
#include "qa/qa.h"
#include "tests/unit/test.h"

/* Prototypes, also when tests/unit/list.h does not list these yet. */
#define T(name) void name(void);
#include "tests/unit/list_scene.h"
#undef T

#define PI	3.14159265358979323846
#define D2R	(PI / 180.0)
#define W_M	2.85
#define D_M	4.5
#define H_M	2.96
#define BASE	"lumen-sandwich-70-v1-scene"

static const char *const models[] = { "trans-normal", "trans-diffuse",
	"transdata", "bsdf"
};

/* --- the example, exported ------------------------------------------- */

struct ex {
	struct tr_submission	*sub;
	struct tr_qa_run	 run;
	struct tr_export_ctx	 ctx;
	struct tr_export_out	*out;
	int			 rc;
	size_t			 saved_sets;
};

static int
ex_load(struct ex *e, int no_gonio)
{
	struct tr_err err = TR_ERR_INIT;
	char path[1024];
	const struct tr_export_format *f;

	memset(e, 0, sizeof(*e));
	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &e->sub, &err), 0);
	if (e->sub == NULL)
		return -1;
	CHECK_INT(tr_qa_run_checks(e->sub, NULL, &e->run, &err), 0);
	e->saved_sets = e->sub->n_sets;
	if (no_gonio)
		e->sub->n_sets = 0;	/* no BTDF: no bsdf-xml */
	e->ctx.sub = e->sub;
	e->ctx.slug = "lumen-sandwich-70";
	e->ctx.version = 1;
	e->ctx.status = "submitted";
	e->ctx.created_at = "2026-01-01T00:00:00Z";
	e->ctx.qa = &e->run;
	f = tr_export_format_find("scene");
	CHECK(f != NULL);
	if (f == NULL || (e->out = malloc(sizeof(*e->out))) == NULL)
		return -1;
	e->rc = tr_export_run(f, &e->ctx, e->out, &err);
	if (e->rc < 0)
		fprintf(stderr, "  scene: %s\n", err.msg);
	CHECK_INT(e->rc, 0);
	return e->rc;
}

static void
ex_release(struct ex *e)
{
	if (e->out != NULL)
		tr_export_out_release(e->out);
	free(e->out);
	if (e->sub != NULL)
		e->sub->n_sets = e->saved_sets;
	tr_qa_run_release(&e->run);
	tr_submission_free(e->sub);
}

static const struct tr_export_file *
file_of(const struct ex *e, const char *name)
{
	size_t i;

	for (i = 0; e->out != NULL && i < e->out->n; i++)
		if (strcmp(e->out->file[i].name, name) == 0)
			return &e->out->file[i];
	return NULL;
}

static const char *
text_of(const struct ex *e, const char *name)
{
	const struct tr_export_file *f = file_of(e, name);

	return f != NULL && f->data.data != NULL ? (const char *)f->data.data :
	    NULL;
}

/* --- a primitive parser ---------------------------------------------- */

#define MAXS	8
#define MAXR	64
#define MAXPRIM	64

struct prim {
	char	mod[80], type[16], id[80];
	int	ns, ni, nr;
	char	s[MAXS][160];
	double	r[MAXR];
};

struct scan {
	const struct ex	*e;
	struct prim	 p[MAXPRIM];
	size_t		 n;
	char		 defined[MAXPRIM][80];
	size_t		 ndef;
	int		 depth;
};

static const char *
skip(const char *t)
{
	for (;;) {
		while (*t == ' ' || *t == '\t' || *t == '\n' || *t == '\r')
			t++;
		if (*t != '#')
			return t;
		while (*t != '\0' && *t != '\n')
			t++;
	}
}

/* The next token into buf; NULL at the end. */
static const char *
token(const char *t, char *buf, size_t len)
{
	size_t n = 0;

	t = skip(t);
	if (*t == '\0')
		return NULL;
	while (*t != '\0' && *t != ' ' && *t != '\t' && *t != '\n' &&
	    *t != '\r') {
		if (n + 1 < len)
			buf[n++] = *t;
		t++;
	}
	buf[n] = '\0';
	return t;
}

static int
count(const char *tok)
{
	char *end;
	long v = strtol(tok, &end, 10);

	return *end == '\0' && v >= 0 && v < 100000 ? (int)v : -1;
}

static int
is_defined(const struct scan *sc, const char *name)
{
	size_t i;

	if (strcmp(name, "void") == 0)
		return 1;
	for (i = 0; i < sc->ndef; i++)
		if (strcmp(sc->defined[i], name) == 0)
			return 1;
	return 0;
}

/* Arguments expected per type: 1 when p's counts fit. */
static int
counts_ok(const struct prim *p)
{
	if (strcmp(p->type, "plastic") == 0)
		return p->ns == 0 && p->ni == 0 && p->nr == 5;
	if (strcmp(p->type, "trans") == 0)
		return p->ns == 0 && p->ni == 0 && p->nr == 7;
	if (strcmp(p->type, "transdata") == 0)
		return p->ns >= 4 && p->ni == 0 && p->nr >= 6;
	if (strcmp(p->type, "BSDF") == 0)
		return p->ns >= 6 && p->ni == 0 && (p->nr == 0 || p->nr == 3 ||
		    p->nr == 6 || p->nr == 9);
	if (strcmp(p->type, "light") == 0)
		return p->ns == 0 && p->ni == 0 && p->nr == 3;
	if (strcmp(p->type, "glow") == 0 || strcmp(p->type, "source") == 0)
		return p->ns == 0 && p->ni == 0 && p->nr == 4;
	if (strcmp(p->type, "polygon") == 0)
		return p->ns == 0 && p->ni == 0 && p->nr >= 9 && p->nr % 3 ==
		    0;
	return 0;
}

static int
is_surface(const char *type)
{
	return strcmp(type, "polygon") == 0 || strcmp(type, "source") == 0;
}

/* Parse one primitive from t into p; returns the rest or NULL. */
static const char *
parse_prim(const char *t, struct prim *p, const char *name)
{
	char tok[200];
	int k;

	memset(p, 0, sizeof(*p));
	if ((t = token(t, p->mod, sizeof(p->mod))) == NULL)
		return NULL;
	if ((t = token(t, p->type, sizeof(p->type))) == NULL ||
	    (t = token(t, p->id, sizeof(p->id))) == NULL ||
	    (t = token(t, tok, sizeof(tok))) == NULL ||
	    (p->ns = count(tok)) < 0 || p->ns > MAXS)
		goto bad;
	for (k = 0; k < p->ns; k++)
		if ((t = token(t, p->s[k], sizeof(p->s[k]))) == NULL)
			goto bad;
	if ((t = token(t, tok, sizeof(tok))) == NULL ||
	    (p->ni = count(tok)) != 0)
		goto bad;
	if ((t = token(t, tok, sizeof(tok))) == NULL ||
	    (p->nr = count(tok)) < 0 || p->nr > MAXR)
		goto bad;
	for (k = 0; k < p->nr; k++) {
		char *end;

		if ((t = token(t, tok, sizeof(tok))) == NULL)
			goto bad;
		p->r[k] = strtod(tok, &end);
		if (*end != '\0' || !isfinite(p->r[k]))
			goto bad;
	}
	return t;
bad:
	test_fail(__FILE__, __LINE__, "%s: malformed primitive '%s %s %s'",
	    name, p->mod, p->type, p->id);
	return NULL;
}

/* Parse a scene file: commands (!xform FILE) are followed into files of
 * the same export; every primitive checked as it comes. */
static int
scan_file(struct scan *sc, const char *name)
{
	const char *t = text_of(sc->e, name);
	struct prim p;

	if (t == NULL) {
		test_fail(__FILE__, __LINE__, "'%s' is referenced but not in "
		    "the export", name);
		return -1;
	}
	if (++sc->depth > 4)
		return -1;
	for (;;) {
		t = skip(t);
		if (*t == '\0')
			break;
		if (*t == '!') {
			char cmd[64], arg[200];
			const char *eol = strchr(t, '\n');

			t = token(t + 1, cmd, sizeof(cmd));
			CHECK_STR(cmd, "xform");
			t = token(t, arg, sizeof(arg));
			CHECK(t != NULL && (eol == NULL || t <= eol));
			if (t == NULL || scan_file(sc, arg) < 0)
				return -1;
			continue;
		}
		if ((t = parse_prim(t, &p, name)) == NULL)
			return -1;
		if (!counts_ok(&p))
			test_fail(__FILE__, __LINE__, "%s: '%s %s' has %d %d %d "
			    "arguments", name, p.type, p.id, p.ns, p.ni, p.nr);
		if (!is_defined(sc, p.mod))
			test_fail(__FILE__, __LINE__, "%s: modifier '%s' of "
			    "'%s' is not defined before", name, p.mod, p.id);
		if (!is_surface(p.type) && sc->ndef < MAXPRIM)
			snprintf(sc->defined[sc->ndef++], 80, "%s", p.id);
		if (strcmp(p.type, "transdata") == 0) {
			CHECK(file_of(sc->e, p.s[1]) != NULL);
			CHECK(file_of(sc->e, p.s[2]) != NULL);
		}
		if (strcmp(p.type, "BSDF") == 0) {
			CHECK(file_of(sc->e, p.s[1]) != NULL);
			CHECK(strcmp(p.s[5], ".") == 0 ||
			    file_of(sc->e, p.s[5]) != NULL);
		}
		if (sc->n < MAXPRIM)
			sc->p[sc->n++] = p;
	}
	sc->depth--;
	return 0;
}

/* The scene of one model, in oconv's order. */
static int
scan_model(struct scan *sc, const struct ex *e, const char *model)
{
	char name[200];

	memset(sc, 0, sizeof(*sc));
	sc->e = e;
	snprintf(name, sizeof(name), BASE "-product-%s.rad", model);
	if (scan_file(sc, BASE "-sky.rad") < 0 ||
	    scan_file(sc, BASE "-room.rad") < 0 ||
	    scan_file(sc, name) < 0)
		return -1;
	return 0;
}

/* --- geometry ------------------------------------------------------- */

static void
sub3(const double *a, const double *b, double *o)
{
	o[0] = a[0] - b[0];
	o[1] = a[1] - b[1];
	o[2] = a[2] - b[2];
}

static void
cross3(const double *a, const double *b, double *o)
{
	o[0] = a[1] * b[2] - a[2] * b[1];
	o[1] = a[2] * b[0] - a[0] * b[2];
	o[2] = a[0] * b[1] - a[1] * b[0];
}

static int
same3(const double *a, const double *b)
{
	return fabs(a[0] - b[0]) < 1e-9 && fabs(a[1] - b[1]) < 1e-9 &&
	    fabs(a[2] - b[2]) < 1e-9;
}

/* Area vector (half the sum of cross products) of polygon p. */
static void
area3(const struct prim *p, double *a)
{
	int n = p->nr / 3, i;

	a[0] = a[1] = a[2] = 0;
	for (i = 0; i < n; i++) {
		double c[3];

		cross3(&p->r[3 * i], &p->r[3 * ((i + 1) % n)], c);
		a[0] += c[0] / 2;
		a[1] += c[1] / 2;
		a[2] += c[2] / 2;
	}
}

/* --- tests ----------------------------------------------------------- */

void
scene_files_complete(void)
{
	struct ex e;
	struct scan sc;
	size_t i, k;
	char name[200];

	if (ex_load(&e, 0) < 0)
		goto done;
	CHECK(file_of(&e, BASE "-room.rad") != NULL);
	CHECK(file_of(&e, BASE "-sky.rad") != NULL);
	CHECK(file_of(&e, BASE "-sensors.pts") != NULL);
	CHECK(file_of(&e, BASE "-run.sh") != NULL);
	CHECK(file_of(&e, BASE ".xml") != NULL);
	CHECK(file_of(&e, BASE "-transdata.cal") != NULL);
	for (k = 0; k < 4; k++) {
		snprintf(name, sizeof(name), BASE "-product-%s.rad",
		    models[k]);
		CHECK(file_of(&e, name) != NULL);
		CHECK_INT(scan_model(&sc, &e, models[k]), 0);
		/* The product pane is the last primitive, on the slug. */
		CHECK(sc.n > 0 && strcmp(sc.p[sc.n - 1].id, "facade_pane") ==
		    0 && strcmp(sc.p[sc.n - 1].mod, "lumen-sandwich-70") == 0);
	}
	/* Every file names itself; the scene's own as scene/1. */
	for (i = 0; i < e.out->n; i++) {
		const char *t = (const char *)e.out->file[i].data.data;
		const char *nm = e.out->file[i].name;

		CHECK(strncmp(nm, BASE, strlen(BASE)) == 0);
		if (strstr(nm, ".xml") != NULL)
			continue;
		CHECK_CONTAINS(t, "product: lumen-sandwich-70@1 (submitted)");
		if (strstr(nm, "-room.") || strstr(nm, "-sky.") ||
		    strstr(nm, "-sensors.") || strstr(nm, "-product-") ||
		    strstr(nm, "-run.sh"))
			CHECK_CONTAINS(t, "export: scene/1");
		/* No file mentions an export name outside the scene. */
		CHECK(strstr(t, "lumen-sandwich-70-v1-trans") == NULL);
		CHECK(strstr(t, "lumen-sandwich-70-v1.xml") == NULL);
	}
	/* The BSDF: up vector +z, thickness 0, XML of the export. */
	CHECK_CONTAINS(text_of(&e, BASE "-product-bsdf.rad"),
	    "void BSDF lumen-sandwich-70\n6 0 " BASE ".xml 0 0 1 .\n0\n0\n");
	/* run.sh runs every model and refuses to run without Radiance. */
	CHECK_CONTAINS(text_of(&e, BASE "-run.sh"),
	    "models='trans-normal trans-diffuse transdata bsdf'");
	CHECK_CONTAINS(text_of(&e, BASE "-run.sh"), "is not installed");
	CHECK_CONTAINS(text_of(&e, BASE "-sky.rad"), "!gensky 3 21 +12 -a "
	    "45.32 -o 75.67 -m 75");
done:
	ex_release(&e);
}

void
scene_room_closed(void)
{
	struct ex e;
	struct scan sc;
	size_t k, i, j;

	if (ex_load(&e, 0) < 0)
		goto done;
	for (k = 0; k < 4; k++) {
		const struct prim *poly[16];
		size_t np = 0, nedge = 0;
		double vol = 0;

		if (scan_model(&sc, &e, models[k]) < 0)
			continue;
		for (i = 0; i < sc.n && np < 16; i++)
			if (strcmp(sc.p[i].type, "polygon") == 0)
				poly[np++] = &sc.p[i];
		CHECK_INT(np, 6);
		for (i = 0; i < np; i++) {
			const struct prim *p = poly[i];
			int n = p->nr / 3, v;
			double a[3], u[3], d[3], len, c[3] = { 0, 0, 0 };

			/* Planar: every vertex on the plane of the area
			 * vector through the first. */
			area3(p, a);
			len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
			CHECK(len > 1e-6);
			for (v = 0; v < n; v++) {
				sub3(&p->r[3 * v], &p->r[0], d);
				CHECK(fabs(d[0] * a[0] + d[1] * a[1] + d[2] *
				    a[2]) / len < 1e-9);
				c[0] += p->r[3 * v] / n;
				c[1] += p->r[3 * v + 1] / n;
				c[2] += p->r[3 * v + 2] / n;
			}
			/* Inward: the normal points toward the room's
			 * centre. */
			u[0] = W_M / 2 - c[0];
			u[1] = D_M / 2 - c[1];
			u[2] = H_M / 2 - c[2];
			CHECK(u[0] * a[0] + u[1] * a[1] + u[2] * a[2] > 0);
			vol += (c[0] * a[0] + c[1] * a[1] + c[2] * a[2]) / 3;
			/* Each directed edge once, its reverse once. */
			for (v = 0; v < n; v++) {
				const double *p0 = &p->r[3 * v];
				const double *p1 = &p->r[3 * ((v + 1) % n)];
				int fwd = 0, rev = 0;

				nedge++;
				for (j = 0; j < np; j++) {
					const struct prim *q = poly[j];
					int m = q->nr / 3, z;

					for (z = 0; z < m; z++) {
						const double *q0 = &q->r[3 * z];
						const double *q1 = &q->r[3 *
						    ((z + 1) % m)];

						fwd += same3(p0, q0) &&
						    same3(p1, q1);
						rev += same3(p0, q1) &&
						    same3(p1, q0);
					}
				}
				if (fwd != 1 || rev != 1)
					test_fail(__FILE__, __LINE__, "%s: an "
					    "edge of '%s' is shared %d+%d "
					    "times", models[k], p->id, fwd,
					    rev);
			}
		}
		CHECK_INT(nedge, 24);
		/* Inward normals: the divergence theorem gives -volume. */
		CHECK_NEAR(vol, -W_M * D_M * H_M, 1e-9);
		/* The pane covers the whole facade, y = 0. */
		for (i = 0; i < np; i++) {
			double a[3];

			if (strcmp(poly[i]->id, "facade_pane") != 0)
				continue;
			area3(poly[i], a);
			CHECK_NEAR(a[1], W_M * H_M, 1e-9);
			for (j = 0; j < (size_t)poly[i]->nr / 3; j++)
				CHECK_NEAR(poly[i]->r[3 * j + 1], 0, 0);
		}
	}
done:
	ex_release(&e);
}

void
scene_sun_position(void)
{
	struct ex e;
	struct scan sc;
	size_t i;
	int found = 0;

	if (ex_load(&e, 0) < 0)
		goto done;
	memset(&sc, 0, sizeof(sc));
	sc.e = &e;
	CHECK_INT(scan_file(&sc, BASE "-sky.rad"), 0);
	for (i = 0; i < sc.n; i++) {
		const double *d = sc.p[i].r;
		double alt, decl, hz, az_from_facade, len;

		if (strcmp(sc.p[i].id, "sun") != 0)
			continue;
		found = 1;
		CHECK_STR(sc.p[i].mod, "solar");
		len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
		CHECK_NEAR(len, 1, 1e-5);
		alt = asin(d[2] / len) / D2R;
		/* Cooper (1969): decl = 23.45 sin(360 (284 + n) / 365),
		 * n = 80 for 21 March; solar noon: alt = 90 - lat + decl. */
		decl = 23.45 * sin(360.0 * (284 + 80) / 365 * D2R);
		CHECK_NEAR(alt, 90 - 45.32 + decl, 0.5);
		CHECK_NEAR(alt, 44.68, 0.5);		/* by hand */
		/* Due south at noon: 25.2 degrees west of the facade's
		 * outward normal (0, -1, 0), i.e. on the -x side. */
		hz = sqrt(d[0] * d[0] + d[1] * d[1]);
		az_from_facade = atan2(-d[0] / hz, -d[1] / hz) / D2R;
		CHECK_NEAR(az_from_facade, 25.2, 0.05);
		CHECK_NEAR(sc.p[i].r[3], 0.533, 1e-9);
	}
	CHECK(found);
done:
	ex_release(&e);
}

void
scene_sensors_inside(void)
{
	struct ex e;
	const char *t;
	char line[256];
	double v[6];
	int n = 0, inside = 0;

	if (ex_load(&e, 0) < 0 || (t = text_of(&e, BASE "-sensors.pts")) ==
	    NULL)
		goto done;
	while (*t != '\0') {
		size_t l = strcspn(t, "\n");
		char *p, *end;
		int k;

		snprintf(line, sizeof(line), "%.*s", (int)l, t);
		t += l + (t[l] == '\n');
		if (line[0] == '#' || line[0] == '\0')
			continue;
		for (k = 0, p = line; k < 6; k++, p = end) {
			v[k] = strtod(p, &end);
			CHECK(end != p);
		}
		CHECK(*skip(end) == '\0');
		n++;
		CHECK_NEAR(v[0], W_M / 2, 1e-9);	/* centre axis */
		if (v[1] > 0) {
			inside++;
			CHECK(v[1] < D_M && v[2] > 0 && v[2] < H_M);
			CHECK(v[5] == 1 ? fabs(v[2] - 0.85) < 1e-9 :
			    v[5] == -1 && H_M - v[2] < 0.05);
		} else {
			/* The facade reference, outside, facing out. */
			CHECK(v[1] > -0.1 && v[4] == -1);
		}
	}
	CHECK_INT(n, 6);
	CHECK_INT(inside, 5);
done:
	ex_release(&e);
}

void
scene_repeatable(void)
{
	struct ex a, b;
	size_t i;

	if (ex_load(&a, 0) == 0 && ex_load(&b, 0) == 0) {
		CHECK_INT(a.out->n, b.out->n);
		for (i = 0; i < a.out->n && i < b.out->n; i++)
			CHECK(a.out->file[i].data.len ==
			    b.out->file[i].data.len &&
			    memcmp(a.out->file[i].data.data,
			    b.out->file[i].data.data,
			    a.out->file[i].data.len) == 0);
		ex_release(&b);
	}
	ex_release(&a);
}

void
scene_without_btdf(void)
{
	struct ex e;
	struct scan sc;

	if (ex_load(&e, 1) < 0)
		goto done;
	CHECK(file_of(&e, BASE "-product-bsdf.rad") == NULL);
	CHECK(file_of(&e, BASE ".xml") == NULL);
	CHECK_CONTAINS(text_of(&e, BASE "-run.sh"),
	    "models='trans-normal trans-diffuse transdata'");
	CHECK_CONTAINS(text_of(&e, BASE "-run.sh"), "model 'bsdf' is not in "
	    "this scene");
	CHECK_INT(scan_model(&sc, &e, "transdata"), 0);
done:
	ex_release(&e);
}
