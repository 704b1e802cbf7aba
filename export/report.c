/* report.c - the QA report of one product version as files (report.h):
 * gathers the plot data from the submission and the run, hands it to
 * svg.c, and writes the QA table as Markdown and HTML.  Text goes through
 * tr_xmlw_text (export/xmlw.c), numbers through tr_xmlw_fixed. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "common/image.h"
#include "common/xmlw.h"
#include "export/bsdfplot.h"
#include "export/btdfmap.h"
#include "export/export.h"
#include "export/qaview.h"
#include "export/report.h"
#include "export/svg.h"
#include "num/quad.h"

#define NAME_MAX_LEN	160		/* a file name in dir */
#define LABEL_MAX	512		/* a title or caption */

/* One polar plot: its file and what it shows; its PNG and EXR maps
 * have the same name with their own extension. */
struct plot {
	char		 name[NAME_MAX_LEN];
	char		 png[NAME_MAX_LEN], exr[NAME_MAX_LEN];
	char		 bar[NAME_MAX_LEN];	/* the PNG's colour bar (SVG) */
	size_t		 set, inc;
	struct tr_btdfmap_scale scale;	/* of the PNG */
};

struct report {
	const char			*dir;
	const struct tr_submission	*sub;
	const struct tr_qa_run		*run;
	const char			*slug;
	const char			*pname;		/* product name */
	char				 tname[160];	/* the same, cut for
							 * a plot title */
	const char			*profile;
	char				 ref[160];	/* slug@version */
	const struct tr_report_info	*info;
	void				(*wrote)(const char *, void *);
	void				*arg;
	struct tr_export_out		*out;		/* in memory, when not
							 * NULL (no dir) */
	struct tr_err			*err;
	size_t				 n_plots;
	struct plot			*plots;
	int				 no_maps;	/* no image plugin */
	int				 shared;	/* one colour scale */
	struct tr_svg_stats		 scale;		/* its data: every
							 * BTDF value */
};

/* The file of the product's one colour bar (shared scale). */
#define SCALE_BAR	"btdf-scale.svg"

static const char no_maps_text[] = "not written: this transreg has no "
    "image support (its OpenImageIO plugin, transreg-image.so, is not "
    "installed)";

/* --- small helpers --------------------------------------------------- */

/* snprintf for titles and captions: a long product name is cut, at a
 * character boundary, rather than failing the report. */
