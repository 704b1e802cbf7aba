/* svg.c - the report's plots as SVG (svg.h): the transmittance plot and
 * the polar plots, their colour scale and axis rounding.
 *
 * Coordinates are written with two decimals, colours as #rrggbb; every
 * document is fully determined by its input. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "export/svg.h"
#include "num/angle.h"

#define FONT		"font-family=\"DejaVu Sans, Verdana, sans-serif\""

/* Markup for a subscript, T<sub>g</sub>, followed by more text up to
 * SUB_END; SUBG leaves a space's width after the subscript (renderers
 * drop spaces at the start of a tspan). */
#define SUB(base, sub)	base "<tspan dy=\"3\" font-size=\"0.75em\">" sub \
			"</tspan><tspan dy=\"-3\">"
#define SUBG(base, sub)	base "<tspan dy=\"3\" font-size=\"0.75em\">" sub \
			"</tspan><tspan dy=\"-3\" dx=\"3.5\">"
#define SUB_END		"</tspan>"

/* --- colour scale and axes ------------------------------------------- */

/* The ramp's stops, equally spaced in t.  Chosen for this report: dark
 * indigo, blue, teal, green, pale yellow; luminance rises at each. */
static const struct tr_svg_rgb ramp_stops[] = {
	{  36,  18,  78 },
	{  44,  78, 158 },
	{  32, 146, 148 },
	{ 128, 196,  84 },
	{ 248, 236, 148 }
};
#define N_STOPS	(sizeof(ramp_stops) / sizeof(ramp_stops[0]))

static unsigned char
mix(unsigned char a, unsigned char b, double f)
{
	double v = (double)a + ((double)b - (double)a) * f;

	return (unsigned char)lround(fmin(255.0, fmax(0.0, v)));
}

struct tr_svg_rgb
tr_svg_ramp(double t)
{
	struct tr_svg_rgb c;
	double x;
	size_t k;

	if (!(t > 0))
		t = 0;			/* also NaN */
	if (t > 1)
		t = 1;
	x = t * (double)(N_STOPS - 1);
	k = (size_t)floor(x);
	if (k >= N_STOPS - 1)
		return ramp_stops[N_STOPS - 1];
	x -= (double)k;
	c.r = mix(ramp_stops[k].r, ramp_stops[k + 1].r, x);
	c.g = mix(ramp_stops[k].g, ramp_stops[k + 1].g, x);
	c.b = mix(ramp_stops[k].b, ramp_stops[k + 1].b, x);
	return c;
}

void
tr_svg_nice_axis(double lo, double hi, int max_ticks, struct tr_svg_axis *a)
{
	static const double steps[] = { 1, 2, 2.5, 5, 10 };
	double raw, mag, m = 10;
	size_t i;

	if (!isfinite(lo))
		lo = 0;
	if (!isfinite(hi) || hi <= lo)
		hi = lo + 1;
	if (max_ticks < 1)
		max_ticks = 1;
	raw = (hi - lo) / max_ticks;
	mag = pow(10, floor(log10(raw)));
	for (i = 0; i < sizeof(steps) / sizeof(steps[0]); i++)
		if (steps[i] * mag >= raw * (1 - 1e-9)) {
			m = steps[i];
			break;
		}
	a->lo = lo;
	a->step = m * mag;
	a->hi = lo + ceil((hi - lo) / a->step - 1e-9) * a->step;
	a->decimals = -(int)floor(log10(a->step) + 1e-9);
	if (a->decimals < 0)
		a->decimals = 0;
	if (m == 2.5 && a->step < 10)
		a->decimals++;
	if (a->decimals > 9)
		a->decimals = 9;
}

static void
put_rgb(struct tr_xmlw *w, struct tr_svg_rgb c)
{
	static const char hex[] = "0123456789abcdef";
	char s[8];

	s[0] = '#';
	s[1] = hex[c.r >> 4];
	s[2] = hex[c.r & 15];
	s[3] = hex[c.g >> 4];
	s[4] = hex[c.g & 15];
	s[5] = hex[c.b >> 4];
	s[6] = hex[c.b & 15];
	s[7] = '\0';
	tr_xmlw_printf(w, "%s", s);
}

/* A number with dec decimals, for a label. */
static void
put_num(struct tr_xmlw *w, double v, int dec)
{
	char s[TR_XMLW_NUM_MAX];

	tr_xmlw_fixed(s, v, dec);
	tr_xmlw_printf(w, "%s", s);
}

/* An angle: whole degrees as integers, else up to two decimals. */
static void
put_angle(struct tr_xmlw *w, double deg)
{
	char s[TR_XMLW_NUM_MAX];

	tr_xmlw_fixed_trim(s, deg, 2);
	tr_xmlw_printf(w, "%s", s);
}

static void
doc_open(struct tr_xmlw *w, int width, int height, const char *title)
{
	tr_xmlw_printf(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
	    "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" "
	    "width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" " FONT ">\n"
	    "<title>", width, height, width, height);
	tr_xmlw_text(w, title, TR_XMLW_LINE);
	tr_xmlw_printf(w, "</title>\n<rect x=\"0\" y=\"0\" width=\"%d\" "
	    "height=\"%d\" fill=\"#ffffff\"/>\n", width, height);
}

