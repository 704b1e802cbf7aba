/* bsdfplot.c - what a practitioner reads first of a product that came as
 * BSDF XML (bsdfplot.h): T(theta) and R(theta) per side and band in one
 * plot (bands.svg), and a heat map of each Klems matrix
 * (matrix-BAND-DIRECTION.svg), from the document's blocks as the file
 * had them.
 *
 * bands.svg: for each Klems block of a transmission or reflection
 * direction, the directional-hemispherical value of each column,
 * sum_o M[o][i] Lambda_o, averaged over the patches of each theta band
 * of the basis (the azimuths of one incidence angle), against that
 * band's theta.  One line per block: colour by direction, dashed for a
 * band other than Visible.
 *
 * matrix-*.svg: row o (outgoing patch) down, column i (incident patch)
 * across, the value on a log10 scale from the matrix's largest value
 * down four decades (the report's colour ramp, export/svg.c); cells of
 * one row with the same colour step are drawn as one rectangle, which
 * keeps the file small.  Zero and values below the scale are the
 * ramp's bottom.  At most MAX_MAPS heat maps, the first blocks of the
 * file. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "num/klems.h"
#include "export/bsdfplot.h"
#include "export/svg.h"

#define W		640
#define H		420
#define ML		60
#define MR		200
#define MT		40
#define MB		50
#define LEVELS		32
#define DECADES		4.0
#define CELL		4		/* heat map pixels per patch */
#define MAX_MAPS	32		/* heat maps per report */

static const char *const dir_colour[4] = {
	"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"
};

static int
dir_index(const char *d)
{
	static const char *const names[4] = { "Transmission Front",
	    "Transmission Back", "Reflection Front", "Reflection Back" };
	int k;

	for (k = 0; k < 4; k++)
		if (strcasecmp(d, names[k]) == 0)
			return k;
	return -1;
}

/* A Klems block of a known direction of the first Layer: its basis, else
 * NULL. */
static const struct tr_klems_basis *
klems_of(const struct tr_bsdf_block *b)
{
	const struct tr_klems_basis *kb;

	if (b->tree != 0 || b->layer != 0 || dir_index(b->direction) < 0 ||
	    (kb = tr_klems_find(b->column_basis)) == NULL ||
	    b->n_rows != (size_t)kb->npatches ||
	    b->n_cols != (size_t)kb->npatches)
		return NULL;
	return kb;
}

/* File-name part: letters and digits kept, anything else '-'. */
static void
slug_part(char *out, size_t len, const char *s)
{
	size_t i, k = 0;

	for (i = 0; s[i] != '\0' && k + 1 < len; i++) {
		char c = s[i];

		if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))
			out[k++] = c;
		else if (c >= 'A' && c <= 'Z')
			out[k++] = (char)(c - 'A' + 'a');
		else if (k > 0 && out[k - 1] != '-')
			out[k++] = '-';
	}
	while (k > 0 && out[k - 1] == '-')
		k--;
	out[k] = '\0';
}

void
tr_bsdfplot_matrix_name(const struct tr_bsdf_block *b, char *out,
    size_t len)
{
	char wl[40], dir[40];

	slug_part(wl, sizeof(wl), b->wavelength);
	slug_part(dir, sizeof(dir), b->direction);
	snprintf(out, len, "matrix-%s-%s.svg", wl[0] ? wl : "band", dir);
}

int
tr_bsdfplot_block_plotted(const struct tr_bsdf_doc *d, size_t i)
{
	size_t k, n = 0;

	if (i >= d->n_blocks || klems_of(&d->blocks[i]) == NULL)
		return 0;
	for (k = 0; k < i; k++)
		if (klems_of(&d->blocks[k]) != NULL)
			n++;
	return n < MAX_MAPS;
}

int
tr_bsdfplot_has(const struct tr_submission *s)
{
	size_t i;

	for (i = 0; s->n_docs > 0 && i < s->docs[0].n_blocks; i++)
		if (klems_of(&s->docs[0].blocks[i]) != NULL)
			return 1;
	return 0;
}

/* T or R against theta_in: the band means of the column sums. */
static int
band_curve(const struct tr_klems_basis *kb, const double *m, double *th,
    double *v)
{
	int n = kb->npatches, p = 0, k, j, i, o;

	for (k = 0; k < kb->nbands; k++) {
		double s = 0;

		for (j = 0; j < kb->band[k].nphi; j++, p++) {
			double c = 0;

			i = p;
			for (o = 0; o < n; o++)
				c += m[(size_t)o * (size_t)n + (size_t)i] *
				    tr_klems_lambda(kb, o);
			s += c;
		}
		th[k] = kb->band[k].theta_deg;
		v[k] = s / kb->band[k].nphi;
	}
	return kb->nbands;
}

