/* pabopto.c - PAB-Opto goniophotometer files: one incident direction,
 * '#' header lines, then records "theta phi value" (or "theta phi X Y Z").
 *
 * What is accepted is documented in docs/formats.md, "PAB-Opto
 * goniophotometer files".  Angles go from the file's single frame to the
 * registry's in the seven steps of docs/conventions.md, "From PAB-Opto
 * files"; the comments below number them. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "common/num.h"
#include "ingest/ingest.h"
#include "ingest/lex_int.h"
#include "num/angle.h"

#define VALUE_MAX	1e7			/* sr^-1; messages say 1e7 */
#define DUP_TOL		1e-9			/* degrees */
#define PHI_CELLS	360000000000LL		/* 360 / DUP_TOL */
#define NONE		((size_t)-1)

/* One record, in the registry frame. */
struct rec {
	double	theta, phi, value;		/* degrees; BSDF */
	long	line, col;
};

struct pab {
	struct tr_ingest__lex lx;
	enum tr_kind	 kind;
	enum tr_side	 side;
	struct tr_pab_info info;
	int		 have_format;
	int		 per;			/* numbers per record: 3 or 5 */
	double		 theta_in, phi_in;	/* file's, then registry's */
	long		 theta_in_line, theta_in_col, phi_in_line;
	long		 datapoints, datapoints_line;	/* -1, 0 if absent */
	long		 data_line;		/* first data line, 0 before */
	int		 mirror;		/* step 5 applies */
	struct rec	*r;
	size_t		 n, cap;
};

/* Header keys: what follows '#' up to a blank or up to a ':'. */
static int	hdr_format(struct pab *, size_t, struct tr_err *);
static int	hdr_intheta(struct pab *, size_t, struct tr_err *);
static int	hdr_inphi(struct pab *, size_t, struct tr_err *);
static int	hdr_incident(struct pab *, size_t, struct tr_err *);
static int	hdr_upphi(struct pab *, size_t, struct tr_err *);
static int	hdr_colorimetry(struct pab *, size_t, struct tr_err *);
static int	hdr_sample_name(struct pab *, size_t, struct tr_err *);
static int	hdr_datapoints(struct pab *, size_t, struct tr_err *);

static const struct hdr_key {
	const char	*key;
	int		(*fn)(struct pab *, size_t, struct tr_err *);
} hdr_keys[] = {
	{ "format:",			hdr_format },
	{ "intheta",			hdr_intheta },
	{ "inphi",			hdr_inphi },
	{ "incident_angle",		hdr_incident },
	{ "upphi",			hdr_upphi },
	{ "colorimetry:",		hdr_colorimetry },
	{ "sample_name",		hdr_sample_name },
	{ "datapoints_in_file:",	hdr_datapoints },
};

#define N_KEYS	(sizeof(hdr_keys) / sizeof(hdr_keys[0]))

/* Read one number after a header key. */
static int
hdr_number(struct pab *p, size_t *pos, const char *what, double min,
    double max, double *v, long *col, struct tr_err *err)
{
	struct tr_ingest__field f;

	if (!tr_ingest__lex_word(&p->lx, pos, &f))
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line,
		    (long)p->lx.n + 1, "missing %s", what);
	if (col != NULL)
		*col = f.col;
	return tr_ingest__lex_number(&p->lx, &f, what, min, max, v, err);
}

/* Nothing may follow a header's value. */
static int
hdr_end(struct pab *p, size_t pos, const char *key, struct tr_err *err)
{
	struct tr_ingest__field f;

	if (tr_ingest__lex_word(&p->lx, &pos, &f))
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line, f.col,
		    "unexpected '%.32s' after '#%s'", f.s, key);
	return 0;
}

static int
twice(struct pab *p, long first, struct tr_err *err)
{
	return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line, 1,
	    "incident angle given twice (first on line %ld)", first);
}

