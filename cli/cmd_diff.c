/* cmd_diff.c - transreg diff PRODUCT@A PRODUCT@B [--json]: what changed
 * between two versions, optical values first: T(theta) per sphere angle
 * and T_dh(theta_in) per gonio incidence, the derived quantities (T(0),
 * T_dd, R_dh, Rd, Rs), QA verdicts; then the measurement sets, the
 * metadata, provenance fields and raw files.  Measurement sets are paired
 * by (kind, side, band), sphere curves by (quantity, side), never by their
 * position in the manifest.  Exit 0 when nothing differs, 1 when
 * something does (as diff(1)). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "cli/cli.h"
#include "qa/json.h"

struct side {
	struct tr_version	*v;
	struct tr_qa_run	 run;
	char			 label[160];
};

struct differ {
	json_t		*changes;	/* array of {section, what, a, b} */
	int		 json;
	int		 n;
	const char	*section;	/* of the changes emitted now */
	const char	*printed;	/* the last section headed */
};

static json_t *
jstr(const char *s)
{
	return s ? json_string(s) : json_null();
}

static json_t *
jnum(double v)
{
	return isfinite(v) && v >= 0 ? json_real(v) : json_null();
}

static void
emit(struct differ *d, const char *what, json_t *a, json_t *b)
{
	char *sa, *sb;

	if (json_equal(a, b)) {
		json_decref(a);
		json_decref(b);
		return;
	}
	d->n++;
	if (d->json) {
		json_array_append_new(d->changes, json_pack("{s:s, s:s, s:o, "
		    "s:o}", "section", d->section, "what", what, "a", a,
		    "b", b));
		return;
	}
	if (d->printed != d->section) {
		printf(" %s:\n", d->section);
		d->printed = d->section;
	}
	sa = json_dumps(a, JSON_ENCODE_ANY | JSON_REAL_PRECISION(6));
	sb = json_dumps(b, JSON_ENCODE_ANY | JSON_REAL_PRECISION(6));
	printf("  %-44s %s -> %s\n", what, sa ? sa : "?", sb ? sb : "?");
	free(sa);
	free(sb);
	json_decref(a);
	json_decref(b);
}

static void
diff_str(struct differ *d, const char *what, const char *a, const char *b)
{
	emit(d, what, jstr(a), jstr(b));
}

static void
diff_num(struct differ *d, const char *what, double a, double b)
{
	emit(d, what, jnum(a), jnum(b));
}

static void
diff_prov(struct differ *d, const char *pre, const struct tr_provenance *a,
    const struct tr_provenance *b)
{
	char w[128];

#define S(f, name) snprintf(w, sizeof(w), "%s.%s", pre, name); \
	diff_str(d, w, a->f, b->f)
#define N(f, name) snprintf(w, sizeof(w), "%s.%s", pre, name); \
	diff_num(d, w, a->f, b->f)
	S(lab, "lab");
	S(instrument, "instrument");
	S(method, "method");
	S(operator_name, "operator");
	S(measured_on, "measured_on");
	S(sample_id, "sample_id");
	S(sample_size, "sample_size");
	N(illuminated_diameter_mm, "illuminated_diameter_mm");
	N(detector_solid_angle_sr, "detector_solid_angle_sr");
	N(relative_uncertainty, "relative_uncertainty");
	N(detection_limit, "detection_limit");
	S(orientation, "orientation");
	S(notes, "notes");
#undef S
#undef N
}

static size_t
total_samples(const struct tr_gonio_set *s)
{
	size_t i, n = 0;

	for (i = 0; i < s->n_inc; i++)
		n += s->inc[i].n;
	return n;
}

/* The band of a gonio set: for a BSDF XML file the manifest's
 * "wavelength" of the measurement holding that file (default Visible,
 * as the reader's); every other format is photopic, "Visible". */
static const char *
set_band(const struct tr_submission *sub, const struct tr_gonio_set *s)
{
	json_t *root, *ms, *m;
	const char *src, *wl = "Visible";
	size_t i;

	if (s->format == NULL || strcmp(s->format, "bsdf-xml") != 0 ||
	    s->n_inc == 0 || (src = s->inc[0].source) == NULL ||
	    sub->manifest_json == NULL)
		return "Visible";
	if ((root = json_loads(sub->manifest_json, 0, NULL)) == NULL)
		return "Visible";
	ms = json_object_get(root, "measurements");
	json_array_foreach(ms, i, m) {
		const char *f = json_string_value(json_object_get(m, "file"));
		const char *w = json_string_value(json_object_get(m,
		    "wavelength"));

		if (f != NULL && strcmp(f, src) == 0) {
			if (w == NULL)
				break;
			/* The known band names are static strings. */
			if (strcmp(w, "Solar") == 0)
				wl = "Solar";
			else if (strcmp(w, "NIR") == 0)
				wl = "NIR";
			else if (strcmp(w, "Visible") != 0)
				wl = "other band";
			break;
		}
	}
	json_decref(root);
	return wl;
}

