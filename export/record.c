/* record.c - JSON views of the data model. */
#include <math.h>

#include "export/record.h"
#include "qa/summary.h"

void
tr_record_range(const double *v, size_t n, double *lo, double *hi)
{
	size_t i;

	*lo = *hi = 0;
	for (i = 0; i < n; i++) {
		if (i == 0 || v[i] < *lo)
			*lo = v[i];
		if (i == 0 || v[i] > *hi)
			*hi = v[i];
	}
}

static json_t *
jrange(const double *v, size_t n)
{
	double lo, hi;

	tr_record_range(v, n, &lo, &hi);
	return json_pack("[f, f]", lo, hi);
}

json_t *
tr_record_num(double v)
{
	return isfinite(v) && v >= 0 ? json_real(v) : json_null();
}

json_t *
tr_record_str(const char *s)
{
	return s ? json_string(s) : json_null();
}

json_t *
tr_record_provenance(const struct tr_provenance *p)
{
	return json_pack("{s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, "
	    "s:o, s:o, s:o}", "lab", tr_record_str(p->lab), "instrument",
	    tr_record_str(p->instrument), "method", tr_record_str(p->method),
	    "operator", tr_record_str(p->operator_name), "measured_on",
	    tr_record_str(p->measured_on), "sample_id",
	    tr_record_str(p->sample_id), "sample_size",
	    tr_record_str(p->sample_size), "illuminated_diameter_mm",
	    tr_record_num(p->illuminated_diameter_mm),
	    "detector_solid_angle_sr",
	    tr_record_num(p->detector_solid_angle_sr), "relative_uncertainty",
	    tr_record_num(p->relative_uncertainty), "detection_limit",
	    tr_record_num(p->detection_limit), "orientation",
	    tr_record_str(p->orientation), "notes", tr_record_str(p->notes));
}

json_t *
tr_record_set(const struct tr_gonio_set *set)
{
	json_t *incs = json_array();
	size_t i, total = 0;

	for (i = 0; i < set->n_inc; i++) {
		const struct tr_incidence *inc = &set->inc[i];

		total += inc->n;
		json_array_append_new(incs, json_pack("{s:f, s:f, s:I, s:o, "
		    "s:o, s:o, s:o}", "theta_in_deg", inc->theta_in_deg,
		    "phi_in_deg", inc->phi_in_deg, "samples",
		    (json_int_t)inc->n, "theta_out_deg",
		    jrange(inc->theta_deg, inc->n), "phi_out_deg",
		    jrange(inc->phi_deg, inc->n), "bsdf_sr",
		    jrange(inc->value, inc->n), "source",
		    tr_record_str(inc->source)));
	}
	return json_pack("{s:s, s:s, s:s, s:s, s:I, s:I, s:o, s:o}", "kind",
	    tr_kind_name(set->kind), "side", tr_side_name(set->side), "layout",
	    tr_layout_name(set->layout), "format", set->format ? set->format :
	    "", "incidence_count", (json_int_t)set->n_inc, "sample_count",
	    (json_int_t)total, "incidences", incs, "provenance",
	    tr_record_provenance(&set->prov));
}

json_t *
tr_record_curve(const struct tr_sphere_curve *c)
{
	json_t *pts = json_array();
	size_t i;

	for (i = 0; i < c->n; i++)
		json_array_append_new(pts, json_pack("{s:f, s:f, s:f}",
		    "theta_deg", c->theta_deg[i], "value", c->value[i],
		    "uncertainty", c->uncertainty[i]));
	return json_pack("{s:s, s:s, s:s, s:I, s:o, s:o, s:o, s:o}", "quantity",
	    tr_quantity_name(c->quantity), "side", tr_side_name(c->side),
	    "format", c->format ? c->format : "", "point_count",
	    (json_int_t)c->n, "theta_deg", jrange(c->theta_deg, c->n),
	    "points", pts, "source", tr_record_str(c->source), "provenance",
	    tr_record_provenance(&c->prov));
}