static void
titles(struct tr_xmlw *w, double x, const char *title, const char *sub)
{
	tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"26\" font-size=\"16\" "
	    "font-weight=\"bold\" fill=\"#111111\">", x);
	tr_xmlw_text(w, title, TR_XMLW_LINE);
	tr_xmlw_printf(w, "</text>\n");
	if (sub != NULL && *sub != '\0') {
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"46\" font-size=\"12\" "
		    "fill=\"#444444\">", x);
		tr_xmlw_text(w, sub, TR_XMLW_LINE);
		tr_xmlw_printf(w, "</text>\n");
	}
}

/* --- the transmittance plot ------------------------------------------ */

#define TW	860
#define TH	500
#define PX0	72.0
#define PX1	615.0
#define PY0	70.0
#define PY1	430.0
#define LX	635.0			/* legend */

#define SPHERE_RGB	"#1f4e9a"
#define NORMAL_RGB	"#333333"
#define NOOV_RGB	"#e03030"
#define N_STYLES	5
#define MAX_LEGEND	8		/* planes named in the legend */

static const char *const plane_rgb[N_STYLES] = {
	"#c8501e", "#2a8c3c", "#8a3fa0", "#b08a00", "#1f8f9a"
};

enum shape { SH_CIRCLE, SH_SQUARE, SH_UP, SH_DOWN, SH_DIAMOND };

#define XMIN	(-3.0)			/* theta axis, a little beyond 0..90 */
#define XMAX	93.0

static double
tx(double theta)
{
	return PX0 + (PX1 - PX0) * (theta - XMIN) / (XMAX - XMIN);
}

static double
ty(const struct tr_svg_axis *a, double v)
{
	return PY1 - (PY1 - PY0) * (v - a->lo) / (a->hi - a->lo);
}

static void
marker(struct tr_xmlw *w, enum shape sh, double x, double y,
    const char *rgb)
{
	const char *st = "stroke=\"#ffffff\" stroke-width=\"0.8\"";

	switch (sh) {
	case SH_CIRCLE:
		tr_xmlw_printf(w, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3.8\" "
		    "fill=\"%s\" %s/>\n", x, y, rgb, st);
		break;
	case SH_SQUARE:
		tr_xmlw_printf(w, "<rect x=\"%.2f\" y=\"%.2f\" width=\"7\" "
		    "height=\"7\" fill=\"%s\" %s/>\n", x - 3.5, y - 3.5, rgb,
		    st);
		break;
	case SH_UP:
		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\" "
		    "fill=\"%s\" %s/>\n", x, y - 4.6, x + 4.2, y + 3.0,
		    x - 4.2, y + 3.0, rgb, st);
		break;
	case SH_DOWN:
		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\" "
		    "fill=\"%s\" %s/>\n", x, y + 4.6, x + 4.2, y - 3.0,
		    x - 4.2, y - 3.0, rgb, st);
		break;
	case SH_DIAMOND:
		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2f"
		    "L%.2f %.2fZ\" fill=\"%s\" %s/>\n", x, y - 4.8, x + 4.2, y,
		    x, y + 4.8, x - 4.2, y, rgb, st);
		break;
	}
}

static void
error_bar(struct tr_xmlw *w, double x, double y_lo, double y_hi,
    double cap, const char *rgb, double width)
{
	tr_xmlw_printf(w, "<path d=\"M%.2f %.2fV%.2fM%.2f %.2fH%.2fM%.2f %.2f"
	    "H%.2f\" stroke=\"%s\" stroke-width=\"%.1f\" fill=\"none\"/>\n",
	    x, y_lo, y_hi, x - cap, y_lo, x + cap, x - cap, y_hi, x + cap,
	    rgb, width);
}

static int
dbl_cmp(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;

	return a < b ? -1 : a > b;
}

/* The distinct phi_in planes of the non-normal points, sorted, into
 * planes (room for n_gonio); returns how many. */
static size_t
find_planes(const struct tr_svg_tplot *p, double *planes)
{
	size_t i, k, n = 0, m = 0;

	for (i = 0; i < p->n_gonio; i++)
		if (!p->gonio[i].normal)
			planes[n++] = p->gonio[i].phi_deg;
	qsort(planes, n, sizeof(double), dbl_cmp);
	for (i = 0; i < n; i = k) {
		planes[m++] = planes[i];
		for (k = i + 1; k < n && planes[k] - planes[i] <=
		    p->plane_tol_deg; k++)
			;
	}
	return m;
}

static size_t
plane_of(const double *planes, size_t m, double phi, double tol)
{
	size_t j;

	for (j = 0; j < m; j++)
		if (fabs(phi - planes[j]) <= tol)
			return j;
	return 0;
}

static void
legend_text(struct tr_xmlw *w, double y, const char *markup,
    const char *rest)
{
	tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"11.5\" "
	    "fill=\"#222222\">%s", LX + 32, y + 4, markup);
	if (rest != NULL)
		tr_xmlw_text(w, rest, TR_XMLW_LINE);
	tr_xmlw_printf(w, "</text>\n");
}

