/* test_rad.c - the Radiance material exports (export/rad.c).
 *
 * Expected numbers come from radiance-materials.md and Reinhart &
 * Andersen (2006), never from the code under test.  The written files
 * are read back with parsers of this file's own: a scene-file tokenizer,
 * a data-file reader and a small evaluator of the function language, so
 * that the transdata proof recomputes what Radiance transmits from the
 * text alone (radiance-materials.md 3.1, 3.2, 6, 7). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/model.h"
#include "export/export.h"
#include "export/rad.h"
#include "num/curve.h"
#include "qa/qa.h"
#include "tests/unit/test.h"

/* Prototypes, also when tests/unit/list.h does not list these yet. */
#define T(name) void name(void);
#include "tests/unit/list_rad.h"
#undef T

#define PI	3.14159265358979323846
#define D2R	(PI / 180.0)

#ifdef TR_RAD_TEST_VERBOSE
#define NOTE(...)	fprintf(stderr, __VA_ARGS__)
#else
#define NOTE(...)	((void)0)
#endif

/* Truncating to 6 decimals changes a transmittance by less than this. */
#define TOL_WRITTEN	1e-5

/* --- fixtures ------------------------------------------------------------ */

/* The example's sphere curve, 0..75 degrees in 5 degree steps. */
static const double ex_theta[16] = {
	0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75
};
static const double ex_value[16] = {
	0.240, 0.238, 0.235, 0.229, 0.222, 0.213, 0.203, 0.192, 0.180, 0.167,
	0.154, 0.140, 0.127, 0.114, 0.101, 0.085
};

/* A hand-made version and QA run: everything a writer reads. */
struct fix {
	struct tr_submission sub;
	struct tr_qa_run run;
	struct tr_export_ctx ctx;
	double	th[32], v[32];
	char	pname[32], mname[32], mslug[32];
};

static void
fix_init(struct fix *f, double rd, double rs, double t0, double tdd,
    const double *th, const double *v, size_t n)
{
	struct tr_qa_derived *d = &f->run.derived;

	memset(f, 0, sizeof(*f));
	tr_submission_init(&f->sub);
	snprintf(f->pname, sizeof(f->pname), "Test Panel");
	snprintf(f->mname, sizeof(f->mname), "Test Maker");
	snprintf(f->mslug, sizeof(f->mslug), "test-maker");
	f->sub.product_name = f->pname;
	f->sub.manufacturer_name = f->mname;
	f->sub.manufacturer_slug = f->mslug;
	memset(f->sub.content_sha256, 'a', 64);
	tr_qa_profile_init(&f->run.profile);
	f->run.n_results = TR_QA_N_RULES;
	f->run.results[TR_QA_IDEAL_DIFFUSER].verdict = TR_QA_PASS;
	d->side = TR_SIDE_FRONT;
	d->rd.value = rd;
	d->rd.source = isfinite(rd) ? TR_QA_SRC_DECLARED : TR_QA_SRC_NONE;
	d->rs.value = rs;
	d->rs.source = isfinite(rs) ? TR_QA_SRC_DECLARED : TR_QA_SRC_NONE;
	d->t0.value = t0;
	d->t0.source = isfinite(t0) ? TR_QA_SRC_SPHERE : TR_QA_SRC_NONE;
	d->tdd.value = tdd;
	d->tdd.source = isfinite(tdd) ? TR_QA_SRC_SPHERE : TR_QA_SRC_NONE;
	if (n > 0) {
		memcpy(f->th, th, n * sizeof(double));
		memcpy(f->v, v, n * sizeof(double));
		d->tdh_sphere.n = n;
		d->tdh_sphere.theta_deg = f->th;
		d->tdh_sphere.value = f->v;
	}
	f->ctx.sub = &f->sub;
	f->ctx.slug = "test-panel";
	f->ctx.version = 3;
	f->ctx.status = "submitted";
	f->ctx.created_at = "2024-01-15T10:00:00Z";
	f->ctx.qa = &f->run;
}

/* The paper's panel: Rd 0.21, Rs 0.08, the example curve. */
static void
fix_paper(struct fix *f, double t0, double tdd)
{
	fix_init(f, 0.21, 0.08, t0, tdd, ex_theta, ex_value, 16);
}

/* Run format on f with flags into *out (0 or the error code). */
static int
run_fmt(struct fix *f, const char *format, int flags,
    struct tr_export_out *out, struct tr_err *err)
{
	const struct tr_export_format *fmt = tr_export_format_find(format);

	CHECK(fmt != NULL);
	if (fmt == NULL)
		return -1;
	f->ctx.flags = flags;
	return tr_export_run(fmt, &f->ctx, out, err);
}

static const struct tr_export_file *
file_named(const struct tr_export_out *out, const char *suffix)
{
	size_t i, n = strlen(suffix), m;

	for (i = 0; i < out->n; i++) {
		m = strlen(out->file[i].name);
		if (m >= n && strcmp(out->file[i].name + m - n, suffix) == 0)
			return &out->file[i];
	}
	return NULL;
}

static const char *
text_of(const struct tr_export_file *f)
{
	return f != NULL && f->data.data != NULL ? (const char *)f->data.data
	    : "";
}

/* --- a scene-file reader (radiance-materials.md 0) ----------------------- */

#define MAX_TOK		64
#define TOK_LEN		200

struct prim {
	char	mod[TOK_LEN], type[TOK_LEN], id[TOK_LEN];
	int	ns, ni, nr;
	char	s[8][TOK_LEN];
	double	r[16];
	char	rtext[16][TOK_LEN];	/* the reals as written */
};

/* Next whitespace-separated token after skipping '#' comments. */
static const char *
next_tok(const char *p, char *tok, size_t len)
{
	size_t n = 0;

	for (;;) {
		while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
			p++;
		if (*p != '#')
			break;
		while (*p != '\0' && *p != '\n')
			p++;
	}
	while (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\n' &&
	    *p != '\r' && *p != '#') {
		if (n + 1 < len)
			tok[n++] = *p;
		p++;
	}
	tok[n] = '\0';
	return p;
}

static int
tok_num(const char *tok, double *v)
{
	char *end;

	if (tok[0] == '\0')
		return -1;
	*v = strtod(tok, &end);
	return *end == '\0' && isfinite(*v) ? 0 : -1;
}

/* Parse the one primitive of text; 0 or -1. */
static int
parse_prim(const char *text, struct prim *m)
{
	char tok[TOK_LEN];
	const char *p = text;
	double x;
	int i;

	memset(m, 0, sizeof(*m));
	p = next_tok(p, m->mod, sizeof(m->mod));
	p = next_tok(p, m->type, sizeof(m->type));
	p = next_tok(p, m->id, sizeof(m->id));
	p = next_tok(p, tok, sizeof(tok));
	if (tok_num(tok, &x) < 0 || x < 0 || x > 8)
		return -1;
	m->ns = (int)x;
	for (i = 0; i < m->ns; i++)
		p = next_tok(p, m->s[i], sizeof(m->s[i]));
	p = next_tok(p, tok, sizeof(tok));
	if (tok_num(tok, &x) < 0 || x != 0)
		return -1;
	p = next_tok(p, tok, sizeof(tok));
	if (tok_num(tok, &x) < 0 || x < 0 || x > 16)
		return -1;
	m->nr = (int)x;
	for (i = 0; i < m->nr; i++) {
		p = next_tok(p, m->rtext[i], sizeof(m->rtext[i]));
		if (tok_num(m->rtext[i], &m->r[i]) < 0)
			return -1;
	}
	p = next_tok(p, tok, sizeof(tok));
	return tok[0] == '\0' && m->mod[0] != '\0' ? 0 : -1;
}

/* The line of text that starts with prefix, into buf ("" if none). */
static void
line_with(const char *text, const char *prefix, char *buf, size_t len)
{
	const char *p = text, *e;
	size_t n = strlen(prefix);

	buf[0] = '\0';
	while (*p != '\0') {
		e = strchr(p, '\n');
		if (e == NULL)
			e = p + strlen(p);
		if ((size_t)(e - p) >= n && strncmp(p, prefix, n) == 0) {
			snprintf(buf, len, "%.*s", (int)(e - p), p);
			return;
		}
		p = *e ? e + 1 : e;
	}
}

/* True when written text x (e.g. "0.404456") agrees with the paper's
 * value shown (e.g. "0.40446") to the digits shown: x rounded to that
 * many decimals is the value shown. */
