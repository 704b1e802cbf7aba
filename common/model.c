/* model.c - names, lifecycles and the content hash of the data model. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "common/hash.h"
#include "common/model.h"

static const char *kind_names[] = { "btdf", "brdf" };
static const char *side_names[] = { "front", "back" };
static const char *layout_names[] = { "points", "sectors" };
static const char *quantity_names[] = { "transmittance", "reflectance" };

const char *
tr_kind_name(enum tr_kind k)
{
	return (unsigned)k < 2 ? kind_names[k] : "?";
}

const char *
tr_side_name(enum tr_side s)
{
	return (unsigned)s < 2 ? side_names[s] : "?";
}

const char *
tr_layout_name(enum tr_layout l)
{
	return (unsigned)l < 2 ? layout_names[l] : "?";
}

const char *
tr_quantity_name(enum tr_quantity q)
{
	return (unsigned)q < 2 ? quantity_names[q] : "?";
}

static int
lookup(const char *s, const char **names, int n)
{
	int i;

	for (i = 0; s != NULL && i < n; i++)
		if (strcmp(s, names[i]) == 0)
			return i;
	return -1;
}

int
tr_kind_parse(const char *s, enum tr_kind *out)
{
	int i = lookup(s, kind_names, 2);

	if (i >= 0)
		*out = (enum tr_kind)i;
	return i < 0 ? -1 : 0;
}

int
tr_side_parse(const char *s, enum tr_side *out)
{
	int i = lookup(s, side_names, 2);

	if (i >= 0)
		*out = (enum tr_side)i;
	return i < 0 ? -1 : 0;
}

int
tr_layout_parse(const char *s, enum tr_layout *out)
{
	int i = lookup(s, layout_names, 2);

	if (i >= 0)
		*out = (enum tr_layout)i;
	return i < 0 ? -1 : 0;
}

int
tr_quantity_parse(const char *s, enum tr_quantity *out)
{
	int i = lookup(s, quantity_names, 2);

	if (i >= 0)
		*out = (enum tr_quantity)i;
	return i < 0 ? -1 : 0;
}

char *
tr_strdup(const char *s)
{
	size_t n;
	char *p;

	if (s == NULL)
		return NULL;
	n = strnlen(s, TR_MAX_TEXT);
	if ((p = malloc(n + 1)) == NULL)
		return NULL;
	memcpy(p, s, n);
	p[n] = '\0';
	return p;
}

void
tr_provenance_init(struct tr_provenance *p)
{
	memset(p, 0, sizeof(*p));
	p->illuminated_diameter_mm = -1;
	p->detector_solid_angle_sr = -1;
	p->relative_uncertainty = -1;
	p->detection_limit = -1;
}

void
tr_provenance_release(struct tr_provenance *p)
{
	if (p == NULL)
		return;
	free(p->lab);
	free(p->instrument);
	free(p->method);
	free(p->operator_name);
	free(p->measured_on);
	free(p->sample_id);
	free(p->sample_size);
	free(p->orientation);
	free(p->notes);
	tr_provenance_init(p);
}

int
tr_incidence_alloc(struct tr_incidence *inc, size_t n, int sectors,
    struct tr_err *err)
{
	size_t k = sectors ? 7 : 3, i;
	double *block;

	if (n > TR_MAX_SAMPLES)
		return tr_err_set(err, TR_ETOOBIG,
		    "%zu samples in one incidence, above the cap of %d", n,
		    TR_MAX_SAMPLES);
	if ((block = calloc(k * (n ? n : 1), sizeof(double))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	free(inc->theta_deg);
	inc->n = n;
	inc->theta_deg = block;
	inc->phi_deg = block + n;
	inc->value = block + 2 * n;
	inc->theta_lo_deg = inc->theta_hi_deg = NULL;
	inc->phi_lo_deg = inc->phi_hi_deg = NULL;
	if (sectors) {
		i = 3;
		inc->theta_lo_deg = block + i++ * n;
		inc->theta_hi_deg = block + i++ * n;
		inc->phi_lo_deg = block + i++ * n;
		inc->phi_hi_deg = block + i * n;
	}
	return 0;
}

void
tr_incidence_release(struct tr_incidence *inc)
{
	if (inc == NULL)
		return;
	free(inc->theta_deg);		/* one block holds all arrays */
	free(inc->source);
	memset(inc, 0, sizeof(*inc));
}

void
tr_gonio_set_release(struct tr_gonio_set *s)
{
	size_t i;

	if (s == NULL)
		return;
	for (i = 0; i < s->n_inc; i++)
		tr_incidence_release(&s->inc[i]);
	free(s->inc);
	free(s->format);
	tr_provenance_release(&s->prov);
	memset(s, 0, sizeof(*s));
	tr_provenance_init(&s->prov);
}

