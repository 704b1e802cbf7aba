/* check_data.c - rules about the measurement itself: noise-floor,
 * coverage and provenance-complete (docs/qa.md). */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "num/harmonic.h"
#include "qa/qa_int.h"

/* Codes of the "kind" column of the coverage and provenance tables. */
enum { K_BTDF = 0, K_BRDF = 1, K_SPHERE_T = 2, K_SPHERE_R = 3 };

static const char *const kind_label[] = {
	"btdf", "brdf", "sphere transmittance", "sphere reflectance"
};

static int
set_kind(const struct tr_gonio_set *gs)
{
	return gs->kind == TR_KIND_BTDF ? K_BTDF : K_BRDF;
}

static int
curve_kind(const struct tr_sphere_curve *cv)
{
	return cv->quantity == TR_Q_TRANSMITTANCE ? K_SPHERE_T : K_SPHERE_R;
}

static const char *const nf_cols[] = {
	"set", "theta_in", "phi_in", "mean_bsdf", "low_signal",
	"share_below", "amp_below", "amp_ripple", "amp_above", "n_bands",
	"ripple", "detection_limit", NULL
};

/* Coherent azimuthal harmonics o-1, o, o+1 of one incidence, each
 * relative to its band's mean: least-squares fits of harmonics 0..o+1 in
 * theta_out bands of band_deg (num/harmonic.h), averaged over the bands
 * that determine them (the artefact has the same phase in every band,
 * noise averages out).  Amplitudes in amp[3]; returns the number of
 * bands, or a negative TR_E* code. */
