/* store.c - the registry's operations, written once in portable SQL over
 * the engine interface (db_int.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/buf.h"
#include "common/hash.h"
#include "db/db_int.h"
#include "ingest/ingest.h"
#include "qa/summary.h"

/* ---- writing ------------------------------------------------------- */

/* Look up or create the manufacturer; *id gets its row id. */
static int
put_manufacturer(struct tr_db *db, const struct tr_submission *sub,
    const char *actor, int64_t *id, struct tr_err *err)
{
	char now[32];
	int rc;

	if ((rc = tr_db__run(db, err, id, "SELECT id FROM manufacturer "
	    "WHERE slug = ?", "t", sub->manufacturer_slug)) < 0)
		return rc;
	if (*id != 0)
		return 0;
	tr_db__now(now);
	if ((rc = tr_db__run(db, err, id, "INSERT INTO manufacturer (slug, "
	    "name, contact, created_at) VALUES (?, ?, ?, ?) RETURNING id",
	    "tttt", sub->manufacturer_slug, sub->manufacturer_name,
	    sub->manufacturer_contact, now)) < 0)
		return rc;
	return tr_db__audit(db, NULL, actor, "manufacturer.create",
	    sub->manufacturer_slug, sub->manufacturer_name, err);
}

/* Look up or create the product; refuse one owned by another maker
 * without naming it. */
static int
put_product(struct tr_db *db, const struct tr_submission *sub,
    int64_t mfr_id, const char *actor, int64_t *id, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	char now[32];
	int rc;

	if ((rc = tr_db__prepare(db, "SELECT p.id, p.manufacturer_id "
	    "FROM product p WHERE p.slug = ?", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "t", sub->product_slug)) < 0)
		goto done;
	if ((rc = tr_db__step(db, st, err)) < 0)
		goto done;
	if (rc == 1) {
		*id = db->eng->column_int(st, 0);
		if (db->eng->column_int(st, 1) != mfr_id)
			/* Not whose it is: the owner's versions may all be
			 * unpublished, and the submitter may not see them. */
			rc = tr_err_field(err, TR_EPERM, NULL, "product.slug",
			    "product '%s' is taken by another manufacturer, "
			    "not '%s': choose another product slug",
			    sub->product_slug, sub->manufacturer_slug);
		else
			rc = 0;
		goto done;
	}
	tr_db__now(now);
	if ((rc = tr_db__run(db, err, id, "INSERT INTO product (slug, "
	    "manufacturer_id, created_at) VALUES (?, ?, ?) RETURNING id",
	    "tit", sub->product_slug, mfr_id, now)) < 0)
		goto done;
	rc = tr_db__audit(db, NULL, actor, "product.create", sub->product_slug,
	    sub->manufacturer_slug, err);
done:
	tr_db__finalize(db, st);
	return rc;
}

static int
put_provenance(struct tr_db *db, int64_t version_id,
    const struct tr_provenance *p, int64_t *id, struct tr_err *err)
{
	return tr_db__run(db, err, id, "INSERT INTO provenance (version_id, "
	    "lab, instrument, method, operator, measured_on, sample_id, "
	    "sample_size, illuminated_diameter_mm, detector_solid_angle_sr, "
	    "relative_uncertainty, detection_limit, orientation, notes) "
	    "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id",
	    "itttttttRRRRtt", version_id, p->lab, p->instrument, p->method,
	    p->operator_name, p->measured_on, p->sample_id, p->sample_size,
	    p->illuminated_diameter_mm, p->detector_solid_angle_sr,
	    p->relative_uncertainty, p->detection_limit, p->orientation,
	    p->notes);
}

/* Id of the raw file stored under path in this version, or 0. */
static int64_t
raw_id_for(const struct tr_submission *sub, const int64_t *raw_ids,
    const char *path)
{
	size_t i;

	for (i = 0; path != NULL && i < sub->n_raw; i++)
		if (strcmp(sub->raw[i].path, path) == 0)
			return raw_ids[i];
	return 0;
}

/* Pack the arrays of one incidence into buffers a, b, c, d. */
static int
pack_incidence(const struct tr_incidence *inc, struct tr_buf *b,
    struct tr_err *err)
{
	int rc;

