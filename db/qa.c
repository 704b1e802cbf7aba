/* qa.c - storing QA runs and reading them back. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "db/db_int.h"

static int
version_id(struct tr_db *db, const char *slug, int version, int64_t *id,
    struct tr_err *err)
{
	int rc;

	if ((rc = tr_db__run(db, err, id, "SELECT v.id FROM product_version v "
	    "JOIN product p ON p.id = v.product_id WHERE p.slug = ? AND "
	    "v.version = ?", "ti", slug, (int64_t)version)) < 0)
		return rc;
	if (*id == 0)
		return tr_err_set(err, TR_ENOTFOUND, "no version %d of product "
		    "'%s'", version, slug);
	return 0;
}

/* The value of derived.KEY.value in the run's derived JSON, or -1 (bound
 * as NULL) when absent, null or not a finite number in 0..1. */
static double
derived_value(const json_t *derived, const char *key)
{
	json_t *v = json_object_get(json_object_get(derived, key), "value");
	double x;

	if (!json_is_number(v))
		return -1;
	x = json_number_value(v);
	return x >= 0 && x <= 1 ? x : -1;
}

static int
store_run(struct tr_db *db, const char *slug, int version,
    const struct tr_db_qa_run *run, const char *actor, int64_t *run_id,
    struct tr_err *err)
{
	char now[32], target[256], detail[128];
	json_t *derived;
	int64_t vid, rid;
	size_t i;
	int rc;

	if ((rc = version_id(db, slug, version, &vid, err)) < 0)
		return rc;
	tr_db__now(now);
	if ((rc = tr_db__run(db, err, &rid, "INSERT INTO qa_run (version_id, "
	    "ruleset, profile, params_json, derived_json, verdict, actor, "
	    "created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?) RETURNING id",
	    "itttttt" "t", vid, run->ruleset, run->profile, run->params_json,
	    run->derived_json, run->verdict, actor, now)) < 0)
		return rc;
	/* The numbers the catalog searches on (schema 0005). */
	derived = json_loads(run->derived_json, 0, NULL);
	rc = tr_db__run(db, err, NULL, "INSERT INTO qa_derived (run_id, t0, "
	    "tdd) VALUES (?, ?, ?)", "iRR", rid,
	    derived_value(derived, "t_normal"), derived_value(derived, "t_dd"));
	json_decref(derived);
	if (rc < 0)
		return rc;
	for (i = 0; i < run->n_results; i++) {
		const struct tr_db_qa_result *r = &run->results[i];

		if ((rc = tr_db__run(db, err, NULL, "INSERT INTO qa_result "
		    "(run_id, seq, check_name, rule_version, verdict, reason, "
		    "metrics_json) VALUES (?, ?, ?, ?, ?, ?, ?)", "iitittt",
		    rid, (int64_t)i, r->check, (int64_t)r->rule_version,
		    r->verdict, r->reason, r->metrics_json)) < 0)
			return rc;
	}
	snprintf(target, sizeof(target), "%s@%d", slug, version);
	snprintf(detail, sizeof(detail), "%s %s: %s", run->ruleset,
	    run->profile, run->verdict);
	if ((rc = tr_db__audit(db, now, actor, "qa.run", target, detail,
	    err)) < 0)
		return rc;
	if (run_id != NULL)
		*run_id = rid;
	return 0;
}

int
tr_db_qa_store(struct tr_db *db, const char *slug, int version,
    const struct tr_db_qa_run *run, const char *actor, int64_t *run_id,
    struct tr_err *err)
{
	int rc;

	if ((rc = db->eng->begin(db, err)) < 0)
		return rc;
	if ((rc = store_run(db, slug, version, run, actor, run_id, err)) < 0 ||
	    (rc = db->eng->commit(db, err)) < 0) {
		db->eng->rollback(db);
		return rc;
	}
	return 0;
}

void
tr_version_refs_free(struct tr_version_ref *refs, size_t n)
{
	size_t i;

	for (i = 0; refs != NULL && i < n; i++) {
		free(refs[i].slug);
		free(refs[i].status);
		free(refs[i].qa_ruleset);
		free(refs[i].qa_verdict);
		free(refs[i].qa_at);
	}
	free(refs);
}