static void	say(char *out, size_t len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void
say(char *out, size_t len, const char *fmt, ...)
{
	va_list ap;
	size_t n;
	int rc;

	va_start(ap, fmt);
	rc = vsnprintf(out, len, fmt, ap);
	va_end(ap);
	if (rc < 0) {
		out[0] = '\0';
		return;
	}
	if ((size_t)rc < len)
		return;
	n = strlen(out);		/* truncated: drop a partial character */
	while (n > 0 && ((unsigned char)out[n - 1] & 0xc0) == 0x80)
		n--;
	if (n > 0 && ((unsigned char)out[n - 1] & 0x80))
		n--;
	out[n] = '\0';
}

/* v with prec decimals, or "-" when NaN. */
static const char *
num(char out[TR_XMLW_NUM_MAX], double v, int prec)
{
	if (!isfinite(v))
		snprintf(out, TR_XMLW_NUM_MAX, "-");
	else
		tr_xmlw_fixed(out, v, prec);
	return out;
}

/* An angle: an integer when whole, else up to two decimals. */
static const char *
angle(char out[TR_XMLW_NUM_MAX], double deg)
{
	tr_xmlw_fixed_trim(out, deg, 2);
	return out;
}

/* s cut to at most max characters (UTF-8), with an ellipsis when cut. */
static void
cut_name(char *out, size_t len, const char *s, size_t max)
{
	size_t i = 0, nch = 0;

	while (s[i] != '\0' && nch < max) {
		i++;
		while (((unsigned char)s[i] & 0xc0) == 0x80)
			i++;
		nch++;
	}
	if (s[i] == '\0')
		say(out, len, "%s", s);
	else
		say(out, len, "%.*s\xe2\x80\xa6", (int)i, s);
}

static int
make_dirs(const char *dir, struct tr_err *err)
{
	char p[TR_REPORT_PATH_MAX];
	size_t n = strlen(dir), i;
	struct stat st;

	if (n == 0)
		return tr_err_set(err, TR_EUSAGE, "empty output directory");
	if (n >= sizeof(p))
		return tr_err_at(err, TR_EIO, dir, 0, 0, "path too long");
	memcpy(p, dir, n + 1);
	for (i = 1; i <= n; i++) {
		char c = p[i];

		if ((c != '/' && c != '\0') || p[i - 1] == '/')
			continue;
		p[i] = '\0';
		if (mkdir(p, 0777) != 0 && errno != EEXIST)
			return tr_err_sys(err, TR_EIO, p,
			    "cannot create directory");
		if (stat(p, &st) != 0)
			return tr_err_sys(err, TR_EIO, p, "cannot stat");
		if (!S_ISDIR(st.st_mode))
			return tr_err_at(err, TR_EIO, p, 0, 0,
			    "not a directory");
		p[i] = c;
	}
	return 0;
}

/* Media type of a report file, by its name. */
static const char *
media_type(const char *name)
{
	size_t n = strlen(name);

	if (n > 4 && strcmp(name + n - 4, ".svg") == 0)
		return "image/svg+xml";
	if (n > 4 && strcmp(name + n - 4, ".png") == 0)
		return "image/png";
	if (n > 4 && strcmp(name + n - 4, ".exr") == 0)
		return "image/x-exr";
	if (n > 5 && strcmp(name + n - 5, ".html") == 0)
		return "text/html";
	return "text/markdown";
}

/* Write w to dir/name (or add it to r->out) and tell the caller. */
static int
emit(struct report *r, struct tr_xmlw *w, const char *name)
{
	char path[TR_REPORT_PATH_MAX];
	size_t n;
	int len, rc;

	if (w->rc < 0)
		return w->rc;
	if (r->out != NULL) {
		struct tr_buf *b;

		if ((rc = tr_export_out_add(r->out, name, media_type(name), &b,
		    r->err)) < 0)
			return rc;
		return tr_buf_add(b, w->buf.data, w->buf.len, r->err);
	}
	n = strlen(r->dir);
	len = snprintf(path, sizeof(path), "%s%s%s", r->dir,
	    n > 0 && r->dir[n - 1] == '/' ? "" : "/", name);
	if (len < 0 || (size_t)len >= sizeof(path))
		return tr_err_at(r->err, TR_EIO, r->dir, 0, 0,
		    "path too long");
	if ((rc = tr_xmlw_write(w, path)) < 0)
		return rc;
	if (r->wrote != NULL)
		r->wrote(path, r->arg);
	return 0;
}

/* emit() for len bytes at data. */
static int
emit_bytes(struct report *r, const unsigned char *data, size_t len,
    const char *name)
{
	struct tr_xmlw w;
	int rc;

	tr_xmlw_init(&w, r->err);
	if ((rc = tr_buf_add(&w.buf, data, len, r->err)) == 0)
		rc = emit(r, &w, name);
	tr_xmlw_release(&w);
	return rc;
}

static const struct tr_sphere_curve *
sphere_curve(const struct tr_submission *sub, enum tr_side side)
{
	size_t i;

	for (i = 0; i < sub->n_curves; i++)
		if (sub->curves[i].quantity == TR_Q_TRANSMITTANCE &&
		    sub->curves[i].side == side && sub->curves[i].n > 0)
			return &sub->curves[i];
	return NULL;
}

/* The absolute uncertainty of point k of cv, as the QA rules take it:
 * the column when every entry is positive, else the provenance's
 * relative uncertainty, else the profile's default. */
static double
sphere_unc(const struct tr_sphere_curve *cv, const struct tr_qa_profile *p,
    size_t k)
{
	size_t i;
	int column = cv->uncertainty != NULL;

	for (i = 0; column && i < cv->n; i++)
		if (!(cv->uncertainty[i] > 0))
			column = 0;
	if (column)
		return cv->uncertainty[k];
	return fabs(cv->value[k]) * (cv->prov.relative_uncertainty > 0 ?
	    cv->prov.relative_uncertainty : p->sphere_default_rel_unc);
}

static double
gonio_rel_unc(const struct tr_gonio_set *gs, const struct tr_qa_profile *p)
{
	if (p->rel_unc >= 0)
		return p->rel_unc;
	if (gs->prov.relative_uncertainty > 0)
		return gs->prov.relative_uncertainty;
	return p->default_rel_unc;
}

/* emit() for export/bsdfplot.c. */
static int
emit_cb(void *arg, struct tr_xmlw *w, const char *name)
{
	return emit(arg, w, name);
}

/* The BSDF XML plots (bands.svg, matrix-*.svg) in the Markdown or HTML
 * page. */
static void
bsdf_links(struct report *r, struct tr_xmlw *w, int html)
{
	const struct tr_bsdf_doc *d;
	char name[160];
	size_t i;

	if (!tr_bsdfplot_has(r->sub))
		return;
	d = &r->sub->docs[0];
	tr_xmlw_printf(w, html ? "<h2>BSDF XML, as it came in</h2>\n<figure>"
	    "<img src=\"bands.svg\" alt=\"T and R against the angle of "
	    "incidence per side and band\"><figcaption>T(&theta;) and "
	    "R(&theta;) per side and band (dashed: not Visible)</figcaption>"
	    "</figure>\n<p>Heat maps of the matrices (log scale):</p>\n<ul>\n" :
	    "\n## BSDF XML, as it came in\n\n![T and R per side and band]"
	    "(bands.svg)\n\nHeat maps of the matrices (log scale):\n\n");
	for (i = 0; i < d->n_blocks; i++) {
		const struct tr_bsdf_block *b = &d->blocks[i];

		if (!tr_bsdfplot_block_plotted(d, i))
			continue;
		tr_bsdfplot_matrix_name(b, name, sizeof(name));
		tr_xmlw_printf(w, html ? "<li><a href=\"%s\">" : "- [", name);
		tr_xmlw_text(w, b->wavelength, html ? 0 : TR_XMLW_MD);
		tr_xmlw_printf(w, " ");
		tr_xmlw_text(w, b->direction, html ? 0 : TR_XMLW_MD);
		tr_xmlw_printf(w, html ? "</a></li>\n" : "](%s)\n", name);
	}
	if (html)
		tr_xmlw_printf(w, "</ul>\n");
}

/* --- transmittance.svg ----------------------------------------------- */

/* The gonio points of the derived side: from the gonio-sphere table
 * when it has rows of that side, else integrated here (no overlap
 * known).  *out is malloc'ed. */
static int
gonio_points(struct report *r, struct tr_svg_tpoint **out, size_t *n,
    double *rel_unc)
{
	const struct tr_qa_run *run = r->run;
	const struct tr_qa_result *gs = &run->results[TR_QA_GONIO_SPHERE];
	const struct tr_qa_table *t = &gs->table;
	struct tr_svg_tpoint *pts;
	size_t i, k, cap = t->nrows;
	int rc;

	*out = NULL;
	*n = 0;
	*rel_unc = NAN;
	for (i = 0; i < r->sub->n_sets; i++)
		if (r->sub->sets[i].kind == TR_KIND_BTDF)
			cap += r->sub->sets[i].n_inc;
	if ((pts = calloc(cap ? cap : 1, sizeof(*pts))) == NULL)
		return tr_err_set(r->err, TR_ENOMEM, "out of memory");
	*out = pts;
	for (i = 0; run->n_results > TR_QA_GONIO_SPHERE && i < t->nrows; i++) {
		double set = tr_qa_table_get(t, i, "set");
		struct tr_svg_tpoint *p = &pts[*n];

		if (!(set >= 0 && set < (double)r->sub->n_sets) ||
		    r->sub->sets[(size_t)set].side != run->derived.side)
			continue;
		p->theta_deg = tr_qa_table_get(t, i, "theta_in");
		p->phi_deg = tr_qa_table_get(t, i, "phi_in");
		p->value = tr_qa_table_get(t, i, "t_gonio");
		p->lo = tr_qa_table_get(t, i, "gonio_lo");
		p->hi = tr_qa_table_get(t, i, "gonio_hi");
		p->overlap = tr_qa_table_get(t, i, "overlap") > 0.5;
		p->normal = p->theta_deg <= run->profile.theta_match_deg;
		(*n)++;
	}
	if (*n > 0) {
		*rel_unc = tr_qa_result_metric(gs, "gonio_rel_unc");
		return 0;
	}
	for (i = 0; i < r->sub->n_sets; i++) {
		const struct tr_gonio_set *s = &r->sub->sets[i];
		double u = gonio_rel_unc(s, &run->profile);

		if (s->kind != TR_KIND_BTDF || s->side != run->derived.side)
			continue;
		if (!isfinite(*rel_unc))
			*rel_unc = u;
		for (k = 0; k < s->n_inc; k++) {
			struct tr_svg_tpoint *p = &pts[*n];
			struct tr_num_quad q;

			if ((rc = tr_num_quad_build(&q, &s->inc[k], s->layout,
			    run->profile.max_hole_deg, r->err)) < 0)
				return rc;
			p->value = tr_num_quad_integrate(&q, s->inc[k].value);
			tr_num_quad_release(&q);
			p->theta_deg = s->inc[k].theta_in_deg;
			p->phi_deg = s->inc[k].phi_in_deg;
			p->lo = p->value * (1 - u);
			p->hi = p->value * (1 + u);
			p->overlap = -1;
			p->normal = p->theta_deg <= run->profile.theta_match_deg;
			(*n)++;
		}
	}
	return 0;
}

static int
write_transmittance(struct report *r)
{
	const struct tr_qa_run *run = r->run;
	const struct tr_qa_result *gs = &run->results[TR_QA_GONIO_SPHERE];
	const struct tr_sphere_curve *cv;
	struct tr_svg_tplot tp;
	struct tr_svg_tpoint *pts = NULL;
	struct tr_xmlw w;
	double *unc = NULL;
	char title[LABEL_MAX], sub[LABEL_MAX], a[TR_XMLW_NUM_MAX];
	char b[TR_XMLW_NUM_MAX];
	size_t i, n = 0;
	int rc;

	tr_xmlw_init(&w, r->err);
	memset(&tp, 0, sizeof(tp));
	if ((rc = gonio_points(r, &pts, &n, &tp.gonio_rel_unc)) < 0)
		goto done;
	if ((cv = sphere_curve(r->sub, run->derived.side)) != NULL) {
		if ((unc = malloc(cv->n * sizeof(double))) == NULL) {
			rc = tr_err_set(r->err, TR_ENOMEM, "out of memory");
			goto done;
		}
		for (i = 0; i < cv->n; i++)
			unc[i] = sphere_unc(cv, &run->profile, i);
		tp.n_sphere = cv->n;
		tp.sphere_theta_deg = cv->theta_deg;
		tp.sphere_value = cv->value;
		tp.sphere_unc = unc;
	}
	say(title, sizeof(title), "%s: hemispherical transmittance, gonio "
	    "against sphere", r->tname);
	if (gs->verdict == TR_QA_NA || run->n_results <= TR_QA_GONIO_SPHERE)
		say(sub, sizeof(sub), "%s \xc2\xb7 %s side \xc2\xb7 %s: %s",
		    r->ref, tr_side_name(run->derived.side), gs->name,
		    tr_qa_verdict_name(gs->verdict));
	else
		say(sub, sizeof(sub), "%s \xc2\xb7 %s side \xc2\xb7 %s: %s, "
		    "%s of %s incidences without overlap", r->ref,
		    tr_side_name(run->derived.side), gs->name,
		    tr_qa_verdict_name(gs->verdict),
		    num(a, tr_qa_result_metric(gs, "n_no_overlap"), 0),
		    num(b, tr_qa_result_metric(gs, "n_angles"), 0));
	tp.title = title;
	tp.subtitle = sub;
	tp.n_gonio = n;
	tp.gonio = pts;
	tp.plane_tol_deg = run->profile.phi_match_deg;
	if ((rc = tr_svg_transmittance(&w, &tp)) == 0)
		rc = emit(r, &w, "transmittance.svg");
done:
	tr_xmlw_release(&w);
	free(unc);
	free(pts);
	return rc;
}

/* --- btdf-*.svg ------------------------------------------------------ */

/* The cells of incidence inc: lattice cells from the quadrature's rings,
 * sectors from their bounds, dots for scattered points. */
static int
cells_of(const struct tr_gonio_set *gs, const struct tr_incidence *inc,
    const struct tr_num_quad *q, struct tr_svg_cell *c)
{
	size_t i;

	for (i = 0; i < inc->n; i++) {
		c[i].value = inc->value[i];
		c[i].theta_deg = inc->theta_deg[i];
		c[i].phi_deg = inc->phi_deg[i];
		c[i].th_lo = c[i].th_hi = inc->theta_deg[i];
		c[i].ph_lo = c[i].ph_hi = inc->phi_deg[i];
		if (gs->layout == TR_LAYOUT_SECTORS) {
			c[i].th_lo = inc->theta_lo_deg[i];
			c[i].th_hi = inc->theta_hi_deg[i];
			c[i].ph_lo = inc->phi_lo_deg[i];
			c[i].ph_hi = inc->phi_hi_deg[i];
		} else if (q->method == TR_NUM_QUAD_LATTICE) {
			const struct tr_num_ring *g = &q->ring[q->ring_of[i]];

			c[i].th_lo = g->lo_deg;
			c[i].th_hi = g->hi_deg;
			if (g->n == 1) {
				c[i].ph_lo = 0;
				c[i].ph_hi = 360;
			} else {
				c[i].ph_lo = inc->phi_deg[i] - g->dphi_deg / 2;
				c[i].ph_hi = inc->phi_deg[i] + g->dphi_deg / 2;
			}
		}
	}
	return 0;
}

/* A colour bar as its own SVG (the PNG maps have none), on the scale
 * of r->scale (shared) or of these n cells. */
static int
write_bar(struct report *r, const char *name, const struct tr_svg_cell *cells,
    size_t n, double det)
{
	struct tr_svg_stats own;
	struct tr_xmlw w;
	double *v = NULL;
	size_t i;
	int rc;

	if (!r->shared) {
		if ((v = malloc((n ? n : 1) * sizeof(double))) == NULL)
			return tr_err_set(r->err, TR_ENOMEM, "out of memory");
		for (i = 0; i < n; i++)
			v[i] = cells[i].value;
		rc = tr_svg_value_stats(v, n, &own);
		free(v);
		if (rc < 0)
			return tr_err_set(r->err, TR_ENOMEM, "out of memory");
	}
	tr_xmlw_init(&w, r->err);
	if ((rc = tr_svg_colour_bar(&w, r->shared ? &r->scale : &own,
	    "BTDF colour bar", "BTDF", det)) == 0)
		rc = emit(r, &w, name);
	tr_xmlw_release(&w);
	return rc;
}

/* The detection limit marked on the colour bars of set gs. */
static double
det_limit(const struct report *r, const struct tr_gonio_set *gs)
{
	const struct tr_qa_profile *prof = &r->run->profile;

	return prof->detection_limit >= 0 ? prof->detection_limit :
	    gs->prov.detection_limit >= 0 ? gs->prov.detection_limit :
	    prof->default_detection_limit;
}

/* The PNG and EXR maps of pl's incidence. */
static int
write_maps(struct report *r, struct plot *pl, const struct tr_svg_cell *cells,
    size_t n, const struct tr_num_quad *q)
{
	double det = det_limit(r, &r->sub->sets[pl->set]);
	unsigned char *png = NULL, *exr = NULL;
	size_t npng = 0, nexr = 0;
	int rc;

	if (r->no_maps)
		return 0;
	if (r->info->no_images) {
		/* Named as a full build would: the plugin's presence decides
		 * as tr_btdfmap_render's TR_ENOTFOUND would. */
		if (tr_image_available(r->err) == TR_ENOTFOUND) {
			r->no_maps = 1;
			tr_err_clear(r->err);
			return 0;
		}
		tr_err_clear(r->err);
		rc = tr_btdfmap_scale_of(cells, n, r->shared ? &r->scale :
		    NULL, &pl->scale, r->err);
		if (rc == 0 && !r->shared)
			rc = write_bar(r, pl->bar, cells, n, det);
		return rc;
	}
	rc = tr_btdfmap_render(cells, n, q->method == TR_NUM_QUAD_NEAREST ?
	    q->nn_radius_deg : 0, r->shared ? &r->scale : NULL, &png, &npng,
	    &exr, &nexr, &pl->scale, r->err);
	if (rc == TR_ENOTFOUND) {	/* the report goes on without maps */
		r->no_maps = 1;
		tr_err_clear(r->err);
		return 0;
	}
	if (rc == 0 && (rc = emit_bytes(r, png, npng, pl->png)) == 0)
		rc = emit_bytes(r, exr, nexr, pl->exr);
	free(png);
	free(exr);
	if (rc == 0 && !r->shared)
		rc = write_bar(r, pl->bar, cells, n, det);
	return rc;
}

static int
write_polar(struct report *r, struct plot *pl)
{
	const struct tr_gonio_set *gs = &r->sub->sets[pl->set];
	const struct tr_incidence *inc = &gs->inc[pl->inc];
	const struct tr_qa_profile *prof = &r->run->profile;
	struct tr_svg_polar pp;
	struct tr_svg_cell *cells = NULL;
	struct tr_num_quad q;
	struct tr_xmlw w;
	char title[LABEL_MAX], sub[LABEL_MAX], note[LABEL_MAX];
	char th[TR_XMLW_NUM_MAX], ph[TR_XMLW_NUM_MAX], tau[TR_XMLW_NUM_MAX];
	int rc;

	memset(&q, 0, sizeof(q));
	tr_xmlw_init(&w, r->err);
	if ((rc = tr_num_quad_build(&q, inc, gs->layout, prof->max_hole_deg,
	    r->err)) < 0)
		goto done;
	if ((cells = calloc(inc->n ? inc->n : 1, sizeof(*cells))) == NULL) {
		rc = tr_err_set(r->err, TR_ENOMEM, "out of memory");
		goto done;
	}
	cells_of(gs, inc, &q, cells);
	say(title, sizeof(title), "BTDF at incidence (\xce\xb8, \xcf\x86) = "
	    "(%s\xc2\xb0, %s\xc2\xb0)", angle(th, inc->theta_in_deg),
	    angle(ph, inc->phi_in_deg));
	say(sub, sizeof(sub), "%s \xc2\xb7 %s", r->tname, r->ref);
	say(note, sizeof(note), "%s face lit, set %zu \xc2\xb7 %zu samples "
	    "\xc2\xb7 hemispherical transmittance %s (integrated)",
	    tr_side_name(gs->side), pl->set, inc->n,
	    num(tau, tr_num_quad_integrate(&q, inc->value), 4));
	memset(&pp, 0, sizeof(pp));
	pp.title = title;
	pp.subtitle = sub;
	pp.note = note;
	pp.quantity = "BTDF";
	pp.theta_in_deg = inc->theta_in_deg;
	pp.phi_in_deg = inc->phi_in_deg;
	pp.transmitted = 1;
	pp.det_limit = det_limit(r, gs);
	pp.scale = r->shared ? &r->scale : NULL;
	pp.n = inc->n;
	pp.cells = cells;
	if ((rc = tr_svg_polar(&w, &pp)) == 0 &&
	    (rc = emit(r, &w, pl->name)) == 0)
		rc = write_maps(r, pl, cells, inc->n, &q);
done:
	tr_xmlw_release(&w);
	tr_num_quad_release(&q);
	free(cells);
	return rc;
}

/* Which incidences of gs get a polar plot: all of them up to
 * POLAR_ALL; of a larger set (a Klems matrix has 145) a handful, the one
 * nearest each of theta_in 0, 15, ..., 75 degrees, nearest azimuth 0
 * among those.  keep[k] is set for the chosen; returns how many. */
#define POLAR_ALL	24
#define POLAR_MAX	48		/* per report: 3 files each, so that a
					 * report stays well inside
					 * TR_EXPORT_MAX_FILES whatever the
					 * number of sets */
static size_t
choose_plots(const struct tr_gonio_set *gs, unsigned char *keep)
{
	static const double want[] = { 0, 15, 30, 45, 60, 75 };
	size_t k, best, n = 0;
	int t;

	memset(keep, 0, gs->n_inc ? gs->n_inc : 1);
	if (gs->n_inc <= POLAR_ALL) {
		memset(keep, 1, gs->n_inc);
		return gs->n_inc;
	}
	for (t = 0; t < (int)(sizeof(want) / sizeof(want[0])); t++) {
		double bd = 1e300;

		for (best = 0, k = 0; k < gs->n_inc; k++) {
			double ph = fmod(gs->inc[k].phi_in_deg, 360.0), d;

			ph = ph > 180 ? 360 - ph : ph < 0 ? -ph : ph;
			d = fabs(gs->inc[k].theta_in_deg - want[t]) * 1000 + ph;
			if (d < bd) {
				bd = d;
				best = k;
			}
		}
		if (!keep[best]) {
			keep[best] = 1;
			n++;
		}
	}
	return n;
}

/* Name the BTDF incidences' plots (choose_plots):
 * btdf[-back]-THETA-PHI[-sN][-K].svg, unique within the report. */
static int
name_plots(struct report *r)
{
	const struct tr_submission *sub = r->sub;
	size_t i, k, j, n = 0, same_side;
	char th[TR_XMLW_NUM_MAX], ph[TR_XMLW_NUM_MAX], extra[32];

	unsigned char *keep;

	for (i = 0; i < sub->n_sets; i++)
		if (sub->sets[i].kind == TR_KIND_BTDF)
			n += sub->sets[i].n_inc;
	if ((r->plots = calloc(n ? n : 1, sizeof(*r->plots))) == NULL ||
	    (keep = malloc(n ? n : 1)) == NULL)
		return tr_err_set(r->err, TR_ENOMEM, "out of memory");
	for (i = 0; i < sub->n_sets; i++) {
		const struct tr_gonio_set *gs = &sub->sets[i];
		size_t first = r->n_plots;

		if (gs->kind != TR_KIND_BTDF)
			continue;
		choose_plots(gs, keep);
		for (same_side = 0, k = 0; k < i; k++)
			if (sub->sets[k].kind == TR_KIND_BTDF &&
			    sub->sets[k].side == gs->side)
				same_side++;
		for (k = 0; k < gs->n_inc; k++) {
			struct plot *pl = &r->plots[r->n_plots];

			if (!keep[k] || r->n_plots >= POLAR_MAX)
				continue;
			extra[0] = '\0';
			if (same_side > 0)
				snprintf(extra, sizeof(extra), "-s%zu", i);
			say(pl->name, sizeof(pl->name), "btdf-%s%s-%s%s.svg",
			    gs->side == TR_SIDE_BACK ? "back-" : "",
			    angle(th, gs->inc[k].theta_in_deg),
			    angle(ph, gs->inc[k].phi_in_deg), extra);
			for (j = first; j < r->n_plots; j++)
				if (strcmp(r->plots[j].name, pl->name) == 0)
					break;
			if (j < r->n_plots)	/* same name after rounding */
				say(pl->name, sizeof(pl->name),
				    "btdf-%s%s-%s%s-%zu.svg", gs->side ==
				    TR_SIDE_BACK ? "back-" : "", th, ph, extra,
				    k);
			n = strlen(pl->name) - 4;	/* without ".svg" */
			say(pl->png, sizeof(pl->png), "%.*s.png", (int)n,
			    pl->name);
			say(pl->exr, sizeof(pl->exr), "%.*s.exr", (int)n,
			    pl->name);
			if (r->shared)
				say(pl->bar, sizeof(pl->bar), SCALE_BAR);
			else
				say(pl->bar, sizeof(pl->bar), "%.*s-scale.svg",
				    (int)n, pl->name);
			pl->set = i;
			pl->inc = k;
			r->n_plots++;
		}
	}
	free(keep);
	return 0;
}

/* --- qa.md and index.html -------------------------------------------- */

/* The source of a derived quantity as the report shows it: "-" for
 * none. */
static const char *
quantity_source(const struct tr_qa_view_value *q)
{
	return q->source == NULL || strcmp(q->source, "none") == 0 ? "-" :
	    q->source;
}

/* After the value of r_specular from the gonio data: its cone. */
static int
shows_cone(const struct tr_qa_view *qv, int k)
{
	return k == TR_QA_VIEW_RS && qv->q[k].source != NULL &&
	    strcmp(qv->q[k].source, "gonio") == 0;
}

/* One row of the gonio-sphere table as text cells. */
struct gsrow {
	char	set[TR_XMLW_NUM_MAX], th[TR_XMLW_NUM_MAX], ph[TR_XMLW_NUM_MAX];
	char	tg[TR_XMLW_NUM_MAX], glo[TR_XMLW_NUM_MAX], ghi[TR_XMLW_NUM_MAX];
	char	ts[TR_XMLW_NUM_MAX], slo[TR_XMLW_NUM_MAX], shi[TR_XMLW_NUM_MAX];
	char	ratio[TR_XMLW_NUM_MAX], unc[TR_XMLW_NUM_MAX];
	int	overlap;
};

static void
gs_row(const struct tr_qa_table *t, size_t i, struct gsrow *g)
{
	num(g->set, tr_qa_table_get(t, i, "set"), 0);
	angle(g->th, tr_qa_table_get(t, i, "theta_in"));
	angle(g->ph, tr_qa_table_get(t, i, "phi_in"));
	num(g->tg, tr_qa_table_get(t, i, "t_gonio"), 4);
	num(g->glo, tr_qa_table_get(t, i, "gonio_lo"), 4);
	num(g->ghi, tr_qa_table_get(t, i, "gonio_hi"), 4);
	num(g->ts, tr_qa_table_get(t, i, "t_sphere"), 4);
	num(g->slo, tr_qa_table_get(t, i, "sphere_lo"), 4);
	num(g->shi, tr_qa_table_get(t, i, "sphere_hi"), 4);
	num(g->ratio, tr_qa_table_get(t, i, "ratio"), 3);
	num(g->unc, 100 * tr_qa_table_get(t, i, "uncovered_frac"), 1);
	g->overlap = tr_qa_table_get(t, i, "overlap") > 0.5;
}

static void
plot_caption(const struct report *r, const struct plot *pl, char *out,
    size_t len)
{
	const struct tr_incidence *inc = &r->sub->sets[pl->set].inc[pl->inc];
	char th[TR_XMLW_NUM_MAX], ph[TR_XMLW_NUM_MAX];

	say(out, len, "\xce\xb8_in %s\xc2\xb0, \xcf\x86_in %s\xc2\xb0",
	    angle(th, inc->theta_in_deg), angle(ph, inc->phi_in_deg));
}

/* The colour scale of a map as text: "0 to 0.25" (linear) or the
 * decades "10^-2 to 10^0" (html: with <sup>). */
static void
scale_text(const struct plot *pl, int html, char *out, size_t len)
{
	char a[TR_XMLW_NUM_MAX], b[TR_XMLW_NUM_MAX];

	tr_xmlw_fixed_trim(a, pl->scale.lo, 4);
	tr_xmlw_fixed_trim(b, pl->scale.hi, 4);
	if (pl->scale.log)
		say(out, len, html ? "10<sup>%.0f</sup> to 10<sup>%.0f</sup> "
		    "sr<sup>\xe2\x88\x92" "1</sup>, logarithmic" : "10^%.0f to "
		    "10^%.0f sr\xe2\x81\xbb\xc2\xb9, logarithmic", pl->scale.lo,
		    pl->scale.hi);
	else
		say(out, len, html ? "%s to %s sr<sup>\xe2\x88\x92" "1</sup>, "
		    "linear" : "%s to %s sr\xe2\x81\xbb\xc2\xb9, linear", a, b);
}

static int
write_md(struct report *r)
{
	const struct tr_qa_run *run = r->run;
	const struct tr_qa_result *gs = &run->results[TR_QA_GONIO_SPHERE];
	const int M = TR_XMLW_MD;
	struct tr_qa_view qv;
	struct tr_xmlw w;
	struct gsrow g;
	char v[TR_XMLW_NUM_MAX], cap[LABEL_MAX];
	size_t i;
	int k, rc;

	tr_qa_view_from_run(&qv, run, r->profile);
	tr_xmlw_init(&w, r->err);
	tr_xmlw_printf(&w, "# QA report: ");
	tr_xmlw_text(&w, r->pname, M);
	tr_xmlw_printf(&w, "\n\n- product: ");
	tr_xmlw_text(&w, r->slug, M);
	if (r->info->version > 0)
		tr_xmlw_printf(&w, ", version %d", r->info->version);
	if (r->info->created_at != NULL) {
		tr_xmlw_printf(&w, " (created ");
		tr_xmlw_text(&w, r->info->created_at, M);
		tr_xmlw_printf(&w, ")");
	}
	if (r->sub->manufacturer_name != NULL) {
		tr_xmlw_printf(&w, "\n- manufacturer: ");
		tr_xmlw_text(&w, r->sub->manufacturer_name, M);
	}
	tr_xmlw_printf(&w, "\n- QA ruleset: %s, profile ", qv.ruleset);
	tr_xmlw_text(&w, qv.profile, M);
	tr_xmlw_printf(&w, "\n- verdict: **%s**\n\n## Checks\n\n"
	    "| check | rule version | verdict | reason |\n"
	    "| --- | ---: | --- | --- |\n", qv.verdict);
	for (i = 0; i < qv.n_checks; i++) {
		const struct tr_qa_view_check *c = &qv.check[i];

		tr_xmlw_printf(&w, "| ");
		tr_xmlw_text(&w, c->name, M);
		tr_xmlw_printf(&w, " | %d | %s | ", c->version, c->verdict);
		tr_xmlw_text(&w, c->reason, M);
		tr_xmlw_printf(&w, " |\n");
	}
	tr_xmlw_printf(&w, "\n## Derived quantities (%s side)\n\n"
	    "| quantity | value | source |\n| --- | ---: | --- |\n", qv.side);
	for (k = 0; k < TR_QA_VIEW_NQ; k++) {
		tr_xmlw_printf(&w, "| %s | %s | %s", tr_qa_view_label(k),
		    num(v, qv.q[k].value, 4), quantity_source(&qv.q[k]));
		if (shows_cone(&qv, k))
			tr_xmlw_printf(&w, ", %s\xc2\xb0 cone",
			    angle(v, qv.cone_half_angle_deg));
		tr_xmlw_printf(&w, " |\n");
	}
	tr_xmlw_printf(&w, "\n## Gonio against sphere, per incidence\n\n"
	    "From the %s check (%s): T_g integrates each BTDF incidence, T_s "
	    "is the sphere curve at the same angle; the ranges are the value "
	    "\xc2\xb1 its uncertainty, and the check asks that they overlap."
	    "\n\n", gs->name, tr_qa_verdict_name(gs->verdict));
	if (gs->table.nrows == 0)
		tr_xmlw_printf(&w, "No common angles: the check needs a BTDF "
		    "set and a sphere transmittance curve of the same side.\n");
	else
		tr_xmlw_printf(&w, "| set | \xce\xb8_in (\xc2\xb0) | "
		    "\xcf\x86_in (\xc2\xb0) | T_g | T_g range | T_s | "
		    "T_s range | overlap | T_g/T_s | uncovered (%%) |\n"
		    "| ---: | ---: | ---: | ---: | --- | ---: | --- | --- | "
		    "---: | ---: |\n");
	for (i = 0; i < gs->table.nrows; i++) {
		gs_row(&gs->table, i, &g);
		tr_xmlw_printf(&w, "| %s | %s | %s | %s | %s\xe2\x80\x93%s | %s "
		    "| %s\xe2\x80\x93%s | %s | %s | %s |\n", g.set, g.th, g.ph,
		    g.tg, g.glo, g.ghi, g.ts, g.slo, g.shi, g.overlap ? "yes" :
		    "**no**", g.ratio, g.unc);
	}
	if (gs->table.dropped > 0)
		tr_xmlw_printf(&w, "\n(%zu more rows not kept by the check)\n",
		    gs->table.dropped);
	bsdf_links(r, &w, 0);
	tr_xmlw_printf(&w, "\n## Plots\n\n![T_dh(\xce\xb8_in), gonio against "
	    "sphere](transmittance.svg)\n\n[transmittance.svg]"
	    "(transmittance.svg): T_dh against the angle of incidence, the "
	    "sphere curve with its error bars and the gonio points per "
	    "\xcf\x86_in plane; shaded: angles where the error bars do not "
	    "overlap.\n\nBTDF polar plots (radius \xce\xb8_out, angle "
	    "\xcf\x86_out; colour: BTDF in sr\xe2\x81\xbb\xc2\xb9):\n");
	for (i = 0; i < r->n_plots; i++) {
		const struct tr_gonio_set *s = &r->sub->sets[r->plots[i].set];

		if (i == 0 || r->plots[i].set != r->plots[i - 1].set)
			tr_xmlw_printf(&w, "\n- BTDF %s side (set %zu):",
			    tr_side_name(s->side), r->plots[i].set);
		plot_caption(r, &r->plots[i], cap, sizeof(cap));
		tr_xmlw_printf(&w, "%s [", i == 0 || r->plots[i].set !=
		    r->plots[i - 1].set ? "" : ",");
		tr_xmlw_text(&w, cap, M);
		tr_xmlw_printf(&w, "](%s)", r->plots[i].name);
	}
	tr_xmlw_printf(&w, "%s", r->n_plots ? "\n" : "\nNone: no BTDF set.\n");
	if (r->n_plots > 0 && r->no_maps)
		tr_xmlw_printf(&w, "\nBTDF maps: %s.\n", no_maps_text);
	if (r->n_plots > 0 && !r->no_maps)
		tr_xmlw_printf(&w, "\nBTDF maps (PNG: false colour, %s; "
		    "EXR: the BTDF in sr\xe2\x81\xbb\xc2\xb9 as 32-bit "
		    "float, NaN where not measured; both equidistant, "
		    "\xcf\x86_out 0 to the right, counter-clockwise):\n\n",
		    r->shared ? "one colour scale for every incidence of the "
		    "product, its bar with ticks in [" SCALE_BAR "](" SCALE_BAR
		    ")" : "each incidence on its own colour scale, its bar "
		    "with ticks in btdf-THETA-PHI-scale.svg");
	for (i = 0; !r->no_maps && i < r->n_plots; i++) {
		char sc[LABEL_MAX];

		plot_caption(r, &r->plots[i], cap, sizeof(cap));
		scale_text(&r->plots[i], 0, sc, sizeof(sc));
		tr_xmlw_printf(&w, "- set %zu, ", r->plots[i].set);
		tr_xmlw_text(&w, cap, M);
		tr_xmlw_printf(&w, ": [%s](%s) (colour bar %s), [%s](%s)\n",
		    r->plots[i].png, r->plots[i].png, sc, r->plots[i].exr,
		    r->plots[i].exr);
	}
	rc = emit(r, &w, "qa.md");
	tr_xmlw_release(&w);
	tr_qa_view_release(&qv);
	return rc;
}

static const char html_head[] =
    "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    "<meta name=\"viewport\" content=\"width=device-width, "
    "initial-scale=1\">\n<title>";

static const char html_style[] =
    "</title>\n<style>\n"
    "body { font-family: \"DejaVu Sans\", Verdana, sans-serif; "
    "margin: 2em auto; max-width: 72em; padding: 0 1em; color: #222; }\n"
    "table { border-collapse: collapse; margin: 1em 0; }\n"
    "th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; "
    "text-align: left; vertical-align: top; }\n"
    "td.n { text-align: right; font-variant-numeric: tabular-nums; }\n"
    ".pass { background: #e3f3e3; } .warn { background: #fbf0c8; }\n"
    ".fail { background: #f8d4d4; } .not-applicable { color: #777; }\n"
    ".no { background: #f8d4d4; font-weight: bold; }\n"
    "figure { display: inline-block; margin: 0.5em; }\n"
    "figcaption { text-align: center; font-size: 0.9em; }\n"
    "</style>\n</head>\n<body>\n";

static int
write_html(struct report *r)
{
	const struct tr_qa_run *run = r->run;
	const struct tr_qa_result *gs = &run->results[TR_QA_GONIO_SPHERE];
	struct tr_qa_view qv;
	struct tr_xmlw w;
	struct gsrow g;
	char v[TR_XMLW_NUM_MAX], cap[LABEL_MAX];
	size_t i;
	int k, rc;

	tr_qa_view_from_run(&qv, run, r->profile);
	tr_xmlw_init(&w, r->err);
	tr_xmlw_printf(&w, "%s", html_head);
	tr_xmlw_printf(&w, "QA report: ");
	tr_xmlw_text(&w, r->pname, 0);
	tr_xmlw_printf(&w, "%s<h1>QA report: ", html_style);
	tr_xmlw_text(&w, r->pname, 0);
	tr_xmlw_printf(&w, "</h1>\n<ul>\n<li>product: ");
	tr_xmlw_text(&w, r->slug, 0);
	if (r->info->version > 0)
		tr_xmlw_printf(&w, ", version %d", r->info->version);
	if (r->info->created_at != NULL) {
		tr_xmlw_printf(&w, " (created ");
		tr_xmlw_text(&w, r->info->created_at, 0);
		tr_xmlw_printf(&w, ")");
	}
	tr_xmlw_printf(&w, "</li>\n");
	if (r->sub->manufacturer_name != NULL) {
		tr_xmlw_printf(&w, "<li>manufacturer: ");
		tr_xmlw_text(&w, r->sub->manufacturer_name, 0);
		tr_xmlw_printf(&w, "</li>\n");
	}
	tr_xmlw_printf(&w, "<li>QA ruleset: %s, profile ", qv.ruleset);
	tr_xmlw_text(&w, qv.profile, 0);
	tr_xmlw_printf(&w, "</li>\n<li>verdict: <strong class=\"%s\">%s"
	    "</strong></li>\n</ul>\n<h2>Checks</h2>\n<table>\n<tr><th>check"
	    "</th><th>rule version</th><th>verdict</th><th>reason</th></tr>\n",
	    qv.verdict, qv.verdict);
	for (i = 0; i < qv.n_checks; i++) {
		const struct tr_qa_view_check *c = &qv.check[i];

		tr_xmlw_printf(&w, "<tr><td>");
		tr_xmlw_text(&w, c->name, 0);
		tr_xmlw_printf(&w, "</td><td class=\"n\">%d</td><td "
		    "class=\"%s\">%s</td><td>", c->version, c->verdict,
		    c->verdict);
		tr_xmlw_text(&w, c->reason, 0);
		tr_xmlw_printf(&w, "</td></tr>\n");
	}
	tr_xmlw_printf(&w, "</table>\n<h2>Derived quantities (%s side)</h2>\n"
	    "<table>\n<tr><th>quantity</th><th>value</th><th>source</th>"
	    "</tr>\n", qv.side);
	for (k = 0; k < TR_QA_VIEW_NQ; k++) {
		tr_xmlw_printf(&w, "<tr><td>");
		tr_xmlw_text(&w, tr_qa_view_label(k), 0);
		tr_xmlw_printf(&w, "</td><td class=\"n\">%s</td><td>%s",
		    num(v, qv.q[k].value, 4), quantity_source(&qv.q[k]));
		if (shows_cone(&qv, k))
			tr_xmlw_printf(&w, ", %s\xc2\xb0 cone",
			    angle(v, qv.cone_half_angle_deg));
		tr_xmlw_printf(&w, "</td></tr>\n");
	}
	tr_xmlw_printf(&w, "</table>\n<h2>Gonio against sphere, per incidence"
	    "</h2>\n<p>From the ");
	tr_xmlw_text(&w, gs->name, 0);
	tr_xmlw_printf(&w, " check (%s): T<sub>g</sub> integrates each BTDF "
	    "incidence, T<sub>s</sub> is the sphere curve at the same angle; "
	    "the ranges are the value \xc2\xb1 its uncertainty, and the check "
	    "asks that they overlap.</p>\n", tr_qa_verdict_name(gs->verdict));
	if (gs->table.nrows == 0)
		tr_xmlw_printf(&w, "<p>No common angles: the check needs a BTDF "
		    "set and a sphere transmittance curve of the same side."
		    "</p>\n");
	else
		tr_xmlw_printf(&w, "<table>\n<tr><th>set</th><th>\xce\xb8"
		    "<sub>in</sub> (\xc2\xb0)</th><th>\xcf\x86<sub>in</sub> "
		    "(\xc2\xb0)</th><th>T<sub>g</sub></th><th>T<sub>g</sub> "
		    "range</th><th>T<sub>s</sub></th><th>T<sub>s</sub> range"
		    "</th><th>overlap</th><th>T<sub>g</sub>/T<sub>s</sub></th>"
		    "<th>uncovered (%%)</th></tr>\n");
	for (i = 0; i < gs->table.nrows; i++) {
		gs_row(&gs->table, i, &g);
		tr_xmlw_printf(&w, "<tr><td class=\"n\">%s</td><td class=\"n\">"
		    "%s</td><td class=\"n\">%s</td><td class=\"n\">%s</td>"
		    "<td class=\"n\">%s\xe2\x80\x93%s</td>"
		    "<td class=\"n\">%s</td>"
		    "<td class=\"n\">%s\xe2\x80\x93%s</td><td%s>%s</td>"
		    "<td class=\"n\">%s</td><td class=\"n\">%s</td></tr>\n",
		    g.set, g.th, g.ph, g.tg, g.glo, g.ghi, g.ts, g.slo, g.shi,
		    g.overlap ? "" : " class=\"no\"", g.overlap ? "yes" : "no",
		    g.ratio, g.unc);
	}
	if (gs->table.nrows > 0)
		tr_xmlw_printf(&w, "</table>\n");
	if (gs->table.dropped > 0)
		tr_xmlw_printf(&w, "<p>(%zu more rows not kept by the check)"
		    "</p>\n", gs->table.dropped);
	bsdf_links(r, &w, 1);
	tr_xmlw_printf(&w, "<h2>Plots</h2>\n<figure><a href=\"transmittance."
	    "svg\"><img src=\"transmittance.svg\" width=\"800\" height=\"500\" "
	    "alt=\"T_dh against the angle of incidence, gonio against sphere"
	    "\"></a><figcaption>T<sub>dh</sub> against the angle of incidence: "
	    "the sphere curve with its error bars and the gonio points per "
	    "\xcf\x86<sub>in</sub> plane; shaded: angles where the error bars "
	    "do not overlap</figcaption></figure>\n");
	for (i = 0; i < r->n_plots; i++) {
		const struct tr_gonio_set *s = &r->sub->sets[r->plots[i].set];

		if (i == 0 || r->plots[i].set != r->plots[i - 1].set)
			tr_xmlw_printf(&w, "%s<h3>BTDF, %s side (set %zu)</h3>\n"
			    "<p>Radius \xce\xb8<sub>out</sub>, angle "
			    "\xcf\x86<sub>out</sub>; colour: BTDF in "
			    "sr<sup>\xe2\x88\x92" "1</sup>.</p>\n<div>\n",
			    i ? "</div>\n" : "", tr_side_name(s->side),
			    r->plots[i].set);
		plot_caption(r, &r->plots[i], cap, sizeof(cap));
		tr_xmlw_printf(&w, "<figure><a href=\"%s\"><img src=\"%s\" "
		    "width=\"600\" height=\"560\" alt=\"BTDF polar plot, ",
		    r->plots[i].name, r->plots[i].name);
		tr_xmlw_text(&w, cap, 0);
		tr_xmlw_printf(&w, "\"></a><figcaption>");
		tr_xmlw_text(&w, cap, 0);
		tr_xmlw_printf(&w, "</figcaption></figure>\n");
	}
	if (r->n_plots > 0 && r->no_maps)
		tr_xmlw_printf(&w, "</div>\n<h2>BTDF maps</h2>\n<p>%s.</p>\n"
		    "<div>\n", no_maps_text);
	if (r->n_plots > 0 && !r->no_maps)
		tr_xmlw_printf(&w, "</div>\n<h2>BTDF maps</h2>\n<p>False "
		    "colour, equidistant (radius \xce\xb8<sub>out</sub>, "
		    "\xcf\x86<sub>out</sub> 0 to the right, counter-clockwise), "
		    "%s, the colour bar beside each map; grey: not measured. "
		    "Each map's EXR holds the BTDF in sr<sup>\xe2\x88\x92" "1"
		    "</sup> as 32-bit float (NaN where not measured).</p>\n"
		    "<div>\n", r->shared ? "one colour scale for every "
		    "incidence of the product" : "each incidence on its own "
		    "colour scale");
	for (i = 0; !r->no_maps && i < r->n_plots; i++) {
		char sc[LABEL_MAX];

		plot_caption(r, &r->plots[i], cap, sizeof(cap));
		scale_text(&r->plots[i], 1, sc, sizeof(sc));
		tr_xmlw_printf(&w, "<figure><img src=\"%s\" width=\"%d\" "
		    "height=\"%d\" alt=\"BTDF map, ", r->plots[i].png,
		    TR_BTDFMAP_PNG_WIDTH, TR_BTDFMAP_SIDE);
		tr_xmlw_text(&w, cap, 0);
		tr_xmlw_printf(&w, "\"><img src=\"%s\" width=\"190\" "
		    "height=\"300\" alt=\"colour bar, BTDF in sr\xe2\x81\xbb"
		    "\xc2\xb9\">", r->plots[i].bar);
		tr_xmlw_printf(&w, "<figcaption>set %zu, ", r->plots[i].set);
		tr_xmlw_text(&w, cap, 0);
		tr_xmlw_printf(&w, "<br>bar: %s<br><a href=\"%s\">float map "
		    "(EXR)</a></figcaption></figure>\n", sc, r->plots[i].exr);
	}
	tr_xmlw_printf(&w, "%s</body>\n</html>\n", r->n_plots ? "</div>\n" :
	    "<p>No BTDF polar plots: no BTDF set.</p>\n");
	rc = emit(r, &w, "index.html");
	tr_xmlw_release(&w);
	tr_qa_view_release(&qv);
	return rc;
}

/* --- the whole report ------------------------------------------------ */

/* The product's colour scale: fitted to every value of every BTDF
 * incidence, so that all its polar plots and maps share one scale and
 * show how the transmission falls off with the angle of incidence. */
static int
product_scale(struct report *r)
{
	const struct tr_submission *sub = r->sub;
	size_t i, k, n = 0, m = 0;
	double *v;
	int rc;

	for (i = 0; i < sub->n_sets; i++)
		if (sub->sets[i].kind == TR_KIND_BTDF)
			for (k = 0; k < sub->sets[i].n_inc; k++)
				n += sub->sets[i].inc[k].n;
	if ((v = malloc((n ? n : 1) * sizeof(double))) == NULL)
		return tr_err_set(r->err, TR_ENOMEM, "out of memory");
	for (i = 0; i < sub->n_sets; i++)
		if (sub->sets[i].kind == TR_KIND_BTDF)
			for (k = 0; k < sub->sets[i].n_inc; k++) {
				const struct tr_incidence *inc =
				    &sub->sets[i].inc[k];

				memcpy(v + m, inc->value, inc->n *
				    sizeof(double));
				m += inc->n;
			}
	rc = tr_svg_value_stats(v, m, &r->scale);
	free(v);
	return rc < 0 ? tr_err_set(r->err, TR_ENOMEM, "out of memory") : 0;
}

/* The plots as the caller of tr_report_build_maps sees them: the same
 * caption and scale text as qa.md. */
static int
tell_maps(const struct report *r, struct tr_report_map **maps,
    size_t *n_maps)
{
	struct tr_report_map *m;
	size_t i;

	if (r->n_plots == 0)
		return 0;
	if ((m = calloc(r->n_plots, sizeof(*m))) == NULL)
		return tr_err_set(r->err, TR_ENOMEM, "out of memory");
	for (i = 0; i < r->n_plots; i++) {
		const struct plot *pl = &r->plots[i];

		say(m[i].svg, sizeof(m[i].svg), "%s", pl->name);
		if (!r->no_maps) {
			say(m[i].png, sizeof(m[i].png), "%s", pl->png);
			say(m[i].exr, sizeof(m[i].exr), "%s", pl->exr);
			say(m[i].bar, sizeof(m[i].bar), "%s", pl->bar);
			scale_text(pl, 0, m[i].scale, sizeof(m[i].scale));
		}
		plot_caption(r, pl, m[i].caption, sizeof(m[i].caption));
		m[i].set = pl->set;
	}
	*maps = m;
	*n_maps = r->n_plots;
	return 0;
}

static int
build(const char *dir, struct tr_export_out *out,
    const struct tr_submission *sub, const struct tr_qa_run *run,
    const struct tr_report_info *info,
    void (*wrote)(const char *path, void *arg), void *arg,
    struct tr_report_map **maps, size_t *n_maps, struct tr_err *err)
{
	static const struct tr_report_info no_info = { NULL, 0, NULL, NULL,
	    0, 0 };
	struct report r;
	size_t i;
	int rc;

	memset(&r, 0, sizeof(r));
	if (info == NULL)
		info = &no_info;
	r.dir = dir;
	r.out = out;
	r.sub = sub;
	r.run = run;
	r.info = info;
	r.wrote = wrote;
	r.arg = arg;
	r.err = err;
	r.slug = info->product ? info->product : sub->product_slug ?
	    sub->product_slug : "product";
	r.pname = sub->product_name ? sub->product_name : r.slug;
	cut_name(r.tname, sizeof(r.tname), r.pname, 48);
	r.profile = info->profile ? info->profile : "default";
	if (info->version > 0)
		snprintf(r.ref, sizeof(r.ref), "%s@%d", r.slug, info->version);
	else
		snprintf(r.ref, sizeof(r.ref), "%s", r.slug);
	if (run->n_results != TR_QA_N_RULES)
		return tr_err_set(err, TR_EUSAGE, "the QA run has %zu results, "
		    "expected %d", run->n_results, TR_QA_N_RULES);
	r.shared = !info->per_incidence_scale;
	if (r.shared && (rc = product_scale(&r)) < 0)
		goto done;
	if ((out == NULL && (rc = make_dirs(dir, err)) < 0) ||
	    (rc = name_plots(&r)) < 0)
		goto done;
	if ((rc = write_transmittance(&r)) < 0 ||
	    (rc = tr_bsdfplot_write(r.sub, r.tname, emit_cb, &r, err)) < 0)
		goto done;
	for (i = 0; i < r.n_plots; i++)
		if ((rc = write_polar(&r, &r.plots[i])) < 0)
			goto done;
	/* The one colour bar of the shared scale, for every map. */
	if (r.shared && r.n_plots > 0 && !r.no_maps && (rc = write_bar(&r,
	    SCALE_BAR, NULL, 0, det_limit(&r, &r.sub->sets[r.plots[0].set])))
	    < 0)
		goto done;
	if ((rc = write_md(&r)) < 0 || (rc = write_html(&r)) < 0)
		goto done;
	if (maps != NULL)
		rc = tell_maps(&r, maps, n_maps);
done:
	free(r.plots);
	return rc;
}

int
tr_report_write(const char *dir, const struct tr_submission *sub,
    const struct tr_qa_run *run, const struct tr_report_info *info,
    void (*wrote)(const char *path, void *arg), void *arg,
    struct tr_err *err)
{
	return build(dir, NULL, sub, run, info, wrote, arg, NULL, NULL, err);
}

int
tr_report_build(struct tr_export_out *out, const struct tr_submission *sub,
    const struct tr_qa_run *run, const struct tr_report_info *info,
    struct tr_err *err)
{
	return build("", out, sub, run, info, NULL, NULL, NULL, NULL, err);
}

int
tr_report_build_maps(struct tr_export_out *out, struct tr_report_map **maps,
    size_t *n_maps, const struct tr_submission *sub,
    const struct tr_qa_run *run, const struct tr_report_info *info,
    struct tr_err *err)
{
	*maps = NULL;
	*n_maps = 0;
	return build("", out, sub, run, info, NULL, NULL, maps, n_maps, err);
}