static void
t_axes(struct tr_xmlw *w, const struct tr_svg_axis *ya)
{
	int k, nt;

	tr_xmlw_printf(w, "<g stroke=\"#e4e4e4\" stroke-width=\"1\">\n");
	for (k = 0; k <= 90; k += 15)
		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fV%.2f\"/>\n", tx(k), PY0,
		    PY1);
	nt = (int)lround((ya->hi - ya->lo) / ya->step);
	for (k = 1; k < nt; k++)
		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fH%.2f\"/>\n", PX0,
		    ty(ya, ya->lo + k * ya->step), PX1);
	tr_xmlw_printf(w, "</g>\n");
}

static void
t_frame(struct tr_xmlw *w, const struct tr_svg_axis *ya)
{
	int k, nt = (int)lround((ya->hi - ya->lo) / ya->step);

	tr_xmlw_printf(w, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
	    "height=\"%.2f\" fill=\"none\" stroke=\"#333333\" "
	    "stroke-width=\"1\"/>\n", PX0, PY0, PX1 - PX0, PY1 - PY0);
	tr_xmlw_printf(w, "<g font-size=\"12\" fill=\"#222222\">\n");
	for (k = 0; k <= 90; k += 15) {
		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fV%.2f\" "
		    "stroke=\"#333333\"/>\n", tx(k), PY1, PY1 + 5);
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\""
		    "middle\">%d\xc2\xb0</text>\n", tx(k), PY1 + 18, k);
	}
	for (k = 0; k <= nt; k++) {
		double v = ya->lo + k * ya->step, y = ty(ya, v);

		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fH%.2f\" "
		    "stroke=\"#333333\"/>\n", PX0 - 5, y, PX0);
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\""
		    "end\">", PX0 - 8, y + 4);
		put_num(w, v, ya->decimals);
		tr_xmlw_printf(w, "</text>\n");
	}
	tr_xmlw_printf(w, "</g>\n");
	tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"12.5\" "
	    "text-anchor=\"middle\" fill=\"#111111\">angle of incidence "
	    SUBG("\xce\xb8", "in") "(degrees from the normal)" SUB_END
	    "</text>\n", (PX0 + PX1) / 2, PY1 + 40);
	tr_xmlw_printf(w, "<text x=\"18\" y=\"%.2f\" font-size=\"12.5\" "
	    "text-anchor=\"middle\" fill=\"#111111\" transform=\"rotate(-90 "
	    "18 %.2f)\">directional-hemispherical transmittance "
	    SUB("T", "dh") SUB_END "</text>\n", (PY0 + PY1) / 2,
	    (PY0 + PY1) / 2);
}

