/* bsdfdoc.c - the bsdf-xml export of a product that came as BSDF XML:
 * the document as it came in (model.h, struct tr_bsdf_doc), every band
 * and every direction block value for value, the root's and Material's
 * elements, and transreg's provenance comment.  Nothing is averaged,
 * made reciprocal or scaled: reciprocity and front/back consistency are
 * QA findings (qa/), not transformations.
 *
 * Numbers.  Each value is written with the fewest significant digits
 * (1..17) that read back to the same double, so "0.5351" stays "0.5351"
 * and every value reads back exactly as the file's did.
 *
 * What is changed, and said in the opening comment:
 *  - IncidentDataStructure Rows is written as Columns (the schema knows
 *    only Columns): the same values, transposed;
 *  - a unit the schema does not know is put into its enumeration (case:
 *    "meter" -> "Meter") or converted to Millimeter (centimeter, inch,
 *    foot), the original named in the comment;
 *  - Material elements the schema does not define, or whose text is not
 *    of its type, are listed in the comment instead of written;
 *  - the file's own XML comments are quoted in the comment;
 *  - a Geometry element (MGF) is not written (it is geometry Radiance
 *    would load); it stays in the raw file.
 * Every AngleBasis a block uses is written out in full from the standard
 * definition (num/klems.h).  A tensor tree is written as the file
 * had it: TensorTree3/4 with each block's AngleBasis LBNL/Shirley-Chiu
 * and the same nesting. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "num/klems.h"
#include "common/num.h"
#include "export/export.h"
#include "export/formats_int.h"
#include "common/xmlw.h"

/* Material's elements in BSDF-v1.7.7.xsd and the type of their text:
 * 'd' double, 's' string, 'L' double with a length unit (required: 'R'),
 * 'D' DeviceTypeEnum. */
static const struct {
	const char	*name;
	char		 type;
} material_el[] = {
	{ "Name", 's' }, { "ProductName", 's' }, { "Manufacturer", 's' },
	{ "Thickness", 'R' }, { "DeviceType", 'D' },
	{ "ThermalConductivity", 'd' }, { "AirPermeability", 'd' },
	{ "EmissivityFront", 'd' }, { "EmissivityBack", 'd' },
	{ "TIR", 'd' }, { "EffectiveOpennessFraction", 'd' },
	{ "PermeabilityFactor", 'd' }, { "Color", 's' },
	{ "AERCAcceptance", 's' }, { "Comments", 's' }, { "Width", 'L' },
	{ "Height", 'L' }, { "Openness", 'L' },
	{ NULL, 0 }
};

static const char *const device_types[] = {
	"Venetian blind horizontal", "Venetian blind vertical", "Woven shade",
	"Diffusing glass", "Specular glass", "Fritted Glass", "Cellular Shade",
	"Pleated Shade", "Solid Layer", "Other", NULL
};

static const struct {
	const char	*name;
	double		 mm;
} length_units[] = {
	{ "Millimeter", 1 }, { "Meter", 1000 }, { "Centimeter", 10 },
	{ "Inch", 25.4 }, { "Foot", 304.8 }, { NULL, 0 }
};

/* v with the fewest significant digits that read back to v; '.' as the
 * decimal point whatever the locale. */