int
tr_sphere_curve_alloc(struct tr_sphere_curve *c, size_t n, struct tr_err *err)
{
	double *block;

	if (n > TR_MAX_SPHERE_POINTS)
		return tr_err_set(err, TR_ETOOBIG,
		    "%zu sphere points, above the cap of %d", n,
		    TR_MAX_SPHERE_POINTS);
	if ((block = calloc(3 * (n ? n : 1), sizeof(double))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	free(c->theta_deg);
	c->n = n;
	c->theta_deg = block;
	c->value = block + n;
	c->uncertainty = block + 2 * n;
	return 0;
}

void
tr_sphere_curve_release(struct tr_sphere_curve *c)
{
	if (c == NULL)
		return;
	free(c->theta_deg);
	free(c->format);
	free(c->source);
	tr_provenance_release(&c->prov);
	memset(c, 0, sizeof(*c));
	tr_provenance_init(&c->prov);
}

void
tr_rawfile_release(struct tr_rawfile *f)
{
	if (f == NULL)
		return;
	free(f->path);
	free(f->data);
	memset(f, 0, sizeof(*f));
}

void
tr_submission_init(struct tr_submission *s)
{
	memset(s, 0, sizeof(*s));
	s->thickness_mm = -1;
	s->diffuse_reflectance = -1;
	s->specular_reflectance = -1;
}

void
tr_submission_release(struct tr_submission *s)
{
	size_t i;

	if (s == NULL)
		return;
	free(s->manufacturer_slug);
	free(s->manufacturer_name);
	free(s->manufacturer_contact);
	free(s->product_slug);
	free(s->product_name);
	free(s->product_type);
	free(s->description);
	free(s->note);
	free(s->submitter);
	free(s->manifest_json);
	for (i = 0; i < s->n_sets; i++)
		tr_gonio_set_release(&s->sets[i]);
	free(s->sets);
	for (i = 0; i < s->n_curves; i++)
		tr_sphere_curve_release(&s->curves[i]);
	free(s->curves);
	for (i = 0; i < s->n_raw; i++)
		tr_rawfile_release(&s->raw[i]);
	free(s->raw);
	for (i = 0; i < s->n_docs; i++)
		tr_bsdf_doc_release(&s->docs[i]);
	free(s->docs);
	tr_submission_init(s);
}

void
tr_submission_free(struct tr_submission *s)
{
	tr_submission_release(s);
	free(s);
}

void
tr_submission_hash(struct tr_submission *s)
{
	struct tr_sha256 h;
	char line[256];
	size_t i;
	int n;

	tr_sha256_init(&h);
	tr_sha256_update(&h, "transreg-content/1\n", 19);
	if (s->manifest_json != NULL)
		tr_sha256_update(&h, s->manifest_json,
		    strlen(s->manifest_json));
	tr_sha256_update(&h, "\n", 1);
	for (i = 0; i < s->n_raw; i++) {
		tr_sha256_update(&h, s->raw[i].path, strlen(s->raw[i].path));
		n = snprintf(line, sizeof(line), "%c%zu%c%s\n", 0,
		    s->raw[i].size, 0, s->raw[i].sha256);
		tr_sha256_update(&h, line, (size_t)n);
	}
	tr_sha256_final_hex(&h, s->content_sha256);
}

int
tr_slug_valid(const char *s)
{
	size_t i, n;

	if (s == NULL || (n = strlen(s)) == 0 || n > 64)
		return 0;
	for (i = 0; i < n; i++)
		if (!((s[i] >= 'a' && s[i] <= 'z') || (s[i] >= '0' &&
		    s[i] <= '9') || (s[i] == '-' && i > 0)))
			return 0;
	return 1;
}

void
tr_bsdf_block_release(struct tr_bsdf_block *b)
{
	if (b == NULL)
		return;
	free(b->wavelength);
	free(b->wavelength_unit);
	free(b->wavelength_type);
	free(b->layer_number);
	free(b->comments);
	free(b->source_spectrum);
	free(b->detector_spectrum);
	free(b->direction);
	free(b->column_basis);
	free(b->row_basis);
	free(b->data_type);
	free(b->value);
	free(b->tree_shape);
	memset(b, 0, sizeof(*b));
}

void
tr_bsdf_doc_release(struct tr_bsdf_doc *d)
{
	size_t i;

	if (d == NULL)
		return;
	free(d->source);
	free(d->structure);
	free(d->comments);
	for (i = 0; i < d->n_fields; i++) {
		free(d->fields[i].name);
		free(d->fields[i].unit);
		free(d->fields[i].value);
	}
	free(d->fields);
	for (i = 0; i < d->n_blocks; i++)
		tr_bsdf_block_release(&d->blocks[i]);
	free(d->blocks);
	memset(d, 0, sizeof(*d));
}

void
tr_bsdf_material_path(char *buf, size_t len, int layer, int k)
{
	char l[24] = "", m[16] = "";

	if (layer > 0)
		snprintf(l, sizeof(l), "Layer%d/", layer + 1);
	if (k > 0)
		snprintf(m, sizeof(m), "%d", k + 1);
	snprintf(buf, len, "%sMaterial%s", l, m);
}

const struct tr_bsdf_block *
tr_bsdf_doc_find(const struct tr_bsdf_doc *d, const char *wl,
    const char *dir)
{
	size_t i;

	for (i = 0; d != NULL && i < d->n_blocks; i++)
		if (d->blocks[i].layer == 0 &&
		    d->blocks[i].wavelength != NULL &&
		    d->blocks[i].direction != NULL &&
		    strcasecmp(d->blocks[i].wavelength, wl) == 0 &&
		    strcasecmp(d->blocks[i].direction, dir) == 0)
			return &d->blocks[i];
	return NULL;
}