int
tr_svg_transmittance(struct tr_xmlw *w, const struct tr_svg_tplot *p)
{
	struct tr_svg_axis ya;
	double *planes = NULL, vmax = 0, off_step, max_off = 0, *noov = NULL;
	double ly;
	size_t i, j, m = 0, n_noov = 0;
	int have_normal = 0;

	if (w->rc < 0)
		return w->rc;
	planes = malloc((p->n_gonio ? p->n_gonio : 1) * sizeof(double));
	noov = malloc((p->n_gonio ? p->n_gonio : 1) * sizeof(double));
	if (planes == NULL || noov == NULL) {
		w->rc = tr_err_set(w->err, TR_ENOMEM, "out of memory");
		goto done;
	}
	m = find_planes(p, planes);
	for (i = 0; i < p->n_gonio; i++) {
		const struct tr_svg_tpoint *g = &p->gonio[i];

		if (g->normal)
			have_normal = 1;
		if (isfinite(g->hi))
			vmax = fmax(vmax, g->hi);
		if (isfinite(g->value))
			vmax = fmax(vmax, g->value);
		if (g->overlap == 0)
			noov[n_noov++] = g->theta_deg;
	}
	for (i = 0; i < p->n_sphere; i++) {
		double u = p->sphere_unc ? p->sphere_unc[i] : 0;

		if (isfinite(p->sphere_value[i] + u))
			vmax = fmax(vmax, p->sphere_value[i] + u);
	}
	tr_svg_nice_axis(0, vmax > 0 ? vmax * 1.04 : 1, 6, &ya);
	/* Offsets in theta: the planes side by side around the sphere's
	 * bar, which stays at its true angle; normal incidence takes the
	 * first plane's place. */
	{
		size_t slots = m ? m : 1;

		off_step = slots <= 4 ? 1.2 : 4.8 / (double)slots;
	}

	doc_open(w, TW, TH, p->title);
	titles(w, PX0, p->title, p->subtitle);
	t_axes(w, &ya);

	/* the angles without overlap, shaded */
	qsort(noov, n_noov, sizeof(double), dbl_cmp);
	for (i = 0; i < n_noov; i++) {
		double a, b;

		if (i > 0 && noov[i] - noov[i - 1] < 0.5)
			continue;
		a = fmax(XMIN, noov[i] - 2);
		b = fmin(XMAX, noov[i] + 2);
		tr_xmlw_printf(w, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
		    "height=\"%.2f\" fill=\"" NOOV_RGB "\" fill-opacity=\"0.14"
		    "\"/>\n", tx(a), PY0, tx(b) - tx(a), PY1 - PY0);
	}

	/* sphere: band, line, bars */
	if (p->n_sphere > 0 && p->sphere_unc != NULL) {
		tr_xmlw_printf(w, "<path fill=\"" SPHERE_RGB "\" "
		    "fill-opacity=\"0.13\" stroke=\"none\" d=\"");
		for (i = 0; i < p->n_sphere; i++)
			tr_xmlw_printf(w, "%s%.2f %.2f", i ? "L" : "M",
			    tx(p->sphere_theta_deg[i]), ty(&ya,
			    p->sphere_value[i] + p->sphere_unc[i]));
		for (i = p->n_sphere; i-- > 0;)
			tr_xmlw_printf(w, "L%.2f %.2f",
			    tx(p->sphere_theta_deg[i]), ty(&ya,
			    p->sphere_value[i] - p->sphere_unc[i]));
		tr_xmlw_printf(w, "Z\"/>\n");
	}
	if (p->n_sphere > 0) {
		tr_xmlw_printf(w, "<path fill=\"none\" stroke=\"" SPHERE_RGB
		    "\" stroke-width=\"1.8\" stroke-linejoin=\"round\" d=\"");
		for (i = 0; i < p->n_sphere; i++)
			tr_xmlw_printf(w, "%s%.2f %.2f", i ? "L" : "M",
			    tx(p->sphere_theta_deg[i]),
			    ty(&ya, p->sphere_value[i]));
		tr_xmlw_printf(w, "\"/>\n");
	}
	for (i = 0; p->sphere_unc != NULL && i < p->n_sphere; i++)
		error_bar(w, tx(p->sphere_theta_deg[i]), ty(&ya,
		    p->sphere_value[i] - p->sphere_unc[i]), ty(&ya,
		    p->sphere_value[i] + p->sphere_unc[i]), 3.5, SPHERE_RGB,
		    1.0);

	/* gonio: bars, then markers on top */
	for (j = 0; j < 2; j++) {
		for (i = 0; i < p->n_gonio; i++) {
			const struct tr_svg_tpoint *g = &p->gonio[i];
			size_t k = g->normal ? 0 : plane_of(planes, m,
			    g->phi_deg, p->plane_tol_deg);
			size_t slots = m ? m : 1;
			double off = ((double)k - (double)(slots - 1) / 2) *
			    off_step, x;
			const char *rgb = g->normal ? NORMAL_RGB :
			    plane_rgb[k % N_STYLES];

			if (slots % 2 == 1)
				off += off_step / 2;
			max_off = fmax(max_off, fabs(off));
			x = tx(fmin(XMAX, fmax(XMIN, g->theta_deg + off)));
			if (!isfinite(g->value))
				continue;
			if (j == 0 && isfinite(g->lo) && isfinite(g->hi))
				error_bar(w, x, ty(&ya, g->lo), ty(&ya, g->hi),
				    2.8, rgb, 1.2);
			else if (j == 1)
				marker(w, g->normal ? SH_DIAMOND :
				    (enum shape)(k % (N_STYLES - 1)), x,
				    ty(&ya, g->value), rgb);
		}
	}
	t_frame(w, &ya);

	/* legend */
	ly = PY0 + 12;
	if (p->n_sphere > 0) {
		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fH%.2f\" stroke=\""
		    SPHERE_RGB "\" stroke-width=\"1.8\"/>\n", LX, ly, LX + 24);
		if (p->sphere_unc != NULL)
			error_bar(w, LX + 12, ly + 6, ly - 6, 3.5, SPHERE_RGB,
			    1.0);
		legend_text(w, ly, SUB("sphere T", "s") "" SUB_END, NULL);
		ly += 15;
		if (p->sphere_unc != NULL) {
			legend_text(w, ly, "(bars and band: \xc2\xb1"
			    "uncertainty)", NULL);
			ly += 15;
		}
		ly += 7;
	}
	for (j = 0; j < m && j < MAX_LEGEND; j++) {
		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fV%.2f\" stroke=\"%s\" "
		    "stroke-width=\"1.2\"/>\n", LX + 12, ly - 7, ly + 7,
		    plane_rgb[j % N_STYLES]);
		marker(w, (enum shape)(j % (N_STYLES - 1)), LX + 12, ly,
		    plane_rgb[j % N_STYLES]);
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" font-size=\""
		    "11.5\" fill=\"#222222\">" SUB("gonio T", "g") ", "
		    SUBG("\xcf\x86", "in"), LX + 32, ly + 4);
		put_angle(w, planes[j]);
		tr_xmlw_printf(w, "\xc2\xb0" SUB_END SUB_END "</text>\n");
		ly += 22;
	}
	if (m > MAX_LEGEND) {
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" font-size=\""
		    "11.5\" fill=\"#222222\">and %zu more planes</text>\n",
		    LX + 32, ly + 4, m - MAX_LEGEND);
		ly += 22;
	}
	if (have_normal) {
		marker(w, SH_DIAMOND, LX + 12, ly, NORMAL_RGB);
		legend_text(w, ly, SUB("gonio T", "g") ", normal incidence"
		    SUB_END, NULL);
		ly += 22;
	}
	if (isfinite(p->gonio_rel_unc) && p->n_gonio > 0) {
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" font-size=\""
		    "11.5\" fill=\"#222222\">gonio bars: \xc2\xb1", LX + 32,
		    ly + 4);
		put_num(w, 100 * p->gonio_rel_unc, 0);
		tr_xmlw_printf(w, "%% relative</text>\n");
		ly += 22;
	}
	if (n_noov > 0) {
		tr_xmlw_printf(w, "<rect x=\"%.2f\" y=\"%.2f\" width=\"24\" "
		    "height=\"14\" fill=\"" NOOV_RGB "\" fill-opacity=\"0.14\"/>"
		    "\n", LX, ly - 7);
		legend_text(w, ly, "error bars do not overlap", NULL);
		ly += 22;
	}
	if (m > 0 && p->n_gonio > 0) {
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"11\" "
		    "fill=\"#666666\">gonio points drawn up to ", LX, ly + 4);
		put_num(w, max_off, 1);
		tr_xmlw_printf(w, "\xc2\xb0</text>\n<text x=\"%.2f\" y=\"%.2f\" "
		    "font-size=\"11\" fill=\"#666666\">off their angle, so "
		    "that</text>\n<text x=\"%.2f\" y=\"%.2f\" font-size=\"11\" "
		    "fill=\"#666666\">the bars stay apart</text>\n", LX,
		    ly + 18, LX, ly + 32);
	}
	tr_xmlw_printf(w, "</svg>\n");