static void
fmt_exact(char out[TR_XMLW_NUM_MAX], double v)
{
	char tmp[TR_XMLW_NUM_MAX];
	const char *why;
	double back;
	size_t i;
	int p;

	if (v == 0) {
		snprintf(out, TR_XMLW_NUM_MAX, "0");
		return;
	}
	for (p = 1; p <= 17; p++) {
		snprintf(tmp, sizeof(tmp), "%.*g", p, v);
		for (i = 0; tmp[i] != '\0'; i++)
			if (!((tmp[i] >= '0' && tmp[i] <= '9') ||
			    tmp[i] == '-' || tmp[i] == '+' || tmp[i] == 'e'))
				tmp[i] = '.';	/* the locale's point */
		if (tr_parse_double(tmp, -HUGE_VAL, HUGE_VAL, &back,
		    &why) == 0 && back == v)
			break;
	}
	/* 200 rather than 2e+02: as many digits as the integer part. */
	if (strchr(tmp, 'e') != NULL && fabs(v) >= 1 && fabs(v) < 1e15) {
		int e = (int)floor(log10(fabs(v)));

		if (e + 1 > p) {
			snprintf(tmp, sizeof(tmp), "%.*g", e + 1, v);
			for (i = 0; tmp[i] != '\0'; i++)
				if (!((tmp[i] >= '0' && tmp[i] <= '9') ||
				    tmp[i] == '-' || tmp[i] == '+'))
					tmp[i] = '.';
		}
	}
	memcpy(out, tmp, sizeof(tmp));
}

static int
put_el(struct tr_buf *b, const char *indent, const char *name,
    const char *unit, const char *text, struct tr_err *err)
{
	int rc;

	if ((rc = tr_buf_printf(b, err, "%s<%s", indent, name)) < 0)
		return rc;
	if (unit != NULL && ((rc = tr_buf_puts(b, " unit=\"", err)) < 0 ||
	    (rc = tr_xmlw_escape(b, unit, 0, err)) < 0 ||
	    (rc = tr_buf_puts(b, "\"", err)) < 0))
		return rc;
	if ((rc = tr_buf_puts(b, ">", err)) < 0 ||
	    (rc = tr_xmlw_escape(b, text, 0, err)) < 0)
		return rc;
	return tr_buf_printf(b, err, "</%s>\n", name);
}

static int
is_number(const char *s, double *v)
{
	const char *why;

	return s != NULL && tr_parse_double(s, -HUGE_VAL, HUGE_VAL, v,
	    &why) == 0;
}

/* Write Material field f (its element el, the name after "Material/"),
 * or say in note why not. */
static int
put_material(const struct tr_bsdf_field *f, const char *el,
    struct tr_buf *b, struct tr_buf *note, int *have_name,
    struct tr_err *err)
{
	char num[TR_XMLW_NUM_MAX];
	double v;
	int i, k;

	for (i = 0; material_el[i].name != NULL; i++)
		if (strcmp(material_el[i].name, el) == 0)
			break;
	if (material_el[i].name == NULL)
		return tr_buf_printf(note, err, "  Material/%s = '%s'%s%s%s: "
		    "not an element of BSDF-v1.7.7.xsd's Material, not "
		    "written\n", el, f->value, f->unit ? " (unit " : "",
		    f->unit ? f->unit : "", f->unit ? ")" : "");
	switch (material_el[i].type) {
	case 's':
		if (strcmp(el, "Name") == 0)
			*have_name = 1;
		return put_el(b, "\t\t\t", el, NULL, f->value, err);
	case 'd':
		if (!is_number(f->value, &v))
			break;
		return put_el(b, "\t\t\t", el, NULL, f->value, err);
	case 'D':
		for (k = 0; device_types[k] != NULL; k++)
			if (strcasecmp(device_types[k], f->value) == 0)
				return put_el(b, "\t\t\t", el, NULL,
				    device_types[k], err);
		break;
	default:		/* 'L', 'R': a length */
		if (!is_number(f->value, &v))
			break;
		if (f->unit == NULL)
			return material_el[i].type == 'R' ? tr_buf_printf(note,
			    err, "  Material/%s = '%s' has no unit, not "
			    "written\n", el, f->value) : put_el(b, "\t\t\t", el,
			    NULL, f->value, err);
		for (k = 0; length_units[k].name != NULL; k++)
			if (strcasecmp(length_units[k].name, f->unit) == 0)
				break;
		if (length_units[k].name == NULL)
			return tr_buf_printf(note, err, "  Material/%s = '%s' "
			    "in unit '%s', which transreg does not know: not "
			    "written\n", el, f->value, f->unit);
		if (k <= 1)
			return put_el(b, "\t\t\t", el, length_units[k].name,
			    f->value, err);
		fmt_exact(num, v * length_units[k].mm);
		if (put_el(b, "\t\t\t", el, "Millimeter", num, err) < 0)
			return err->code;
		return tr_buf_printf(note, err, "  Material/%s: the file's %s "
		    "%s written as %s Millimeter (the schema knows Meter and "
		    "Millimeter)\n", el, f->value, f->unit, num);
	}
	return tr_buf_printf(note, err, "  Material/%s = '%s': not of the "
	    "schema's type, not written\n", el, f->value);
}