static int
hdr_format(struct pab *p, size_t pos, struct tr_err *err)
{
	struct tr_ingest__field f, last = { NULL, 0 };

	while (tr_ingest__lex_word(&p->lx, &pos, &f))
		last = f;
	if (last.s == NULL)
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line,
		    (long)p->lx.n + 1, "'#format:' names no format");
	if (strcasecmp(last.s, "DSF") == 0)
		p->info.is_dsf = 1;
	else if (strcasecmp(last.s, "BSDF") != 0 &&
	    strcasecmp(last.s, "BRDF") != 0 &&
	    strcasecmp(last.s, "BTDF") != 0)
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line,
		    last.col, "unknown format '%.32s' (expected DSF, BSDF, "
		    "BRDF or BTDF)", last.s);
	p->have_format = 1;
	return 0;
}

static int
hdr_intheta(struct pab *p, size_t pos, struct tr_err *err)
{
	int rc;

	if (p->theta_in_line != 0)
		return twice(p, p->theta_in_line, err);
	if ((rc = hdr_number(p, &pos, "theta_in", -180, 180, &p->theta_in,
	    &p->theta_in_col, err)) < 0)
		return rc;
	p->theta_in_line = p->lx.line;
	return hdr_end(p, pos, "intheta", err);
}

static int
hdr_inphi(struct pab *p, size_t pos, struct tr_err *err)
{
	int rc;

	if (p->phi_in_line != 0)
		return twice(p, p->phi_in_line, err);
	if ((rc = hdr_number(p, &pos, "phi_in", -360, 720, &p->phi_in, NULL,
	    err)) < 0)
		return rc;
	p->phi_in_line = p->lx.line;
	return hdr_end(p, pos, "inphi", err);
}

static int
hdr_incident(struct pab *p, size_t pos, struct tr_err *err)
{
	int rc;

	if (p->theta_in_line != 0 || p->phi_in_line != 0)
		return twice(p, p->theta_in_line ? p->theta_in_line :
		    p->phi_in_line, err);
	if ((rc = hdr_number(p, &pos, "theta_in", -180, 180, &p->theta_in,
	    &p->theta_in_col, err)) < 0 ||
	    (rc = hdr_number(p, &pos, "phi_in", -360, 720, &p->phi_in, NULL,
	    err)) < 0)
		return rc;
	p->theta_in_line = p->phi_in_line = p->lx.line;
	return hdr_end(p, pos, "incident_angle", err);
}

static int
hdr_upphi(struct pab *p, size_t pos, struct tr_err *err)
{
	int rc;

	if ((rc = hdr_number(p, &pos, "upphi", -360, 720,
	    &p->info.upphi_deg, NULL, err)) < 0)
		return rc;
	return hdr_end(p, pos, "upphi", err);
}

static int
hdr_colorimetry(struct pab *p, size_t pos, struct tr_err *err)
{
	struct tr_ingest__field f = { p->lx.buf + p->lx.n, (long)p->lx.n + 1 };

	(void)tr_ingest__lex_word(&p->lx, &pos, &f);
	if (strcasecmp(f.s, "CIE-Y") == 0)
		p->info.xyz = 0;
	else if (strcasecmp(f.s, "CIE-XYZ") == 0)
		p->info.xyz = 1;
	else
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line, f.col,
		    "unknown colorimetry '%.32s' (expected CIE-Y or CIE-XYZ)",
		    f.s);
	p->per = p->info.xyz ? 5 : 3;
	return hdr_end(p, pos, "colorimetry:", err);
}

/* The rest of the line, trimmed, without surrounding double quotes. */
static int
hdr_sample_name(struct pab *p, size_t pos, struct tr_err *err)
{
	const char *s = p->lx.buf + pos;
	size_t n = p->lx.n - pos;

	while (n > 0 && (*s == ' ' || *s == '\t'))
		s++, n--;
	while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
		n--;
	if (n >= 2 && s[0] == '"' && s[n - 1] == '"')
		s++, n -= 2;
	if (n >= sizeof(p->info.sample_name))
		return tr_err_at(err, TR_ETOOBIG, p->lx.name, p->lx.line,
		    (long)(s - p->lx.buf) + 1, "sample name is longer than "
		    "%zu bytes", sizeof(p->info.sample_name) - 1);
	memcpy(p->info.sample_name, s, n);
	p->info.sample_name[n] = '\0';
	return 0;
}