	b[0].len = b[1].len = b[2].len = b[3].len = 0;
	if ((rc = tr_buf_add_f64le(&b[0], inc->theta_deg, inc->n, err)) < 0 ||
	    (rc = tr_buf_add_f64le(&b[1], inc->phi_deg, inc->n, err)) < 0 ||
	    (rc = tr_buf_add_f64le(&b[2], inc->value, inc->n, err)) < 0)
		return rc;
	if (inc->theta_lo_deg == NULL)
		return 0;
	if ((rc = tr_buf_add_f64le(&b[3], inc->theta_lo_deg, inc->n, err)) < 0
	    || (rc = tr_buf_add_f64le(&b[3], inc->theta_hi_deg, inc->n,
	    err)) < 0 ||
	    (rc = tr_buf_add_f64le(&b[3], inc->phi_lo_deg, inc->n, err)) < 0)
		return rc;
	return tr_buf_add_f64le(&b[3], inc->phi_hi_deg, inc->n, err);
}

static int
put_set(struct tr_db *db, int64_t version_id, size_t seq,
    const struct tr_gonio_set *set, const struct tr_submission *sub,
    const int64_t *raw_ids, struct tr_err *err)
{
	struct tr_buf b[4];
	struct tr_stmt *st = NULL;
	int64_t prov_id, set_id;
	size_t i;
	int rc, k;

	for (k = 0; k < 4; k++)
		tr_buf_init(&b[k], 0);
	if ((rc = put_provenance(db, version_id, &set->prov, &prov_id,
	    err)) < 0)
		goto done;
	if ((rc = tr_db__run(db, err, &set_id, "INSERT INTO measurement_set "
	    "(version_id, seq, kind, side, layout, format, provenance_id) "
	    "VALUES (?, ?, ?, ?, ?, ?, ?) RETURNING id", "iitttti",
	    version_id, (int64_t)seq, tr_kind_name(set->kind),
	    tr_side_name(set->side), tr_layout_name(set->layout),
	    set->format, prov_id)) < 0)
		goto done;
	if ((rc = tr_db__prepare(db, "INSERT INTO incidence (set_id, seq, "
	    "theta_in_deg, phi_in_deg, n_samples, theta_deg, phi_deg, value, "
	    "bounds, raw_file_id) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", &st,
	    err)) < 0)
		goto done;
	for (i = 0; i < set->n_inc; i++) {
		const struct tr_incidence *inc = &set->inc[i];

		if ((rc = pack_incidence(inc, b, err)) < 0)
			goto done;
		db->eng->reset(st);
		if ((rc = tr_db__bind(db, st, err, "iirribbb", set_id,
		    (int64_t)i, inc->theta_in_deg, inc->phi_in_deg,
		    (int64_t)inc->n, b[0].data, b[0].len, b[1].data, b[1].len,
		    b[2].data, b[2].len)) < 0)
			goto done;
		rc = inc->theta_lo_deg != NULL ?
		    db->eng->bind_blob(st, 9, b[3].data, b[3].len) :
		    db->eng->bind_null(st, 9);
		if (rc == 0) {
			int64_t rid = raw_id_for(sub, raw_ids, inc->source);

			rc = rid ? db->eng->bind_int(st, 10, rid) :
			    db->eng->bind_null(st, 10);
		}
		if (rc < 0) {
			rc = tr_err_set(err, TR_EDB, "cannot bind incidence");
			goto done;
		}
		if ((rc = tr_db__step(db, st, err)) < 0)
			goto done;
	}
	rc = 0;
done:
	tr_db__finalize(db, st);
	for (k = 0; k < 4; k++)
		tr_buf_release(&b[k]);
	return rc;
}

