/* svg.h - the plots of a QA report as SVG documents: T_dh(theta_in) of the
 * goniophotometer against the integrating sphere, and polar plots of one
 * outgoing hemisphere on a perceptually ordered colour scale.
 *
 * Plain arrays in, one whole document appended to a struct tr_xmlw out;
 * nothing here knows about submissions, runs or files.  Angles follow
 * docs/conventions.md (theta from the hemisphere's normal, phi
 * counter-clockwise from +X seen from the front face).  All text goes
 * through tr_xmlw_text, all numbers through the locale-free formatter. */
#ifndef TR_EXPORT_SVG_H
#define TR_EXPORT_SVG_H

#include <stddef.h>

#include "common/xmlw.h"

struct tr_svg_rgb {
	unsigned char	r, g, b;
};

/* The colour of t on the report's colour scale, t clamped to [0, 1]: a
 * five-stop piecewise-linear ramp in sRGB from dark indigo through blue,
 * teal and green to pale yellow, whose luminance rises strictly with t
 * (tests/unit/test_report.c checks that). */
struct tr_svg_rgb tr_svg_ramp(double t);

/* A linear axis from 0 or lo to hi in round steps. */
struct tr_svg_axis {
	double	lo, hi;			/* hi rounded up to a whole step */
	double	step;			/* 1, 2, 2.5 or 5 x 10^k */
	int	decimals;		/* for the tick labels */
};

/* Pick a round step giving at most max_ticks intervals over lo..hi
 * (hi <= lo is widened to lo..lo + 1) and round hi up to it. */
void	tr_svg_nice_axis(double lo, double hi, int max_ticks,
	    struct tr_svg_axis *a);

/* One gonio point of the transmittance plot. */
struct tr_svg_tpoint {
	double	theta_deg;		/* theta_in */
	double	phi_deg;		/* phi_in: its plane */
	double	value, lo, hi;		/* T_g and its error bar */
	int	normal;			/* normal incidence: no plane */
	int	overlap;		/* 1 overlaps the sphere's bar, 0 not,
					 * -1 unknown (no sphere) */
};

struct tr_svg_tplot {
	const char	*title;
	const char	*subtitle;	/* may be NULL */
	size_t		 n_sphere;	/* sphere curve, theta increasing */
	const double	*sphere_theta_deg;
	const double	*sphere_value;
	const double	*sphere_unc;	/* absolute; NULL: no error bars */
	size_t		 n_gonio;
	const struct tr_svg_tpoint *gonio;
	double		 gonio_rel_unc;	/* for the legend; NaN: not shown */
	double		 plane_tol_deg;	/* phi_in within this: same plane */
};

/* Append the plot of T_dh against theta_in (0..90): the sphere curve as
 * a line with error bars and a band, the gonio points per phi_in plane
 * (own marker and colour, offset a little in theta so that the bars
 * stay apart) with their error bars, the angles where some gonio bar
 * misses the sphere's shaded, axes, ticks, legend, title.  Returns the
 * writer's error state (0 or a TR_E* code). */
int	tr_svg_transmittance(struct tr_xmlw *w, const struct tr_svg_tplot *p);

/* Several products' T_dh(theta_in) on one plot (the catalog's compare
 * page): one line with markers per series, in up to TR_SVG_CMP_MAX
 * distinct colours and marker shapes, a legend naming each. */
#define TR_SVG_CMP_MAX	8
struct tr_svg_cseries {
	const char	*label;		/* "lumen-sandwich-70@1" */
	const char	*note;		/* second legend line ("sphere"); or NULL */
	size_t		 n;		/* theta increasing */
	const double	*theta_deg;
	const double	*value;
};
struct tr_svg_cplot {
	const char	*title;
	const char	*subtitle;	/* may be NULL */
	size_t		 n;		/* at most TR_SVG_CMP_MAX */
	const struct tr_svg_cseries *series;
};

/* Append the comparison plot: the transmittance plot's axes (theta_in
 * 0..90 degrees, T_dh from 0 to a round bound over every series), each
 * series as a line with its markers.  TR_EUSAGE for more than
 * TR_SVG_CMP_MAX series.  Returns the writer's error state. */
int	tr_svg_compare(struct tr_xmlw *w, const struct tr_svg_cplot *p);

/* One sample of a polar plot: a cell of the hemisphere, or a dot when
 * th_hi <= th_lo (scattered points). */
struct tr_svg_cell {
	double	value;
	double	theta_deg, phi_deg;	/* centre (dots are drawn here) */
	double	th_lo, th_hi;		/* theta extent, 0..90 */
	double	ph_lo, ph_hi;		/* phi extent; >= 360 wide is a ring */
};

/* What a colour scale is fitted to: the positive, finite values. */
struct tr_svg_stats {
	double	min_pos, median, max;	/* 0 when n_pos == 0 */
	size_t	n_pos;
};

/* Fill st from the n values of v.  Returns 0 or TR_ENOMEM. */
int	tr_svg_value_stats(const double *v, size_t n, struct tr_svg_stats *st);

/* The report's colour scale, fitted to st: logarithmic over whole
 * decades (lo..hi of log10) when the largest value is over 30 times the
 * median, else linear from 0 to a round upper bound hi (ax: its ticks).
 * The polar plots (SVG) and the false-colour maps (PNG) share it. */
struct tr_svg_scale {
	int			log;
	double			lo, hi;	/* linear: values; log: decades */
	struct tr_svg_axis	ax;	/* linear */
};
void	tr_svg_scale_fit(const struct tr_svg_stats *st, struct tr_svg_scale *s);
/* Where v lies on s: 0 at lo, 1 at hi, not clamped; 0 for v <= 0. */
double	tr_svg_scale_t(const struct tr_svg_scale *s, double v);

struct tr_svg_polar {
	const char	*title;
	const char	*subtitle;	/* may be NULL */
	const char	*note;		/* a third, smaller line; may be NULL */
	const char	*quantity;	/* colour bar label: "BTDF" */
	double		 theta_in_deg, phi_in_deg;	/* the incidence */
	int		 transmitted;	/* mark the straight-through
					 * direction, else the mirror one */
	double		 det_limit;	/* sr^-1 marked on the bar; NaN none */
	const struct tr_svg_stats *scale;	/* the colour scale's data,
					 * e.g. shared by every plot of a set;
					 * NULL: fitted to these cells */
	size_t		 n;
	const struct tr_svg_cell *cells;
};

/* Append a polar plot of the outgoing hemisphere: radius theta_out
 * (0 at the centre, 90 on the rim), angle phi_out (0 to the right,
 * counter-clockwise), each cell coloured by value (linear scale from 0,
 * or logarithmic when the largest value of the scale's data is over 30
 * times their median), a colour bar in sr^-1, rings at 30/60/90 degrees,
 * the source azimuth and the straight-through (or mirror) direction
 * marked.  Returns the writer's error state. */
int	tr_svg_polar(struct tr_xmlw *w, const struct tr_svg_polar *p);

/* Append a document holding only the colour bar of the scale fitted to
 * st, as the polar plots draw it: the ramp, a labelled tick per step
 * (per decade, "log scale", on a logarithmic scale), the axis title
 * "QUANTITY (sr^-1)", the detection limit dashed when finite and > 0;
 * title is the document's <title>.  The false-colour PNG maps use it as
 * their bar (a raster has no legible text).  Returns the writer's
 * error state. */
int	tr_svg_colour_bar(struct tr_xmlw *w, const struct tr_svg_stats *st,
	    const char *title, const char *quantity, double det_limit);

#endif