int
tr_export__angle_basis(const struct tr_klems_basis *kb, struct tr_buf *b,
    struct tr_err *err)
{
	char th[TR_XMLW_NUM_MAX], lo[TR_XMLW_NUM_MAX], hi[TR_XMLW_NUM_MAX];
	int k, rc;

	if ((rc = tr_buf_printf(b, err, "\t\t\t<AngleBasis>\n"
	    "\t\t\t\t<AngleBasisName>%s</AngleBasisName>\n", kb->name)) < 0)
		return rc;
	for (k = 0; k < kb->nbands && rc == 0; k++) {
		const struct tr_klems_band *bd = &kb->band[k];

		fmt_exact(th, bd->theta_deg);
		fmt_exact(lo, bd->lo_deg);
		fmt_exact(hi, bd->hi_deg);
		rc = tr_buf_printf(b, err, "\t\t\t\t<AngleBasisBlock>\n"
		    "\t\t\t\t\t<Theta>%s</Theta>\n"
		    "\t\t\t\t\t<nPhis>%d</nPhis>\n"
		    "\t\t\t\t\t<ThetaBounds>\n"
		    "\t\t\t\t\t\t<LowerTheta>%s</LowerTheta>\n"
		    "\t\t\t\t\t\t<UpperTheta>%s</UpperTheta>\n"
		    "\t\t\t\t\t</ThetaBounds>\n"
		    "\t\t\t\t</AngleBasisBlock>\n", th, bd->nphi, lo, hi);
	}
	if (rc == 0)
		rc = tr_buf_puts(b, "\t\t\t</AngleBasis>\n", err);
	return rc;
}

/* The values of a matrix block, one row (outgoing patch) a line. */
static int
put_matrix(const struct tr_bsdf_block *k, struct tr_buf *b,
    struct tr_err *err)
{
	char num[TR_XMLW_NUM_MAX];
	size_t o, i;
	int rc;

	if ((rc = tr_buf_grow(b, k->n * 12 + 64, err)) < 0)
		return rc;
	for (o = 0; o < k->n_rows; o++)
		for (i = 0; i < k->n_cols; i++) {
			fmt_exact(num, k->value[o * k->n_cols + i]);
			if ((rc = tr_buf_puts(b, num, err)) < 0 ||
			    (rc = tr_buf_puts(b, i + 1 < k->n_cols ? " " :
			    "\n", err)) < 0)
				return rc;
		}
	return 0;
}

/* A tensor tree: its shape with the values in place. */
static int
put_tree(const struct tr_bsdf_block *k, struct tr_buf *b,
    struct tr_err *err)
{
	char num[TR_XMLW_NUM_MAX];
	const char *p;
	size_t v = 0;
	int rc = 0, depth = 0;

	for (p = k->tree_shape; p != NULL && *p != '\0' && rc == 0; p++) {
		if (*p == '{') {
			rc = tr_buf_printf(b, err, "%s{", depth ? " " : "");
			depth++;
		} else if (*p == '}') {
			depth--;
			rc = tr_buf_puts(b, depth ? " }" : " }\n", err);
		} else if (v < k->n) {
			fmt_exact(num, k->value[v++]);
			rc = tr_buf_printf(b, err, " %s", num);
		}
	}
	return rc;
}

