/* load.c - reading the registry back: lists, versions, audit, verify. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/buf.h"
#include "common/hash.h"
#include "db/db_int.h"
#include "ingest/ingest.h"

static double
col_real_or(struct tr_db *db, struct tr_stmt *st, int i, double dflt)
{
	if (db->eng->column_type(st, i) == TR_COL_NULL)
		return dflt;
	return db->eng->column_real(st, i);
}

/* Decode a BLOB of n packed doubles into out; TR_EDB if its size is off. */
static int
col_f64(struct tr_db *db, struct tr_stmt *st, int i, size_t n, double *out,
    struct tr_err *err)
{
	size_t len;
	const void *p = db->eng->column_blob(st, i, &len);

	if (len != 8 * n || (n > 0 && p == NULL))
		return tr_err_set(err, TR_EDB, "stored array has %zu bytes, "
		    "expected %zu", len, 8 * n);
	if (n > 0)
		tr_f64le_decode(p, n, out);
	return 0;
}

void
tr_product_list_release(struct tr_product_list *l)
{
	size_t i;

	if (l == NULL)
		return;
	for (i = 0; i < l->n; i++) {
		free(l->rows[i].slug);
		free(l->rows[i].manufacturer);
		free(l->rows[i].name);
		free(l->rows[i].type);
		free(l->rows[i].latest_status);
	}
	free(l->rows);
	l->rows = NULL;
	l->n = 0;
}

