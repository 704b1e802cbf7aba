/* test_manifest.c - the manifest reader on the example product and on
 * manifests held in memory. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "tests/unit/test.h"

static int
load_example(struct tr_submission **out, struct tr_err *err)
{
	char path[1024];

	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	return tr_ingest_manifest(path, out, err);
}

void
manifest_reads_example(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *s = NULL;
	const struct tr_gonio_set *btdf, *brdf;
	size_t i;

	CHECK_INT(load_example(&s, &err), 0);
	if (s == NULL) {
		fprintf(stderr, "  %s: %s\n", err.where, err.msg);
		return;
	}
	CHECK_STR(s->product_slug, "lumen-sandwich-70");
	CHECK_STR(s->manufacturer_slug, "lumen-panels");
	CHECK_NEAR(s->thickness_mm, 70, 0);
	CHECK_NEAR(s->diffuse_reflectance, 0.21, 0);
	CHECK_NEAR(s->specular_reflectance, 0.08, 0);
	CHECK_INT(s->n_sets, 2);
	CHECK_INT(s->n_curves, 1);
	CHECK_INT(s->n_raw, 18);
	CHECK_STR(s->raw[0].path, "manifest.json");
	btdf = &s->sets[0];
	brdf = &s->sets[1];
	CHECK_INT(btdf->kind, TR_KIND_BTDF);
	CHECK_INT(btdf->layout, TR_LAYOUT_POINTS);
	CHECK_INT(btdf->n_inc, 15);
	CHECK_INT(brdf->kind, TR_KIND_BRDF);
	CHECK_INT(brdf->layout, TR_LAYOUT_SECTORS);
	CHECK_INT(brdf->n_inc, 7);
	CHECK_NEAR(btdf->prov.relative_uncertainty, 0.15, 0);
	CHECK_CONTAINS(btdf->prov.orientation, "#upphi 0");
	for (i = 0; i < btdf->n_inc; i++) {
		CHECK(btdf->inc[i].n > 0);
		CHECK(btdf->inc[i].source != NULL);
	}
	/* Every raw file's bytes are the file's. */
	for (i = 0; i < s->n_raw; i++)
		CHECK(s->raw[i].data != NULL && strlen(s->raw[i].sha256) == 64);
	CHECK_INT(s->curves[0].n, 16);
	CHECK_NEAR(s->curves[0].value[0], 0.240, 1e-12);
	CHECK_NEAR(s->curves[0].theta_deg[15], 75, 0);
	CHECK_STR(s->curves[0].source, "sphere.csv");
	CHECK_INT(strlen(s->content_sha256), 64);
	tr_submission_free(s);
}

void
manifest_hash_is_stable(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *a = NULL, *b = NULL;

	CHECK_INT(load_example(&a, &err), 0);
	CHECK_INT(load_example(&b, &err), 0);
	if (a != NULL && b != NULL)
		CHECK_STR(a->content_sha256, b->content_sha256);
	tr_submission_free(a);
	tr_submission_free(b);
}

static int
load_mem(const char *json, struct tr_err *err)
{
	struct tr_submission *s = NULL;
	int rc;

	rc = tr_ingest_manifest_mem("m.json", "/nonexistent",
	    (const unsigned char *)json, strlen(json), &s, err);
	tr_submission_free(s);
	return rc;
}

#define HEAD "{\"format\": \"transreg-submission/1\", " \
	"\"manufacturer\": {\"slug\": \"m\", \"name\": \"M\"}, "

void
manifest_names_fields(void)
{
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(load_mem("{\"format\": \"x\"}", &err), TR_EPARSE);
	CHECK_STR(err.where, "m.json: format");
	CHECK_CONTAINS(err.msg, "unknown format 'x'");
	CHECK_INT(load_mem(HEAD "\"product\": {\"slug\": \"p\", \"name\": "
	    "\"P\", \"type\": \"film\", \"thickness_mm\": \"7\"}}", &err),
	    TR_EPARSE);
	CHECK_STR(err.where, "m.json: product.thickness_mm");
	CHECK_CONTAINS(err.msg, "must be a number, not a string");
	CHECK_INT(load_mem(HEAD "\"product\": {\"slug\": \"p\", \"name\": "
	    "\"P\", \"type\": \"film\"}, \"measurements\": [{\"kind\": "
	    "\"btdf\", \"format\": \"pab-opto\", \"files\": [\"*.txt\"], "
	    "\"provenance\": {\"relative_uncertainty\": 2}}]}", &err),
	    TR_ERANGE);
	CHECK_STR(err.where,
	    "m.json: measurements[0].provenance.relative_uncertainty");
	CHECK_INT(load_mem(HEAD "\"product\": {\"slug\": \"p\", \"name\": "
	    "\"P\", \"type\": \"film\"}, \"measurements\": [{\"kind\": "
	    "\"btdf\", \"format\": \"pab-opto\", \"files\": [\"*.txt\"], "
	    "\"provenance\": {}}]}", &err), TR_ENOTFOUND);
	CHECK_STR(err.where, "m.json: measurements[0].files[0]");
	CHECK_CONTAINS(err.msg, "no file matches '*.txt'");
	CHECK_INT(load_mem("{\"format\": \"transreg-submission/1\",\n"
	    "  \"a\": }", &err), TR_EPARSE);
	CHECK_STR(err.where, "m.json:2:8");
	CHECK_INT(load_mem(HEAD "\"product\": {\"slug\": \"P!\"}}", &err),
	    TR_EPARSE);
	CHECK_STR(err.where, "m.json: product.slug");
}
