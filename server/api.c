/* api.c - the JSON API under /api/v1/: health, the product search, a
 * product with its versions, a version with its provenance, derived
 * quantities, QA run and review history, submissions (a .tar.gz with a
 * manifest) and review decisions.  Who may see what is the library's
 * rule (tr_access_may_see); a version a reader may not see is 404, as if
 * it did not exist. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "app/app.h"
#include "common/num.h"
#include "common/version.h"
#include "export/export.h"
#include "export/record.h"
#include "ingest/ingest.h"
#include "ingest/tarball.h"
#include "qa/qa.h"
#include "qa/summary.h"
#include "server/reqparse.h"
#include "server/server_int.h"

void
tr_api_health(struct tr_req *r, struct tr_resp *resp)
{
	tr_srv__json(resp, 200, json_pack("{s:s, s:s, s:s}", "status", "ok",
	    "version", TR_VERSION, "engine", tr_db_engine_name(r->db)));
}

/* ---- search ------------------------------------------------------- */

static int
num_arg(struct tr_req *r, struct tr_resp *resp, const char *name,
    double *out)
{
	const char *s = tr_srv__arg(r, name), *why;

	if (s == NULL || s[0] == '\0')
		return 0;
	if (tr_parse_double(s, 0, 1, out, &why) < 0) {
		tr_srv__error(resp, 400, "bad_request", "%s: '%.40s' is %s "
		    "(want a number within 0..1)", name, s, why);
		return -1;
	}
	return 0;
}

static int
long_arg(struct tr_req *r, struct tr_resp *resp, const char *name,
    long min, long max, long *out)
{
	const char *s = tr_srv__arg(r, name), *why;

	if (s == NULL || s[0] == '\0')
		return 0;
	if (tr_parse_long(s, min, max, out, &why) < 0) {
		tr_srv__error(resp, 400, "bad_request", "%s: '%.40s' is %s "
		    "(want an integer within %ld..%ld)", name, s, why, min,
		    max);
		return -1;
	}
	return 0;
}

int
tr_api_search_args(struct tr_req *r, struct tr_search *q,
    struct tr_resp *resp)
{
	tr_search_init(q);
	q->text = tr_srv__arg(r, "q");
	q->manufacturer = tr_srv__arg(r, "manufacturer");
	q->type = tr_srv__arg(r, "type");
	q->qa = tr_srv__arg(r, "qa");
	{
		char lo[40], hi[40];
		int c;

		/* The BSDF XML summary: COL_min, COL_max; sort=[-]COL. */
		for (c = 0; c < TR_SEARCH_SUM_COLS; c++) {
			snprintf(lo, sizeof(lo), "%s_min", tr_summary_name(c));
			snprintf(hi, sizeof(hi), "%s_max", tr_summary_name(c));
			if (num_arg(r, resp, lo, &q->sum_min[c]) < 0 ||
			    num_arg(r, resp, hi, &q->sum_max[c]) < 0)
				return -1;
		}
		q->sort = tr_srv__arg(r, "sort");
	}
	if (num_arg(r, resp, "t0_min", &q->t0_min) < 0 ||
	    num_arg(r, resp, "t0_max", &q->t0_max) < 0 ||
	    num_arg(r, resp, "tdd_min", &q->tdd_min) < 0 ||
	    num_arg(r, resp, "tdd_max", &q->tdd_max) < 0 ||
	    long_arg(r, resp, "limit", 1, TR_SEARCH_LIMIT_MAX,
	    &q->limit) < 0 ||
	    long_arg(r, resp, "offset", 0, TR_SEARCH_OFFSET_MAX,
	    &q->offset) < 0)
		return -1;
	return 0;
}

void
tr_api_products(struct tr_req *r, struct tr_resp *resp)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_search_result res;
	struct tr_search q;
	json_t *arr;
	char url[300];
	size_t i;

	if (tr_api_search_args(r, &q, resp) < 0)
		return;
	if (tr_db_search_products(r->db, &q, &r->who, &res, &err) < 0) {
		tr_search_result_release(&res);
		tr_srv__from_err(resp, &err);
		return;
	}
	arr = json_array();
	for (i = 0; i < res.n; i++) {
		snprintf(url, sizeof(url), "/api/v1/products/%s",
		    res.rows[i].slug);
		json_array_append_new(arr, tr_app_search_row_json(&res.rows[i],
		    url));
	}
	tr_srv__json(resp, 200, json_pack("{s:I, s:I, s:I, s:o}", "total",
	    (json_int_t)res.total, "limit", (json_int_t)(q.limit ? q.limit :
	    TR_SEARCH_LIMIT_DEFAULT), "offset", (json_int_t)q.offset,
	    "products", arr));
	tr_search_result_release(&res);
}