static int
agrees(const char *x, const char *shown)
{
	const char *dot = strchr(shown, '.');
	int dec = dot ? (int)strlen(dot + 1) : 0;
	double vx, vs, p = pow(10, dec);

	if (tok_num(x, &vx) < 0 || tok_num(shown, &vs) < 0)
		return 0;
	return fabs(floor(vx * p + 0.5) - floor(vs * p + 0.5)) < 0.5;
}

/* --- what trans renders, written out from radiance-materials.md 1.6 ----- */

static double
fresnel(double c)
{
	return exp(-5.85 * c) - 0.00287989916;
}

/* K = integral_0^1 2 mu (1 - F(mu)) d mu by Simpson's rule. */
static double
k_numeric(void)
{
	int i, n = 2000;
	double h = 1.0 / n, s = 0;

	for (i = 0; i <= n; i++) {
		double mu = i * h, g = 2 * mu * (1 - fresnel(mu));

		s += g * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
	}
	return s * h / 3;
}

/* Rendered T(theta) (theta < 0: uniform sky) of trans reals r[0..6]. */
static double
trans_renders(const double *r, double theta_deg)
{
	double base = r[0] * r[5] * (1 - r[3]);
	double k = k_numeric();

	if (!(r[4] * r[4] <= 1e-6 && r[3] >= 0.018))
		return base;
	if (theta_deg < 0)
		return base * k;
	return base * (1 - fresnel(cos(theta_deg * D2R))) *
	    (r[6] + (1 - r[6]) * k);
}

/* --- a data-file reader (radiance-materials.md 6), one dimension -------- */

struct dat {
	size_t	n;
	double	x[64], v[64];
};

static int
parse_dat(const char *text, struct dat *d)
{
	char tok[TOK_LEN];
	const char *p = text;
	double x, beg, end, m;
	size_t i;

	memset(d, 0, sizeof(*d));
	p = next_tok(p, tok, sizeof(tok));
	if (tok_num(tok, &x) < 0 || x != 1)
		return -1;
	p = next_tok(p, tok, sizeof(tok));
	if (tok_num(tok, &beg) < 0)
		return -1;
	p = next_tok(p, tok, sizeof(tok));
	if (tok_num(tok, &end) < 0)
		return -1;
	p = next_tok(p, tok, sizeof(tok));
	if (tok_num(tok, &m) < 0 || m < 2 || m > 64 || m != floor(m))
		return -1;
	d->n = (size_t)m;
	for (i = 0; i < d->n; i++) {
		if (beg == end) {	/* irregular: the points follow */
			p = next_tok(p, tok, sizeof(tok));
			if (tok_num(tok, &d->x[i]) < 0)
				return -1;
			if (i > 0 && !(d->x[i] > d->x[i - 1]))
				return -1;
		} else
			d->x[i] = beg + (double)i * (end - beg) / (m - 1);
	}
	for (i = 0; i < d->n; i++) {
		p = next_tok(p, tok, sizeof(tok));
		if (tok_num(tok, &d->v[i]) < 0)
			return -1;
	}
	p = next_tok(p, tok, sizeof(tok));
	return tok[0] == '\0' ? 0 : -1;
}

static double
dat_at(const struct dat *d, double x)
{
	size_t k;

	if (x < d->x[0] || x > d->x[d->n - 1])
		return NAN;
	for (k = 0; k + 2 < d->n && x > d->x[k + 1]; k++)
		;
	return d->v[k] + (d->v[k + 1] - d->v[k]) * (x - d->x[k]) /
	    (d->x[k + 1] - d->x[k]);
}

/* --- a function-file evaluator (radiance-materials.md 7) ---------------- */

#define CAL_MAX_DEFS	16
#define CAL_MAX_ARGS	8
#define NAME_LEN	32

struct caldef {
	char		 name[NAME_LEN];
	int		 np;			/* -1: a variable */
	char		 param[CAL_MAX_ARGS][NAME_LEN];
	const char	*body, *end;
};

struct cal {
	char		 text[8192];		/* comments blanked */
	size_t		 n;
	struct caldef	 def[CAL_MAX_DEFS];
};

/* The ray: what Radiance sets while shading. */
struct ray {
	double	N[3];				/* NxP.. = Nx.. */
	double	D[3];				/* Dx.. */
};

struct ev {
	const struct cal *cal;
	const struct ray *ray;
	const struct caldef *fn;		/* parameters of */
	const double	*arg;
	const char	*p, *end;
	int		 bad, depth;
};

static int
is_name_char(int c, int first)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
	    (!first && ((c >= '0' && c <= '9') || c == '.'));
}

static void
skip_ws(struct ev *e)
{
	while (e->p < e->end && (*e->p == ' ' || *e->p == '\t' ||
	    *e->p == '\n' || *e->p == '\r'))
		e->p++;
}

static double	ev_expr(struct ev *e);
static double	ev_call(const struct cal *c, const struct ray *r,
		    const char *name, const double *a, int na, int depth,
		    int *bad);

static double
ev_name(struct ev *e, const char *name)
{
	double a[CAL_MAX_ARGS];
	int na = 0, i;

	skip_ws(e);
	if (e->p < e->end && *e->p == '(') {
		e->p++;
		skip_ws(e);
		if (e->p < e->end && *e->p == ')')
			e->p++;
		else
			for (;;) {
				if (na == CAL_MAX_ARGS) {
					e->bad = 1;
					return NAN;
				}
				a[na++] = ev_expr(e);
				skip_ws(e);
				if (e->p < e->end && *e->p == ',') {
					e->p++;
					continue;
				}
				if (e->p < e->end && *e->p == ')') {
					e->p++;
					break;
				}
				e->bad = 1;
				return NAN;
			}
		return ev_call(e->cal, e->ray, name, a, na, e->depth, &e->bad);
	}
	if (e->fn != NULL)
		for (i = 0; i < e->fn->np; i++)
			if (strcmp(e->fn->param[i], name) == 0)
				return e->arg[i];
	return ev_call(e->cal, e->ray, name, NULL, -1, e->depth, &e->bad);
}

static double
ev_primary(struct ev *e)
{
	char name[NAME_LEN];
	size_t n = 0;
	double v;
	char *endp;

	skip_ws(e);
	if (e->p >= e->end) {
		e->bad = 1;
		return NAN;
	}
	if (*e->p == '(') {
		e->p++;
		v = ev_expr(e);
		skip_ws(e);
		if (e->p < e->end && *e->p == ')')
			e->p++;
		else
			e->bad = 1;
		return v;
	}
	if ((*e->p >= '0' && *e->p <= '9') || *e->p == '.') {
		v = strtod(e->p, &endp);
		if (endp == e->p || endp > e->end)
			e->bad = 1;
		e->p = endp;
		return v;
	}
	if (!is_name_char(*e->p, 1)) {
		e->bad = 1;
		return NAN;
	}
	while (e->p < e->end && is_name_char(*e->p, n == 0) &&
	    n + 1 < sizeof(name))
		name[n++] = *e->p++;
	name[n] = '\0';
	return ev_name(e, name);
}

static double
ev_unary(struct ev *e)
{
	double b;

	skip_ws(e);
	if (e->p < e->end && *e->p == '-') {
		e->p++;
		return -ev_unary(e);
	}
	if (e->p < e->end && *e->p == '+') {
		e->p++;
		return ev_unary(e);
	}
	b = ev_primary(e);
	skip_ws(e);
	if (e->p < e->end && *e->p == '^') {
		e->p++;
		return pow(b, ev_unary(e));
	}
	return b;
}

static double
ev_term(struct ev *e)
{
	double v = ev_unary(e);

	for (;;) {
		skip_ws(e);
		if (e->p < e->end && *e->p == '*') {
			e->p++;
			v *= ev_unary(e);
		} else if (e->p < e->end && *e->p == '/') {
			e->p++;
			v /= ev_unary(e);
		} else
			return v;
	}
}

static double
ev_expr(struct ev *e)
{
	double v = ev_term(e);

	for (;;) {
		skip_ws(e);
		if (e->p < e->end && *e->p == '+') {
			e->p++;
			v += ev_term(e);
		} else if (e->p < e->end && *e->p == '-') {
			e->p++;
			v -= ev_term(e);
		} else
			return v;
	}
}

/* name(a[0..na-1]) or, for na < 0, the variable name: a definition of
 * the file, a ray variable, or what rayinit.cal and calfunc.c give. */