done:
	free(planes);
	free(noov);
	return w->rc;
}

/* --- several products' transmittance ------------------------------- */

/* Okabe and Ito's colour-blind-safe palette (without its yellow, too
 * pale on white), and black. */
static const char *const cmp_rgb[TR_SVG_CMP_MAX] = {
	"#0072b2", "#d55e00", "#009e73", "#cc79a7", "#56b4e9", "#e69f00",
	"#000000", "#7a5195"
};

int
tr_svg_compare(struct tr_xmlw *w, const struct tr_svg_cplot *p)
{
	struct tr_svg_axis ya;
	double vmax = 0, ly;
	size_t i, k;

	if (w->rc < 0)
		return w->rc;
	if (p->n > TR_SVG_CMP_MAX)
		return w->rc = tr_err_set(w->err, TR_EUSAGE, "at most %d "
		    "products on one plot, not %zu", TR_SVG_CMP_MAX, p->n);
	for (i = 0; i < p->n; i++)
		for (k = 0; k < p->series[i].n; k++)
			if (isfinite(p->series[i].value[k]))
				vmax = fmax(vmax, p->series[i].value[k]);
	tr_svg_nice_axis(0, vmax > 0 ? vmax * 1.04 : 1, 6, &ya);
	doc_open(w, TW, TH, p->title);
	titles(w, PX0, p->title, p->subtitle);
	t_axes(w, &ya);
	for (i = 0; i < p->n; i++) {
		const struct tr_svg_cseries *c = &p->series[i];
		int first = 1;

		if (c->n == 0)
			continue;
		tr_xmlw_printf(w, "<path fill=\"none\" stroke=\"%s\" "
		    "stroke-width=\"2\" stroke-linejoin=\"round\" d=\"",
		    cmp_rgb[i]);
		for (k = 0; k < c->n; k++) {
			if (!isfinite(c->value[k]))
				continue;
			tr_xmlw_printf(w, "%s%.2f %.2f", first ? "M" : "L",
			    tx(c->theta_deg[k]), ty(&ya, c->value[k]));
			first = 0;
		}
		tr_xmlw_printf(w, "\"/>\n");
		for (k = 0; k < c->n; k++)
			if (isfinite(c->value[k]))
				marker(w, (enum shape)(i % N_STYLES),
				    tx(c->theta_deg[k]), ty(&ya, c->value[k]),
				    cmp_rgb[i]);
	}
	t_frame(w, &ya);
	ly = PY0 + 12;
	for (i = 0; i < p->n; i++) {
		const struct tr_svg_cseries *c = &p->series[i];

		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fH%.2f\" stroke=\"%s\" "
		    "stroke-width=\"2\"/>\n", LX, ly, LX + 24, cmp_rgb[i]);
		marker(w, (enum shape)(i % N_STYLES), LX + 12, ly, cmp_rgb[i]);
		legend_text(w, ly, "", c->label);
		ly += 15;
		if (c->note != NULL) {
			tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" "
			    "font-size=\"11.5\" fill=\"#555555\">", LX + 32,
			    ly + 4);
			tr_xmlw_text(w, c->note, TR_XMLW_LINE);
			tr_xmlw_printf(w, "</text>\n");
			ly += 15;
		}
		ly += 9;
	}
	tr_xmlw_printf(w, "</svg>\n");
	return w->rc;
}

/* --- polar plots ----------------------------------------------------- */

#define PW	600
#define PH	560
#define CX	235.0
#define CY	280.0
#define RAD	170.0
#define BX	480.0			/* colour bar */
#define BY0	122.0
#define BY1	412.0
#define BW	18.0

double
tr_svg_scale_t(const struct tr_svg_scale *s, double v)
{
	if (!(v > 0))
		return 0;
	if (s->log)
		return (log10(v) - s->lo) / (s->hi - s->lo);
	return v / s->hi;
}