static int
write_bands(const struct tr_bsdf_doc *d, const char *title,
    struct tr_xmlw *w)
{
	double th[TR_KLEMS_MAX_BANDS], v[TR_KLEMS_MAX_BANDS], vmax = 0;
	char a[TR_XMLW_NUM_MAX], b[TR_XMLW_NUM_MAX];
	size_t i;
	int k, n, line = 0, t;

	for (i = 0; i < d->n_blocks; i++) {
		const struct tr_klems_basis *kb = klems_of(&d->blocks[i]);

		if (kb == NULL)
			continue;
		n = band_curve(kb, d->blocks[i].value, th, v);
		for (k = 0; k < n; k++)
			vmax = v[k] > vmax ? v[k] : vmax;
	}
	vmax = vmax > 0 ? ceil(vmax * 10) / 10 : 1;
	if (vmax > 1)
		vmax = ceil(vmax);
	tr_xmlw_printf(w, "<svg xmlns=\"http://www.w3.org/2000/svg\" "
	    "width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
	    "font-family=\"sans-serif\" font-size=\"12\">\n"
	    "<rect width=\"%d\" height=\"%d\" fill=\"#ffffff\"/>\n"
	    "<text x=\"%d\" y=\"22\" font-size=\"14\">", W, H, W, H, W, H, ML);
	tr_xmlw_text(w, title, 0);
	tr_xmlw_printf(w, "</text>\n<rect x=\"%d\" y=\"%d\" width=\"%d\" "
	    "height=\"%d\" fill=\"none\" stroke=\"#000000\"/>\n", ML, MT,
	    W - ML - MR, H - MT - MB);
	for (t = 0; t <= 9; t++) {
		int x = ML + (W - ML - MR) * t / 9;

		tr_xmlw_printf(w, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">"
		    "%d</text>\n", x, H - MB + 16, t * 10);
	}
	for (t = 0; t <= 5; t++) {
		int y = H - MB - (H - MT - MB) * t / 5;

		tr_xmlw_fixed(a, vmax * t / 5, vmax >= 2 ? 1 : 2);
		tr_xmlw_printf(w, "<text x=\"%d\" y=\"%d\" text-anchor=\"end\">%s"
		    "</text>\n", ML - 6, y + 4, a);
	}
	tr_xmlw_printf(w, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">"
	    "angle of incidence (deg)</text>\n<text x=\"16\" y=\"%d\" "
	    "transform=\"rotate(-90 16 %d)\" text-anchor=\"middle\">"
	    "directional-hemispherical T, R</text>\n", ML + (W - ML - MR) / 2,
	    H - 12, MT + (H - MT - MB) / 2, MT + (H - MT - MB) / 2);
	for (i = 0; i < d->n_blocks; i++) {
		const struct tr_bsdf_block *bl = &d->blocks[i];
		const struct tr_klems_basis *kb = klems_of(bl);
		int vis;

		if (kb == NULL)
			continue;
		vis = strcasecmp(bl->wavelength, "Visible") == 0;
		n = band_curve(kb, bl->value, th, v);
		tr_xmlw_printf(w, "<polyline fill=\"none\" stroke=\"%s\" "
		    "stroke-width=\"2\"%s points=\"",
		    dir_colour[dir_index(bl->direction)], vis ? "" :
		    " stroke-dasharray=\"6 4\"");
		for (k = 0; k < n; k++) {
			tr_xmlw_fixed(a, ML + (W - ML - MR) * th[k] / 90, 1);
			tr_xmlw_fixed(b, H - MB - (H - MT - MB) * v[k] / vmax,
			    1);
			tr_xmlw_printf(w, "%s%s,%s", k ? " " : "", a, b);
		}
		tr_xmlw_printf(w, "\"/>\n<line x1=\"%d\" y1=\"%d\" x2=\"%d\" "
		    "y2=\"%d\" stroke=\"%s\" stroke-width=\"2\"%s/>\n<text "
		    "x=\"%d\" y=\"%d\">", W - MR + 10, MT + 8 + 16 * line,
		    W - MR + 34, MT + 8 + 16 * line,
		    dir_colour[dir_index(bl->direction)], vis ? "" :
		    " stroke-dasharray=\"6 4\"", W - MR + 40,
		    MT + 12 + 16 * line);
		tr_xmlw_text(w, bl->wavelength, 0);
		tr_xmlw_printf(w, " ");
		tr_xmlw_text(w, bl->direction, 0);
		tr_xmlw_printf(w, "</text>\n");
		line++;
	}
	tr_xmlw_printf(w, "</svg>\n");
	return w->rc;
}

static void
hex(char out[8], struct tr_svg_rgb c)
{
	snprintf(out, 8, "#%02x%02x%02x", c.r, c.g, c.b);
}

static int
level(double v, double top)
{
	double t;

	if (!(v > 0) || !(top > 0))
		return 0;
	t = (log10(v) - (log10(top) - DECADES)) / DECADES;
	t = t < 0 ? 0 : t > 1 ? 1 : t;
	return (int)lround(t * (LEVELS - 1));
}