static int
hdr_datapoints(struct pab *p, size_t pos, struct tr_err *err)
{
	struct tr_ingest__field f = { p->lx.buf + p->lx.n, (long)p->lx.n + 1 };
	const char *why = "empty";

	(void)tr_ingest__lex_word(&p->lx, &pos, &f);
	if (tr_parse_long(f.s, 0, 1000000000L, &p->datapoints, &why) < 0)
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line, f.col,
		    "datapoints_in_file '%.32s' is %s", f.s,
		    strcmp(why, "empty") == 0 ? "missing" : why);
	p->datapoints_line = p->lx.line;
	return hdr_end(p, pos, "datapoints_in_file:", err);
}

/* A '#' line: dispatch on its key; unknown keys are ignored. */
static int
header_line(struct pab *p, long seen[N_KEYS], struct tr_err *err)
{
	const char *key = p->lx.buf + 1;
	size_t k, n = 0, i;

	if (p->data_line != 0)
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line, 1,
		    "header line after the data (data start on line %ld)",
		    p->data_line);
	while (1 + n < p->lx.n && key[n] != ' ' && key[n] != '\t')
		if (key[n++] == ':')
			break;
	for (i = 0; i < N_KEYS; i++) {
		k = strlen(hdr_keys[i].key);
		if (k != n || memcmp(key, hdr_keys[i].key, n) != 0)
			continue;
		if (seen[i] != 0)
			return tr_err_at(err, TR_EPARSE, p->lx.name,
			    p->lx.line, 1, "repeated '#%s' header (first on "
			    "line %ld)", hdr_keys[i].key, seen[i]);
		seen[i] = p->lx.line;
		return hdr_keys[i].fn(p, 1 + n, err);
	}
	return 0;
}

/* Steps 4 and 5: the file's up onto +Y, then X mirrored if the sample
 * was measured turned round; wrapped into [0, 360). */
static double
to_registry_phi(const struct pab *p, double phi)
{
	phi += 90.0 - p->info.upphi_deg;
	if (p->mirror)
		phi = 180.0 - phi;
	return tr_num_wrap360(phi);
}

/* At the first data line: the header is complete; convert the incidence. */
static int
data_start(struct pab *p, struct tr_err *err)
{
	double th = p->theta_in, ph = p->phi_in;

	p->data_line = p->lx.line;
	if (!p->have_format)
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line, 1,
		    "missing '#format:' header");
	if (p->theta_in_line == 0)
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line, 1,
		    "missing incident angle header ('#intheta' or "
		    "'#incident_angle')");
	if (th < 0) {					/* step 1 */
		th = -th;
		ph += 180.0;
	}
	if (th == 90.0)					/* step 2 */
		return tr_err_at(err, TR_ERANGE, p->lx.name, p->theta_in_line,
		    p->theta_in_col, "theta_in '%g' is exactly 90 (in the "
		    "sample plane)", p->theta_in);
	p->info.file_theta_in_back = th > 90.0;
	if (th > 90.0)					/* step 3 */
		th = 180.0 - th;
	p->mirror = p->info.file_theta_in_back != (p->side == TR_SIDE_BACK);
	p->theta_in = th;
	p->phi_in = th == 0 ? 0 : to_registry_phi(p, ph);
	return 0;
}

/* Step 7, at the first record: does the component match the kind? */
static int
check_kind(struct pab *p, const struct tr_ingest__field *f,
    struct tr_err *err)
{
	int same = p->info.file_theta_out_back == p->info.file_theta_in_back;

	if (p->kind == TR_KIND_BTDF && same)
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line,
		    f->col, "outgoing directions on the incident side make "
		    "this a 'brdf', not a 'btdf'");
	if (p->kind == TR_KIND_BRDF && !same)
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line,
		    f->col, "outgoing directions opposite the incidence make "
		    "this a 'btdf', not a 'brdf'");
	return 0;
}

/* All outgoing directions must lie on one side of the sample. */
static int
check_side(struct pab *p, int back, const struct tr_ingest__field *f,
    struct tr_err *err)
{
	if (p->n == 0) {
		p->info.file_theta_out_back = back;
		return check_kind(p, f, err);
	}
	if (back == p->info.file_theta_out_back)
		return 0;
	return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line, f->col,
	    "outgoing directions on both sides (theta_out %s 90 here, %s 90 "
	    "on line %ld)", back ? ">" : "<", back ? "<" : ">", p->r[0].line);
}