static int
put_block(const struct tr_bsdf_block *k, struct tr_buf *b,
    struct tr_buf *note, struct tr_err *err)
{
	const char *unit = k->wavelength_unit;
	double v;
	int rc;

	if (unit == NULL || (strcasecmp(unit, "Integral") != 0 &&
	    strcasecmp(unit, "Nanometer") != 0)) {
		const char *u = is_number(k->wavelength, &v) ? "Nanometer" :
		    "Integral";

		if ((rc = tr_buf_printf(note, err, "  band '%s': unit '%s' "
		    "written as '%s'\n", k->wavelength, unit ? unit : "(none)",
		    u)) < 0)
			return rc;
		unit = u;
	} else {
		unit = strcasecmp(unit, "Integral") == 0 ? "Integral" :
		    "Nanometer";
	}
	/* A block stored without its LayerNumber (before schema 0011) was
	 * written "System", as it is still. */
	if ((rc = tr_buf_puts(b, "\t\t<WavelengthData>\n", err)) < 0 ||
	    (rc = put_el(b, "\t\t\t", "LayerNumber", NULL, k->layer_number ?
	    k->layer_number : "System", err)) < 0 ||
	    (rc = tr_buf_puts(b, "\t\t\t<Wavelength unit=\"", err)) < 0 ||
	    (rc = tr_xmlw_escape(b, unit, 0, err)) < 0 ||
	    (k->wavelength_type != NULL && ((rc = tr_buf_puts(b, "\" type=\"",
	    err)) < 0 || (rc = tr_xmlw_escape(b, k->wavelength_type, 0,
	    err)) < 0)) ||
	    (rc = tr_buf_puts(b, "\">", err)) < 0 ||
	    (rc = tr_xmlw_escape(b, k->wavelength, 0, err)) < 0 ||
	    (rc = tr_buf_puts(b, "</Wavelength>\n", err)) < 0 ||
	    (k->source_spectrum != NULL && (rc = put_el(b, "\t\t\t",
	    "SourceSpectrum", NULL, k->source_spectrum, err)) < 0) ||
	    (k->detector_spectrum != NULL && (rc = put_el(b, "\t\t\t",
	    "DetectorSpectrum", NULL, k->detector_spectrum, err)) < 0) ||
	    (k->comments != NULL && (rc = put_el(b, "\t\t\t", "Comments",
	    NULL, k->comments, err)) < 0) ||
	    (rc = tr_buf_puts(b, "\t\t\t<WavelengthDataBlock>\n", err)) < 0 ||
	    (rc = put_el(b, "\t\t\t\t", "WavelengthDataDirection", NULL,
	    k->direction, err)) < 0)
		return rc;
	if (k->tree != 0)
		rc = put_el(b, "\t\t\t\t", "AngleBasis", NULL,
		    "LBNL/Shirley-Chiu", err);
	else if ((rc = put_el(b, "\t\t\t\t", "ColumnAngleBasis", NULL,
	    k->column_basis, err)) == 0 && k->row_basis != NULL)
		rc = put_el(b, "\t\t\t\t", "RowAngleBasis", NULL,
		    k->row_basis, err);
	if (rc < 0 || (rc = put_el(b, "\t\t\t\t", "ScatteringDataType", NULL,
	    k->data_type ? k->data_type : "BTDF", err)) < 0 ||
	    (rc = tr_buf_puts(b, "\t\t\t\t<ScatteringData>\n", err)) < 0)
		return rc;
	rc = k->tree != 0 ? put_tree(k, b, err) : put_matrix(k, b, err);
	if (rc == 0)
		rc = tr_buf_puts(b, "\t\t\t\t</ScatteringData>\n"
		    "\t\t\t</WavelengthDataBlock>\n"
		    "\t\t</WavelengthData>\n", err);
	return rc;
}