static double
ev_call(const struct cal *c, const struct ray *r, const char *name,
    const double *a, int na, int depth, int *bad)
{
	static const char *const rv[] = {
		"NxP", "NyP", "NzP", "Nx", "Ny", "Nz", "Dx", "Dy", "Dz", NULL
	};
	size_t i;
	int k;

	if (depth > 20) {
		*bad = 1;
		return NAN;
	}
	for (i = 0; i < c->n; i++) {
		const struct caldef *d = &c->def[i];
		struct ev e;
		double v;

		if (strcmp(d->name, name) != 0)
			continue;
		if (na >= 0 && d->np >= 0 && na < d->np) {
			*bad = 1;
			return NAN;
		}
		memset(&e, 0, sizeof(e));
		e.cal = c;
		e.ray = r;
		e.fn = d->np >= 0 ? d : NULL;
		e.arg = a;
		e.p = d->body;
		e.end = d->end;
		e.depth = depth + 1;
		v = ev_expr(&e);
		skip_ws(&e);
		if (e.bad || e.p != e.end)
			*bad = 1;
		return v;
	}
	if (na < 0) {
		for (k = 0; rv[k] != NULL; k++)
			if (strcmp(rv[k], name) == 0)
				return k < 6 ? r->N[k % 3] : r->D[k - 6];
		if (strcmp(name, "PI") == 0)
			return PI;
		if (strcmp(name, "DEGREE") == 0)
			return PI / 180;
	} else if (na == 1) {
		if (strcmp(name, "Acos") == 0)	/* rayinit.cal: bounded */
			return acos(fmax(-1.0, fmin(1.0, a[0])));
		if (strcmp(name, "abs") == 0)
			return fabs(a[0]);
		if (strcmp(name, "cos") == 0)
			return cos(a[0]);
		if (strcmp(name, "sqrt") == 0)
			return sqrt(a[0]);
	} else if (na == 3 && strcmp(name, "if") == 0)
		return a[0] > 0 ? a[1] : a[2];
	*bad = 1;
	return NAN;
}