void
tr_svg_scale_fit(const struct tr_svg_stats *st, struct tr_svg_scale *s)
{
	memset(s, 0, sizeof(*s));
	if (st->n_pos > 0 && st->max > 30 * st->median) {
		s->log = 1;
		s->lo = floor(log10(fmax(st->min_pos, st->max * 1e-4)));
		s->hi = ceil(log10(st->max));
		if (s->hi <= s->lo)
			s->hi = s->lo + 1;
		return;
	}
	tr_svg_nice_axis(0, st->max, 6, &s->ax);
	s->lo = 0;
	s->hi = s->ax.hi;
}

int
tr_svg_value_stats(const double *v, size_t n, struct tr_svg_stats *st)
{
	double *pos;
	size_t i, m = 0;

	memset(st, 0, sizeof(*st));
	if ((pos = malloc((n ? n : 1) * sizeof(double))) == NULL)
		return TR_ENOMEM;
	for (i = 0; i < n; i++)
		if (isfinite(v[i]) && v[i] > 0)
			pos[m++] = v[i];
	qsort(pos, m, sizeof(double), dbl_cmp);
	if (m > 0) {
		st->min_pos = pos[0];
		st->median = pos[m / 2];
		st->max = pos[m - 1];
	}
	st->n_pos = m;
	free(pos);
	return 0;
}

static int
pick_scale(const struct tr_svg_polar *p, struct tr_svg_scale *s)
{
	struct tr_svg_stats own;
	const struct tr_svg_stats *st = p->scale;
	double *v;
	size_t i;

	memset(s, 0, sizeof(*s));
	if (st == NULL) {
		if ((v = malloc((p->n ? p->n : 1) * sizeof(double))) == NULL)
			return -1;
		for (i = 0; i < p->n; i++)
			v[i] = p->cells[i].value;
		i = tr_svg_value_stats(v, p->n, &own) < 0;
		free(v);
		if (i)
			return -1;
		st = &own;
	}
	tr_svg_scale_fit(st, s);
	return 0;
}

static void
polar_xy(double theta, double phi, double *x, double *y)
{
	double r = RAD * theta / 90.0;

	*x = CX + r * cos(phi * TR_NUM_D2R);
	*y = CY - r * sin(phi * TR_NUM_D2R);
}

static void
cell(struct tr_xmlw *w, const struct tr_svg_cell *c, struct tr_svg_rgb rgb)
{
	double r0 = RAD * fmax(0, c->th_lo) / 90.0;
	double r1 = RAD * fmin(90, c->th_hi) / 90.0;
	double d = c->ph_hi - c->ph_lo, x0, y0, x1, y1, x2, y2, x3, y3;
	int large = d > 180;

	tr_xmlw_printf(w, "<path fill=\"");
	put_rgb(w, rgb);
	tr_xmlw_printf(w, "\" stroke=\"");
	put_rgb(w, rgb);
	tr_xmlw_printf(w, "\" ");
	if (d >= 360 - 1e-9) {
		tr_xmlw_printf(w, "fill-rule=\"evenodd\" d=\"M%.1f %.1fA%.1f "
		    "%.1f 0 1 0 %.1f %.1fA%.1f %.1f 0 1 0 %.1f %.1fZ", CX + r1,
		    CY, r1, r1, CX - r1, CY, r1, r1, CX + r1, CY);
		if (r0 > 0)
			tr_xmlw_printf(w, "M%.1f %.1fA%.1f %.1f 0 1 0 %.1f %.1f"
			    "A%.1f %.1f 0 1 0 %.1f %.1fZ", CX + r0, CY, r0, r0,
			    CX - r0, CY, r0, r0, CX + r0, CY);
		tr_xmlw_printf(w, "\"/>\n");
		return;
	}
	polar_xy(c->th_hi, c->ph_lo, &x1, &y1);
	polar_xy(c->th_hi, c->ph_hi, &x2, &y2);
	if (r0 <= 0) {
		tr_xmlw_printf(w, "d=\"M%.1f %.1fL%.1f %.1fA%.1f %.1f 0 %d 0 "
		    "%.1f %.1fZ\"/>\n", CX, CY, x1, y1, r1, r1, large, x2, y2);
		return;
	}
	polar_xy(c->th_lo, c->ph_lo, &x0, &y0);
	polar_xy(c->th_lo, c->ph_hi, &x3, &y3);
	tr_xmlw_printf(w, "d=\"M%.1f %.1fL%.1f %.1fA%.1f %.1f 0 %d 0 %.1f %.1f"
	    "L%.1f %.1fA%.1f %.1f 0 %d 1 %.1f %.1fZ\"/>\n", x0, y0, x1, y1,
	    r1, r1, large, x2, y2, x3, y3, r0, r0, large, x0, y0);
}