/* The field called name, or NULL. */
static const struct tr_bsdf_field *
field(const struct tr_bsdf_doc *d, const char *name)
{
	size_t i;

	for (i = 0; i < d->n_fields; i++)
		if (strcmp(d->fields[i].name, name) == 0)
			return &d->fields[i];
	return NULL;
}

/* Does d have fields of Material k of Layer layer? */
static int
has_material(const struct tr_bsdf_doc *d, int layer, int k)
{
	char prefix[48];
	size_t i, np;

	tr_bsdf_material_path(prefix, sizeof(prefix) - 1, layer, k);
	np = strlen(prefix);
	prefix[np++] = '/';
	prefix[np] = '\0';
	for (i = 0; i < d->n_fields; i++)
		if (strncmp(d->fields[i].name, prefix, np) == 0)
			return 1;
	return 0;
}

/* Material k of Layer layer: its LayerNumber attribute, if the file gave
 * one that is an integer (the schema's type), and its elements. */
static int
put_material_el(const struct tr_submission *s, const char *slug,
    const struct tr_bsdf_doc *d, int layer, int k, struct tr_buf *body,
    struct tr_buf *note, struct tr_err *err)
{
	char prefix[48], fallback[64];
	const char *why;
	size_t i, np;
	long ln;
	int rc = 0, have_name = 0, attr = 0;

	tr_bsdf_material_path(prefix, sizeof(prefix) - 1, layer, k);
	np = strlen(prefix);
	prefix[np++] = '/';
	prefix[np] = '\0';
	for (i = 0; i < d->n_fields && rc == 0; i++) {
		const struct tr_bsdf_field *f = &d->fields[i];

		if (strncmp(f->name, prefix, np) != 0 ||
		    strcmp(f->name + np, "@LayerNumber") != 0)
			continue;
		if (tr_parse_long(f->value, 0, 1000000, &ln, &why) == 0)
			attr = 1;
		else
			rc = tr_buf_printf(note, err, "  %s@LayerNumber = '%s': "
			    "not an integer, not written\n", prefix, f->value);
		break;
	}
	if (rc < 0 || (rc = tr_buf_puts(body, "\t\t<Material", err)) < 0 ||
	    (attr && (rc = tr_buf_printf(body, err, " LayerNumber=\"%ld\"",
	    ln)) < 0) || (rc = tr_buf_puts(body, ">\n", err)) < 0)
		return rc;
	for (i = 0; i < d->n_fields && rc == 0; i++)
		if (strncmp(d->fields[i].name, prefix, np) == 0 &&
		    d->fields[i].name[np] != '@')
			rc = put_material(&d->fields[i], d->fields[i].name + np,
			    body, note, &have_name, err);
	if (k > 0)
		snprintf(fallback, sizeof(fallback), "Material %d", k + 1);
	else
		snprintf(fallback, sizeof(fallback), "Layer %d", layer + 1);
	if (rc < 0 || (!have_name && (rc = put_el(body, "\t\t\t", "Name",
	    NULL, layer > 0 || k > 0 ? fallback : s->product_name ?
	    s->product_name : slug, err)) < 0))
		return rc;
	return tr_buf_puts(body, "\t\t</Material>\n", err);
}

/* A name the writer may put between < and >: ASCII letters, digits,
 * '_', '-', '.', not starting with a digit, '-' or '.'. */
static int
xml_name_ok(const char *s, size_t n)
{
	size_t i;

	if (n == 0 || n > 64 || !((s[0] >= 'A' && s[0] <= 'Z') ||
	    (s[0] >= 'a' && s[0] <= 'z') || s[0] == '_'))
		return 0;
	for (i = 1; i < n; i++)
		if (!((s[i] >= 'A' && s[i] <= 'Z') || (s[i] >= 'a' &&
		    s[i] <= 'z') || (s[i] >= '0' && s[i] <= '9') ||
		    s[i] == '_' || s[i] == '-' || s[i] == '.'))
			return 0;
	return 1;
}