static void
set_key(const struct tr_submission *sub, const struct tr_gonio_set *s,
    char *buf, size_t len)
{
	snprintf(buf, len, "%s %s %s", tr_kind_name(s->kind),
	    tr_side_name(s->side), set_band(sub, s));
}

/* The k-th set of sub (0-based) with key, or NULL. */
static const struct tr_gonio_set *
nth_set(const struct tr_submission *sub, const char *key, size_t k)
{
	char kb[96];
	size_t i;

	for (i = 0; i < sub->n_sets; i++) {
		set_key(sub, &sub->sets[i], kb, sizeof(kb));
		if (strcmp(kb, key) == 0 && k-- == 0)
			return &sub->sets[i];
	}
	return NULL;
}

/* Call fn for each pair of sets with the same key: those of a in order,
 * then those of b that a lacks.  A key that occurs twice on a side is
 * paired in order of occurrence, labelled "key #2". */
static void
each_set_pair(struct differ *d, const struct tr_submission *a,
    const struct tr_submission *b, void (*fn)(struct differ *,
    const char *, const struct tr_gonio_set *, const struct tr_gonio_set *))
{
	char key[96], label[120];
	size_t i, k, j;

	for (i = 0; i < a->n_sets + b->n_sets; i++) {
		const struct tr_submission *own = i < a->n_sets ? a : b;
		const struct tr_gonio_set *s = i < a->n_sets ? &a->sets[i] :
		    &b->sets[i - a->n_sets];

		set_key(own, s, key, sizeof(key));
		/* its rank among own's sets with this key */
		for (k = 0, j = 0; &own->sets[j] != s; j++) {
			char kb[96];

			set_key(own, &own->sets[j], kb, sizeof(kb));
			k += strcmp(kb, key) == 0;
		}
		if (own == b && nth_set(a, key, k) != NULL)
			continue;	/* paired already */
		if (k == 0)
			snprintf(label, sizeof(label), "%s", key);
		else
			snprintf(label, sizeof(label), "%s #%zu", key, k + 1);
		fn(d, label, own == a ? s : nth_set(a, key, k),
		    own == b ? s : nth_set(b, key, k));
	}
}

static void
set_summary(struct differ *d, const char *label, const struct tr_gonio_set *x,
    const struct tr_gonio_set *y)
{
	char w[160];

	if (x == NULL || y == NULL) {
		json_t *j = json_string("present");

		snprintf(w, sizeof(w), "%s", label);
		/* j goes to exactly one side; emit takes both. */
		emit(d, w, x ? j : json_null(), y ? j : json_null());
		return;
	}
	snprintf(w, sizeof(w), "%s.format", label);
	diff_str(d, w, x->format, y->format);
	snprintf(w, sizeof(w), "%s.incidences", label);
	emit(d, w, json_integer((json_int_t)x->n_inc),
	    json_integer((json_int_t)y->n_inc));
	snprintf(w, sizeof(w), "%s.samples", label);
	emit(d, w, json_integer((json_int_t)total_samples(x)),
	    json_integer((json_int_t)total_samples(y)));
}

static void
set_prov(struct differ *d, const char *label, const struct tr_gonio_set *x,
    const struct tr_gonio_set *y)
{
	char w[160];

	if (x == NULL || y == NULL)
		return;		/* the set itself is listed */
	snprintf(w, sizeof(w), "%s.provenance", label);
	diff_prov(d, w, &x->prov, &y->prov);
}

/* The curve of sub with quantity q and side sd, or NULL. */
static const struct tr_sphere_curve *
find_curve(const struct tr_submission *sub, enum tr_quantity q,
    enum tr_side sd)
{
	size_t i;

	for (i = 0; i < sub->n_curves; i++)
		if (sub->curves[i].quantity == q && sub->curves[i].side == sd)
			return &sub->curves[i];
	return NULL;
}

static const char *
curve_label(enum tr_quantity q, enum tr_side sd)
{
	if (q == TR_Q_TRANSMITTANCE)
		return sd == TR_SIDE_FRONT ? "sphere-transmittance front" :
		    "sphere-transmittance back";
	return sd == TR_SIDE_FRONT ? "sphere-reflectance front" :
	    "sphere-reflectance back";
}