/* ---- product and version ------------------------------------------ */

/* The newest version of v's product that r->who may see, or 0. */
static int
latest_visible(const struct tr_req *r, const struct tr_version *v)
{
	int best = 0;
	size_t i;

	for (i = 0; i < v->n_versions; i++)
		if (tr_access_may_see(&r->who, v->versions[i].status,
		    v->sub.manufacturer_slug) && v->versions[i].version > best)
			best = v->versions[i].version;
	return best;
}

int
tr_srv__load_visible(struct tr_req *r, struct tr_resp *resp,
    const char *slug, int version, int flags, struct tr_version **out)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version *v = NULL;
	int yes = 0, want;

	*out = NULL;
	if (version > 0) {
		if (tr_db_may_see_version(r->db, &r->who, slug, version, &yes,
		    &err) < 0 && err.code != TR_ENOTFOUND) {
			tr_srv__from_err(resp, &err);
			return -1;
		}
		if (!yes)
			goto notfound;
		if (tr_db_load_version(r->db, slug, version, flags, out,
		    &err) < 0) {
			tr_srv__from_err(resp, &err);
			return -1;
		}
		return 0;
	}
	if (tr_db_load_version(r->db, slug, 0, flags, &v, &err) < 0) {
		if (err.code == TR_ENOTFOUND)
			goto notfound;
		tr_srv__from_err(resp, &err);
		return -1;
	}
	if ((want = latest_visible(r, v)) == 0) {
		tr_version_free(v);
		goto notfound;
	}
	if (want == v->version) {
		*out = v;
		return 0;
	}
	tr_version_free(v);
	if (tr_db_load_version(r->db, slug, want, flags, out, &err) < 0) {
		tr_srv__from_err(resp, &err);
		return -1;
	}
	return 0;
notfound:
	tr_srv__not_found(resp, slug, version);
	return -1;
}

void
tr_srv__not_found(struct tr_resp *resp, const char *slug, int version)
{
	if (version > 0)
		tr_srv__error(resp, 404, "not_found", "no version %d of product "
		    "'%.100s'", version, slug);
	else
		tr_srv__error(resp, 404, "not_found", "no product '%.100s'",
		    slug);
}

/* The review state of slug@version as JSON members of o. */
static void
add_state(struct tr_db *db, json_t *o, const char *slug, int version)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version_state st;

	memset(&st, 0, sizeof(st));
	if (tr_db_version_state(db, slug, version, &st, &err) == 0) {
		json_object_set_new(o, "withdrawn_reason",
		    tr_record_str(st.withdrawn_reason));
		json_object_set_new(o, "superseded_by", st.superseded_by > 0 ?
		    json_integer(st.superseded_by) : json_null());
		json_object_set_new(o, "override_reason",
		    tr_record_str(st.override_reason));
	}
	tr_version_state_release(&st);
}

static json_t *
versions_json(struct tr_req *r, const struct tr_version *v,
    const char *slug)
{
	json_t *arr = json_array();
	char url[300];
	size_t i;

	for (i = 0; i < v->n_versions; i++) {
		const struct tr_version_row *row = &v->versions[i];
		json_t *o;

		if (!tr_access_may_see(&r->who, row->status,
		    v->sub.manufacturer_slug))
			continue;
		snprintf(url, sizeof(url), "/api/v1/products/%s/versions/%d",
		    slug, row->version);
		o = json_pack("{s:i, s:s, s:s, s:o, s:s}", "version",
		    row->version, "status", row->status, "created_at",
		    row->created_at, "note", tr_record_str(row->note), "url",
		    url);
		add_state(r->db, o, slug, row->version);
		json_array_append_new(arr, o);
	}
	return arr;
}

void
tr_api_product(struct tr_req *r, struct tr_resp *resp, const char *slug)
{
	struct tr_version *v = NULL;
	const struct tr_submission *s;

	/* The product's identity and versions: none of the data. */
	if (tr_srv__load_visible(r, resp, slug, 0, TR_DB_LOAD_HEAD, &v) < 0)
		return;
	s = &v->sub;
	tr_srv__json(resp, 200, json_pack("{s:s, s:s, s:s, s:o, s:{s:s, s:s},"
	    " s:i, s:o}", "product", s->product_slug, "name", s->product_name,
	    "type", s->product_type, "description",
	    tr_record_str(s->description), "manufacturer", "slug",
	    s->manufacturer_slug, "name", s->manufacturer_name,
	    "latest_version", v->version, "versions",
	    versions_json(r, v, slug)));
	tr_version_free(v);
}