static int
put_curve(struct tr_db *db, int64_t version_id, size_t seq,
    const struct tr_sphere_curve *c, const struct tr_submission *sub,
    const int64_t *raw_ids, struct tr_err *err)
{
	struct tr_buf b[3];
	int64_t prov_id;
	int rc, k;

	for (k = 0; k < 3; k++)
		tr_buf_init(&b[k], 0);
	if ((rc = put_provenance(db, version_id, &c->prov, &prov_id, err)) < 0)
		goto done;
	if ((rc = tr_buf_add_f64le(&b[0], c->theta_deg, c->n, err)) < 0 ||
	    (rc = tr_buf_add_f64le(&b[1], c->value, c->n, err)) < 0 ||
	    (rc = tr_buf_add_f64le(&b[2], c->uncertainty, c->n, err)) < 0)
		goto done;
	rc = tr_db__run(db, err, NULL, "INSERT INTO sphere_curve (version_id, "
	    "seq, quantity, side, format, provenance_id, n_points, theta_deg, "
	    "value, uncertainty, raw_file_id) "
	    "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", "iitttiibbbI",
	    version_id, (int64_t)seq, tr_quantity_name(c->quantity),
	    tr_side_name(c->side), c->format, prov_id, (int64_t)c->n,
	    b[0].data, b[0].len, b[1].data, b[1].len, b[2].data, b[2].len,
	    raw_id_for(sub, raw_ids, c->source));
done:
	for (k = 0; k < 3; k++)
		tr_buf_release(&b[k]);
	return rc;
}

/* A BSDF XML file as it came in: the document, its header fields, its
 * blocks (schema 0006). */
static int
put_doc(struct tr_db *db, int64_t version_id, size_t seq,
    const struct tr_bsdf_doc *d, int64_t raw_file_id, struct tr_err *err)
{
	struct tr_buf v;
	int64_t doc_id;
	size_t i;
	int rc;

	tr_buf_init(&v, 0);
	if ((rc = tr_db__run(db, err, &doc_id, "INSERT INTO bsdf_doc "
	    "(version_id, seq, raw_file_id, structure, comments) VALUES "
	    "(?, ?, ?, ?, ?) RETURNING id", "iiItt", version_id, (int64_t)seq,
	    raw_file_id, d->structure ? d->structure : "Columns",
	    d->comments)) < 0)
		goto done;
	for (i = 0; i < d->n_fields; i++)
		if ((rc = tr_db__run(db, err, NULL, "INSERT INTO bsdf_field "
		    "(doc_id, seq, name, unit, value) VALUES (?, ?, ?, ?, ?)",
		    "iittt", doc_id, (int64_t)i, d->fields[i].name,
		    d->fields[i].unit, d->fields[i].value ?
		    d->fields[i].value : "")) < 0)
			goto done;
	for (i = 0; i < d->n_blocks; i++) {
		const struct tr_bsdf_block *b = &d->blocks[i];

		v.len = 0;
		if ((rc = tr_buf_add_f64le(&v, b->value, b->n, err)) < 0 ||
		    (rc = tr_db__run(db, err, NULL, "INSERT INTO bsdf_block "
		    "(doc_id, seq, wavelength, wavelength_unit, source_spectrum, "
		    "detector_spectrum, direction, column_basis, row_basis, "
		    "data_type, tree, n_rows, n_cols, n_values, value, "
		    "tree_shape, layer, layer_number, wavelength_type, "
		    "comments) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
		    "?, ?, ?, ?, ?, ?, ?)", "iittttttttiiiibtittt", doc_id,
		    (int64_t)i,
		    b->wavelength, b->wavelength_unit, b->source_spectrum,
		    b->detector_spectrum, b->direction, b->column_basis,
		    b->row_basis, b->data_type, (int64_t)b->tree,
		    (int64_t)b->n_rows, (int64_t)b->n_cols, (int64_t)b->n,
		    v.data ? (const void *)v.data : (const void *)"", v.len,
		    b->tree_shape, (int64_t)b->layer, b->layer_number,
		    b->wavelength_type, b->comments)) < 0)
			goto done;
	}
	if (seq == 0) {
		/* The first document's summary, for search and sort. */
		struct tr_summary sm;
		struct tr_stmt *st = NULL;
		int c;

		if ((rc = tr_summary_of(d, &sm, err)) < 0 ||
		    (rc = tr_db__prepare(db, "INSERT INTO bsdf_summary "
		    "(version_id, t_vis_front, t_vis_back, r_vis_front, "
		    "r_vis_back, tdd_front, tdd_back, rdd_front, rdd_back, "
		    "tdir_front, tdir_back, t_sol_front, t_sol_back, "
		    "r_sol_front, r_sol_back, doc_id) VALUES (?, ?, ?, ?, ?, "
		    "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", &st, err)) < 0)
			goto done;
		rc = db->eng->bind_int(st, 1, version_id);
		for (c = 0; c < TR_SUM_N && rc == 0; c++)
			rc = isfinite(sm.v[c]) ? db->eng->bind_real(st, c + 2,
			    sm.v[c]) : db->eng->bind_null(st, c + 2);
		if (rc == 0)
			rc = db->eng->bind_int(st, TR_SUM_N + 2, doc_id);
		if (rc < 0)
			rc = tr_err_set(err, TR_EDB, "cannot bind the summary");
		else
			rc = tr_db__step(db, st, err);
		tr_db__finalize(db, st);
		if (rc < 0)
			goto done;
		rc = 0;
	}
done:
	tr_buf_release(&v);
	return rc;
}