/* Read the definitions of a .cal text; 0 or -1. */
static int
parse_cal(const char *text, struct cal *c)
{
	size_t n = strlen(text), i;
	char *p, *semi, *q;
	int depth = 0;

	memset(c, 0, sizeof(*c));
	if (n >= sizeof(c->text))
		return -1;
	memcpy(c->text, text, n + 1);
	for (i = 0; i < n; i++) {		/* { comments } nest */
		if (c->text[i] == '{')
			depth++;
		if (depth > 0) {
			if (c->text[i] == '}')
				depth--;
			c->text[i] = ' ';
		} else if (c->text[i] == '}')
			return -1;
	}
	if (depth != 0)
		return -1;
	for (p = c->text; (semi = strchr(p, ';')) != NULL; p = semi + 1) {
		struct caldef *d;
		size_t k = 0;

		while (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r')
			p++;
		if (c->n == CAL_MAX_DEFS)
			return -1;
		d = &c->def[c->n++];
		while (is_name_char(*p, k == 0) && k + 1 < NAME_LEN)
			d->name[k++] = *p++;
		if (k == 0)
			return -1;
		while (*p == ' ')
			p++;
		d->np = -1;
		if (*p == '(') {
			d->np = 0;
			for (p++;;) {
				while (*p == ' ')
					p++;
				if (*p == ')') {
					p++;
					break;
				}
				if (d->np == CAL_MAX_ARGS)
					return -1;
				for (k = 0, q = d->param[d->np];
				    is_name_char(*p, k == 0) && k + 1 <
				    NAME_LEN; k++)
					q[k] = *p++;
				if (k == 0)
					return -1;
				d->np++;
				while (*p == ' ')
					p++;
				if (*p == ',')
					p++;
				else if (*p != ')')
					return -1;
			}
		}
		while (*p == ' ')
			p++;
		if (*p != '=' && *p != ':')
			return -1;
		d->body = p + 1;
		d->end = semi;
	}
	for (; *p != '\0'; p++)
		if (*p != ' ' && *p != '\n' && *p != '\t' && *p != '\r')
			return -1;
	return 0;
}

/* --- the tests ------------------------------------------------------------ */

void
rad_worked_check(void)
{
	struct fix f;
	struct tr_export_out out;
	struct tr_err err = TR_ERR_INIT;
	struct prim m;
	char line[256];
	static const char *const shown[7] = {
		"0.48913", "0.48913", "0.48913", "0.08", "0", "0.5333", "0"
	};
	int i;

	/* radiance-materials.md 1.5: Rd 0.21, Rs 0.08, Td 0.24, Ts 0. */
	fix_paper(&f, 0.24, 0.1621);
	CHECK_INT(run_fmt(&f, "trans-normal", TR_EXPORT_CLASSIC, &out, &err),
	    0);
	CHECK_INT(out.n, 1);
	CHECK_STR(out.file[0].name, "test-panel-v3-trans-normal.rad");
	CHECK_INT(parse_prim(text_of(&out.file[0]), &m), 0);
	CHECK_STR(m.mod, "void");
	CHECK_STR(m.type, "trans");
	CHECK_STR(m.id, "test-panel");
	CHECK_INT(m.ns, 0);
	CHECK_INT(m.nr, 7);
	for (i = 0; i < 7; i++)
		if (!agrees(m.rtext[i], shown[i]))
			test_fail(__FILE__, __LINE__, "A%d = %s, the paper %s",
			    i + 1, m.rtext[i], shown[i]);
	/* The rule: truncated to 6 decimals, trailing zeros dropped. */
	line_with(text_of(&out.file[0]), "7 ", line, sizeof(line));
	CHECK_STR(line, "7 0.48913 0.48913 0.48913 0.08 0 0.533333 0");
	/* The comment states inputs, intermediates and formulas. */
	CHECK_CONTAINS(text_of(&out.file[0]), "#   Rd = 0.21  diffuse "
	    "reflectance (declared)");
	CHECK_CONTAINS(text_of(&out.file[0]), "#   Rs = 0.08");
	CHECK_CONTAINS(text_of(&out.file[0]), "#   Td = T - Ts = 0.24");
	CHECK_CONTAINS(text_of(&out.file[0]), "#   Ts = T x 0 = 0");
	CHECK_CONTAINS(text_of(&out.file[0]), "#      = (0.21 + 0.24 + 0) / "
	    "(1 - 0.08)\n#      = 0.4891304 -> 0.48913");
	CHECK_CONTAINS(text_of(&out.file[0]), "#   A6 = (Td + Ts) / (Rd + Td "
	    "+ Ts) = 0.5333333 -> 0.533333");
	CHECK_CONTAINS(text_of(&out.file[0]), "#   A7 = Ts / (Td + Ts) = 0");
	CHECK_CONTAINS(text_of(&out.file[0]), "#   A5 = roughness = 0\n");
	CHECK_CONTAINS(text_of(&out.file[0]), "#   A4 = Rs = 0.08 -> 0.08");
	/* Inverse check of 1.5 from the written reals. */
	CHECK_NEAR(m.r[0] * (1 - m.r[3]) * (1 - m.r[5]), 0.21, TOL_WRITTEN);
	CHECK_NEAR(m.r[0] * (1 - m.r[3]) * m.r[5], 0.24, TOL_WRITTEN);
	/* The header names the export. */
	CHECK_CONTAINS(text_of(&out.file[0]), "# product: test-panel@3 "
	    "(submitted)\n");
	CHECK_CONTAINS(text_of(&out.file[0]), "# export: trans-normal/1\n");
	CHECK_CONTAINS(text_of(&out.file[0]), "# transreg: ");
	CHECK_CONTAINS(text_of(&out.file[0]), "# content-sha256: aaaa");
	tr_export_out_release(&out);

	/* The default leaves the Fresnel branch by a small roughness. */
	CHECK_INT(run_fmt(&f, "trans-normal", 0, &out, &err), 0);
	line_with(text_of(&out.file[0]), "7 ", line, sizeof(line));
	CHECK_STR(line, "7 0.48913 0.48913 0.48913 0.08 0.01 0.533333 0");
	tr_export_out_release(&out);
}

void
rad_paper_trans16(void)
{
	struct fix f;
	struct tr_export_out out;
	struct tr_err err = TR_ERR_INIT;
	struct prim m;
	static const char *const shown[7] = {
		"0.40446", "0.40446", "0.40446", "0.08", "0", "0.435635", "0"
	};
	int i;

	/* Reinhart & Andersen 2006, 2.2: trans16%, T_dd = 0.1621. */
	fix_paper(&f, 0.24, 0.1621);
	CHECK_INT(run_fmt(&f, "trans-diffuse", TR_EXPORT_CLASSIC, &out, &err),
	    0);
	CHECK_STR(out.file[0].name, "test-panel-v3-trans-diffuse.rad");
	CHECK_INT(parse_prim(text_of(&out.file[0]), &m), 0);
	CHECK_INT(m.nr, 7);
	for (i = 0; i < 7; i++)
		if (!agrees(m.rtext[i], shown[i]))
			test_fail(__FILE__, __LINE__, "A%d = %s, the paper %s",
			    i + 1, m.rtext[i], shown[i]);
	/* 0.1621 / 0.3721 = 0.43563558...: truncated as the paper. */
	CHECK_STR(m.rtext[5], "0.435635");
	CHECK_STR(m.rtext[0], "0.404456");
	CHECK_NEAR(m.r[0] * (1 - m.r[3]) * m.r[5], 0.1621, TOL_WRITTEN);
	tr_export_out_release(&out);
}

/* --- building submissions for a real QA run ----------------------------- */

static void
prov(struct tr_provenance *p)
{
	tr_provenance_init(p);
	p->lab = tr_strdup("Test Lab");
	p->instrument = tr_strdup("test instrument");
	p->method = tr_strdup("synthetic");
	p->operator_name = tr_strdup("T. Est");
	p->measured_on = tr_strdup("2024-01-15");
	p->sample_id = tr_strdup("S1");
	p->sample_size = tr_strdup("300 x 300 mm");
	p->orientation = tr_strdup("front = exterior");
	p->relative_uncertainty = 0.1;
	p->illuminated_diameter_mm = 150;
	p->detector_solid_angle_sr = 0.01;
	p->detection_limit = 0.001;
}

struct btdf {
	double	lambert;		/* tau of the diffuse part */
	double	lobe;			/* height of the through lobe, 1/sr */
	double	sigma_deg, cut_deg;
};

/* Diffuse lambert / pi plus, at normal incidence, a Gaussian lobe around
 * the through direction (the pole of the transmitted hemisphere). */
static double
btdf_at(const struct btdf *b, double thi, double tho)
{
	double v = b->lambert / PI;

	if (thi == 0 && tho <= b->cut_deg)
		v += b->lobe * exp(-tho * tho / (2 * b->sigma_deg *
		    b->sigma_deg));
	return v;
}

/* The lobe's flux: 2 pi integral L exp(-t^2/2s^2) cos t sin t dt. */
static double
lobe_flux(const struct btdf *b)
{
	int i, n = 4000;
	double h = b->cut_deg * D2R / n, s = 0;

	for (i = 0; i < n; i++) {
		double t = (i + 0.5) * h, td = t / D2R;

		s += b->lobe * exp(-td * td / (2 * b->sigma_deg * b->sigma_deg)) *
		    cos(t) * sin(t) * h;
	}
	return 2 * PI * s;
}

/* A submission: one BTDF set (points, rings every dth, 15 degree
 * azimuths) at theta_in 0, 15, ..., 75; a sphere curve 0..90 by 10 with
 * value t; declared Rd and Rs. */
static struct tr_submission *
sub_btdf(const struct btdf *b, double dth, double t, double rd, double rs)
{
	struct tr_submission *s = malloc(sizeof(*s));
	struct tr_err err = TR_ERR_INIT;
	struct tr_gonio_set *g;
	struct tr_sphere_curve *c;
	int k, i, j, nr = (int)lround(90 / dth), np = 24;

	CHECK(s != NULL);
	tr_submission_init(s);
	s->product_slug = tr_strdup("lambert-panel");
	s->product_name = tr_strdup("Lambert {Panel}");
	s->manufacturer_slug = tr_strdup("test-maker");
	s->manufacturer_name = tr_strdup("Test Maker");
	s->diffuse_reflectance = rd;
	s->specular_reflectance = rs;
	s->sets = calloc(1, sizeof(*s->sets));
	s->curves = calloc(1, sizeof(*s->curves));
	CHECK(s->sets != NULL && s->curves != NULL);
	s->n_sets = 1;
	g = &s->sets[0];
	g->kind = TR_KIND_BTDF;
	g->side = TR_SIDE_FRONT;
	g->layout = TR_LAYOUT_POINTS;
	prov(&g->prov);
	g->n_inc = 6;
	g->inc = calloc(6, sizeof(*g->inc));
	CHECK(g->inc != NULL);
	for (k = 0; k < 6; k++) {
		struct tr_incidence *inc = &g->inc[k];
		size_t n = 0;

		CHECK_INT(tr_incidence_alloc(inc, 1 + (size_t)nr * np, 0, &err),
		    0);
		inc->theta_in_deg = 15 * k;
		inc->phi_in_deg = 0;
		for (i = 0; i <= nr; i++)
			for (j = 0; j < (i ? np : 1); j++, n++) {
				inc->theta_deg[n] = i * dth;
				inc->phi_deg[n] = j * 15;
				inc->value[n] = btdf_at(b, inc->theta_in_deg,
				    i * dth);
			}
	}
	s->n_curves = 1;
	c = &s->curves[0];
	c->quantity = TR_Q_TRANSMITTANCE;
	c->side = TR_SIDE_FRONT;
	prov(&c->prov);
	CHECK_INT(tr_sphere_curve_alloc(c, 10, &err), 0);
	for (i = 0; i < 10; i++) {
		c->theta_deg[i] = 10 * i;
		c->value[i] = t;
		c->uncertainty[i] = 0.01;
	}
	tr_submission_hash(s);
	return s;
}

static void
ctx_of(struct tr_export_ctx *ctx, const struct tr_submission *s,
    const struct tr_qa_run *run, int flags)
{
	memset(ctx, 0, sizeof(*ctx));
	ctx->sub = s;
	ctx->slug = "lambert-panel";
	ctx->version = 1;
	ctx->status = "submitted";
	ctx->created_at = "2024-02-01T00:00:00Z";
	ctx->qa = run;
	ctx->flags = flags;
}

/* Parse the material of format's .rad on ctx into *m; 0 or -1. */
static int
export_prim(const struct tr_export_ctx *ctx, const char *format,
    struct prim *m)
{
	struct tr_export_out out;
	struct tr_err err = TR_ERR_INIT;
	int rc;

	rc = tr_export_run(tr_export_format_find(format), ctx, &out, &err);
	CHECK_INT(rc, 0);
	if (rc == 0) {
		NOTE("%s", text_of(file_named(&out, ".rad")));
		rc = parse_prim(text_of(file_named(&out, ".rad")), m);
	}
	tr_export_out_release(&out);
	return rc;
}

void
rad_lambertian(void)
{
	struct btdf b = { 0.2, 0, 1, 0 };
	struct tr_submission *s = sub_btdf(&b, 5, 0.2, 0.3, 0.05);
	struct tr_qa_run run;
	struct tr_export_ctx ctx;
	struct tr_err err = TR_ERR_INIT;
	struct prim m;
	static const char *const fmts[2] = { "trans-normal", "trans-diffuse" };
	int i, flags;

	CHECK_INT(tr_qa_run_checks(s, NULL, &run, &err), 0);
	CHECK_STR(tr_qa_verdict_name(run.results[TR_QA_IDEAL_DIFFUSER].verdict),
	    "pass");
	CHECK_NEAR(run.derived.t0.value, 0.2, 1e-12);
	CHECK_NEAR(run.derived.tdd.value, 0.2, 1e-12);
	for (flags = 0; flags <= TR_EXPORT_CLASSIC; flags += TR_EXPORT_CLASSIC)
		for (i = 0; i < 2; i++) {
			ctx_of(&ctx, s, &run, flags);
			CHECK_INT(export_prim(&ctx, fmts[i], &m), 0);
			CHECK_STR(m.type, "trans");
			CHECK_INT(m.nr, 7);
			/* Td = C (1 - A4) A6 (1 - A7), Ts = C (1 - A4) A6 A7 */
			CHECK_NEAR(m.r[0] * (1 - m.r[3]) * m.r[5] *
			    (1 - m.r[6]), 0.2, TOL_WRITTEN);
			CHECK_NEAR(m.r[6], 0, 0);
			CHECK_NEAR(m.r[0] * (1 - m.r[3]) * (1 - m.r[5]), 0.3,
			    TOL_WRITTEN);
			CHECK_NEAR(m.r[3], 0.05, 0);
			CHECK_NEAR(m.r[4], flags ? 0 : TR_RAD_ROUGHNESS, 0);
		}
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

void
rad_fidelity_model(void)
{
	static const double paper16[7] = {
		0.40446, 0.40446, 0.40446, 0.08, 0, 0.435635, 0
	};
	double rough[7], nominal = 0.40446 * 0.435635 * 0.92;
	struct tr_rad_fidelity fd;
	struct fix f;
	struct tr_err err = TR_ERR_INIT;
	size_t i;

	/* radiance-materials.md 1.6, rtrace on a 10 m pane. */
	CHECK_NEAR(tr_rad_fresnel_k(), 0.94559, 0.000005);
	CHECK_NEAR(tr_rad_fresnel_k(), k_numeric(), 1e-9);
	CHECK_NEAR(tr_rad_fresnel(1), 0, 1e-11);
	CHECK_NEAR(tr_rad_fresnel(cos(60 * D2R)), 0.0508, 0.00005);
	CHECK_NEAR(tr_rad_fresnel(cos(80 * D2R)), 0.359, 0.0005);
	CHECK(tr_rad_trans_fresnel(paper16));
	CHECK_NEAR(tr_rad_trans_rendered(paper16, 0), 0.1533, 0.00005);
	CHECK_NEAR(tr_rad_trans_rendered(paper16, 45), 0.1513, 0.00005);
	CHECK_NEAR(tr_rad_trans_rendered(paper16, 60), 0.1455, 0.00005);
	CHECK_NEAR(tr_rad_trans_rendered(paper16, 75), 0.1200, 0.00005);
	CHECK_NEAR(tr_rad_trans_rendered_sky(paper16), nominal * 0.94559,
	    0.00001);
	memcpy(rough, paper16, sizeof(rough));
	rough[4] = 0.05;
	CHECK(!tr_rad_trans_fresnel(rough));
	for (i = 0; i <= 75; i += 15)
		CHECK_NEAR(tr_rad_trans_rendered(rough, (double)i), 0.1621,
		    0.00002);
	CHECK_NEAR(tr_rad_trans_rendered_sky(rough), 0.1621, 0.00002);
	/* The classic inversion: 5% less at normal, 26% less at 75. */
	CHECK_NEAR(1 - tr_rad_trans_rendered(paper16, 0) / nominal, 0.05,
	    0.005);
	CHECK_NEAR(1 - tr_rad_trans_rendered(paper16, 75) / nominal, 0.26,
	    0.005);
	/* Rs below 0.018: no Fresnel term even at roughness 0. */
	rough[3] = 0.015;
	rough[4] = 0;
	CHECK(!tr_rad_trans_fresnel(rough));

	/* The same through tr_rad_fidelity on the worked check. */
	fix_paper(&f, 0.24, 0.1621);
	CHECK_INT(tr_rad_fidelity(&f.ctx, TR_EXPORT_CLASSIC, "trans-normal",
	    &fd, &err), 0);
	CHECK_STR(fd.method, "classic");
	CHECK_STR(fd.material, "trans");
	CHECK_STR(fd.curve_source, "sphere");
	CHECK(fd.fresnel);
	CHECK_INT(fd.n_reals, 7);
	CHECK_INT(fd.n, 16);
	CHECK_NEAR(fd.row[0].vs_target, -0.054, 0.001);
	CHECK_NEAR(fd.row[15].theta_deg, 75, 0);
	CHECK_NEAR(fd.row[15].vs_target, -0.26, 0.001);
	CHECK_NEAR(fd.row[15].measured, 0.085, 0);
	CHECK_NEAR(fd.row[15].deviation, fd.row[15].rendered / 0.085 - 1,
	    1e-12);
	CHECK_NEAR(fd.sky_measured, 0.1621, 0);
	CHECK_NEAR(fd.sky_rendered, 0.24 * k_numeric(), TOL_WRITTEN);
	tr_rad_fidelity_release(&fd);
	/* Unknown formats are a usage error. */
	CHECK_INT(tr_rad_fidelity(&f.ctx, 0, "bsdf-xml", &fd, &err),
	    TR_EUSAGE);
	tr_rad_fidelity_release(&fd);
}

/* Every angle of the fidelity table in the header is the model's. */
static void
check_table(const char *text, const struct tr_rad_fidelity *fd)
{
	char want[128], got[128], pre[32];
	size_t i;

	for (i = 0; i < fd->n; i++) {
		snprintf(pre, sizeof(pre), "#  %6g  ", fd->row[i].theta_deg);
		line_with(text, pre, got, sizeof(got));
		snprintf(want, sizeof(want), "%s%8.4f  %8.4f  %8.4f", pre,
		    fd->row[i].measured, fd->row[i].target,
		    fd->row[i].rendered);
		CHECK(strncmp(got, want, strlen(want)) == 0);
		if (strncmp(got, want, strlen(want)) != 0)
			fprintf(stderr, "  got '%s', want '%s...'\n", got, want);
	}
	line_with(text, "#     sky  ", got, sizeof(got));
	CHECK(got[0] != '\0');
}

void
rad_compensated_default(void)
{
	struct fix f;
	struct tr_export_ctx ctx;
	struct tr_export_out out;
	struct tr_err err = TR_ERR_INIT;
	struct tr_rad_fidelity fd;
	struct prim m;
	struct btdf b = { 0.15, 5, 3, 10 };
	struct tr_submission *s;
	struct tr_qa_run run;
	double share;
	size_t i;

	/* Ts = 0: roughness; rendered from the parsed reals, with the
	 * model written out in this file, is the target at every angle
	 * and under the sky, within the truncation of the reals. */
	fix_paper(&f, 0.24, 0.1621);
	CHECK_INT(export_prim(&f.ctx, "trans-normal", &m), 0);
	CHECK(m.r[4] * m.r[4] > 1e-6);
	for (i = 0; i < 16; i++)
		CHECK_NEAR(trans_renders(m.r, ex_theta[i]), 0.24, TOL_WRITTEN);
	CHECK_NEAR(trans_renders(m.r, -1), 0.24, TOL_WRITTEN);
	CHECK_INT(export_prim(&f.ctx, "trans-diffuse", &m), 0);
	CHECK_NEAR(trans_renders(m.r, -1), 0.1621, TOL_WRITTEN);
	CHECK_NEAR(trans_renders(m.r, 75), 0.1621, TOL_WRITTEN);
	/* and the header's table is the fidelity model's */
	f.ctx.flags = 0;
	CHECK_INT(run_fmt(&f, "trans-diffuse", 0, &out, &err), 0);
	CHECK_INT(tr_rad_fidelity(&f.ctx, 0, "trans-diffuse", &fd, &err), 0);
	CHECK_STR(fd.method, "roughness");
	CHECK(!fd.fresnel);
	check_table(text_of(&out.file[0]), &fd);
	CHECK_NEAR(fd.sky_deviation, 0, TOL_WRITTEN);
	tr_rad_fidelity_release(&fd);
	tr_export_out_release(&out);

	/* Ts > 0: a through lobe at normal incidence.  The regular part
	 * must stay on shadow rays, so A5 = 0 and the exit-side Fresnel
	 * loss is divided out. */
	s = sub_btdf(&b, 1, 0.25, 0.2, 0.06);
	CHECK_INT(tr_qa_run_checks(s, NULL, &run, &err), 0);
	/* A through peak: the ideal-diffuser rule does not apply (it used
	 * to fail; docs/qa.md), and the split below still happens. */
	CHECK_STR(tr_qa_verdict_name(run.results[TR_QA_IDEAL_DIFFUSER].verdict),
	    "not-applicable");
	CHECK_CONTAINS(run.results[TR_QA_IDEAL_DIFFUSER].reason,
	    "through peak, not a diffuser");
	share = lobe_flux(&b) / (lobe_flux(&b) + b.lambert);
	ctx_of(&ctx, s, &run, 0);
	CHECK_INT(export_prim(&ctx, "trans-normal", &m), 0);
	CHECK_NEAR(m.r[4], 0, 0);
	CHECK(m.r[6] > 0);
	/* Radiance renders T(0) = 0.25 at normal incidence */
	CHECK_NEAR(trans_renders(m.r, 0), 0.25, TOL_WRITTEN);
	/* with the regular part Ts = T share at 0 degrees */
	CHECK_NEAR(m.r[0] * (1 - m.r[3]) * m.r[5] * m.r[6] / 0.25, share,
	    0.05 * share);
	CHECK_INT(export_prim(&ctx, "trans-diffuse", &m), 0);
	CHECK_NEAR(trans_renders(m.r, -1), 0.25, TOL_WRITTEN);
	CHECK_INT(tr_rad_fidelity(&ctx, 0, "trans-diffuse", &fd, &err), 0);
	CHECK_STR(fd.method, "compensated");
	CHECK(fd.fresnel);
	CHECK_NEAR(fd.sky_rendered, 0.25, TOL_WRITTEN);
	tr_rad_fidelity_release(&fd);
	/* --classic: the textbook inversion renders less */
	ctx.flags = TR_EXPORT_CLASSIC;
	CHECK_INT(export_prim(&ctx, "trans-normal", &m), 0);
	CHECK(trans_renders(m.r, 0) < 0.25 - 0.001);
	CHECK_NEAR(m.r[0] * (1 - m.r[3]) * m.r[5], 0.25, TOL_WRITTEN);
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

/* What Radiance's transdata does with direct light from the light
 * direction l (unit, toward the light) seen from every view direction on
 * the +Z side (normal +Z toward the viewer): the directional-hemispherical
 * transmittance (l behind) or reflectance (l in front), per
 * radiance-materials.md 3.1 and 3.2, integrated over the views with the
 * exact projected solid angle of 2 x 15 degree cells. */
static double
transdata_direct(const struct prim *m, const struct cal *c,
    const struct dat *d, const double l[3], int *bad)
{
	const double *r = m->r;
	double rspec = r[3], trans = r[4] * (1 - r[3]);
	double tspec = trans * r[5], tdiff = trans - tspec;
	double rdiff = 1 - trans - rspec, sum = 0, a[5], v, fv;
	double cos_l = l[2];
	struct ray ray;
	int i, j;

	for (i = 0; i < 45; i++)
		for (j = 0; j < 24; j++) {
			double t1 = 2 * i * D2R, t2 = 2 * (i + 1) * D2R;
			double tc = (t1 + t2) / 2, pc = (j + 0.5) * 15 * D2R;
			double w = 15 * D2R / 2 * (cos(t1) * cos(t1) -
			    cos(t2) * cos(t2));

			ray.N[0] = ray.N[1] = 0;
			ray.N[2] = 1;
			ray.D[0] = -sin(tc) * cos(pc);
			ray.D[1] = -sin(tc) * sin(pc);
			ray.D[2] = -cos(tc);
			a[0] = l[0];
			a[1] = l[1];
			a[2] = l[2];
			a[3] = 6e-5;
			v = ev_call(c, &ray, m->s[3], a, 4, 0, bad);
			if (!isfinite(v))
				*bad = 1;
			a[0] = dat_at(d, v);
			a[1] = l[0];
			a[2] = l[1];
			a[3] = l[2];
			a[4] = 6e-5;
			fv = ev_call(c, &ray, m->s[0], a, 5, 0, bad);
			if (cos_l < 0)
				sum += w * (r[0] * tdiff / PI + r[0] * tspec *
				    fv);
			else
				sum += w * (r[0] * rdiff / PI + rspec * fv);
		}
	return sum;
}

/* The value of the parsed .cal's function m->s[0] for the data value v
 * and light from l (unit, toward the light) seen along the normal. */
static double
cal_value(const struct prim *m, const struct cal *c, double v,
    const double l[3], int *bad)
{
	struct ray ray;
	double a[5];

	ray.N[0] = ray.N[1] = 0;
	ray.N[2] = 1;
	ray.D[0] = ray.D[1] = 0;
	ray.D[2] = -1;
	a[0] = v;
	a[1] = l[0];
	a[2] = l[1];
	a[3] = l[2];
	a[4] = 6e-5;
	return ev_call(c, &ray, m->s[0], a, 5, 0, bad);
}

/* transdata of a product with Rd rd, Rs rs and the curve th/tv, parsed
 * back: T at every angle (direct, integrated through the parsed .cal and
 * .dat) and under the sky; R for direct light at every angle (the same
 * integral) and for indirect light (3.3).  Default: compensated when
 * Rd + Rs + T_dd <= 1 (C = Rd + Rs + T_dd, A5 = T_dd / (C (1 - Rs)), f =
 * C/pi on the viewer's side: R = Rd + Rs both ways), else the classic
 * reals with f = 1/pi there; --classic: the classic reals, f = v. */
static void
transdata_case_r(double rd, double rs, const double *th, const double *tv,
    size_t n, int flags)
{
	struct fix f;
	struct tr_export_out out;
	struct tr_err err = TR_ERR_INIT;
	struct prim m;
	struct cal *c = malloc(sizeof(*c));
	struct dat d;
	const struct tr_export_file *frad, *fcal, *fdat;
	double tdd = tr_num_tdd(th, tv, n), l[3];
	char want[200];
	size_t i;
	int bad = 0, classic = (flags & TR_EXPORT_CLASSIC) != 0;
	int comp = !classic && rd + rs + tdd <= 1;

	CHECK(c != NULL);
	if (c == NULL)
		return;
	fix_init(&f, rd, rs, tv[0], tdd, th, tv, n);
	CHECK_INT(run_fmt(&f, "transdata", flags, &out, &err), 0);
	CHECK_INT(out.n, 3);
	frad = file_named(&out, "-transdata.rad");
	fcal = file_named(&out, "-transdata.cal");
	fdat = file_named(&out, "-transdata.dat");
	CHECK(frad != NULL && fcal != NULL && fdat != NULL);
	if (frad == NULL || fcal == NULL || fdat == NULL)
		goto done;
	CHECK_STR(frad->name, "test-panel-v3-transdata.rad");
	CHECK_INT(parse_prim(text_of(frad), &m), 0);
	CHECK_STR(m.type, "transdata");
	/* func datafile funcfile x1: the files written next to it */
	CHECK_INT(m.ns, 4);
	CHECK_STR(m.s[1], fdat->name);
	CHECK_STR(m.s[2], fcal->name);
	CHECK_INT(m.nr, 6);
	CHECK_INT(parse_cal(text_of(fcal), c), 0);
	CHECK_INT(parse_dat(text_of(fdat), &d), 0);
	/* the axis covers 0..90 */
	CHECK_NEAR(d.x[0], 0, 0);
	CHECK_NEAR(d.x[d.n - 1], 90, 0);
	/* headers: all three name the export */
	snprintf(want, sizeof(want), "# export: transdata/2\n");
	CHECK_CONTAINS(text_of(frad), want);
	CHECK_CONTAINS(text_of(fdat), want);
	CHECK_CONTAINS(text_of(fcal), "  export: transdata/2\n");
	CHECK_CONTAINS(text_of(frad), comp ? "# variant: default, "
	    "compensated" : classic ? "# variant: classic" :
	    "# variant: default, not compensated: C' = Rd + Rs + T_dd = ");
	CHECK_CONTAINS(text_of(frad), "RAYPATH");

	for (i = 0; i < n; i++) {
		double t, rr;

		/* light behind the pane, incident at th[i] */
		l[0] = sin(th[i] * D2R);
		l[1] = 0;
		l[2] = -cos(th[i] * D2R);
		t = transdata_direct(&m, c, &d, l, &bad);
		CHECK_NEAR(t, tv[i], TOL_WRITTEN);
		/* from the other side (the material is two-sided) */
		l[0] = -l[0];
		CHECK_NEAR(transdata_direct(&m, c, &d, l, &bad), t, 1e-12);
		/* reflection of direct light at the same angle */
		l[2] = -l[2];
		rr = transdata_direct(&m, c, &d, l, &bad);
		if (classic)
			CHECK_NEAR(rr, rd + rs * PI * tv[i] / (PI *
			    m.r[0] * m.r[4] * (1 - m.r[3])), TOL_WRITTEN);
		else
			CHECK_NEAR(rr, rd + rs, TOL_WRITTEN);
		/* the .cal's constant on the viewer's side: C/pi, C the
		 * written A1, when compensated; 1/pi otherwise */
		if (!classic)
			CHECK_NEAR(cal_value(&m, c, 0.123, l, &bad), comp ?
			    m.r[0] / PI : 1 / PI, 1e-15);
		/* and the data value v behind the surface */
		l[2] = -l[2];
		CHECK_NEAR(cal_value(&m, c, 0.123, l, &bad), 0.123, 0);
	}
	/* between the measured angles: the linear interpolant */
	if (n >= 2) {
		double mid = (th[0] + th[1]) / 2;

		l[0] = sin(mid * D2R);
		l[1] = 0;
		l[2] = -cos(mid * D2R);
		CHECK_NEAR(transdata_direct(&m, c, &d, l, &bad),
		    (tv[0] + tv[1]) / 2, TOL_WRITTEN);
	}
	CHECK_INT(bad, 0);
	/* indirect light: C trans = C A5 (1 - A4) = T_dd (3.3) */
	CHECK_NEAR(m.r[0] * m.r[4] * (1 - m.r[3]), tdd, TOL_WRITTEN);
	/* reflected: C (1 - trans) = C (1 - A5 (1 - A4)) (3.3) */
	if (comp)
		CHECK_NEAR(m.r[0] * (1 - m.r[4] * (1 - m.r[3])), rd + rs,
		    TOL_WRITTEN);
	else
		CHECK_NEAR(m.r[0] * (1 - m.r[4] * (1 - m.r[3])), rd + rs *
		    (rd + tdd) / (1 - rs), TOL_WRITTEN);
	if (comp) {
		/* C' = Rd + Rs + T_dd, A5' = T_dd / (C' (1 - Rs)) */
		CHECK_NEAR(m.r[0], rd + rs + tdd, 2e-6);
		CHECK_NEAR(m.r[4], tdd / ((rd + rs + tdd) * (1 - rs)), 2e-6);
		/* rdiff = 1 - trans - rspec >= 0 */
		CHECK(1 - m.r[4] * (1 - m.r[3]) - m.r[3] >= 0);
	} else {
		/* the reals of 3.1: C = (Rd + T_dd)/(1 - Rs), A5 = T_dd/(Rd
		 * + T_dd) */
		CHECK_NEAR(m.r[0], (rd + tdd) / (1 - rs), 2e-6);
		CHECK_NEAR(m.r[4], tdd / (rd + tdd), 2e-6);
	}
	CHECK_NEAR(m.r[3], rs, 1e-6);
	CHECK_NEAR(m.r[5], 1, 0);
	/* what the JSON record is given: the method, and the indirect R
	 * of the parsed reals */
	{
		struct tr_rad_fidelity fd;

		CHECK_INT(tr_rad_fidelity(&f.ctx, flags, "transdata", &fd,
		    &err), 0);
		CHECK_STR(fd.method, comp ? "compensated" : "transdata");
		CHECK_NEAR(fd.sky_r_rendered, m.r[0] * (1 - m.r[4] *
		    (1 - m.r[3])), 1e-12);
		tr_rad_fidelity_release(&fd);
	}
done:
	tr_export_out_release(&out);
	free(c);
}

static void
transdata_case(const double *th, const double *tv, size_t n, int flags)
{
	transdata_case_r(0.21, 0.08, th, tv, n, flags);
}

void
rad_transdata_proof(void)
{
	static const double th2[5] = { 10, 30, 50, 70, 80 };
	static const double tv2[5] = { 0.5, 0.45, 0.3, 0.15, 0.05 };
	static const double th3[3] = { 0, 45, 90 };
	static const double tv3[3] = { 0.3, 0.2, 0.02 };
	static const double tv4[3] = { 0.6, 0.4, 0.05 };

	transdata_case(ex_theta, ex_value, 16, 0);
	transdata_case(ex_theta, ex_value, 16, TR_EXPORT_CLASSIC);
	transdata_case(th2, tv2, 5, 0);		/* axis gains 0 and 90 */
	transdata_case(th2, tv2, 5, TR_EXPORT_CLASSIC);
	transdata_case(th3, tv3, 3, 0);		/* a measured 90 */
	/* a synthetic product: shiny (Rs 0.3), little diffuse reflection;
	 * compensated (0.05 + 0.3 + T_dd <= 1) */
	transdata_case_r(0.05, 0.3, th2, tv2, 5, 0);
	transdata_case_r(0.05, 0.3, th2, tv2, 5, TR_EXPORT_CLASSIC);
	/* Rd + Rs + T_dd > 1 (0.5 + 0.3 + 0.39): C' > 1, not a material;
	 * the default falls back to the classic reals, f = 1/pi */
	transdata_case_r(0.5, 0.3, th3, tv4, 3, 0);
}

/* --- the reflectance the fidelity tables state ---------------------------- */

/* R and R-dev of the table row with prefix pre ("#  %6g  " or "#     sky  "):
 * the 7th and 8th fields.  0, or -1 when the row is missing. */
static int
table_r(const char *text, const char *pre, double *r, double *dev)
{
	char line[200], f[9][32];
	const char *p;
	double pct;
	size_t k, n;

	line_with(text, pre, line, sizeof(line));
	if (line[0] != '#')
		return -1;
	for (p = line + 1, k = 0; k < 9; k++)
		p = next_tok(p, f[k], sizeof(f[k]));
	if (f[7][0] == '\0' || f[8][0] != '\0')
		return -1;
	n = strlen(f[7]);
	if (f[7][n - 1] != '%')
		return -1;
	f[7][n - 1] = '\0';
	if (tok_num(f[6], r) < 0 || tok_num(f[7], &pct) < 0)
		return -1;
	*dev = pct / 100;
	return 0;
}

/* What trans reflects (radiance-materials.md 1.1, 1.3), integrated
 * numerically here over the exit side's view angles mu: the mirror part
 * rspec(cos theta), and the diffuse part C rdiff(mu) (1 - F(cos theta_l)),
 * rdiff(mu) = (1 - rspec(mu))(1 - A6), weighted 2 mu d mu.  theta < 0: a
 * uniform sky, where ambient rays see rspec(mu) + C rdiff(mu). */
static double
trans_reflects(const double *r, double theta_deg)
{
	int fr = r[4] * r[4] <= 1e-6 && r[3] >= 0.018, i, n = 2000;
	double h = 1.0 / n, s = 0, cl = cos(theta_deg * D2R);

	for (i = 0; i <= n; i++) {
		double mu = i * h, rsp = r[3] + (fr ? fresnel(mu) *
		    (1 - r[3]) : 0), g;

		if (theta_deg < 0)
			g = 2 * mu * (rsp + r[0] * (1 - rsp) * (1 - r[5]));
		else
			g = 2 * mu * r[0] * (1 - rsp) * (1 - r[5]) *
			    (fr ? 1 - fresnel(cl) : 1);
		s += g * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
	}
	s *= h / 3;
	if (theta_deg >= 0)
		s += r[3] + (fr ? fresnel(cl) * (1 - r[3]) : 0);
	return s;
}

/* The rendered reflectance in each header, recomputed from the parsed
 * files: direct light at every angle, indirect light under the sky. */
static void
reflect_case(const char *format, int flags, double want_sky)
{
	struct fix f;
	struct tr_export_out out;
	struct tr_err err = TR_ERR_INIT;
	struct prim m;
	struct cal *c = malloc(sizeof(*c));
	struct dat d;
	const struct tr_export_file *frad;
	char pre[32];
	double r, dev, want, l[3];
	size_t i;
	int bad = 0, td = strcmp(format, "transdata") == 0;

	CHECK(c != NULL);
	if (c == NULL)
		return;
	fix_paper(&f, 0.24, 0.1621);
	CHECK_INT(run_fmt(&f, format, flags, &out, &err), 0);
	frad = file_named(&out, td ? "-transdata.rad" : ".rad");
	CHECK(frad != NULL);
	if (frad == NULL)
		goto done;
	CHECK_INT(parse_prim(text_of(frad), &m), 0);
	CHECK_CONTAINS(text_of(frad), "against Rd + Rs = 0.2900");
	if (td) {
		CHECK_INT(parse_cal(text_of(file_named(&out,
		    "-transdata.cal")), c), 0);
		CHECK_INT(parse_dat(text_of(file_named(&out,
		    "-transdata.dat")), &d), 0);
	}
	for (i = 0; i < 16; i++) {
		snprintf(pre, sizeof(pre), "#  %6g  ", ex_theta[i]);
		CHECK_INT(table_r(text_of(frad), pre, &r, &dev), 0);
		if (td) {
			/* light on the viewer's side, incident at theta */
			l[0] = sin(ex_theta[i] * D2R);
			l[1] = 0;
			l[2] = cos(ex_theta[i] * D2R);
			want = transdata_direct(&m, c, &d, l, &bad);
		} else
			want = trans_reflects(m.r, ex_theta[i]);
		CHECK_NEAR(r, want, 0.00005);
		CHECK_NEAR(dev, want / 0.29 - 1, 0.00005);
		if (!(flags & TR_EXPORT_CLASSIC) && ex_theta[i] == 0)
			CHECK_NEAR(r, 0.29, 0.00005);
	}
	CHECK_INT(table_r(text_of(frad), "#     sky  ", &r, &dev), 0);
	/* transdata's ambient reflection is lumped: C (1 - trans) (3.3) */
	want = td ? m.r[0] * (1 - m.r[4] * (1 - m.r[3])) :
	    trans_reflects(m.r, -1);
	CHECK_NEAR(r, want, 0.00005);
	CHECK_NEAR(r, want_sky, 0.0001);
	CHECK_NEAR(dev, want / 0.29 - 1, 0.00005);
	CHECK_INT(bad, 0);
	NOTE("%s%s: R(0) %.4f sky %.4f\n", format, flags ? " --classic" : "",
	    trans_reflects(m.r, 0), r);
done:
	tr_export_out_release(&out);
	free(c);
}

void
rad_reflectance_stated(void)
{
	/* Rd 0.21 and Rs 0.08: trans outside the Fresnel branch reflects
	 * Rd + Rs; so does the default (compensated) transdata, C = Rd + Rs
	 * + T_dd; the classic transdata's indirect light sees Rd + C Rs
	 * with C = (0.21 + 0.1621) / 0.92 = 0.404457: 0.21 + 0.032357 =
	 * 0.242357. */
	reflect_case("trans-normal", 0, 0.29);
	reflect_case("trans-diffuse", 0, 0.29);
	reflect_case("transdata", 0, 0.29);	/* compensated */
	reflect_case("transdata", TR_EXPORT_CLASSIC, 0.21 + 0.08 * 0.3721 /
	    0.92);
	/* The textbook trans (Fresnel branch) under the sky: A4 + (1 -
	 * A4)(1 - K) + Rd K = 0.08 + 0.92 (1 - K) + 0.21 K. */
	reflect_case("trans-diffuse", TR_EXPORT_CLASSIC, 0.08 + 0.92 *
	    (1 - k_numeric()) + 0.21 * k_numeric());
	reflect_case("trans-normal", TR_EXPORT_CLASSIC, 0.08 + 0.92 *
	    (1 - k_numeric()) + 0.21 * k_numeric());
}

void
rad_transdata_paper(void)
{
	struct fix f;
	struct tr_export_out out;
	struct tr_err err = TR_ERR_INIT;
	struct prim m;
	struct dat d;
	/* Reinhart & Andersen 2006, refl.dat; the sphere curve is the data
	 * times pi T_dd (T_dd = 0.1621). */
	static const double pv[16] = {
		0.4713, 0.4674, 0.4615, 0.4497, 0.4359, 0.4183, 0.3986, 0.3770,
		0.3534, 0.3279, 0.3024, 0.2749, 0.2494, 0.2239, 0.1983, 0.1669
	};
	double tv[16];
	size_t i;

	for (i = 0; i < 16; i++)
		tv[i] = pv[i] * PI * 0.1621;
	fix_init(&f, 0.21, 0.08, tv[0], 0.1621, ex_theta, tv, 16);
	/* T_dd of this curve is not exactly 0.1621; the data follow the
	 * curve's own T_dd, so compare the products pi v T_dd. */
	CHECK_INT(run_fmt(&f, "transdata", TR_EXPORT_CLASSIC, &out, &err), 0);
	CHECK_INT(parse_prim(text_of(file_named(&out, ".rad")), &m), 0);
	CHECK_INT(parse_dat(text_of(file_named(&out, ".dat")), &d), 0);
	CHECK_INT(d.n, 17);
	for (i = 0; i < 16; i++)
		CHECK_NEAR(d.v[i] * m.r[0] * m.r[4] * (1 - m.r[3]),
		    pv[i] * 0.1621, 2e-6);
	CHECK_NEAR(d.x[16], 90, 0);
	CHECK_NEAR(d.v[16], 0, 0);
	CHECK_NEAR(m.r[3], 0.08, 0);
	tr_export_out_release(&out);
}

void
rad_repeatable(void)
{
	static const char *const fmts[3] = {
		"trans-normal", "trans-diffuse", "transdata"
	};
	struct btdf b = { 0.2, 0, 1, 0 };
	struct tr_submission *s = sub_btdf(&b, 5, 0.2, 0.3, 0.05);
	struct tr_qa_run run;
	struct tr_export_ctx ctx;
	struct tr_export_out a, c, k;
	struct tr_err err = TR_ERR_INIT;
	size_t i, j;

	CHECK_INT(tr_qa_run_checks(s, NULL, &run, &err), 0);
	for (i = 0; i < 3; i++) {
		ctx_of(&ctx, s, &run, 0);
		CHECK_INT(tr_export_run(tr_export_format_find(fmts[i]), &ctx,
		    &a, &err), 0);
		CHECK_INT(tr_export_run(tr_export_format_find(fmts[i]), &ctx,
		    &c, &err), 0);
		ctx.flags = TR_EXPORT_CLASSIC;
		CHECK_INT(tr_export_run(tr_export_format_find(fmts[i]), &ctx,
		    &k, &err), 0);
		CHECK_INT(a.n, c.n);
		for (j = 0; j < a.n && j < c.n; j++) {
			CHECK_STR(a.file[j].name, c.file[j].name);
			CHECK_INT(a.file[j].data.len, c.file[j].data.len);
			CHECK(a.file[j].data.len == c.file[j].data.len &&
			    memcmp(a.file[j].data.data, c.file[j].data.data,
			    a.file[j].data.len) == 0);
			/* only '#' comments, blank lines and the material
			 * in a .rad; braces of the name kept out of .cal */
		}
		CHECK(a.file[0].data.len != k.file[0].data.len ||
		    memcmp(a.file[0].data.data, k.file[0].data.data,
		    a.file[0].data.len) != 0);
		if (i == 2) {
			const char *cal = text_of(file_named(&a, ".cal"));
			struct cal *cc = malloc(sizeof(*cc));

			/* "Lambert {Panel}" must not end the comment */
			CHECK_CONTAINS(cal, "name: Lambert (Panel)");
			CHECK(cc != NULL && parse_cal(cal, cc) == 0);
			free(cc);
		}
		tr_export_out_release(&a);
		tr_export_out_release(&c);
		tr_export_out_release(&k);
	}
	tr_qa_run_release(&run);
	tr_submission_free(s);
}

void
rad_missing_data(void)
{
	struct fix f;
	struct tr_export_out out;
	struct tr_err err = TR_ERR_INIT;
	struct tr_rad_fidelity fd;

	/* no T(0) */
	fix_init(&f, 0.21, 0.08, NAN, 0.1621, NULL, NULL, 0);
	CHECK_INT(run_fmt(&f, "trans-normal", 0, &out, &err), TR_ENOTFOUND);
	CHECK_CONTAINS(err.msg, "trans-normal needs the normal-incidence "
	    "transmittance T(0)");
	tr_export_out_release(&out);
	/* no sphere curve and no gonio T(theta) either (transdata now
	 * takes the gonio curve when there is no sphere curve) */
	CHECK_INT(run_fmt(&f, "transdata", 0, &out, &err), TR_ENOTFOUND);
	CHECK_STR(err.msg, "transdata needs a transmittance curve T(theta): "
	    "no sphere curve, and no BTDF data at two or more incidence "
	    "angles");
	tr_export_out_release(&out);
	CHECK_INT(tr_rad_fidelity(&f.ctx, 0, "transdata", &fd, &err),
	    TR_ENOTFOUND);
	tr_rad_fidelity_release(&fd);
	/* no T_dd */
	fix_init(&f, 0.21, 0.08, 0.24, NAN, NULL, NULL, 0);
	CHECK_INT(run_fmt(&f, "trans-diffuse", 0, &out, &err), TR_ENOTFOUND);
	CHECK_CONTAINS(err.msg, "trans-diffuse needs the diffuse-diffuse "
	    "transmittance T_dd");
	tr_export_out_release(&out);
	/* no reflectances */
	fix_init(&f, NAN, 0.08, 0.24, 0.1621, ex_theta, ex_value, 16);
	CHECK_INT(run_fmt(&f, "trans-normal", 0, &out, &err), TR_ENOTFOUND);
	CHECK_CONTAINS(err.msg, "the diffuse reflectance Rd");
	tr_export_out_release(&out);
	fix_init(&f, 0.21, NAN, 0.24, 0.1621, ex_theta, ex_value, 16);
	CHECK_INT(run_fmt(&f, "transdata", 0, &out, &err), TR_ENOTFOUND);
	CHECK_CONTAINS(err.msg, "the specular reflectance Rs");
	tr_export_out_release(&out);
	/* Rs = 1 cannot be inverted */
	fix_init(&f, 0.0, 1.0, 0.24, 0.1621, ex_theta, ex_value, 16);
	CHECK_INT(run_fmt(&f, "trans-normal", 0, &out, &err), TR_ERANGE);
	tr_export_out_release(&out);
}