static int
harmonics(const struct tr_incidence *inc, int o, double band_deg,
    double amp[3], struct tr_err *err)
{
	double re[3] = { 0, 0, 0 }, im[3] = { 0, 0, 0 }, lo;
	struct tr_num_harm hf;
	size_t *idx, k, nb;
	int h, rc, nbands = 0, last;

	if ((idx = malloc((inc->n ? inc->n : 1) * sizeof(size_t))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (lo = 0; lo < 90; lo += band_deg) {
		last = lo + band_deg >= 90;
		for (k = nb = 0; k < inc->n; k++)
			if (inc->theta_deg[k] >= lo && (inc->theta_deg[k] <
			    lo + band_deg || last))
				idx[nb++] = k;
		rc = tr_num_harm_fit(inc->theta_deg, inc->phi_deg, inc->value,
		    idx, nb, o + 1, &hf, err);
		if (rc < 0) {
			free(idx);
			return rc;
		}
		if (rc > 0 || !(hf.a[0] > 0))
			continue;
		for (h = 0; h < 3; h++) {
			re[h] += hf.a[o - 1 + h] / hf.a[0];
			im[h] += hf.b[o - 1 + h] / hf.a[0];
		}
		nbands++;
	}
	free(idx);
	for (h = 0; h < 3; h++)
		amp[h] = nbands ? hypot(re[h], im[h]) / nbands : NAN;
	return nbands;
}

int
tr_qa__check_noise(struct tr_qa__ctx *c, struct tr_qa_result *r,
    struct tr_err *err)
{
	const struct tr_qa_profile *p = c->p;
	size_t i, j, k, ninc = 0, nlow = 0, nrip = 0, nrip_low = 0;
	size_t nbelow = 0, nsamp = 0, n_xml = 0, nbl = 0;
	double wbelow = 0, wall = 0, max_amp = NAN, lim_min = NAN, row[12];
	double max_share = NAN, sh;
	char list[96] = "", dflt[96] = "", bl_list[96] = "";
	int o = p->ripple_order < 1 ? 1 : p->ripple_order, rc, any_dflt = 0;

	tr_qa__table_cols(r, nf_cols);
	for (i = 0; i < c->n_sets; i++) {
		const struct tr_qa__set *s = &c->sets[i];
		double lim = s->det_limit;

		/* A BSDF XML matrix is processed data (WINDOW, genBSDF): with
		 * no detection limit given, its small values are data, not a
		 * noise floor to judge. */
		if (s->from_xml && s->det_default) {
			n_xml++;
			continue;
		}
		any_dflt |= s->det_default;
		if (!(lim >= lim_min))
			lim_min = lim;
		for (j = 0; j < s->gs->n_inc; j++) {
			const struct tr_incidence *inc = &s->gs->inc[j];
			const struct tr_num_quad *q = &s->quad[j];
			double wb = 0, amp[3], mean;
			size_t nb = 0;
			int low, rip, nr;

			for (k = 0; k < inc->n; k++)
				if (inc->value[k] < lim) {
					nb++;
					wb += q->weight_sr[k];
				}
			mean = q->covered_sr > 0 ? s->tau[j] / q->covered_sr :
			    0;
			low = mean < p->low_signal_factor * lim;
			if ((nr = harmonics(inc, o, p->ripple_band_deg, amp,
			    err)) < 0)
				return nr;
			sh = q->covered_sr > 0 ? wb / q->covered_sr : NAN;
			rip = nr > 0 && amp[1] >= p->ripple_min_amp &&
			    amp[1] >= p->ripple_ratio * fmax(amp[0], amp[2]);
			row[0] = (double)s->index;
			row[1] = inc->theta_in_deg;
			row[2] = inc->phi_in_deg;
			row[3] = mean;
			row[4] = low;
			row[5] = sh;
			row[6] = amp[0];
			row[7] = amp[1];
			row[8] = amp[2];
			row[9] = (double)nr;
			row[10] = rip;
			row[11] = lim;
			if ((rc = tr_qa__table_row(r, row, err)) < 0)
				return rc;
			ninc++;
			nlow += low;
			nrip += rip;
			nrip_low += rip && low;
			if (rip)
				tr_qa__list_add(list, sizeof(list),
				    inc->theta_in_deg);
			if (rip && !(amp[1] <= max_amp))
				max_amp = amp[1];
			if (!(sh <= max_share))
				max_share = sh;
			if (sh > p->below_limit_warn) {
				nbl++;
				tr_qa__list_add(bl_list, sizeof(bl_list),
				    inc->theta_in_deg);
			}
			nbelow += nb;
			nsamp += inc->n;
			wbelow += wb;
			wall += q->covered_sr;
		}
	}
	tr_qa__metric(r, "n_incidences", (double)ninc);
	tr_qa__metric(r, "detection_limit", lim_min);
	tr_qa__metric(r, "detection_limit_is_default", any_dflt);
	tr_qa__metric(r, "n_xml_sets_skipped", (double)n_xml);
	if (any_dflt)
		snprintf(dflt, sizeof(dflt), " (the profile's default: no "
		    "detection limit given)");
	tr_qa__metric(r, "share_below_limit", wall > 0 ? wbelow / wall : NAN);
	tr_qa__metric(r, "share_below_limit_count", nsamp ?
	    (double)nbelow / (double)nsamp : NAN);
	tr_qa__metric(r, "max_share_below_limit", max_share);
	tr_qa__metric(r, "n_below_limit_warn", (double)nbl);
	tr_qa__metric(r, "n_low_signal", (double)nlow);
	tr_qa__metric(r, "ripple_order", o);
	tr_qa__metric(r, "n_ripple", (double)nrip);
	tr_qa__metric(r, "n_ripple_low_signal", (double)nrip_low);
	tr_qa__metric(r, "max_ripple_amp", max_amp);
	if (ninc == 0) {
		r->verdict = TR_QA_NA;
		if (n_xml > 0)
			tr_qa__reason(r, "BSDF XML matrices only, with no "
			    "detection limit given: processed data, whose "
			    "small values are not a noise floor to judge");
		else
			tr_qa__reason(r, "no goniophotometer data");
		return 0;
	}
	if (nrip > 0 && nbl > 0) {
		r->verdict = TR_QA_WARN;
		tr_qa__reason(r, "%d-fold azimuthal ripple at %zu incidences "
		    "(theta_in %s), %zu of them low-signal: an instrument "
		    "artefact near the detection limit; and up to %.0f%% of "
		    "the outgoing hemisphere below the detection limit %g "
		    "sr^-1%s at %zu incidences (theta_in %s)", o, nrip, list,
		    nrip_low, 100 * max_share, lim_min, dflt, nbl, bl_list);
	} else if (nrip > 0) {
		r->verdict = TR_QA_WARN;
		tr_qa__reason(r, "%d-fold azimuthal ripple at %zu incidences "
		    "(theta_in %s), %zu of them low-signal: an instrument "
		    "artefact near the detection limit", o, nrip, list,
		    nrip_low);
	} else if (nbl > 0) {
		r->verdict = TR_QA_WARN;
		tr_qa__reason(r, "up to %.0f%% of the outgoing hemisphere "
		    "below the detection limit %g sr^-1%s at %zu incidences "
		    "(theta_in %s); %.1f%% over all", 100 * max_share, lim_min,
		    dflt, nbl, bl_list, 100 * wbelow / wall);
	} else {
		r->verdict = TR_QA_PASS;
		tr_qa__reason(r, "%.1f%% of the outgoing hemisphere below the "
		    "detection limit %g sr^-1%s; no %d-fold ripple (%zu "
		    "low-signal incidences)", wall > 0 ? 100 * wbelow / wall :
		    0.0, lim_min, dflt, o, nlow);
	}
	return 0;
}

static const char *const cov_cols[] = {
	"kind", "index", "side", "theta_min", "theta_max", "max_step",
	"max_gap_deg", "uncovered_max", "verdict", NULL
};

static int
dbl_cmp(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;

	return a < b ? -1 : a > b;
}

/* Range and largest step of the distinct values of v (sorted in place;
 * values within tm of each other count once). */
static void
range_step(double *v, size_t n, double tm, double *lo, double *hi,
    double *step)
{
	size_t k;
	double last;

	*lo = *hi = *step = NAN;
	if (n == 0)
		return;
	qsort(v, n, sizeof(double), dbl_cmp);
	*lo = v[0];
	*hi = v[n - 1];
	last = v[0];
	for (k = 1; k < n; k++) {
		if (v[k] - last <= tm)
			continue;
		if (!(v[k] - last <= *step))
			*step = v[k] - last;
		last = v[k];
	}
}

struct cov_state {
	enum tr_qa_verdict v;
	char	what[200];
	enum tr_qa_verdict what_v;
	size_t	more;
};

/* Angles that all lie within 0 .. pi/2 (and reach past 0.5, so that it
 * is not a tiny range near normal incidence) read as degrees are what
 * a file written in radians looks like. */
#define RADIANS_LIKELY(hi)	((hi) > 0.5 && (hi) <= M_PI / 2 + 1e-6)

static void	cov_note(struct cov_state *cs, enum tr_qa_verdict v,
		    const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Keep the first of the worst findings for the reason; count the rest. */
static void
cov_note(struct cov_state *cs, enum tr_qa_verdict v, const char *fmt, ...)
{
	va_list ap;

	if (v == TR_QA_PASS)
		return;
	if (cs->what[0] != '\0' && v <= cs->what_v) {
		cs->more++;
		return;
	}
	if (cs->what[0] != '\0')
		cs->more++;
	va_start(ap, fmt);
	vsnprintf(cs->what, sizeof(cs->what), fmt, ap);
	va_end(ap);
	cs->what_v = v;
}

static int
cov_set(struct tr_qa__ctx *c, const struct tr_qa__set *s,
    struct tr_qa_result *r, struct cov_state *cs, double *gap_max,
    double *unc_max, size_t *nholes, struct tr_err *err)
{
	const struct tr_qa_profile *p = c->p;
	const struct tr_gonio_set *gs = s->gs;
	const char *lab = kind_label[set_kind(gs)];
	const char *sd = tr_side_name(gs->side);
	double *th, lo, hi, step, gap_set = 0, unc_set = 0, row[9], tm;
	enum tr_qa_verdict vi = TR_QA_PASS, vh = TR_QA_PASS, v;
	struct tr_num_gap_ws *ws;
	size_t j;
	int rc;

	tm = p->theta_match_deg;
	if ((rc = tr_num_gap_ws_new(&ws, err)) < 0)
		return rc;
	if ((th = malloc((gs->n_inc ? gs->n_inc : 1) * sizeof(double))) ==
	    NULL) {
		tr_num_gap_ws_free(ws);
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	for (j = 0; j < gs->n_inc; j++) {
		double gap;

		th[j] = gs->inc[j].theta_in_deg;
		tr_num_max_gap_ws(ws, &s->quad[j], &gs->inc[j], &gap);
		gap_set = fmax(gap_set, gap);
		unc_set = fmax(unc_set, s->quad[j].uncovered_frac);
		if (gap > p->max_hole_deg ||
		    s->quad[j].uncovered_frac > p->uncovered_warn)
			(*nholes)++;
	}
	tr_num_gap_ws_free(ws);
	range_step(th, gs->n_inc, tm, &lo, &hi, &step);
	free(th);
	if (gs->n_inc >= 3 && RADIANS_LIKELY(hi)) {
		vi = TR_QA_FAIL;
		cov_note(cs, vi, "%s %s: incidence angles end at %g deg: "
		    "radians? (%g rad = %.0f deg)", lab, sd, hi, hi,
		    hi * 180 / M_PI);
	} else if (gs->n_inc == 0 || lo > tm ||
	    hi < p->inc_theta_min_deg - tm) {
		vi = TR_QA_FAIL;
		cov_note(cs, vi, "%s %s: incidences do not span 0 to 60 deg "
		    "(up to %g)", lab, sd, hi);
	} else if (hi < p->inc_theta_good_deg - tm) {
		vi = TR_QA_WARN;
		cov_note(cs, vi, "%s %s: incidences reach only %g deg "
		    "(ideally 75)", lab, sd, hi);
	} else if (step > p->inc_step_max_deg + tm) {
		vi = TR_QA_WARN;
		cov_note(cs, vi, "%s %s: theta_in steps up to %g deg", lab, sd,
		    step);
	}
	if (gap_set > 2 * p->max_hole_deg || unc_set > p->uncovered_fail)
		vh = TR_QA_FAIL;
	else if (gap_set > p->max_hole_deg || unc_set > p->uncovered_warn)
		vh = TR_QA_WARN;
	if (gap_set > p->max_hole_deg)
		cov_note(cs, vh, "%s %s: holes in the outgoing hemisphere up "
		    "to %.0f deg across", lab, sd, gap_set);
	else
		cov_note(cs, vh, "%s %s: %.1f%% of the outgoing hemisphere "
		    "uncovered", lab, sd, 100 * unc_set);
	v = tr_qa__worse(vi, vh);
	row[0] = set_kind(gs);
	row[1] = (double)s->index;
	row[2] = gs->side;
	row[3] = lo;
	row[4] = hi;
	row[5] = step;
	row[6] = gap_set;
	row[7] = unc_set;
	row[8] = v;
	cs->v = tr_qa__worse(cs->v, v);
	*gap_max = fmax(*gap_max, gap_set);
	*unc_max = fmax(*unc_max, unc_set);
	return tr_qa__table_row(r, row, err);
}

int
tr_qa__check_coverage(struct tr_qa__ctx *c, struct tr_qa_result *r,
    struct tr_err *err)
{
	const struct tr_qa_profile *p = c->p;
	struct cov_state cs;
	double gap_max = NAN, unc_max = NAN, tmax[2] = { NAN, NAN };
	double smin = NAN, smax = NAN, sstep = NAN, row[9], tm;
	size_t i, k, nholes = 0;
	int rc;

	memset(&cs, 0, sizeof(cs));
	cs.v = TR_QA_NA;
	tm = p->theta_match_deg;
	tr_qa__table_cols(r, cov_cols);
	if (c->n_sets > 0)
		gap_max = unc_max = 0;
	for (i = 0; i < c->n_sets; i++) {
		const struct tr_gonio_set *gs = c->sets[i].gs;
		int kd = set_kind(gs);

		if ((rc = cov_set(c, &c->sets[i], r, &cs, &gap_max, &unc_max,
		    &nholes, err)) < 0)
			return rc;
		for (k = 0; k < gs->n_inc; k++)
			if (!(gs->inc[k].theta_in_deg <= tmax[kd]))
				tmax[kd] = gs->inc[k].theta_in_deg;
	}
	for (i = 0; i < c->sub->n_curves; i++) {
		const struct tr_sphere_curve *cv = &c->sub->curves[i];
		const char *lab = kind_label[curve_kind(cv)];
		const char *sd = tr_side_name(cv->side);
		enum tr_qa_verdict vr, vs;
		double lo, hi, step, *th;

		if ((th = malloc((cv->n ? cv->n : 1) * sizeof(double))) == NULL)
			return tr_err_set(err, TR_ENOMEM, "out of memory");
		if (cv->n > 0)
			memcpy(th, cv->theta_deg, cv->n * sizeof(double));
		range_step(th, cv->n, 1e-9, &lo, &hi, &step);
		free(th);
		if (lo <= tm && hi >= p->sphere_theta_good_deg - tm)
			vr = TR_QA_PASS;
		else if (lo <= p->sphere_step_max_deg + tm &&
		    hi >= p->sphere_theta_min_deg - tm)
			vr = TR_QA_WARN;
		else
			vr = TR_QA_FAIL;
		if (cv->n >= 2 && step <= p->sphere_step_good_deg + tm)
			vs = TR_QA_PASS;
		else if (cv->n >= 2 && step <= p->sphere_step_max_deg + tm)
			vs = TR_QA_WARN;
		else
			vs = TR_QA_FAIL;
		if (cv->n >= 3 && RADIANS_LIKELY(hi))
			cov_note(&cs, vr = TR_QA_FAIL, "%s %s: angles end at %g "
			    "deg: radians? (%g rad = %.0f deg)", lab, sd, hi,
			    hi, hi * 180 / M_PI);
		else if (lo > tm)
			cov_note(&cs, vr, "%s %s: starts at %g deg, not 0",
			    lab, sd, lo);
		else
			cov_note(&cs, vr, "%s %s: ends at %g deg (ideally 75)",
			    lab, sd, hi);
		cov_note(&cs, vs, "%s %s: steps up to %g deg (ideally 5)", lab,
		    sd, step);
		row[0] = curve_kind(cv);
		row[1] = (double)i;
		row[2] = cv->side;
		row[3] = lo;
		row[4] = hi;
		row[5] = step;
		row[6] = NAN;
		row[7] = NAN;
		row[8] = tr_qa__worse(vr, vs);
		cs.v = tr_qa__worse(cs.v, row[8]);
		if ((rc = tr_qa__table_row(r, row, err)) < 0)
			return rc;
		if (curve_kind(cv) == K_SPHERE_T) {
			if (!(lo >= smin))
				smin = lo;
			if (!(hi <= smax))
				smax = hi;
			if (!(step <= sstep))
				sstep = step;
		}
	}
	r->verdict = cs.v;
	tr_qa__metric(r, "btdf_theta_in_max", tmax[K_BTDF]);
	tr_qa__metric(r, "brdf_theta_in_max", tmax[K_BRDF]);
	tr_qa__metric(r, "max_gap_deg", gap_max);
	tr_qa__metric(r, "uncovered_frac_max", unc_max);
	tr_qa__metric(r, "n_incidences_with_holes", (double)nholes);
	tr_qa__metric(r, "sphere_theta_min", smin);
	tr_qa__metric(r, "sphere_theta_max", smax);
	tr_qa__metric(r, "sphere_step_max", sstep);
	if (cs.v == TR_QA_NA)
		tr_qa__reason(r, "no measurements");
	else if (cs.v == TR_QA_PASS)
		tr_qa__reason(r, "incidences, outgoing hemispheres (largest "
		    "hole %.0f deg) and sphere curves cover the required "
		    "range", isfinite(gap_max) ? gap_max : 0.0);
	else if (cs.more > 0)
		tr_qa__reason(r, "%s; and %zu more", cs.what, cs.more);
	else
		tr_qa__reason(r, "%s", cs.what);
	return 0;
}

static const char *const pv_cols[] = {
	"kind", "index", "side", "n_missing_required",
	"n_missing_recommended", "verdict", NULL
};

static int
blank(const char *s)
{
	if (s == NULL)
		return 1;
	for (; *s != '\0'; s++)
		if (!isspace((unsigned char)*s))
			return 0;
	return 1;
}

/* YYYY-MM-DD with a month 01..12 and a day 01..31. */
static int
is_date(const char *s)
{
	int i, m, d;

	if (s == NULL || strlen(s) != 10 || s[4] != '-' || s[7] != '-')
		return 0;
	for (i = 0; i < 10; i++)
		if (i != 4 && i != 7 && !isdigit((unsigned char)s[i]))
			return 0;
	m = (s[5] - '0') * 10 + (s[6] - '0');
	d = (s[8] - '0') * 10 + (s[9] - '0');
	return m >= 1 && m <= 12 && d >= 1 && d <= 31;
}

struct pv_state {
	enum tr_qa_verdict v;
	char	req[200], rec[200];	/* the first sets lacking fields */
	size_t	n_req, n_rec;		/* missing fields, all sets */
};

static void
missing(char *buf, size_t len, size_t *count, int *first,
    const char *label, const char *side, size_t index, const char *field)
{
	size_t n = strlen(buf);

	(*count)++;
	if (n + 8 >= len)
		return;
	if (*first && n == 0)
		snprintf(buf + n, len - n, "%s %s (%zu) lacks '%s'", label,
		    side, index, field);
	else if (*first)
		snprintf(buf + n, len - n, "; %s %s (%zu) lacks '%s'", label,
		    side, index, field);
	else
		snprintf(buf + n, len - n, ", '%s'", field);
	*first = 0;
}

static int
pv_one(struct pv_state *ps, struct tr_qa_result *r,
    const struct tr_provenance *pr, int kind, size_t index,
    enum tr_side side, int unc_column, int xml, struct tr_err *err)
{
	const char *lab = kind_label[kind], *sd = tr_side_name(side);
	size_t nreq = ps->n_req, nrec = ps->n_rec;
	int gonio = (kind == K_BTDF || kind == K_BRDF) && !xml, f1 = 1,
	    f2 = 1;
	double row[6];
	enum tr_qa_verdict v;

	if (blank(pr->lab))
		missing(ps->req, sizeof(ps->req), &ps->n_req, &f1, lab, sd,
		    index, "lab");
	/* A BSDF XML file (WINDOW, genBSDF) is processed data: who made it
	 * is required; the instrument, date and uncertainty of the
	 * measurement behind it are recommended; the goniophotometer's
	 * illuminated diameter, detector solid angle and detection limit
	 * do not apply. */
	if (blank(pr->instrument))
		missing(xml ? ps->rec : ps->req, sizeof(ps->req), xml ?
		    &ps->n_rec : &ps->n_req, xml ? &f2 : &f1, lab, sd, index,
		    "instrument");
	if (!is_date(pr->measured_on))
		missing(xml ? ps->rec : ps->req, sizeof(ps->req), xml ?
		    &ps->n_rec : &ps->n_req, xml ? &f2 : &f1, lab, sd, index,
		    "measured_on");
	if (!(pr->relative_uncertainty > 0) && !unc_column)
		missing(xml ? ps->rec : ps->req, sizeof(ps->req), xml ?
		    &ps->n_rec : &ps->n_req, xml ? &f2 : &f1, lab, sd, index,
		    "relative_uncertainty");
	if (gonio && !(pr->illuminated_diameter_mm > 0))
		missing(ps->req, sizeof(ps->req), &ps->n_req, &f1, lab, sd,
		    index, "illuminated_diameter_mm");
	if (blank(pr->method))
		missing(ps->rec, sizeof(ps->rec), &ps->n_rec, &f2, lab, sd,
		    index, "method");
	if (blank(pr->operator_name))
		missing(ps->rec, sizeof(ps->rec), &ps->n_rec, &f2, lab, sd,
		    index, "operator");
	if (blank(pr->sample_id))
		missing(ps->rec, sizeof(ps->rec), &ps->n_rec, &f2, lab, sd,
		    index, "sample_id");
	if (blank(pr->sample_size))
		missing(ps->rec, sizeof(ps->rec), &ps->n_rec, &f2, lab, sd,
		    index, "sample_size");
	if (blank(pr->orientation))
		missing(ps->rec, sizeof(ps->rec), &ps->n_rec, &f2, lab, sd,
		    index, "orientation");
	if (gonio && !(pr->detection_limit >= 0))
		missing(ps->rec, sizeof(ps->rec), &ps->n_rec, &f2, lab, sd,
		    index, "detection_limit");
	if (gonio && !(pr->detector_solid_angle_sr > 0))
		missing(ps->rec, sizeof(ps->rec), &ps->n_rec, &f2, lab, sd,
		    index, "detector_solid_angle_sr");
	v = ps->n_req > nreq ? TR_QA_FAIL : ps->n_rec > nrec ? TR_QA_WARN :
	    TR_QA_PASS;
	ps->v = tr_qa__worse(ps->v, v);
	row[0] = kind;
	row[1] = (double)index;
	row[2] = side;
	row[3] = (double)(ps->n_req - nreq);
	row[4] = (double)(ps->n_rec - nrec);
	row[5] = v;
	return tr_qa__table_row(r, row, err);
}

int
tr_qa__check_provenance(struct tr_qa__ctx *c, struct tr_qa_result *r,
    struct tr_err *err)
{
	const struct tr_submission *sub = c->sub;
	struct pv_state ps;
	size_t i, k;
	int rc;

	memset(&ps, 0, sizeof(ps));
	ps.v = TR_QA_NA;
	tr_qa__table_cols(r, pv_cols);
	for (i = 0; i < sub->n_sets; i++)
		if ((rc = pv_one(&ps, r, &sub->sets[i].prov,
		    set_kind(&sub->sets[i]), i, sub->sets[i].side, 0,
		    sub->sets[i].format != NULL && strcmp(sub->sets[i].format,
		    "bsdf-xml") == 0, err)) < 0)
			return rc;
	for (i = 0; i < sub->n_curves; i++) {
		const struct tr_sphere_curve *cv = &sub->curves[i];
		int col = cv->uncertainty != NULL && cv->n > 0;

		for (k = 0; col && k < cv->n; k++)
			if (!(cv->uncertainty[k] > 0))
				col = 0;
		if ((rc = pv_one(&ps, r, &cv->prov, curve_kind(cv), i,
		    cv->side, col, 0, err)) < 0)
			return rc;
	}
	r->verdict = ps.v;
	tr_qa__metric(r, "n_sets", (double)(sub->n_sets + sub->n_curves));
	tr_qa__metric(r, "n_missing_required", (double)ps.n_req);
	tr_qa__metric(r, "n_missing_recommended", (double)ps.n_rec);
	if (ps.v == TR_QA_NA)
		tr_qa__reason(r, "no measurements");
	else if (ps.v == TR_QA_FAIL)
		tr_qa__reason(r, "%s", ps.req);
	else if (ps.v == TR_QA_WARN)
		tr_qa__reason(r, "required provenance complete; recommended "
		    "missing: %s", ps.rec);
	else
		tr_qa__reason(r, "all %zu measurement sets carry the required "
		    "and recommended provenance", sub->n_sets + sub->n_curves);
	return 0;
}