static int
write_matrix(const struct tr_bsdf_block *bl, const char *title,
    struct tr_xmlw *w)
{
	const struct tr_klems_basis *kb = klems_of(bl);
	int n = kb->npatches, o, i, j, side = n * CELL, x0 = 50, y0 = 50;
	double top = 0;
	char a[TR_XMLW_NUM_MAX], col[8];
	size_t k;

	for (k = 0; k < bl->n; k++)
		top = bl->value[k] > top ? bl->value[k] : top;
	tr_xmlw_printf(w, "<svg xmlns=\"http://www.w3.org/2000/svg\" "
	    "width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
	    "font-family=\"sans-serif\" font-size=\"12\" "
	    "shape-rendering=\"crispEdges\">\n<rect width=\"%d\" height=\"%d\" "
	    "fill=\"#ffffff\"/>\n<text x=\"%d\" y=\"20\" font-size=\"14\">",
	    side + 170, side + 90, side + 170, side + 90, side + 170,
	    side + 90, x0);
	tr_xmlw_text(w, title, 0);
	tr_xmlw_printf(w, "</text>\n<text x=\"%d\" y=\"%d\">incident patch "
	    "(column) 0..%d</text>\n<text x=\"14\" y=\"%d\" "
	    "transform=\"rotate(-90 14 %d)\">outgoing patch (row) 0..%d"
	    "</text>\n", x0, y0 + side + 20, n - 1, y0 + side / 2 + 60,
	    y0 + side / 2 + 60, n - 1);
	for (o = 0; o < n; o++) {
		for (i = 0; i < n; i = j) {
			int lv = level(bl->value[(size_t)o * (size_t)n +
			    (size_t)i], top);
			struct tr_svg_rgb c = tr_svg_ramp((double)lv /
			    (LEVELS - 1));

			for (j = i + 1; j < n && level(bl->value[(size_t)o *
			    (size_t)n + (size_t)j], top) == lv; j++)
				;
			hex(col, c);
			tr_xmlw_printf(w, "<rect x=\"%d\" y=\"%d\" width=\"%d\" "
			    "height=\"%d\" fill=\"%s\"/>\n",
			    x0 + i * CELL, y0 + o * CELL, (j - i) * CELL, CELL,
			    col);
		}
	}
	/* The colour bar: log10 BSDF, four decades below the largest. */
	for (k = 0; k < LEVELS; k++) {
		struct tr_svg_rgb c = tr_svg_ramp((double)k / (LEVELS - 1));

		hex(col, c);
		tr_xmlw_printf(w, "<rect x=\"%d\" y=\"%d\" width=\"16\" "
		    "height=\"%d\" fill=\"%s\"/>\n", x0 + side + 20,
		    y0 + side - (int)(k + 1) * side / LEVELS, side / LEVELS + 1,
		    col);
	}
	tr_xmlw_fixed(a, top, 4);
	tr_xmlw_printf(w, "<text x=\"%d\" y=\"%d\">%s sr^-1</text>\n",
	    x0 + side + 40, y0 + 10, a);
	tr_xmlw_fixed(a, top * pow(10, -DECADES), 6);
	tr_xmlw_printf(w, "<text x=\"%d\" y=\"%d\">%s and below</text>\n"
	    "</svg>\n", x0 + side + 40, y0 + side, a);
	return w->rc;
}

int
tr_bsdfplot_write(const struct tr_submission *s, const char *tname,
    int (*emit)(void *arg, struct tr_xmlw *w, const char *name), void *arg,
    struct tr_err *err)
{
	const struct tr_bsdf_doc *d;
	struct tr_xmlw w;
	char title[512], name[160];
	size_t i, k;
	int rc;

	if (!tr_bsdfplot_has(s))
		return 0;
	d = &s->docs[0];
	tr_xmlw_init(&w, err);
	snprintf(title, sizeof(title), "%s: T(theta) and R(theta) per side "
	    "and band", tname);
	if ((rc = write_bands(d, title, &w)) == 0)
		rc = emit(arg, &w, "bands.svg");
	tr_xmlw_release(&w);
	for (i = 0, k = 0; i < d->n_blocks && rc == 0 && k < MAX_MAPS; i++) {
		const struct tr_bsdf_block *bl = &d->blocks[i];

		if (klems_of(bl) == NULL)
			continue;
		k++;
		tr_xmlw_init(&w, err);
		snprintf(title, sizeof(title), "%s: %s %s, %s (log scale)",
		    tname, bl->wavelength, bl->direction, bl->column_basis);
		tr_bsdfplot_matrix_name(bl, name, sizeof(name));
		if ((rc = write_matrix(bl, title, &w)) == 0)
			rc = emit(arg, &w, name);
		tr_xmlw_release(&w);
	}
	return rc;
}