static int
put_version(struct tr_db *db, const struct tr_submission *sub,
    const char *actor, int *version_out, struct tr_err *err)
{
	int64_t mfr_id, product_id, version_id, next, *raw_ids = NULL;
	char now[32], target[512];
	size_t i;
	int rc;

	if ((rc = put_manufacturer(db, sub, actor, &mfr_id, err)) < 0 ||
	    (rc = put_product(db, sub, mfr_id, actor, &product_id, err)) < 0)
		return rc;
	if ((rc = tr_db__run(db, err, &next, "SELECT coalesce(max(version), "
	    "0) + 1 FROM product_version WHERE product_id = ?", "i",
	    product_id)) < 0)
		return rc;
	tr_db__now(now);
	if ((rc = tr_db__run(db, err, &version_id, "INSERT INTO "
	    "product_version (product_id, version, status, name, type, "
	    "thickness_mm, description, note, diffuse_reflectance, "
	    "specular_reflectance, submitter, created_at, content_sha256, "
	    "manifest_json) VALUES (?, ?, 'submitted', ?, ?, ?, ?, ?, ?, ?, "
	    "?, ?, ?, ?) RETURNING id", "iittRttRRtttt", product_id, next,
	    sub->product_name, sub->product_type, sub->thickness_mm,
	    sub->description, sub->note, sub->diffuse_reflectance,
	    sub->specular_reflectance, sub->submitter ? sub->submitter : actor,
	    now, sub->content_sha256, sub->manifest_json)) < 0)
		return rc;
	if ((raw_ids = calloc(sub->n_raw + 1, sizeof(*raw_ids))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < sub->n_raw; i++) {
		const struct tr_rawfile *f = &sub->raw[i];

		if ((rc = tr_db__run(db, err, &raw_ids[i], "INSERT INTO "
		    "raw_file (version_id, seq, path, size, sha256, content) "
		    "VALUES (?, ?, ?, ?, ?, ?) RETURNING id", "iitit" "b",
		    version_id, (int64_t)i, f->path, (int64_t)f->size,
		    f->sha256, f->data, f->size)) < 0)
			goto done;
	}
	for (i = 0; i < sub->n_sets; i++)
		if ((rc = put_set(db, version_id, i, &sub->sets[i], sub, raw_ids,
		    err)) < 0)
			goto done;
	for (i = 0; i < sub->n_curves; i++)
		if ((rc = put_curve(db, version_id, i, &sub->curves[i], sub,
		    raw_ids, err)) < 0)
			goto done;
	for (i = 0; i < sub->n_docs; i++)
		if ((rc = put_doc(db, version_id, i, &sub->docs[i],
		    raw_id_for(sub, raw_ids, sub->docs[i].source), err)) < 0)
			goto done;
	snprintf(target, sizeof(target), "%s@%lld", sub->product_slug,
	    (long long)next);
	if ((rc = tr_db__audit(db, NULL, actor, "version.submit", target,
	    sub->content_sha256, err)) < 0)
		goto done;
	*version_out = (int)next;
done:
	free(raw_ids);
	return rc;
}

int
tr_db_submit(struct tr_db *db, const struct tr_submission *sub,
    const char *actor, int *version_out, struct tr_err *err)
{
	int rc;

	if ((rc = db->eng->begin(db, err)) < 0)
		return rc;
	if ((rc = put_version(db, sub, actor, version_out, err)) < 0 ||
	    (rc = db->eng->commit(db, err)) < 0) {
		db->eng->rollback(db);
		return rc;
	}
	return 0;
}

/* ---- schema 0011: documents of versions stored before 0006 ---------- */

#define BACKFILL_MAX	100000		/* versions in one pass */

/* The ids of rows a query (one integer column) returns, at most max. */
static int
ids_of(struct tr_db *db, const char *sql, int64_t arg, int64_t **out,
    size_t *n, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	size_t cap = 0;
	int64_t *v = NULL, *nv;
	int rc;

	*out = NULL;
	*n = 0;
	if ((rc = tr_db__prepare(db, sql, &st, err)) < 0)
		return rc;
	if (arg > 0 && (rc = tr_db__bind(db, st, err, "i", arg)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1 && *n < BACKFILL_MAX) {
		if (*n == cap) {
			cap = cap ? 2 * cap : 16;
			if ((nv = realloc(v, cap * sizeof(*v))) == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				goto done;
			}
			v = nv;
		}
		v[(*n)++] = db->eng->column_int(st, 0);
	}
done:
	tr_db__finalize(db, st);
	if (rc < 0) {
		free(v);
		*n = 0;
		return rc;
	}
	*out = v;
	return 0;
}

/* One raw file of a version: read again as BSDF XML, stored as document
 * seq with its summary (seq 0).  A file the reader now refuses is left
 * as it was (*stored 0): its version keeps its sets, and the export says
 * it built the document from them. */
static int
backfill_file(struct tr_db *db, int64_t version_id, int64_t raw_id,
    size_t seq, int *stored, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_err e2 = TR_ERR_INIT;
	struct tr_gonio_set *sets = NULL;
	struct tr_bsdf_doc doc;
	unsigned char *data = NULL;
	char *path = NULL;
	size_t n = 0, i, ns = 0;
	int rc;

	*stored = 0;
	memset(&doc, 0, sizeof(doc));
	if ((rc = tr_db__prepare(db, "SELECT path, content FROM raw_file "
	    "WHERE id = ?", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", raw_id)) < 0 ||
	    (rc = tr_db__step(db, st, err)) <= 0)
		goto done;
	{
		const void *b = db->eng->column_blob(st, 1, &n);

		path = tr_db__col_dup(db, st, 0);
		if (path == NULL || (data = malloc(n ? n : 1)) == NULL) {
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
			goto done;
		}
		if (n > 0)
			memcpy(data, b, n);
	}
	tr_db__finalize(db, st);
	st = NULL;
	if (tr_ingest_bsdf_xml_doc(path, data, n, NULL, &sets, &ns, &doc,
	    &e2) < 0) {
		rc = 0;
		goto done;
	}
	if ((rc = put_doc(db, version_id, seq, &doc, raw_id, err)) == 0)
		*stored = 1;
done:
	tr_db__finalize(db, st);
	for (i = 0; i < ns; i++)
		tr_gonio_set_release(&sets[i]);
	free(sets);
	tr_bsdf_doc_release(&doc);
	free(data);
	free(path);
	return rc < 0 ? rc : 0;
}

int
tr_db__backfill_docs(struct tr_db *db, int *n_docs, struct tr_err *err)
{
	int64_t *vers = NULL, *raws = NULL;
	size_t nv = 0, nr = 0, i, k, seq;
	int rc, stored;

	*n_docs = 0;
	if ((rc = ids_of(db, "SELECT v.id FROM product_version v WHERE NOT "
	    "EXISTS (SELECT 1 FROM bsdf_doc d WHERE d.version_id = v.id) AND "
	    "EXISTS (SELECT 1 FROM measurement_set s WHERE s.version_id = "
	    "v.id AND s.format = 'bsdf-xml') ORDER BY v.id", 0, &vers, &nv,
	    err)) < 0)
		return rc;
	for (i = 0; i < nv && rc == 0; i++) {
		/* Its bsdf-xml files, in the order they were submitted. */
		free(raws);
		raws = NULL;
		if ((rc = ids_of(db, "SELECT r.id FROM raw_file r WHERE "
		    "r.id IN (SELECT n.raw_file_id FROM incidence n JOIN "
		    "measurement_set s ON s.id = n.set_id WHERE s.version_id "
		    "= ? AND s.format = 'bsdf-xml') ORDER BY r.seq", vers[i],
		    &raws, &nr, err)) < 0)
			break;
		for (k = 0, seq = 0; k < nr && rc == 0; k++) {
			rc = backfill_file(db, vers[i], raws[k], seq, &stored,
			    err);
			seq += (size_t)stored;
			*n_docs += stored;
		}
	}
	free(raws);
	free(vers);
	return rc;
}