#define THERMAL_DEPTH	8		/* as ingest/bsdfxml.c keeps */

/* The root-level Thermal element as the file had it, rebuilt from the
 * "Thermal/..." fields (ingest/bsdfxml.c, keep_thermal): each field a
 * leaf element, its path the elements around it, "#k" the k-th sibling
 * of a name; consecutive fields share the open elements of their common
 * path.  A path with a name the writer will not put in a tag is not
 * written, and said in the note. */
static int
put_thermal(const struct tr_bsdf_doc *d, struct tr_buf *b,
    struct tr_buf *note, struct tr_err *err)
{
	const char *open[THERMAL_DEPTH];	/* segments, with their "#k" */
	size_t olen[THERMAL_DEPTH];
	static const char tabs[] = "\t\t\t\t\t\t\t\t\t\t";
	size_t i, no = 0, nf = 0;
	int rc = 0, started = 0;

	for (i = 0; i < d->n_fields && rc == 0; i++) {
		const char *seg[THERMAL_DEPTH + 1], *p, *q;
		size_t slen[THERMAL_DEPTH + 1], ns = 0, k, j, bare;
		char el[80];
		int ok = 1;

		if (strncmp(d->fields[i].name, "Thermal/", 8) != 0)
			continue;
		for (p = d->fields[i].name + 8; ok && *p != '\0'; p = q) {
			q = strchr(p, '/');
			q = q != NULL ? q : p + strlen(p);
			if (ns == THERMAL_DEPTH + 1)
				ok = 0;
			else {
				seg[ns] = p;
				slen[ns++] = (size_t)(q - p);
			}
			if (*q == '/')
				q++;
		}
		for (k = 0; ok && k < ns; k++) {
			for (bare = 0; bare < slen[k] && seg[k][bare] != '#';
			    bare++)
				;
			ok = xml_name_ok(seg[k], bare);
		}
		if (!ok || ns == 0) {
			rc = tr_buf_printf(note, err, "  %s: not a name this "
			    "writer puts in a tag, not written\n",
			    d->fields[i].name);
			continue;
		}
		if (!started) {
			if ((rc = tr_buf_puts(b, "\t<Thermal>\n", err)) < 0)
				break;
			started = 1;
		}
		/* close what this field is not inside */
		for (j = 0; j < no && j + 1 < ns && olen[j] == slen[j] &&
		    memcmp(open[j], seg[j], slen[j]) == 0; j++)
			;
		while (rc == 0 && no > j) {
			no--;
			for (bare = 0; bare < olen[no] && open[no][bare] !=
			    '#'; bare++)
				;
			rc = tr_buf_printf(b, err, "%.*s</%.*s>\n",
			    (int)(no + 2), tabs, (int)bare, open[no]);
		}
		/* open the rest of its path */
		for (; rc == 0 && no + 1 < ns; no++) {
			open[no] = seg[no];
			olen[no] = slen[no];
			for (bare = 0; bare < olen[no] && open[no][bare] !=
			    '#'; bare++)
				;
			rc = tr_buf_printf(b, err, "%.*s<%.*s>\n",
			    (int)(no + 2), tabs, (int)bare, open[no]);
		}
		for (bare = 0; bare < slen[ns - 1] && seg[ns - 1][bare] != '#';
		    bare++)
			;
		snprintf(el, sizeof(el), "%.*s", (int)bare, seg[ns - 1]);
		if (rc == 0) {
			char ind[THERMAL_DEPTH + 3];

			snprintf(ind, sizeof(ind), "%.*s", (int)(ns + 1), tabs);
			rc = put_el(b, ind, el, d->fields[i].unit,
			    d->fields[i].value, err);
		}
		nf++;
	}
	while (rc == 0 && no > 0) {
		size_t bare;

		no--;
		for (bare = 0; bare < olen[no] && open[no][bare] != '#'; bare++)
			;
		rc = tr_buf_printf(b, err, "%.*s</%.*s>\n", (int)(no + 2),
		    tabs, (int)bare, open[no]);
	}
	if (rc == 0 && started)
		rc = tr_buf_puts(b, "\t</Thermal>\n", err);
	if (rc == 0 && nf > 0)
		rc = tr_buf_printf(note, err, "  Thermal: the file's %zu "
		    "elements as it had them (WINDOW's TARCOG block; Radiance "
		    "ignores it)\n", nf);
	return rc;
}