/* What each number of a record is, for CIE-Y and for CIE-XYZ records;
 * the value (or Y) is checked once the record is complete. */
static const struct num_spec {
	const char	*what;
	double		 min, max;
} spec_y[] = {
	{ "theta_out",	-180,		180 },
	{ "phi_out",	-360,		720 },
	{ "value",	-HUGE_VAL,	HUGE_VAL },
}, spec_xyz[] = {
	{ "theta_out",	-180,		180 },
	{ "phi_out",	-360,		720 },
	{ "X",		-HUGE_VAL,	HUGE_VAL },
	{ "Y",		-HUGE_VAL,	HUGE_VAL },
	{ "Z",		-HUGE_VAL,	HUGE_VAL },
};

static int
check_value(struct pab *p, const struct tr_ingest__field *f, double v,
    const char *what, struct tr_err *err)
{
	if (v < 0)
		return tr_err_at(err, TR_ERANGE, p->lx.name, p->lx.line, f->col,
		    "%s '%.32s' is negative", what, f->s);
	if (v > VALUE_MAX)
		return tr_err_at(err, TR_ERANGE, p->lx.name, p->lx.line, f->col,
		    "%s '%.32s' is above 1e7", what, f->s);
	return 0;
}

static int
add_rec(struct pab *p, const struct rec *r, struct tr_err *err)
{
	struct rec *nr;

	if (p->n == TR_MAX_SAMPLES)
		return tr_err_at(err, TR_ETOOBIG, p->lx.name, r->line, r->col,
		    "more than %d records", TR_MAX_SAMPLES);
	if ((nr = tr_ingest__grow(p->r, &p->cap, p->n + 1, sizeof(*nr),
	    TR_MAX_SAMPLES)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	p->r = nr;
	p->r[p->n++] = *r;
	return 0;
}

/* One record: p->per fields f, already parsed into v. */
static int
record(struct pab *p, const struct tr_ingest__field *f, const double *v,
    struct tr_err *err)
{
	int k = p->per == 5 ? 3 : 2, rc, back;
	struct rec r = { v[0], v[1], v[k], p->lx.line, f[0].col };

	if ((rc = check_value(p, &f[k], v[k], p->per == 5 ? "Y" : "value",
	    err)) < 0)
		return rc;
	if (r.theta < 0) {				/* step 1 */
		r.theta = -r.theta;
		r.phi += 180.0;
	}
	if (r.theta == 90.0)				/* step 2 */
		return tr_err_at(err, TR_ERANGE, p->lx.name, p->lx.line,
		    f[0].col, "theta_out '%.32s' is exactly 90 (in the sample "
		    "plane)", f[0].s);
	back = r.theta > 90.0;
	if ((rc = check_side(p, back, f, err)) < 0)	/* step 7 */
		return rc;
	if (back)					/* step 3 */
		r.theta = 180.0 - r.theta;
	r.phi = to_registry_phi(p, r.phi);		/* steps 4, 5 */
	if (p->info.is_dsf)				/* step 6 */
		r.value /= cos(r.theta * TR_NUM_D2R);
	if (r.value > VALUE_MAX)
		return tr_err_at(err, TR_ERANGE, p->lx.name, p->lx.line,
		    f[0].col, "bsdf %g (dsf / cos theta_out) is above 1e7",
		    r.value);
	return add_rec(p, &r, err);
}

/* A data line holds whole records, p->per numbers each; each number is
 * checked as it is read. */
static int
data_line(struct pab *p, struct tr_err *err)
{
	const struct num_spec *spec = p->per == 5 ? spec_xyz : spec_y;
	struct tr_ingest__field f[5];
	double v[5];
	size_t pos = 0;
	int k = 0, rc;

	if (p->data_line == 0 && (rc = data_start(p, err)) < 0)
		return rc;
	while (tr_ingest__lex_word(&p->lx, &pos, &f[k])) {
		if ((rc = tr_ingest__lex_number(&p->lx, &f[k], spec[k].what,
		    spec[k].min, spec[k].max, &v[k], err)) < 0)
			return rc;
		if (++k == p->per) {
			if ((rc = record(p, f, v, err)) < 0)
				return rc;
			k = 0;
		}
	}
	if (k != 0)
		return tr_err_at(err, TR_EPARSE, p->lx.name, p->lx.line,
		    f[0].col, "truncated record: %d of %d numbers", k, p->per);
	return 0;
}

/* Duplicate directions: records are put into cells of DUP_TOL degrees,
 * so a twin within DUP_TOL lies in the same or a neighbouring cell. */
struct cell {
	long long	kt, kp;
	size_t		i;
};

static int
cell_cmp(const void *a, const void *b)
{
	const struct cell *x = a, *y = b;

	if (x->kt != y->kt)
		return x->kt < y->kt ? -1 : 1;
	if (x->kp != y->kp)
		return x->kp < y->kp ? -1 : 1;
	return (x->i > y->i) - (x->i < y->i);
}

/* Sort c by cell_cmp.  The cells' numbers (below 2^53) are exact as
 * doubles, so the order of (kt, kp, i) is that of the direction keys
 * (kt, kp, i), which tr_num_dirkey_sort finds in the file's runs (its
 * rings) faster than qsort: the same order, cell_cmp being total. */
static void
sort_cells(struct cell *c, size_t n)
{
	struct tr_num_dirkey *k;
	size_t i;

	if ((k = malloc((n ? n : 1) * sizeof(*k))) == NULL) {
		qsort(c, n, sizeof(*c), cell_cmp);
		return;
	}
	for (i = 0; i < n; i++) {
		k[i].theta_deg = (double)c[i].kt;
		k[i].phi_deg = (double)c[i].kp;
		k[i].index = c[i].i;
	}
	if (tr_num_dirkey_sort(k, n) == 0)
		for (i = 0; i < n; i++) {
			c[i].kt = (long long)k[i].theta_deg;
			c[i].kp = (long long)k[i].phi_deg;
			c[i].i = k[i].index;
		}
	else
		qsort(c, n, sizeof(*c), cell_cmp);
	free(k);
}

static struct cell
cell_of(const struct rec *r, size_t i)
{
	struct cell c;

	c.kt = (long long)floor(r->theta / DUP_TOL);
	c.kp = (long long)floor(r->phi / DUP_TOL);
	if (c.kp >= PHI_CELLS)
		c.kp = PHI_CELLS - 1;
	c.i = i;
	return c;
}

static int
same_dir(const struct rec *a, const struct rec *b)
{
	double dphi = fabs(a->phi - b->phi);

	if (dphi > 180.0)
		dphi = 360.0 - dphi;
	return fabs(a->theta - b->theta) <= DUP_TOL && dphi <= DUP_TOL;
}

/* A record before i in cell (kt, kp) with record i's direction, or NONE.
 * c is sorted; within a cell entries are in file order. */
static size_t
twin_in_cell(const struct rec *r, const struct cell *c, size_t n, size_t i,
    long long kt, long long kp)
{
	struct cell key = { kt, kp, 0 };
	size_t lo = 0, hi = n, mid;

	while (lo < hi) {
		mid = lo + (hi - lo) / 2;
		if (cell_cmp(&c[mid], &key) < 0)
			lo = mid + 1;
		else
			hi = mid;
	}
	for (; lo < n && c[lo].kt == kt && c[lo].kp == kp && c[lo].i < i; lo++)
		if (same_dir(&r[c[lo].i], &r[i]))
			return c[lo].i;
	return NONE;
}

static size_t
earlier_twin(const struct rec *r, const struct cell *c, size_t n, size_t i)
{
	struct cell me = cell_of(&r[i], i);
	long long dt, dp;
	size_t j;

	for (dt = -1; dt <= 1; dt++)
		for (dp = -1; dp <= 1; dp++) {
			j = twin_in_cell(r, c, n, i, me.kt + dt,
			    (me.kp + dp + PHI_CELLS) % PHI_CELLS);
			if (j != NONE)
				return j;
		}
	return NONE;
}

/* Can any two records be twins?  Twins lie in the same or neighbouring
 * cells (|dkt| <= 1, |dkp| <= 1 around the circle), and c is sorted, so
 * neighbouring cells are next to each other in c: within a row (one kt)
 * the kp of consecutive entries, across rows the kt of consecutive rows.
 * 0 when no pair of records is that close (then there is no duplicate);
 * 1 when some pair may be (then the exact search below decides). */
static int
may_have_twins(const struct cell *c, size_t n)
{
	size_t i, row = 0;

	for (i = 1; i <= n; i++) {
		if (i < n && c[i].kt == c[row].kt) {
			if (c[i].kp - c[i - 1].kp <= 1)
				return 1;
			continue;
		}
		/* Row [row, i): its ends meet around the circle? */
		if (i - row > 1 && c[row].kp + PHI_CELLS - c[i - 1].kp <= 2)
			return 1;
		if (i < n && c[i].kt - c[row].kt <= 1)
			return 1;
		row = i;
	}
	return 0;
}

static int
check_duplicates(struct pab *p, struct tr_err *err)
{
	struct cell *c;
	size_t i, j;
	int rc = 0;

	if ((c = malloc(p->n * sizeof(*c))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < p->n; i++)
		c[i] = cell_of(&p->r[i], i);
	sort_cells(c, p->n);
	if (!may_have_twins(c, p->n)) {
		free(c);
		return 0;
	}
	for (i = 0; i < p->n && rc == 0; i++)
		if ((j = earlier_twin(p->r, c, p->n, i)) != NONE)
			rc = tr_err_at(err, TR_EPARSE, p->lx.name, p->r[i].line,
			    p->r[i].col, "duplicate outgoing direction (same "
			    "as line %ld)", p->r[j].line);
	free(c);
	return rc;
}

/* After the last line: the file-wide checks, then fill out. */
static int
finish(struct pab *p, struct tr_incidence *out, struct tr_err *err)
{
	size_t i;
	int rc;

	if (p->n == 0)
		return tr_err_at(err, TR_EPARSE, p->lx.name, 0, 0,
		    "no data records");
	if (p->datapoints_line != 0 && (size_t)p->datapoints != p->n)
		return tr_err_at(err, TR_EPARSE, p->lx.name,
		    p->datapoints_line, 1, "'#datapoints_in_file:' says %ld, "
		    "the file has %zu records", p->datapoints, p->n);
	if ((rc = check_duplicates(p, err)) < 0 ||
	    (rc = tr_incidence_alloc(out, p->n, 0, err)) < 0)
		return rc;
	out->theta_in_deg = p->theta_in;
	out->phi_in_deg = p->phi_in;
	for (i = 0; i < p->n; i++) {
		out->theta_deg[i] = p->r[i].theta;
		out->phi_deg[i] = p->r[i].phi;
		out->value[i] = p->r[i].value;
	}
	return 0;
}

static int
parse(struct pab *p, struct tr_incidence *out, struct tr_err *err)
{
	long seen[N_KEYS] = { 0 };
	int rc;

	while ((rc = tr_ingest__lex_next(&p->lx, err)) > 0) {
		if (p->lx.buf[0] == '#')
			rc = header_line(p, seen, err);
		else if (!tr_ingest__lex_blank(&p->lx))
			rc = data_line(p, err);
		if (rc < 0)
			return rc;
	}
	return rc < 0 ? rc : finish(p, out, err);
}

int
tr_ingest_pabopto(const char *name, const unsigned char *data, size_t len,
    enum tr_kind kind, enum tr_side side, struct tr_incidence *out,
    struct tr_pab_info *info, struct tr_err *err)
{
	struct pab *p;
	int rc;

	memset(out, 0, sizeof(*out));
	if (info != NULL)
		memset(info, 0, sizeof(*info));
	if ((kind != TR_KIND_BTDF && kind != TR_KIND_BRDF) ||
	    (side != TR_SIDE_FRONT && side != TR_SIDE_BACK))
		return tr_err_set(err, TR_EUSAGE, "bad kind or side");
	if ((p = calloc(1, sizeof(*p))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	p->kind = kind;
	p->side = side;
	p->per = 3;
	p->datapoints = -1;
	if ((rc = tr_ingest__lex_init(&p->lx, name, data, len, err)) == 0)
		rc = parse(p, out, err);
	if (rc < 0)
		tr_incidence_release(out);
	else if (info != NULL)
		*info = p->info;
	free(p->r);
	free(p);
	return rc;
}