int
tr_db_list_products(struct tr_db *db, struct tr_product_list *out,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	size_t cap = 0;
	int rc;

	out->n = 0;
	out->rows = NULL;
	if ((rc = tr_db__prepare(db, "SELECT p.slug, m.slug, v.name, v.type, "
	    "v.version, v.status, (SELECT count(*) FROM product_version c "
	    "WHERE c.product_id = p.id) FROM product p "
	    "JOIN manufacturer m ON m.id = p.manufacturer_id "
	    "JOIN product_version v ON v.product_id = p.id AND v.version = "
	    "(SELECT max(version) FROM product_version x WHERE x.product_id "
	    "= p.id) ORDER BY p.slug", &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_product_row *r;

		if (out->n == cap) {
			size_t ncap = cap ? 2 * cap : 16;
			void *p = realloc(out->rows, ncap * sizeof(*r));

			if (p == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				break;
			}
			out->rows = p;
			cap = ncap;
		}
		r = &out->rows[out->n++];
		r->slug = tr_db__col_dup(db, st, 0);
		r->manufacturer = tr_db__col_dup(db, st, 1);
		r->name = tr_db__col_dup(db, st, 2);
		r->type = tr_db__col_dup(db, st, 3);
		r->latest_version = (int)db->eng->column_int(st, 4);
		r->latest_status = tr_db__col_dup(db, st, 5);
		r->n_versions = (int)db->eng->column_int(st, 6);
	}
	tr_db__finalize(db, st);
	if (rc < 0) {
		tr_product_list_release(out);
		return rc;
	}
	return 0;
}

void
tr_version_free(struct tr_version *v)
{
	size_t i;

	if (v == NULL)
		return;
	free(v->status);
	free(v->created_at);
	free(v->manufacturer_name);
	tr_submission_release(&v->sub);
	for (i = 0; i < v->n_versions; i++) {
		free(v->versions[i].status);
		free(v->versions[i].created_at);
		free(v->versions[i].submitter);
		free(v->versions[i].note);
		free(v->versions[i].content_sha256);
	}
	free(v->versions);
	free(v);
}

static int
load_provenance(struct tr_db *db, int64_t id, struct tr_provenance *p,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT lab, instrument, method, "
	    "operator, measured_on, sample_id, sample_size, "
	    "illuminated_diameter_mm, detector_solid_angle_sr, "
	    "relative_uncertainty, detection_limit, orientation, notes "
	    "FROM provenance WHERE id = ?", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", id)) < 0)
		goto done;
	if ((rc = tr_db__step(db, st, err)) != 1) {
		if (rc == 0)
			rc = tr_err_set(err, TR_EDB, "provenance %lld missing",
			    (long long)id);
		goto done;
	}
	p->lab = tr_db__col_dup(db, st, 0);
	p->instrument = tr_db__col_dup(db, st, 1);
	p->method = tr_db__col_dup(db, st, 2);
	p->operator_name = tr_db__col_dup(db, st, 3);
	p->measured_on = tr_db__col_dup(db, st, 4);
	p->sample_id = tr_db__col_dup(db, st, 5);
	p->sample_size = tr_db__col_dup(db, st, 6);
	p->illuminated_diameter_mm = col_real_or(db, st, 7, -1);
	p->detector_solid_angle_sr = col_real_or(db, st, 8, -1);
	p->relative_uncertainty = col_real_or(db, st, 9, -1);
	p->detection_limit = col_real_or(db, st, 10, -1);
	p->orientation = tr_db__col_dup(db, st, 11);
	p->notes = tr_db__col_dup(db, st, 12);
	rc = 0;
done:
	tr_db__finalize(db, st);
	return rc;
}

static int
load_incidences(struct tr_db *db, int64_t set_id, struct tr_gonio_set *set,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	size_t cap = 0;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT i.theta_in_deg, i.phi_in_deg, "
	    "i.n_samples, i.theta_deg, i.phi_deg, i.value, i.bounds, r.path "
	    "FROM incidence i LEFT JOIN raw_file r ON r.id = i.raw_file_id "
	    "WHERE i.set_id = ? ORDER BY i.seq", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", set_id)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_incidence *inc;
		int64_t n = db->eng->column_int(st, 2);
		int sectors = db->eng->column_type(st, 6) != TR_COL_NULL;

		if (set->n_inc == cap) {
			size_t ncap = cap ? 2 * cap : 16;
			void *p = realloc(set->inc, ncap * sizeof(*inc));

			if (p == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				goto done;
			}
			set->inc = p;
			cap = ncap;
		}
		inc = &set->inc[set->n_inc];
		memset(inc, 0, sizeof(*inc));
		if (n < 0 || n > TR_MAX_SAMPLES) {
			rc = tr_err_set(err, TR_EDB, "bad sample count %lld",
			    (long long)n);
			goto done;
		}
		set->n_inc++;
		if ((rc = tr_incidence_alloc(inc, (size_t)n, sectors, err)) < 0)
			goto done;
		inc->theta_in_deg = db->eng->column_real(st, 0);
		inc->phi_in_deg = db->eng->column_real(st, 1);
		inc->source = tr_db__col_dup(db, st, 7);
		if ((rc = col_f64(db, st, 3, inc->n, inc->theta_deg, err)) < 0 ||
		    (rc = col_f64(db, st, 4, inc->n, inc->phi_deg, err)) < 0 ||
		    (rc = col_f64(db, st, 5, inc->n, inc->value, err)) < 0)
			goto done;
		/* The bounds arrays follow value in the same block. */
		if (sectors && (rc = col_f64(db, st, 6, 4 * inc->n,
		    inc->theta_lo_deg, err)) < 0)
			goto done;
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

static int
load_sets(struct tr_db *db, struct tr_version *v, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_submission *s = &v->sub;
	size_t cap = 0;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT id, kind, side, layout, format, "
	    "provenance_id FROM measurement_set WHERE version_id = ? "
	    "ORDER BY seq", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", v->id)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_gonio_set *set;

		if (s->n_sets == cap) {
			size_t ncap = cap ? 2 * cap : 4;
			void *p = realloc(s->sets, ncap * sizeof(*set));

			if (p == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				goto done;
			}
			s->sets = p;
			cap = ncap;
		}
		set = &s->sets[s->n_sets++];
		memset(set, 0, sizeof(*set));
		tr_provenance_init(&set->prov);
		tr_kind_parse(db->eng->column_text(st, 1), &set->kind);
		tr_side_parse(db->eng->column_text(st, 2), &set->side);
		tr_layout_parse(db->eng->column_text(st, 3), &set->layout);
		set->format = tr_db__col_dup(db, st, 4);
		if ((rc = load_provenance(db, db->eng->column_int(st, 5),
		    &set->prov, err)) < 0 ||
		    (rc = load_incidences(db, db->eng->column_int(st, 0), set,
		    err)) < 0)
			goto done;
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

static int
load_curves(struct tr_db *db, struct tr_version *v, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_submission *s = &v->sub;
	size_t cap = 0;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT c.quantity, c.side, c.format, "
	    "c.provenance_id, c.n_points, c.theta_deg, c.value, c.uncertainty, "
	    "r.path FROM sphere_curve c LEFT JOIN raw_file r ON "
	    "r.id = c.raw_file_id WHERE c.version_id = ? ORDER BY c.seq", &st,
	    err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", v->id)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_sphere_curve *c;
		int64_t n = db->eng->column_int(st, 4);

		if (s->n_curves == cap) {
			size_t ncap = cap ? 2 * cap : 4;
			void *p = realloc(s->curves, ncap * sizeof(*c));

			if (p == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				goto done;
			}
			s->curves = p;
			cap = ncap;
		}
		c = &s->curves[s->n_curves++];
		memset(c, 0, sizeof(*c));
		tr_provenance_init(&c->prov);
		tr_quantity_parse(db->eng->column_text(st, 0), &c->quantity);
		tr_side_parse(db->eng->column_text(st, 1), &c->side);
		c->format = tr_db__col_dup(db, st, 2);
		c->source = tr_db__col_dup(db, st, 8);
		if (n < 1 || n > TR_MAX_SPHERE_POINTS) {
			rc = tr_err_set(err, TR_EDB, "bad point count %lld",
			    (long long)n);
			goto done;
		}
		if ((rc = tr_sphere_curve_alloc(c, (size_t)n, err)) < 0 ||
		    (rc = load_provenance(db, db->eng->column_int(st, 3),
		    &c->prov, err)) < 0 ||
		    (rc = col_f64(db, st, 5, c->n, c->theta_deg, err)) < 0 ||
		    (rc = col_f64(db, st, 6, c->n, c->value, err)) < 0 ||
		    (rc = col_f64(db, st, 7, c->n, c->uncertainty, err)) < 0)
			goto done;
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

/* The header fields and blocks of the stored document doc_id. */
static int
load_doc_parts(struct tr_db *db, int64_t doc_id, struct tr_bsdf_doc *d,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int64_t n;
	int rc;

	if ((rc = tr_db__run(db, err, &n, "SELECT count(*) FROM bsdf_field "
	    "WHERE doc_id = ?", "i", doc_id)) < 0)
		return rc;
	if (n > TR_MAX_BSDF_FIELDS)
		return tr_err_set(err, TR_EDB, "bad field count %lld",
		    (long long)n);
	if (n > 0 && (d->fields = calloc((size_t)n, sizeof(*d->fields))) ==
	    NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((rc = tr_db__prepare(db, "SELECT name, unit, value FROM bsdf_field "
	    "WHERE doc_id = ? ORDER BY seq", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", doc_id)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1 && d->n_fields <
	    (size_t)n) {
		struct tr_bsdf_field *f = &d->fields[d->n_fields++];

		f->name = tr_db__col_dup(db, st, 0);
		f->unit = tr_db__col_dup(db, st, 1);
		f->value = tr_db__col_dup(db, st, 2);
	}
	if (rc < 0)
		goto done;
	tr_db__finalize(db, st);
	st = NULL;
	if ((rc = tr_db__run(db, err, &n, "SELECT count(*) FROM bsdf_block "
	    "WHERE doc_id = ?", "i", doc_id)) < 0)
		return rc;
	if (n > TR_MAX_BSDF_BLOCKS)
		return tr_err_set(err, TR_EDB, "bad block count %lld",
		    (long long)n);
	if (n > 0 && (d->blocks = calloc((size_t)n, sizeof(*d->blocks))) ==
	    NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((rc = tr_db__prepare(db, "SELECT wavelength, wavelength_unit, "
	    "source_spectrum, detector_spectrum, direction, column_basis, "
	    "row_basis, data_type, tree, n_rows, n_cols, n_values, value, "
	    "tree_shape, layer, layer_number, wavelength_type, comments FROM "
	    "bsdf_block WHERE doc_id = ? ORDER BY seq", &st,
	    err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", doc_id)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1 && d->n_blocks <
	    (size_t)n) {
		struct tr_bsdf_block *b = &d->blocks[d->n_blocks++];
		int64_t nv = db->eng->column_int(st, 11);

		b->wavelength = tr_db__col_dup(db, st, 0);
		b->wavelength_unit = tr_db__col_dup(db, st, 1);
		b->source_spectrum = tr_db__col_dup(db, st, 2);
		b->detector_spectrum = tr_db__col_dup(db, st, 3);
		b->direction = tr_db__col_dup(db, st, 4);
		b->column_basis = tr_db__col_dup(db, st, 5);
		b->row_basis = tr_db__col_dup(db, st, 6);
		b->data_type = tr_db__col_dup(db, st, 7);
		b->tree = (int)db->eng->column_int(st, 8);
		b->n_rows = (size_t)db->eng->column_int(st, 9);
		b->n_cols = (size_t)db->eng->column_int(st, 10);
		b->layer = (int)db->eng->column_int(st, 14);
		b->layer_number = tr_db__col_dup(db, st, 15);
		b->wavelength_type = tr_db__col_dup(db, st, 16);
		b->comments = tr_db__col_dup(db, st, 17);
		if (nv < 0 || nv > (1L << 22)) {
			rc = tr_err_set(err, TR_EDB, "bad value count %lld",
			    (long long)nv);
			goto done;
		}
		b->n = (size_t)nv;
		if ((b->value = malloc((b->n ? b->n : 1) * sizeof(double))) ==
		    NULL) {
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
			goto done;
		}
		if ((rc = col_f64(db, st, 12, b->n, b->value, err)) < 0)
			goto done;
		if (db->eng->column_type(st, 13) != TR_COL_NULL) {
			const char *t = db->eng->column_text(st, 13);
			size_t k = t ? strlen(t) : 0;

			if ((b->tree_shape = malloc(k + 1)) == NULL) {
				rc = tr_err_set(err, TR_ENOMEM,
				    "out of memory");
				goto done;
			}
			memcpy(b->tree_shape, t ? t : "", k + 1);
		}
		if (b->wavelength == NULL || b->direction == NULL) {
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
			goto done;
		}
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

/* A version stored before schema 0006 has bsdf-xml sets but no stored
 * document: read its raw file again (kept byte for byte), so that it too
 * is exported as it came in.  Nothing is written; a file that cannot be
 * read leaves the version without a document (the export then builds
 * one from the sets, and says so). */
static int
reread_doc(struct tr_db *db, struct tr_version *v, struct tr_err *err)
{
	struct tr_submission *s = &v->sub;
	struct tr_stmt *st = NULL;
	const char *path = NULL;
	size_t i, k, n;
	int rc;

	for (i = 0; i < s->n_sets && path == NULL; i++)
		if (s->sets[i].format != NULL && strcmp(s->sets[i].format,
		    "bsdf-xml") == 0 && s->sets[i].n_inc > 0)
			path = s->sets[i].inc[0].source;
	if (path == NULL)
		return 0;
	if ((rc = tr_db__prepare(db, "SELECT content FROM raw_file WHERE "
	    "version_id = ? AND path = ?", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "it", v->id, path)) < 0 ||
	    (rc = tr_db__step(db, st, err)) <= 0)
		goto done;
	{
		const void *data = db->eng->column_blob(st, 0, &n);
		struct tr_err e2 = TR_ERR_INIT;
		struct tr_gonio_set *sets = NULL;
		struct tr_bsdf_doc doc;
		size_t ns = 0;

		for (k = 0; k < 1 && data != NULL; k++) {
			/* NULL: Visible, else Solar, else the first band */
			if (tr_ingest_bsdf_xml_doc(path, data, n, NULL,
			    &sets, &ns, &doc, &e2) < 0) {
				tr_err_clear(&e2);
				continue;
			}
			for (i = 0; i < ns; i++)
				tr_gonio_set_release(&sets[i]);
			free(sets);
			if ((s->docs = calloc(1, sizeof(*s->docs))) == NULL ||
			    (doc.source = tr_strdup(path)) == NULL) {
				tr_bsdf_doc_release(&doc);
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				goto done;
			}
			s->docs[0] = doc;
			s->n_docs = 1;
			break;
		}
	}
	rc = 0;
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

static int
load_docs(struct tr_db *db, struct tr_version *v, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_submission *s = &v->sub;
	int64_t n;
	int rc;

	if ((rc = tr_db__run(db, err, &n, "SELECT count(*) FROM bsdf_doc "
	    "WHERE version_id = ?", "i", v->id)) < 0)
		return rc;
	if (n == 0)
		return reread_doc(db, v, err);
	if (n > TR_MAX_SETS)
		return tr_err_set(err, TR_EDB, "bad document count %lld",
		    (long long)n);
	if ((s->docs = calloc((size_t)n, sizeof(*s->docs))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((rc = tr_db__prepare(db, "SELECT d.id, d.structure, d.comments, "
	    "r.path FROM bsdf_doc d LEFT JOIN raw_file r ON "
	    "r.id = d.raw_file_id WHERE d.version_id = ? ORDER BY d.seq", &st,
	    err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", v->id)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1 && s->n_docs <
	    (size_t)n) {
		struct tr_bsdf_doc *d = &s->docs[s->n_docs++];

		d->structure = tr_db__col_dup(db, st, 1);
		d->comments = tr_db__col_dup(db, st, 2);
		d->source = tr_db__col_dup(db, st, 3);
		if ((rc = load_doc_parts(db, db->eng->column_int(st, 0), d,
		    err)) < 0)
			goto done;
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

static int
load_raw(struct tr_db *db, struct tr_version *v, int with_data,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_submission *s = &v->sub;
	int64_t n;
	int rc;

	if ((rc = tr_db__run(db, err, &n, "SELECT count(*) FROM raw_file "
	    "WHERE version_id = ?", "i", v->id)) < 0)
		return rc;
	if ((s->raw = calloc((size_t)n + 1, sizeof(*s->raw))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((rc = tr_db__prepare(db, with_data ? "SELECT path, size, sha256, "
	    "content FROM raw_file WHERE version_id = ? ORDER BY seq" :
	    "SELECT path, size, sha256 FROM raw_file WHERE version_id = ? "
	    "ORDER BY seq", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", v->id)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1 && s->n_raw < (size_t)n) {
		struct tr_rawfile *f = &s->raw[s->n_raw++];
		const char *h = db->eng->column_text(st, 2);

		f->path = tr_db__col_dup(db, st, 0);
		f->size = (size_t)db->eng->column_int(st, 1);
		snprintf(f->sha256, sizeof(f->sha256), "%s", h ? h : "");
		if (with_data) {
			size_t len;
			const void *p = db->eng->column_blob(st, 3, &len);

			if ((f->data = malloc(len + 1)) == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				goto done;
			}
			if (len > 0)
				memcpy(f->data, p, len);
			f->data[len] = '\0';
			f->size = len;
		}
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

static int
load_versions(struct tr_db *db, int64_t product_id, struct tr_version *v,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int64_t n;
	int rc;

	if ((rc = tr_db__run(db, err, &n, "SELECT count(*) FROM "
	    "product_version WHERE product_id = ?", "i", product_id)) < 0)
		return rc;
	if ((v->versions = calloc((size_t)n + 1, sizeof(*v->versions))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((rc = tr_db__prepare(db, "SELECT version, status, created_at, "
	    "submitter, note, content_sha256 FROM product_version WHERE "
	    "product_id = ? ORDER BY version", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", product_id)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1 &&
	    v->n_versions < (size_t)n) {
		struct tr_version_row *r = &v->versions[v->n_versions++];

		r->version = (int)db->eng->column_int(st, 0);
		r->status = tr_db__col_dup(db, st, 1);
		r->created_at = tr_db__col_dup(db, st, 2);
		r->submitter = tr_db__col_dup(db, st, 3);
		r->note = tr_db__col_dup(db, st, 4);
		r->content_sha256 = tr_db__col_dup(db, st, 5);
	}
done:
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

int
tr_db__no_version(struct tr_err *err, const char *slug, int version)
{
	if (version)
		return tr_err_set(err, TR_ENOTFOUND, "no version %d of "
		    "product '%s'", version, slug);
	return tr_err_set(err, TR_ENOTFOUND, "no product '%s'", slug);
}

void
tr_db__head_from_row(struct tr_db *db, struct tr_stmt *st, const char *slug,
    struct tr_version *v, int64_t *product_id)
{
	struct tr_submission *s = &v->sub;

	v->id = db->eng->column_int(st, 0);
	v->version = (int)db->eng->column_int(st, 1);
	v->status = tr_db__col_dup(db, st, 2);
	v->created_at = tr_db__col_dup(db, st, 3);
	s->product_slug = strdup(slug);
	s->product_name = tr_db__col_dup(db, st, 4);
	s->product_type = tr_db__col_dup(db, st, 5);
	s->thickness_mm = col_real_or(db, st, 6, -1);
	s->description = tr_db__col_dup(db, st, 7);
	s->note = tr_db__col_dup(db, st, 8);
	s->diffuse_reflectance = col_real_or(db, st, 9, -1);
	s->specular_reflectance = col_real_or(db, st, 10, -1);
	s->submitter = tr_db__col_dup(db, st, 11);
	snprintf(s->content_sha256, sizeof(s->content_sha256), "%s",
	    db->eng->column_text(st, 12));
	s->manifest_json = tr_db__col_dup(db, st, 13);
	s->manufacturer_slug = tr_db__col_dup(db, st, 14);
	s->manufacturer_name = tr_db__col_dup(db, st, 15);
	s->manufacturer_contact = tr_db__col_dup(db, st, 16);
	*product_id = db->eng->column_int(st, 17);
}

/* Read the product_version row into v (and its product's identity). */
static int
load_head(struct tr_db *db, const char *slug, int version,
    struct tr_version *v, int64_t *product_id, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT " TR_DB__HEAD_COLS
	    " " TR_DB__HEAD_FROM, &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "tii", slug, (int64_t)version,
	    (int64_t)version)) < 0)
		goto done;
	if ((rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 0) {
		rc = tr_db__no_version(err, slug, version);
		goto done;
	}
	tr_db__head_from_row(db, st, slug, v, product_id);
	rc = 0;
done:
	tr_db__finalize(db, st);
	return rc;
}

/* The measurements: raw files, sets, curves, documents.  Their BLOBs
 * are copied out once, so they are read as bulk reads (SQLite: not
 * through the memory map, whose touched pages would double the resident
 * size of a large version: 145 x 5000 samples, a 37 MB file). */
static int
load_body(struct tr_db *db, struct tr_version *v, int flags,
    struct tr_err *err)
{
	struct tr_err err2 = TR_ERR_INIT;
	int rc;

	if ((rc = db->eng->bulk_reads(db, 1, err)) < 0)
		return rc;
	if ((rc = load_raw(db, v, flags & TR_DB_LOAD_RAW, err)) < 0 ||
	    (rc = load_sets(db, v, err)) < 0 ||
	    (rc = load_curves(db, v, err)) < 0 ||
	    (rc = load_docs(db, v, err)) < 0) {
		/* The first error is the one reported. */
		(void)db->eng->bulk_reads(db, 0, &err2);
		return rc;
	}
	return db->eng->bulk_reads(db, 0, err);
}

int
tr_db_load_version(struct tr_db *db, const char *slug, int version,
    int flags, struct tr_version **out, struct tr_err *err)
{
	struct tr_version *v;
	int64_t product_id = 0;
	int rc;

	*out = NULL;
	if ((v = calloc(1, sizeof(*v))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	tr_submission_init(&v->sub);
	if ((rc = load_head(db, slug, version, v, &product_id, err)) < 0 ||
	    (!(flags & TR_DB_LOAD_HEAD) && (rc = load_body(db, v, flags,
	    err)) < 0) ||
	    (!(flags & TR_DB_LOAD_NO_VERSIONS) &&
	    (rc = load_versions(db, product_id, v, err)) < 0)) {
		tr_version_free(v);
		return rc;
	}
	*out = v;
	return 0;
}

int
tr_db_audit_each(struct tr_db *db,
    int (*cb)(const struct tr_audit_row *row, void *arg), void *arg,
    struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT id, at, actor, action, target, "
	    "detail FROM audit_log ORDER BY id", &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_audit_row r;

		r.id = db->eng->column_int(st, 0);
		r.at = db->eng->column_text(st, 1);
		r.actor = db->eng->column_text(st, 2);
		r.action = db->eng->column_text(st, 3);
		r.target = db->eng->column_text(st, 4);
		r.detail = db->eng->column_text(st, 5);
		if (cb(&r, arg) != 0) {
			rc = 0;
			break;
		}
	}
	tr_db__finalize(db, st);
	return rc < 0 ? rc : 0;
}

int
tr_db_verify(struct tr_db *db,
    void (*cb)(const struct tr_verify_item *item, void *arg), void *arg,
    long *n_checked, long *n_bad, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	long checked = 0, bad = 0;
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT p.slug, v.version, r.path, "
	    "r.size, r.sha256, r.content FROM raw_file r "
	    "JOIN product_version v ON v.id = r.version_id "
	    "JOIN product p ON p.id = v.product_id "
	    "ORDER BY p.slug, v.version, r.seq", &st, err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		struct tr_verify_item it;
		char hex[TR_SHA256_HEX], why[160];
		const char *want = db->eng->column_text(st, 4);
		size_t len;
		const void *p = db->eng->column_blob(st, 5, &len);

		it.product = db->eng->column_text(st, 0);
		it.version = (int)db->eng->column_int(st, 1);
		it.path = db->eng->column_text(st, 2);
		it.ok = 1;
		it.reason = NULL;
		tr_sha256_hex(p ? p : "", len, hex);
		if ((int64_t)len != db->eng->column_int(st, 3)) {
			snprintf(why, sizeof(why), "size %zu, recorded %lld",
			    len, (long long)db->eng->column_int(st, 3));
			it.ok = 0;
		} else if (want == NULL || strcmp(hex, want) != 0) {
			snprintf(why, sizeof(why), "sha256 %.12s..., recorded "
			    "%.12s...", hex, want ? want : "");
			it.ok = 0;
		}
		if (!it.ok) {
			it.reason = why;
			bad++;
		}
		checked++;
		if (cb != NULL)
			cb(&it, arg);
	}
	tr_db__finalize(db, st);
	if (n_checked != NULL)
		*n_checked = checked;
	if (n_bad != NULL)
		*n_bad = bad;
	return rc < 0 ? rc : 0;
}