static int
event_json(const struct tr_review_event *ev, void *arg)
{
	json_array_append_new(arg, json_pack("{s:i, s:o, s:s, s:o, s:o, s:o, "
	    "s:o, s:s, s:s}", "version", ev->version, "from",
	    tr_record_str(ev->from), "to", ev->to, "reason",
	    tr_record_str(ev->reason), "override_reason",
	    tr_record_str(ev->override_reason), "qa_verdict",
	    tr_record_str(ev->qa_verdict), "superseded_by",
	    ev->superseded_by > 0 ? json_integer(ev->superseded_by) :
	    json_null(), "actor", ev->actor, "at", ev->at));
	return 0;
}

void
tr_api_version(struct tr_req *r, struct tr_resp *resp, const char *slug,
    int version)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version *v = NULL;
	const struct tr_submission *s;
	const struct tr_export_format *f;
	json_t *root, *arr, *qa = NULL;
	char *qa_text = NULL, url[400];

	if (tr_srv__load_visible(r, resp, slug, version, 0, &v) < 0)
		return;
	s = &v->sub;
	if (tr_db_qa_latest_json(r->db, slug, v->version, &qa_text, &err) < 0) {
		tr_version_free(v);
		tr_srv__from_err(resp, &err);
		return;
	}
	if (qa_text != NULL)
		qa = json_loads(qa_text, 0, NULL);
	free(qa_text);
	root = json_pack("{s:s, s:i, s:s, s:s, s:o, s:s, s:o, s:{s:s, s:s}, "
	    "s:s, s:s, s:o, s:o}", "product", s->product_slug, "version",
	    v->version, "status", v->status, "created_at", v->created_at,
	    "submitter", tr_record_str(s->submitter), "content_sha256",
	    s->content_sha256, "note", tr_record_str(s->note), "manufacturer",
	    "slug", s->manufacturer_slug, "name", s->manufacturer_name, "name",
	    s->product_name, "type", s->product_type, "thickness_mm",
	    tr_record_num(s->thickness_mm), "description",
	    tr_record_str(s->description));
	if (root == NULL) {
		json_decref(qa);
		tr_version_free(v);
		tr_srv__error(resp, 500, "internal", "out of memory");
		return;
	}
	add_state(r->db, root, slug, v->version);
	tr_record_add_data(root, s);
	json_object_set_new(root, "derived", json_is_object(qa) ?
	    json_incref(json_object_get(qa, "derived")) : json_null());
	if (json_object_get(root, "derived") == NULL)
		json_object_set_new(root, "derived", json_null());
	json_object_set_new(root, "qa", qa ? qa : json_null());
	arr = json_array();
	for (f = tr_export_formats; f->name != NULL; f++) {
		snprintf(url, sizeof(url), "/api/v1/products/%s/versions/%d/"
		    "exports/%s", slug, v->version, f->name);
		json_t *o = json_pack("{s:s, s:i, s:s, s:s, s:s}", "format",
		    f->name, "format_version", f->version, "summary",
		    f->summary, "use", f->use, "url", url);

		/* the -1/+1 sigma variants' downloads */
		if (o != NULL && tr_export_format_has_variants(f)) {
			json_t *vo = json_object();
			static const char *const vn[2] = { "low", "high" };
			int k;

			for (k = 0; k < 2 && vo != NULL; k++) {
				snprintf(url, sizeof(url), "/api/v1/products/%s/"
				    "versions/%d/exports/%s-%s", slug,
				    v->version, f->name, vn[k]);
				json_object_set_new(vo, vn[k], json_string(url));
			}
			json_object_set_new(o, "variants", vo ? vo :
			    json_null());
		}
		json_array_append_new(arr, o);
	}
	json_object_set_new(root, "exports", arr);
	arr = json_array();
	if (tr_db_review_each(r->db, slug, v->version, event_json, arr,
	    &err) < 0) {
		json_decref(arr);
		json_decref(root);
		tr_version_free(v);
		tr_srv__from_err(resp, &err);
		return;
	}
	json_object_set_new(root, "review_events", arr);
	tr_version_free(v);
	tr_srv__json(resp, 200, root);
}

/* ---- review ------------------------------------------------------- */

int
tr_api_need_token(struct tr_req *r, struct tr_resp *resp)
{
	if (r->who.role != TR_ROLE_ANONYMOUS)
		return 0;
	tr_srv__error(resp, 401, "unauthorized", "this needs a token: "
	    "'Authorization: Bearer TOKEN'");
	return -1;
}