json_t *
tr_record_summary(const struct tr_submission *s)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_summary sm;
	json_t *o;
	int c;

	json_t *from, *why;

	if (tr_summary_of_sub(s, &sm, &err) < 0)
		return json_null();
	o = json_object();
	from = json_object();
	why = json_object();
	for (c = 0; c < TR_SUM_N; c++) {
		json_object_set_new(o, tr_summary_name(c),
		    tr_record_num(sm.v[c]));
		if (!isnan(sm.v[c]) && sm.from[c] != NULL)
			json_object_set_new(from, tr_summary_name(c),
			    json_string(sm.from[c]));
		if (isnan(sm.v[c]) && sm.why[c] != NULL)
			json_object_set_new(why, tr_summary_name(c),
			    json_string(sm.why[c]));
	}
	json_object_set_new(o, "sources", from);
	json_object_set_new(o, "not_derived", why);
	return o;
}

json_t *
tr_record_bsdf(const struct tr_submission *s)
{
	const struct tr_bsdf_doc *d;
	json_t *o, *blocks, *mat;
	size_t i;

	if (s->n_docs == 0)
		return json_null();
	d = &s->docs[0];
	blocks = json_array();
	for (i = 0; i < d->n_blocks; i++) {
		const struct tr_bsdf_block *b = &d->blocks[i];

		json_array_append_new(blocks, json_pack("{s:s, s:o, s:o, s:s, "
		    "s:o, s:I, s:I, s:I, s:I, s:o}", "wavelength",
		    b->wavelength, "unit", tr_record_str(b->wavelength_unit),
		    "type", tr_record_str(b->wavelength_type), "direction",
		    b->direction, "basis", b->tree ? json_string(b->tree == 3 ?
		    "TensorTree3" : "TensorTree4") :
		    tr_record_str(b->column_basis), "rows",
		    (json_int_t)b->n_rows, "columns", (json_int_t)b->n_cols,
		    "values", (json_int_t)b->n, "layer", (json_int_t)b->layer +
		    1, "layer_number", tr_record_str(b->layer_number)));
	}
	mat = json_object();
	for (i = 0; i < d->n_fields; i++) {
		const struct tr_bsdf_field *f = &d->fields[i];

		json_object_set_new(mat, f->name, f->unit ? json_pack("{s:s, "
		    "s:s}", "value", f->value ? f->value : "", "unit",
		    f->unit) : json_string(f->value ? f->value : ""));
	}
	o = json_pack("{s:o, s:o, s:o, s:o, s:o, s:o}", "source",
	    tr_record_str(d->source), "structure",
	    tr_record_str(d->structure), "blocks", blocks, "header", mat,
	    "comments", tr_record_str(d->comments), "summary",
	    tr_record_summary(s));
	return o != NULL ? o : json_null();
}

void
tr_record_add_data(json_t *root, const struct tr_submission *s)
{
	json_t *arr = json_array();
	size_t i;

	for (i = 0; i < s->n_sets; i++)
		json_array_append_new(arr, tr_record_set(&s->sets[i]));
	json_object_set_new(root, "measurements", arr);
	arr = json_array();
	for (i = 0; i < s->n_curves; i++)
		json_array_append_new(arr, tr_record_curve(&s->curves[i]));
	json_object_set_new(root, "sphere_curves", arr);
	json_object_set_new(root, "raw_files", tr_record_raw_files(s));
	json_object_set_new(root, "bsdf_xml", tr_record_bsdf(s));
	json_object_set_new(root, "summary", tr_record_summary(s));
}

json_t *
tr_record_raw_files(const struct tr_submission *s)
{
	json_t *arr = json_array();
	size_t i;

	for (i = 0; i < s->n_raw; i++)
		json_array_append_new(arr, json_pack("{s:s, s:I, s:s}", "path",
		    s->raw[i].path, "size", (json_int_t)s->raw[i].size,
		    "sha256", s->raw[i].sha256));
	return arr;
}