/* One Layer element: the Material fields of that layer (the first's
 * "Material/...", the k-th's "Layerk/Material/..."), the DataDefinition
 * with each angle basis its blocks use, the blocks. */
static int
put_layer(const struct tr_submission *s, const char *slug,
    const struct tr_bsdf_doc *d, int layer, int tree, struct tr_buf *body,
    struct tr_buf *note, struct tr_err *err)
{
	const struct tr_klems_basis *used[8];
	size_t i, j, n_used = 0;
	int rc, k;

	for (i = 0; i < d->n_blocks; i++) {
		const struct tr_klems_basis *kb;

		if (d->blocks[i].layer != layer || d->blocks[i].tree != 0)
			continue;
		kb = tr_klems_find(d->blocks[i].column_basis);
		for (j = 0; kb != NULL && j < n_used && used[j] != kb; j++)
			;
		if (kb != NULL && j == n_used && n_used < 8)
			used[n_used++] = kb;
	}
	if ((rc = tr_buf_puts(body, "\t<Layer>\n", err)) < 0)
		return rc;
	/* The first Layer always has a Material (the product's name when
	 * the file gave none); then every Material the file gave. */
	for (k = 0; k < 64 && rc == 0; k++) {
		if (!has_material(d, layer, k) && (k > 0 || layer > 0))
			break;
		rc = put_material_el(s, slug, d, layer, k, body, note, err);
	}
	if (rc < 0)
		return rc;
	if ((rc = tr_buf_printf(body, err, "\t\t<DataDefinition>\n"
	    "\t\t\t<IncidentDataStructure>%s</IncidentDataStructure>\n",
	    tree == 3 ? "TensorTree3" : tree == 4 ? "TensorTree4" :
	    "Columns")) < 0)
		return rc;
	for (j = 0; j < n_used && rc == 0; j++)
		rc = tr_export__angle_basis(used[j], body, err);
	if (rc < 0 || (rc = tr_buf_puts(body, "\t\t</DataDefinition>\n",
	    err)) < 0)
		return rc;
	for (i = 0; i < d->n_blocks && rc == 0; i++)
		if (d->blocks[i].layer == layer)
			rc = put_block(&d->blocks[i], body, note, err);
	if (rc == 0)
		rc = tr_buf_puts(body, "\t</Layer>\n", err);
	return rc;
}

int
tr_export__bsdf_doc(const struct tr_export_ctx *ctx,
    struct tr_export_out *out, struct tr_err *err)
{
	const struct tr_submission *s = ctx->sub;
	const struct tr_bsdf_doc *d = &s->docs[0];
	const struct tr_export_format *fmt = tr_export_format_find("bsdf-xml");
	const struct tr_bsdf_field *f;
	struct tr_buf head, note, body, *file;
	char base[150], name[160];
	size_t i;
	int rc, tree = 0, layer, n_layers = 1;