int
tr_db_list_versions(struct tr_db *db, struct tr_version_ref **out,
    size_t *n, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	struct tr_version_ref *refs = NULL;
	size_t cap = 0, k = 0;
	int rc;

	*out = NULL;
	*n = 0;
	if ((rc = tr_db__prepare(db, "SELECT p.slug, v.version, v.status, "
	    "q.ruleset, q.verdict, q.created_at FROM product_version v "
	    "JOIN product p ON p.id = v.product_id "
	    "LEFT JOIN qa_run q ON q.id = (SELECT max(id) FROM qa_run x "
	    "WHERE x.version_id = v.id) ORDER BY p.slug, v.version", &st,
	    err)) < 0)
		return rc;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		if (k == cap) {
			size_t ncap = cap ? 2 * cap : 64;
			void *p = realloc(refs, ncap * sizeof(*refs));

			if (p == NULL) {
				rc = tr_err_set(err, TR_ENOMEM, "out of memory");
				break;
			}
			refs = p;
			cap = ncap;
		}
		refs[k].slug = tr_db__col_dup(db, st, 0);
		refs[k].version = (int)db->eng->column_int(st, 1);
		refs[k].status = tr_db__col_dup(db, st, 2);
		refs[k].qa_ruleset = tr_db__col_dup(db, st, 3);
		refs[k].qa_verdict = tr_db__col_dup(db, st, 4);
		refs[k].qa_at = tr_db__col_dup(db, st, 5);
		k++;
	}
	tr_db__finalize(db, st);
	if (rc < 0) {
		tr_version_refs_free(refs, k);
		return rc;
	}
	*out = refs;
	*n = k;
	return 0;
}

static json_t *
parse_or_null(const char *text)
{
	json_t *j = text ? json_loads(text, 0, NULL) : NULL;

	return j ? j : json_null();
}

int
tr_db_qa_latest_json(struct tr_db *db, const char *slug, int version,
    char **out, struct tr_err *err)
{
	struct tr_stmt *st = NULL;
	json_t *root = NULL, *results;
	int64_t vid, run = 0;
	int rc;

	*out = NULL;
	if ((rc = version_id(db, slug, version, &vid, err)) < 0)
		return rc;
	if ((rc = tr_db__prepare(db, "SELECT id, ruleset, profile, verdict, "
	    "created_at, actor, params_json, derived_json FROM qa_run WHERE "
	    "version_id = ? ORDER BY id DESC LIMIT 1", &st, err)) < 0)
		return rc;
	if ((rc = tr_db__bind(db, st, err, "i", vid)) < 0 ||
	    (rc = tr_db__step(db, st, err)) <= 0)
		goto done;
	run = db->eng->column_int(st, 0);
	root = json_pack("{s:s, s:s, s:s, s:s, s:s, s:o, s:o}", "ruleset",
	    db->eng->column_text(st, 1), "profile", db->eng->column_text(st, 2),
	    "verdict", db->eng->column_text(st, 3), "at",
	    db->eng->column_text(st, 4), "actor", db->eng->column_text(st, 5),
	    "parameters", parse_or_null(db->eng->column_text(st, 6)),
	    "derived", parse_or_null(db->eng->column_text(st, 7)));
	tr_db__finalize(db, st);
	st = NULL;
	if (root == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	results = json_array();
	json_object_set_new(root, "results", results);
	if ((rc = tr_db__prepare(db, "SELECT check_name, rule_version, "
	    "verdict, reason, metrics_json FROM qa_result WHERE run_id = ? "
	    "ORDER BY seq", &st, err)) < 0 ||
	    (rc = tr_db__bind(db, st, err, "i", run)) < 0)
		goto done;
	while ((rc = tr_db__step(db, st, err)) == 1) {
		json_t *m = parse_or_null(db->eng->column_text(st, 4));
		json_t *o = json_is_object(m) ? m : json_object();

		if (o != m)
			json_decref(m);
		json_object_set_new(o, "check",
		    json_string(db->eng->column_text(st, 0)));
		json_object_set_new(o, "rule_version",
		    json_integer(db->eng->column_int(st, 1)));
		json_object_set_new(o, "verdict",
		    json_string(db->eng->column_text(st, 2)));
		json_object_set_new(o, "reason",
		    json_string(db->eng->column_text(st, 3)));
		json_array_append_new(results, o);
	}
	if (rc < 0)
		goto done;
	if ((*out = json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(10)))
	    == NULL)
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
	else
		rc = 0;
done:
	tr_db__finalize(db, st);
	json_decref(root);
	return rc < 0 ? rc : 0;
}