/* Values per angle over the union of both curves' angles; sym is "T". */
static void
diff_points(struct differ *d, const char *label, const char *sym,
    size_t nx, const double *xt, const double *xv, size_t ny,
    const double *yt, const double *yv)
{
	size_t i = 0, j = 0;
	char w[160];

	while (i < nx || j < ny) {
		double tx = i < nx ? xt[i] : HUGE_VAL;
		double ty = j < ny ? yt[j] : HUGE_VAL;
		double t = tx < ty ? tx : ty;

		snprintf(w, sizeof(w), "%s %s(%g)", label, sym, t);
		emit(d, w, tx == t ? json_real(xv[i]) : json_null(),
		    ty == t ? json_real(yv[j]) : json_null());
		if (tx == t)
			i++;
		if (ty == t)
			j++;
	}
}

/* T(theta) (R(theta)) per angle of the sphere curves, paired by
 * quantity and side. */
static void
diff_curves(struct differ *d, const struct tr_submission *a,
    const struct tr_submission *b)
{
	int q, sd;

	for (q = TR_Q_TRANSMITTANCE; q <= TR_Q_REFLECTANCE; q++)
		for (sd = TR_SIDE_FRONT; sd <= TR_SIDE_BACK; sd++) {
			const struct tr_sphere_curve *x = find_curve(a,
			    (enum tr_quantity)q, (enum tr_side)sd);
			const struct tr_sphere_curve *y = find_curve(b,
			    (enum tr_quantity)q, (enum tr_side)sd);

			if (x == NULL && y == NULL)
				continue;
			diff_points(d, curve_label((enum tr_quantity)q,
			    (enum tr_side)sd), q == TR_Q_TRANSMITTANCE ? "T" :
			    "R", x ? x->n : 0, x ? x->theta_deg : NULL,
			    x ? x->value : NULL, y ? y->n : 0,
			    y ? y->theta_deg : NULL, y ? y->value : NULL);
		}
}

static void
diff_curve_prov(struct differ *d, const struct tr_submission *a,
    const struct tr_submission *b)
{
	char w[160];
	int q, sd;

	for (q = TR_Q_TRANSMITTANCE; q <= TR_Q_REFLECTANCE; q++)
		for (sd = TR_SIDE_FRONT; sd <= TR_SIDE_BACK; sd++) {
			const struct tr_sphere_curve *x = find_curve(a,
			    (enum tr_quantity)q, (enum tr_side)sd);
			const struct tr_sphere_curve *y = find_curve(b,
			    (enum tr_quantity)q, (enum tr_side)sd);

			snprintf(w, sizeof(w), "%s.provenance",
			    curve_label((enum tr_quantity)q, (enum tr_side)sd));
			if (x != NULL && y != NULL)
				diff_prov(d, w, &x->prov, &y->prov);
			else if (x != NULL || y != NULL) {
				json_t *j = json_string("present");

				snprintf(w, sizeof(w), "%s", curve_label(
				    (enum tr_quantity)q, (enum tr_side)sd));
				emit(d, w, x ? j : json_null(),
				    y ? j : json_null());
			}
		}
}

static json_t *
quantity(const struct tr_qa_quantity *q)
{
	return q->source == TR_QA_SRC_NONE || !isfinite(q->value) ?
	    json_null() : json_real(q->value);
}

static void
diff_derived(struct differ *d, const struct tr_qa_run *a,
    const struct tr_qa_run *b)
{
	diff_points(d, "gonio", "T_dh", a->derived.tdh_gonio.n,
	    a->derived.tdh_gonio.theta_deg, a->derived.tdh_gonio.value,
	    b->derived.tdh_gonio.n, b->derived.tdh_gonio.theta_deg,
	    b->derived.tdh_gonio.value);
	emit(d, "derived.T(0)", quantity(&a->derived.t0),
	    quantity(&b->derived.t0));
	emit(d, "derived.T_dd", quantity(&a->derived.tdd),
	    quantity(&b->derived.tdd));
	emit(d, "derived.R_dh", quantity(&a->derived.rdh),
	    quantity(&b->derived.rdh));
	emit(d, "derived.R_diffuse", quantity(&a->derived.rd),
	    quantity(&b->derived.rd));
	emit(d, "derived.R_specular", quantity(&a->derived.rs),
	    quantity(&b->derived.rs));
}

static void
diff_verdicts(struct differ *d, const struct tr_qa_run *a,
    const struct tr_qa_run *b)
{
	size_t i;
	char w[128];

	diff_str(d, "qa", tr_qa_verdict_name(tr_qa_run_verdict(a)),
	    tr_qa_verdict_name(tr_qa_run_verdict(b)));
	for (i = 0; i < a->n_results && i < b->n_results; i++) {
		snprintf(w, sizeof(w), "qa.%s", a->results[i].name);
		diff_str(d, w, tr_qa_verdict_name(a->results[i].verdict),
		    tr_qa_verdict_name(b->results[i].verdict));
	}
}