	tr_buf_init(&head, TR_EXPORT_MAX_BYTES);
	tr_buf_init(&note, TR_EXPORT_MAX_BYTES);
	tr_buf_init(&body, TR_EXPORT_MAX_BYTES);
	for (i = 0; i < d->n_blocks; i++) {
		if (d->blocks[i].tree != 0)
			tree = d->blocks[i].tree;
		if (d->blocks[i].layer >= n_layers)
			n_layers = d->blocks[i].layer + 1;
	}
	if ((rc = tr_buf_printf(&note, err, "as it came in: %s, %zu "
	    "direction blocks (", d->source ? d->source : "the BSDF XML file",
	    d->n_blocks)) < 0)
		goto done;
	for (i = 0; i < d->n_blocks && rc == 0; i++)
		rc = tr_buf_printf(&note, err, "%s%s %s", i ? ", " : "",
		    d->blocks[i].wavelength, d->blocks[i].direction);
	if (rc < 0 || (rc = tr_buf_puts(&note, "), every value as the file "
	    "had it (the fewest digits that read back to the same number); "
	    "nothing averaged, made reciprocal or scaled: reciprocity and "
	    "front/back consistency are QA findings\n", err)) < 0)
		goto done;
	if (d->structure != NULL && strcasecmp(d->structure, "Rows") == 0 &&
	    (rc = tr_buf_puts(&note, "  IncidentDataStructure: the file's "
	    "Rows written as Columns (the same values, transposed)\n",
	    err)) < 0)
		goto done;
	if (tree != 0 && (rc = tr_buf_printf(&note, err, "  TensorTree%d as "
	    "the file had it (BSDF-v1.7.7.xsd has no tensor trees; Radiance "
	    "reads them)\n", tree)) < 0)
		goto done;
	if ((rc = tr_buf_puts(&body, "<WindowElement "
	    "xmlns=\"http://windows.lbl.gov\" "
	    "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
	    "xsi:schemaLocation=\"http://windows.lbl.gov BSDF-v1.7.7.xsd\">\n",
	    err)) < 0)
		goto done;
	f = field(d, "WindowElementType");
	if ((rc = put_el(&body, "\t", "WindowElementType", NULL, f != NULL &&
	    (strcasecmp(f->value, "Layer") == 0 || strcasecmp(f->value,
	    "Material") == 0) ? (strcasecmp(f->value, "Layer") == 0 ?
	    "Layer" : "Material") : "System", err)) < 0 ||
	    (rc = tr_buf_puts(&body, "\t<FileType>BSDF</FileType>\n"
	    "\t<Optical>\n", err)) < 0)
		goto done;
	if (n_layers > 1 && (rc = tr_buf_printf(&note, err, "  %d Layer "
	    "elements, each with its blocks (Radiance reads the first)\n",
	    n_layers)) < 0)
		goto done;
	for (layer = 0; layer < n_layers && rc == 0; layer++)
		rc = put_layer(s, ctx->slug, d, layer, tree, &body, &note, err);
	if (rc < 0 || (rc = tr_buf_puts(&body, "\t</Optical>\n", err)) < 0 ||
	    (rc = put_thermal(d, &body, &note, err)) < 0 ||
	    (rc = tr_buf_puts(&body, "</WindowElement>\n", err)) < 0)
		goto done;
	if (d->comments != NULL && (rc = tr_buf_printf(&note, err, "the "
	    "file's comments: %s\n", d->comments)) < 0)
		goto done;
	if ((rc = tr_buf_puts(&head, "transreg BSDF XML export\n",
	    err)) < 0 || (rc = tr_export_header(ctx, fmt, "  ", &head,
	    err)) < 0 || (rc = tr_buf_add(&head, note.data, note.len,
	    err)) < 0 || (rc = tr_buf_add(&head, "", 1, err)) < 0)
		goto done;
	tr_export_basename(ctx, base, sizeof(base));
	snprintf(name, sizeof(name), "%s.xml", base);
	if ((rc = tr_export_out_add(out, name, "application/xml", &file,
	    err)) < 0 ||
	    (rc = tr_buf_puts(file, "<?xml version=\"1.0\" "
	    "encoding=\"UTF-8\"?>\n", err)) < 0 ||
	    (rc = tr_export__xml_comment(file, (const char *)head.data,
	    err)) < 0)
		goto done;
	rc = tr_buf_add(file, body.data, body.len, err);
done:
	tr_buf_release(&head);
	tr_buf_release(&note);
	tr_buf_release(&body);
	return rc;
}