static void
warm_one(const char *slug, int version, const struct tr_export_format *fmt,
    int flags, int result, const struct tr_err *e, void *arg)
{
	json_t *failed = arg;

	(void)slug;
	(void)version;
	(void)flags;		/* nominal exports only */
	if (result == TR_APP_WARM_FAILED)
		json_array_append_new(failed, json_pack("{s:s, s:s}", "format",
		    fmt->name, "error", e->msg));
	else if (result == TR_APP_WARM_NOT_KEPT)
		json_array_append_new(failed, json_pack("{s:s, s:s}", "format",
		    fmt->name, "error", "made but not kept in the export cache"));
}

/* What the exports made at publication came to: {"made", "kept"
 * (already), "failed": [{"format", "error"}]}, or {"error"} when none
 * could be made. */
static json_t *
warm_exports(struct tr_req *r, const char *slug, int version)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_app_warm_stats st;
	json_t *failed = json_array();

	memset(&st, 0, sizeof(st));
	if (failed == NULL)
		return NULL;
	if (tr_app_export_warm(r->db, slug, version, 0, warm_one, failed, &st,
	    &err) < 0) {
		json_decref(failed);
		return json_pack("{s:s}", "error", err.msg);
	}
	return json_pack("{s:i, s:i, s:o}", "made", (int)st.made, "kept",
	    (int)st.kept, "failed", failed);
}

void
tr_api_review(struct tr_req *r, struct tr_resp *resp, const char *slug,
    int version)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version_state st;
	struct tr_review_req req;
	json_t *root = NULL, *out;
	char msg[600];

	memset(&st, 0, sizeof(st));
	if (tr_api_need_token(r, resp) < 0)
		goto done;
	if (tr_srv__parse_review(r->body.data ? (const void *)r->body.data :
	    "", r->body.len, &req, &root, msg, sizeof(msg)) < 0) {
		tr_srv__error(resp, 400, "bad_request", "%s", msg);
		goto done;
	}
	if (tr_db_version_state(r->db, slug, version, &st, &err) < 0) {
		if (err.code == TR_ENOTFOUND)
			tr_srv__not_found(resp, slug, version);
		else
			tr_srv__from_err(resp, &err);
		goto done;
	}
	if (!tr_access_may_see(&r->who, st.status, st.manufacturer)) {
		tr_srv__not_found(resp, slug, version);
		goto done;
	}
	if (!tr_status_transition_allowed(st.status, req.to)) {
		tr_srv__error(resp, 409, "conflict", "%s@%d is %s; it cannot "
		    "become %s", slug, version, st.status, req.to);
		goto done;
	}
	/* Publishing signs the release statement with the server's key,
	 * if it was started with one (refused if that key was retired). */
	req.key = r->srv->o.key;
	if (tr_db_review(r->db, &r->who, slug, version, &req, &err) < 0) {
		tr_srv__from_err(resp, &err);
		goto done;
	}
	out = json_pack("{s:s, s:i, s:s, s:s}", "product", slug, "version",
	    version, "status", req.to, "by", r->who.label);
	/* Published (committed): every export made and kept now, so that
	 * the first download reads it back; a failure is reported in the
	 * answer, the approval stands. */
	if (out != NULL && strcmp(req.to, "published") == 0 &&
	    !r->srv->o.no_export_cache &&
	    !json_is_false(json_object_get(root, "exports")))
		json_object_set_new(out, "exports", warm_exports(r, slug,
		    version));
	tr_srv__json(resp, 200, out);
done:
	tr_version_state_release(&st);
	json_decref(root);
}

/* ---- submissions -------------------------------------------------- */

static int
upload_type_ok(const char *ct)
{
	static const char *const ok[] = { "application/gzip",
	    "application/x-gzip", "application/x-tar+gzip",
	    "application/x-tar", "application/x-gtar",
	    "application/octet-stream", NULL };
	size_t i, n;

	if (ct == NULL)
		return 1;		/* curl --data-binary without -H */
	for (i = 0; ok[i] != NULL; i++) {
		n = strlen(ok[i]);
		if (strncmp(ct, ok[i], n) == 0 && (ct[n] == '\0' ||
		    ct[n] == ';' || ct[n] == ' '))
			return 1;
	}
	return 0;
}

/* Drop the temporary directory from err's location: the client named
 * no such path. */
static void
strip_dir(struct tr_err *err, const char *dir)
{
	size_t n = strlen(dir);

	if (strncmp(err->where, dir, n) == 0 && err->where[n] == '/')
		memmove(err->where, err->where + n + 1,
		    strlen(err->where + n + 1) + 1);
}