static void
diff_raw(struct differ *d, const struct tr_submission *a,
    const struct tr_submission *b)
{
	size_t i, j;
	char w[300];

	for (i = 0; i < a->n_raw; i++) {
		for (j = 0; j < b->n_raw; j++)
			if (strcmp(a->raw[i].path, b->raw[j].path) == 0)
				break;
		snprintf(w, sizeof(w), "raw %s", a->raw[i].path);
		emit(d, w, json_string(a->raw[i].sha256), j < b->n_raw ?
		    json_string(b->raw[j].sha256) : json_null());
	}
	for (j = 0; j < b->n_raw; j++) {
		for (i = 0; i < a->n_raw; i++)
			if (strcmp(a->raw[i].path, b->raw[j].path) == 0)
				break;
		if (i == a->n_raw) {
			snprintf(w, sizeof(w), "raw %s", b->raw[j].path);
			emit(d, w, json_null(), json_string(b->raw[j].sha256));
		}
	}
}

static int
load_side(struct cli_ctx *ctx, const char *ref, struct side *s,
    struct tr_err *err)
{
	char slug[128];
	int version;

	if (cli_parse_ref(ref, slug, sizeof(slug), &version) < 0)
		return tr_err_set(err, TR_EUSAGE, "'%s' is not "
		    "PRODUCT[@VERSION]", ref);
	if (tr_db_load_version(ctx->db, slug, version, 0, &s->v, err) < 0)
		return err->code;
	snprintf(s->label, sizeof(s->label), "%s@%d", slug, s->v->version);
	return tr_qa_run_checks(&s->v->sub, NULL, &s->run, err);
}

int
cmd_diff(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "json", no_argument, NULL, 'j' }, { NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct side a, b;
	struct differ d;
	const struct tr_submission *x, *y;
	int c, rc = CLI_EXIT_OK;

	memset(&d, 0, sizeof(d));
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c != 'j')
			return cli_usage_error("diff", "bad option");
		d.json = 1;
	}
	if (optind + 2 != argc)
		return cli_usage_error("diff", "give two PRODUCT@VERSION");
	memset(&a, 0, sizeof(a));
	memset(&b, 0, sizeof(b));
	if (load_side(ctx, argv[optind], &a, &err) < 0 ||
	    load_side(ctx, argv[optind + 1], &b, &err) < 0) {
		rc = err.code == TR_EUSAGE ? cli_usage_error("diff", "%s",
		    err.msg) : cli_fail(&err);
		goto done;
	}
	x = &a.v->sub;
	y = &b.v->sub;
	d.changes = json_array();
	if (!d.json)
		printf("%s -> %s\n", a.label, b.label);
	d.section = "optical";
	diff_curves(&d, x, y);
	diff_derived(&d, &a.run, &b.run);
	d.section = "qa";
	diff_verdicts(&d, &a.run, &b.run);
	d.section = "measurements";
	each_set_pair(&d, x, y, set_summary);
	d.section = "metadata";
	diff_str(&d, "status", a.v->status, b.v->status);
	diff_str(&d, "name", x->product_name, y->product_name);
	diff_str(&d, "type", x->product_type, y->product_type);
	diff_num(&d, "thickness_mm", x->thickness_mm, y->thickness_mm);
	diff_str(&d, "description", x->description, y->description);
	diff_str(&d, "note", x->note, y->note);
	diff_num(&d, "surface.diffuse_reflectance", x->diffuse_reflectance,
	    y->diffuse_reflectance);
	diff_num(&d, "surface.specular_reflectance", x->specular_reflectance,
	    y->specular_reflectance);
	d.section = "provenance";
	each_set_pair(&d, x, y, set_prov);
	diff_curve_prov(&d, x, y);
	d.section = "files";
	diff_str(&d, "content_sha256", x->content_sha256, y->content_sha256);
	diff_raw(&d, x, y);
	if (d.json) {
		json_t *j = json_pack("{s:s, s:s, s:i, s:O}", "a", a.label, "b",
		    b.label, "differences", d.n, "changes", d.changes);

		cli_print_json(j);
		json_decref(j);
	} else if (d.n == 0)
		printf("  no differences\n");
	rc = d.n ? CLI_EXIT_FAIL : CLI_EXIT_OK;
done:
	json_decref(d.changes);
	tr_qa_run_release(&a.run);
	tr_qa_run_release(&b.run);
	tr_version_free(a.v);
	tr_version_free(b.v);
	return rc;
}