static void
polar_grid(struct tr_xmlw *w)
{
	double x, y;
	int k;

	tr_xmlw_printf(w, "<g fill=\"none\" stroke=\"#000000\" "
	    "stroke-opacity=\"0.35\" stroke-width=\"0.8\">\n");
	for (k = 0; k < 360; k += 30) {
		polar_xy(90, k, &x, &y);
		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fL%.2f %.2f\"/>\n", CX, CY,
		    x, y);
	}
	for (k = 30; k < 90; k += 30)
		tr_xmlw_printf(w, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"/>"
		    "\n", CX, CY, RAD * k / 90.0);
	tr_xmlw_printf(w, "</g>\n<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" "
	    "fill=\"none\" stroke=\"#333333\" stroke-width=\"1.2\"/>\n", CX, CY,
	    RAD);
	/* ring labels, along phi = 112.5, with a white halo */
	tr_xmlw_printf(w, "<g font-size=\"12\" fill=\"#111111\" stroke=\""
	    "#ffffff\" stroke-width=\"2.5\" stroke-opacity=\"0.8\" "
	    "paint-order=\"stroke\" text-anchor=\"middle\">\n");
	for (k = 30; k <= 90; k += 30) {
		polar_xy(k - 4, 112.5, &x, &y);
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\">%d\xc2\xb0</text>"
		    "\n", x, y + 4, k);
	}
	tr_xmlw_printf(w, "</g>\n<g font-size=\"12.5\" fill=\"#222222\">\n");
	for (k = 0; k < 360; k += 30) {
		double c = cos(k * TR_NUM_D2R);
		const char *anchor = c > 0.3 ? "start" : c < -0.3 ? "end" :
		    "middle";

		x = CX + (RAD + 20) * c;
		y = CY - (RAD + 20) * sin(k * TR_NUM_D2R);
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" "
		    "text-anchor=\"%s\">%d\xc2\xb0</text>\n", x, y + 4, anchor,
		    k);
	}
	tr_xmlw_printf(w, "</g>\n");
}

/* The colour bar of scale s for quantity (in sr^-1), its top at y0 and
 * bottom at y1, its left edge at BX_: a gradient, a tick and label per
 * step (per decade on a log scale), the detection limit dashed. */
static void
colour_bar(struct tr_xmlw *w, const char *quantity, double det_limit,
    const struct tr_svg_scale *s, double BX_, double BY0_, double BY1_)
{
	size_t i;
	int k, nt;

	tr_xmlw_printf(w, "<defs><linearGradient id=\"ramp\" x1=\"0\" y1=\"1\" "
	    "x2=\"0\" y2=\"0\">\n");
	for (i = 0; i < N_STOPS; i++) {
		tr_xmlw_printf(w, "<stop offset=\"%.3f\" stop-color=\"",
		    (double)i / (double)(N_STOPS - 1));
		put_rgb(w, ramp_stops[i]);
		tr_xmlw_printf(w, "\"/>\n");
	}
	tr_xmlw_printf(w, "</linearGradient></defs>\n<rect x=\"%.2f\" y=\""
	    "%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"url(#ramp)\" "
	    "stroke=\"#333333\" stroke-width=\"0.8\"/>\n", BX_, BY0_, BW,
	    BY1_ - BY0_);
	tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"13\" "
	    "text-anchor=\"middle\" fill=\"#111111\">", BX_ + BW / 2, BY0_ - 26);
	tr_xmlw_text(w, quantity ? quantity : "value", 0);
	tr_xmlw_printf(w, " (sr\xe2\x81\xbb\xc2\xb9)</text>\n");
	if (s->log)
		tr_xmlw_printf(w, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"11.5\" "
		    "text-anchor=\"middle\" fill=\"#444444\">log scale</text>\n",
		    BX_ + BW / 2, BY0_ - 10);
	tr_xmlw_printf(w, "<g font-size=\"12\" fill=\"#222222\">\n");
	nt = s->log ? (int)lround(s->hi - s->lo) :
	    (int)lround(s->ax.hi / s->ax.step);
	for (k = 0; k <= nt; k++) {
		double y = BY1_ - (BY1_ - BY0_) * k / (double)nt;

		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fH%.2f\" "
		    "stroke=\"#333333\"/>\n<text x=\"%.2f\" y=\"%.2f\">",
		    BX_ + BW, y, BX_ + BW + 4, BX_ + BW + 7, y + 4);
		if (s->log) {
			int e = (int)lround(s->lo) + k;

			put_num(w, pow(10, e), e < 0 ? -e : 0);
		} else
			put_num(w, k * s->ax.step, s->ax.decimals);
		tr_xmlw_printf(w, "</text>\n");
	}
	tr_xmlw_printf(w, "</g>\n");
	if (isfinite(det_limit) && det_limit > 0) {
		double t = tr_svg_scale_t(s, det_limit), y;
		int dec = 3 - (int)fmin(0, floor(log10(det_limit)) + 2);

		if (t >= 0 && t <= 1) {
			y = BY1_ - (BY1_ - BY0_) * t;
			tr_xmlw_printf(w, "<path d=\"M%.2f %.2fH%.2f\" stroke=\""
			    "#000000\" stroke-width=\"1.2\" stroke-dasharray=\""
			    "3 2\"/>\n", BX_ - 4, y, BX_ + BW);
		}
		tr_xmlw_printf(w, "<g font-size=\"11.5\" fill=\"#444444\">"
		    "<text x=\"%.2f\" y=\"%.2f\">dashed: detection</text>"
		    "<text x=\"%.2f\" y=\"%.2f\">limit ", BX_ - 12, BY1_ + 20,
		    BX_ - 12, BY1_ + 35);
		put_num(w, det_limit, dec > 9 ? 9 : dec);
		tr_xmlw_printf(w, " sr\xe2\x81\xbb\xc2\xb9</text></g>\n");
	}
}