int
tr_api_submit_head(struct tr_req *r, struct tr_resp *resp)
{
	if (tr_api_need_token(r, resp) < 0)
		return -1;
	if (r->who.role != TR_ROLE_MANUFACTURER &&
	    r->who.role != TR_ROLE_ADMIN) {
		tr_srv__error(resp, 403, "forbidden", "a %s may not submit; "
		    "submissions need a manufacturer token",
		    tr_role_name(r->who.role));
		return -1;
	}
	if (!upload_type_ok(tr_srv__header(r, "Content-Type"))) {
		tr_srv__error(resp, 415, "unsupported_media_type", "send the "
		    "submission as a .tar.gz (Content-Type: application/gzip)");
		return -1;
	}
	return 0;
}

void
tr_api_submit(struct tr_req *r, struct tr_resp *resp)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_submission *sub = NULL;
	struct tr_qa_run run;
	const char *tmp = getenv("TMPDIR");
	char dir[512], path[600], url[300];
	json_t *qa;
	int version = 0, made = 0, n;

	memset(&run, 0, sizeof(run));
	if (tr_api_submit_head(r, resp) < 0)
		return;
	if (r->body_err) {
		tr_srv__error(resp, 500, "internal", "cannot store the upload "
		    "in a temporary file");
		return;
	}
	if (r->body_fd < 0 || r->body_n == 0) {
		tr_srv__error(resp, 400, "bad_request", "empty body: send the "
		    "submission as a .tar.gz");
		return;
	}
	n = snprintf(dir, sizeof(dir), "%s/transreg-upload-XXXXXX",
	    tmp && tmp[0] ? tmp : "/tmp");
	if (n < 0 || (size_t)n >= sizeof(dir) || mkdtemp(dir) == NULL) {
		tr_srv__error(resp, 500, "internal", "cannot make a temporary "
		    "directory");
		return;
	}
	made = 1;
	if (lseek(r->body_fd, 0, SEEK_SET) != 0)
		tr_err_sys(&err, TR_EIO, TR_TARBALL_NAME, "cannot read the "
		    "upload");
	if (err.code != 0 ||
	    tr_tarball_extract_fd(r->body_fd, dir, NULL, &err) < 0) {
		if (err.code == TR_EIO || err.code == TR_ENOMEM)
			tr_srv__from_err(resp, &err);
		else if (err.code == TR_ETOOBIG)
			tr_srv__from_err(resp, &err);
		else {
			strip_dir(&err, dir);
			err.code = TR_EPARSE;
			tr_srv__from_err(resp, &err);
		}
		goto done;
	}
	snprintf(path, sizeof(path), "%s/manifest.json", dir);
	if (access(path, F_OK) != 0) {
		tr_srv__error(resp, 422, "invalid_submission", "%s: the archive "
		    "has no manifest.json at its top level", TR_TARBALL_NAME);
		goto done;
	}
	if (tr_ingest_manifest(path, &sub, &err) < 0) {
		strip_dir(&err, dir);
		if (err.code == TR_EIO || err.code == TR_ENOTFOUND)
			err.code = TR_EPARSE;	/* a file the manifest names */
		tr_srv__from_err(resp, &err);
		goto done;
	}
	if (tr_db_submit_as(r->db, sub, &r->who, &version, &err) < 0) {
		tr_srv__from_err(resp, &err);
		goto done;
	}
	/* The same QA run as after 'transreg submit'.  The version is
	 * stored either way; a failed run can be redone with 'check'. */
	if (tr_app_qa_after_submit(r->db, sub, version, r->who.label, &run,
	    &err) == 0)
		qa = json_pack("{s:s, s:s}", "profile", "default", "verdict",
		    tr_qa_verdict_name(tr_qa_run_verdict(&run)));
	else
		qa = json_pack("{s:n, s:s}", "verdict", "error", err.msg);
	snprintf(url, sizeof(url), "/api/v1/products/%s/versions/%d",
	    sub->product_slug, version);
	tr_srv__json(resp, 201, json_pack("{s:s, s:i, s:s, s:o, s:s}",
	    "product", sub->product_slug, "version", version, "status",
	    "submitted", "qa", qa, "url", url));
	snprintf(resp->location, sizeof(resp->location), "%s", url);
done:
	tr_qa_run_release(&run);
	tr_submission_free(sub);
	if (made) {
		struct tr_err e2 = TR_ERR_INIT;

		if (tr_tarball_remove(dir, &e2) < 0 && r->srv->o.log != NULL)
			fprintf(r->srv->o.log, "transreg: cannot remove %s: "
			    "%s\n", dir, e2.msg);
	}
}