#define CBW	190			/* the colour bar alone */
#define CBH	300

int
tr_svg_colour_bar(struct tr_xmlw *w, const struct tr_svg_stats *st,
    const char *title, const char *quantity, double det_limit)
{
	struct tr_svg_scale s;

	if (w->rc < 0)
		return w->rc;
	tr_svg_scale_fit(st, &s);
	doc_open(w, CBW, CBH, title);
	colour_bar(w, quantity, det_limit, &s, 40, 48, CBH - 52);
	tr_xmlw_printf(w, "</svg>\n");
	return w->rc;
}

int
tr_svg_polar(struct tr_xmlw *w, const struct tr_svg_polar *p)
{
	struct tr_svg_scale s;
	double x, y;
	size_t i;

	if (w->rc < 0)
		return w->rc;
	if (pick_scale(p, &s) < 0)
		return w->rc = tr_err_set(w->err, TR_ENOMEM, "out of memory");
	doc_open(w, PW, PH, p->title);
	titles(w, 20, p->title, p->subtitle);
	if (p->note != NULL && *p->note != '\0') {
		tr_xmlw_printf(w, "<text x=\"20\" y=\"64\" font-size=\"12\" "
		    "fill=\"#555555\">");
		tr_xmlw_text(w, p->note, TR_XMLW_LINE);
		tr_xmlw_printf(w, "</text>\n");
	}
	/* the hemisphere: no data is light grey */
	tr_xmlw_printf(w, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" "
	    "fill=\"#eeeeee\"/>\n<g stroke-width=\"0.5\">\n", CX, CY, RAD);
	for (i = 0; i < p->n; i++) {
		const struct tr_svg_cell *c = &p->cells[i];
		struct tr_svg_rgb rgb = tr_svg_ramp(tr_svg_scale_t(&s, c->value));

		if (!isfinite(c->value))
			continue;
		if (c->th_hi > c->th_lo)
			cell(w, c, rgb);
		else {
			polar_xy(c->theta_deg, c->phi_deg, &x, &y);
			tr_xmlw_printf(w, "<circle cx=\"%.2f\" cy=\"%.2f\" "
			    "r=\"3\" fill=\"", x, y);
			put_rgb(w, rgb);
			tr_xmlw_printf(w, "\"/>\n");
		}
	}
	tr_xmlw_printf(w, "</g>\n");
	polar_grid(w);
	/* the incidence: source azimuth on the rim, the straight-through
	 * (or mirror) direction inside */
	if (p->theta_in_deg > 0.5) {
		double a = p->phi_in_deg * TR_NUM_D2R, ca = cos(a), sa = sin(a);

		tr_xmlw_printf(w, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\" "
		    "fill=\"#d02020\"/>\n", CX + (RAD + 3) * ca,
		    CY - (RAD + 3) * sa, CX + (RAD + 14) * ca - 5 * sa,
		    CY - (RAD + 14) * sa - 5 * ca, CX + (RAD + 14) * ca + 5 * sa,
		    CY - (RAD + 14) * sa + 5 * ca);
	}
	polar_xy(p->theta_in_deg, p->phi_in_deg + 180, &x, &y);
	tr_xmlw_printf(w, "<g fill=\"none\"><circle cx=\"%.2f\" cy=\"%.2f\" "
	    "r=\"6\" stroke=\"#ffffff\" stroke-width=\"3\"/><circle cx=\"%.2f\" "
	    "cy=\"%.2f\" r=\"6\" stroke=\"#000000\" stroke-width=\"1.3\"/>"
	    "<path d=\"M%.2f %.2fH%.2fM%.2f %.2fV%.2f\" stroke=\"#000000\" "
	    "stroke-width=\"1.3\"/></g>\n", x, y, x, y, x - 6, y, x + 6, x,
	    y - 6, y + 6);
	colour_bar(w, p->quantity, p->det_limit, &s, BX, BY0, BY1);
	tr_xmlw_printf(w, "<g font-size=\"12\" fill=\"#333333\">\n<text "
	    "x=\"20\" y=\"%d\">radius " SUB("\xce\xb8", "out") ": 0\xc2\xb0 at "
	    "the centre, 90\xc2\xb0 on the rim;" SUB_END "</text>\n<text "
	    "x=\"20\" y=\"%d\">angle " SUB("\xcf\x86", "out") ": counter-"
	    "clockwise from +X, seen from the front" SUB_END "</text>\n"
	    "<text x=\"20\" y=\"%d\">", PH - 46, PH - 29, PH - 12);
	if (p->theta_in_deg > 0.5)
		tr_xmlw_printf(w, "<tspan fill=\"#d02020\">\xe2\x96\xb2</tspan> "
		    "azimuth of the source (" SUB("\xcf\x86", "in") ");" SUB_END
		    " ");
	tr_xmlw_printf(w, "\xe2\x8a\x95 %s direction (" SUB("\xce\xb8", "in")
	    "," SUB_END " " SUBG("\xcf\x86", "in") "+ 180\xc2\xb0)" SUB_END
	    "</text>\n</g>\n</svg>\n", p->transmitted ? "straight-through" :
	    "mirror");
	return w->rc;
}
