/* test_access.c - roles, the transition table, visibility, tokens and the
 * review workflow (db/access.c).  The database tests run on SQLite (a
 * temporary file), or on PostgreSQL when $TRANSREG_TEST_PG names a test
 * database, which each test empties (make check-pg). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "db/db.h"
#include "db/db_int.h"
#include "ingest/ingest.h"
#include "tests/unit/test.h"
#include "tests/unit/testdb.h"

static struct tr_db *
fresh_db(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = testdb_open("access");

	if (db != NULL)
		CHECK_INT(tr_db_migrate(db, NULL, &err), 0);
	return db;
}

static void
principal(struct tr_principal *p, enum tr_role role, const char *label,
    const char *mfr)
{
	memset(p, 0, sizeof(*p));
	p->role = role;
	snprintf(p->label, sizeof(p->label), "%s", label);
	if (mfr != NULL)
		snprintf(p->manufacturer, sizeof(p->manufacturer), "%s", mfr);
}

void
access_role_names(void)
{
	struct tr_err err = TR_ERR_INIT;
	enum tr_role r = TR_ROLE_ANONYMOUS;

	CHECK_INT(tr_role_parse("reviewer", &r, &err), 0);
	CHECK_INT(r, TR_ROLE_REVIEWER);
	CHECK_INT(tr_role_parse("manufacturer", &r, &err), 0);
	CHECK_INT(r, TR_ROLE_MANUFACTURER);
	CHECK_INT(tr_role_parse("admin", &r, &err), 0);
	CHECK_STR(tr_role_name(r), "admin");
	CHECK_INT(tr_role_parse("anonymous", &r, &err), TR_EUSAGE);
	CHECK_INT(tr_role_parse("root", &r, &err), TR_EUSAGE);
	CHECK_CONTAINS(err.msg, "unknown role 'root'");
	CHECK_STR(tr_role_name(TR_ROLE_ANONYMOUS), "anonymous");
	CHECK_STR(tr_role_name((enum tr_role)42), "anonymous");
}

void
access_transition_table(void)
{
	static const char *const st[] = { "submitted", "published",
	    "rejected", "withdrawn" };
	size_t i, j, n = 0;

	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++)
			n += (size_t)tr_status_transition_allowed(st[i], st[j]);
	CHECK_INT(n, 3);
	CHECK(tr_status_transition_allowed("submitted", "published"));
	CHECK(tr_status_transition_allowed("submitted", "rejected"));
	CHECK(tr_status_transition_allowed("published", "withdrawn"));
	CHECK(!tr_status_transition_allowed("rejected", "published"));
	CHECK(!tr_status_transition_allowed("withdrawn", "published"));
	CHECK(!tr_status_transition_allowed("published", "submitted"));
	CHECK(!tr_status_transition_allowed(NULL, "published"));
}

void
access_may_see_matrix(void)
{
	static const char *const st[] = { "submitted", "published",
	    "rejected", "withdrawn" };
	struct tr_principal anon, mfr, other, rev, adm, local;
	size_t i;

	tr_principal_anonymous(&anon);
	principal(&mfr, TR_ROLE_MANUFACTURER, "lab", "maker");
	principal(&other, TR_ROLE_MANUFACTURER, "olab", "other");
	principal(&rev, TR_ROLE_REVIEWER, "rev", NULL);
	principal(&adm, TR_ROLE_ADMIN, "adm", NULL);
	tr_principal_local(&local, "cli:me");
	CHECK_INT(local.role, TR_ROLE_ADMIN);
	CHECK_STR(local.label, "cli:me");
	for (i = 0; i < 4; i++) {
		int pub = i == 1 || i == 3;

		CHECK_INT(tr_access_may_see(&anon, st[i], "maker"), pub);
		CHECK_INT(tr_access_may_see(&other, st[i], "maker"), pub);
		CHECK_INT(tr_access_may_see(&mfr, st[i], "maker"), 1);
		CHECK_INT(tr_access_may_see(&rev, st[i], "maker"), 1);
		CHECK_INT(tr_access_may_see(&adm, st[i], "maker"), 1);
		CHECK_INT(tr_access_may_see(&local, st[i], "maker"), 1);
	}
	/* A manufacturer principal without its slug sees nobody's drafts. */
	principal(&mfr, TR_ROLE_MANUFACTURER, "lab", NULL);
	CHECK_INT(tr_access_may_see(&mfr, "submitted", ""), 0);
	CHECK_INT(tr_access_may_see(&anon, NULL, "maker"), 0);
}

void
access_role_checks(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_principal anon, mfr, rev, adm;

	tr_principal_anonymous(&anon);
	principal(&mfr, TR_ROLE_MANUFACTURER, "lab", "maker");
	principal(&rev, TR_ROLE_REVIEWER, "rev", NULL);
	principal(&adm, TR_ROLE_ADMIN, "adm", NULL);

	CHECK_INT(tr_access_may_submit(&adm, "anyone", &err), 0);
	CHECK_INT(tr_access_may_submit(&mfr, "maker", &err), 0);
	CHECK_INT(tr_access_may_submit(&mfr, "other", &err), TR_EPERM);
	CHECK_CONTAINS(err.msg, "only for manufacturer 'maker', not 'other'");
	CHECK_INT(tr_access_may_submit(&rev, "maker", &err), TR_EPERM);
	CHECK_INT(tr_access_may_submit(&anon, "maker", &err), TR_EPERM);

	CHECK_INT(tr_access_may_transition(&rev, "submitted", "published",
	    "maker", &err), 0);
	CHECK_INT(tr_access_may_transition(&adm, "submitted", "rejected",
	    "maker", &err), 0);
	CHECK_INT(tr_access_may_transition(&mfr, "submitted", "published",
	    "maker", &err), TR_EPERM);
	CHECK_INT(tr_access_may_transition(&mfr, "published", "withdrawn",
	    "maker", &err), 0);
	CHECK_INT(tr_access_may_transition(&mfr, "published", "withdrawn",
	    "other", &err), TR_EPERM);
	CHECK_INT(tr_access_may_transition(&anon, "published", "withdrawn",
	    "maker", &err), TR_EPERM);
	CHECK_INT(tr_access_may_transition(&adm, "rejected", "published",
	    "maker", &err), TR_EPERM);
	CHECK_CONTAINS(err.msg, "a rejected version cannot become published");

	CHECK_INT(tr_access_may_admin(&adm, &err), 0);
	CHECK_INT(tr_access_may_admin(&rev, &err), TR_EPERM);
	CHECK_INT(tr_access_may_admin(&mfr, &err), TR_EPERM);
	CHECK_INT(tr_access_may_admin(&anon, &err), TR_EPERM);
}

static int
count_row(const struct tr_token_row *r, void *arg)
{
	(*(int *)arg)++;
	CHECK(strncmp(r->label, "trg_", 4) != 0);
	return 0;
}

void
access_tokens_db(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_principal adm, rev, got;
	struct tr_db *db = fresh_db();
	char tok[TR_TOKEN_LEN + 1], tok2[TR_TOKEN_LEN + 1];
	char junk[TR_TOKEN_LEN + 1];
	int64_t n = -1;
	int rows = 0;

	if (db == NULL)
		return;
	tr_principal_local(&adm, "cli:test");
	principal(&rev, TR_ROLE_REVIEWER, "rev", NULL);
	CHECK_INT(tr_db_token_create(db, &adm, "lab-1", TR_ROLE_MANUFACTURER,
	    "maker", tok, &err), 0);
	CHECK_INT(strlen(tok), TR_TOKEN_LEN);
	CHECK(strncmp(tok, "trg_", 4) == 0);
	CHECK_INT(tr_db_token_create(db, &adm, "rev-1", TR_ROLE_REVIEWER, NULL,
	    tok2, &err), 0);
	CHECK(strcmp(tok, tok2) != 0);
	CHECK_INT(tr_db_token_create(db, &adm, "rev-1", TR_ROLE_REVIEWER, NULL,
	    junk, &err), TR_EEXISTS);
	CHECK_INT(tr_db_token_create(db, &rev, "rev-2", TR_ROLE_REVIEWER, NULL,
	    junk, &err), TR_EPERM);
	CHECK_INT(tr_db_token_create(db, &adm, "x", TR_ROLE_MANUFACTURER, NULL,
	    junk, &err), TR_EUSAGE);
	CHECK_INT(tr_db_token_create(db, &adm, "x", TR_ROLE_ADMIN, "maker",
	    junk, &err), TR_EUSAGE);
	CHECK_INT(tr_db_token_create(db, &adm, "a:b", TR_ROLE_ADMIN, NULL,
	    junk, &err), TR_EUSAGE);
	CHECK_INT(tr_db_token_create(db, &adm, "x", TR_ROLE_MANUFACTURER,
	    "Bad Slug", junk, &err), TR_EUSAGE);

	/* Neither the secret nor anything derived from it but its hash. */
	CHECK_INT(tr_db__run(db, &err, &n, "SELECT count(*) FROM access_token "
	    "WHERE token_hash = ? OR label = ?", "tt", tok, tok), 0);
	CHECK_INT(n, 0);

	CHECK_INT(tr_db_token_authenticate(db, tok, &got, &err), 0);
	CHECK_INT(got.role, TR_ROLE_MANUFACTURER);
	CHECK_STR(got.label, "lab-1");
	CHECK_STR(got.manufacturer, "maker");
	tok[10] = tok[10] == 'A' ? 'B' : 'A';
	CHECK_INT(tr_db_token_authenticate(db, tok, &got, &err), TR_EPERM);
	CHECK_STR(err.msg, "unknown token");
	CHECK_INT(got.role, TR_ROLE_ANONYMOUS);
	CHECK_INT(tr_db_token_authenticate(db, "trg_short", &got, &err),
	    TR_EPERM);

	CHECK_INT(tr_db_token_each(db, &adm, count_row, &rows, &err), 0);
	CHECK_INT(rows, 2);
	CHECK_INT(tr_db_token_each(db, &rev, count_row, &rows, &err),
	    TR_EPERM);

	CHECK_INT(tr_db_token_revoke(db, &rev, "rev-1", &err), TR_EPERM);
	CHECK_INT(tr_db_token_revoke(db, &adm, "rev-1", &err), 0);
	CHECK_INT(tr_db_token_revoke(db, &adm, "rev-1", &err), TR_EEXISTS);
	CHECK_INT(tr_db_token_revoke(db, &adm, "nobody", &err), TR_ENOTFOUND);
	CHECK_INT(tr_db_token_authenticate(db, tok2, &got, &err), TR_EPERM);
	CHECK_CONTAINS(err.msg, "token 'rev-1' was revoked at ");

	/* The triggers: only revocation, once. */
	CHECK(tr_db__exec(db, "UPDATE access_token SET revoked_at = NULL",
	    &err) < 0);
	CHECK_CONTAINS(err.msg, "tokens can only be revoked");
	CHECK(tr_db__exec(db, "UPDATE access_token SET role = 'admin'",
	    &err) < 0);
	CHECK(tr_db__exec(db, "DELETE FROM access_token", &err) < 0);
	CHECK_INT(tr_db__run(db, &err, &n, "SELECT count(*) FROM audit_log "
	    "WHERE actor = 'cli:test' AND action LIKE 'token.%'", ""), 0);
	CHECK_INT(n, 3);
	testdb_drop(db);
}

static void
store_qa(struct tr_db *db, int version, const char *verdict)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db_qa_run run;

	memset(&run, 0, sizeof(run));
	run.ruleset = "transreg-qa/1";
	run.profile = "test";
	run.params_json = "{}";
	run.derived_json = "{}";
	run.verdict = verdict;
	CHECK_INT(tr_db_qa_store(db, "lumen-sandwich-70", version, &run,
	    "test", NULL, &err), 0);
}

void
access_review_db(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_principal adm, mfr, other, rev, anon;
	struct tr_submission *sub = NULL;
	struct tr_version_state vs;
	struct tr_review_req req;
	struct tr_db *db = fresh_db();
	const char *P = "lumen-sandwich-70";
	char path[512];
	int v = 0, yes = -1;

	if (db == NULL)
		return;
	snprintf(path, sizeof(path), "%s/../examples/lumen-sandwich-70/"
	    "manifest.json", test_srcdir());
	CHECK_INT(tr_ingest_manifest(path, &sub, &err), 0);
	if (sub == NULL) {
		testdb_drop(db);
		return;
	}
	tr_principal_local(&adm, "cli:test");
	tr_principal_anonymous(&anon);
	principal(&mfr, TR_ROLE_MANUFACTURER, "lab", "lumen-panels");
	principal(&other, TR_ROLE_MANUFACTURER, "olab", "other");
	principal(&rev, TR_ROLE_REVIEWER, "rev", NULL);

	CHECK_INT(tr_db_submit_as(db, sub, &other, &v, &err), TR_EPERM);
	CHECK_INT(tr_db_submit_as(db, sub, &rev, &v, &err), TR_EPERM);
	CHECK_INT(tr_db_submit_as(db, sub, &mfr, &v, &err), 0);
	CHECK_INT(v, 1);
	CHECK_INT(tr_db_submit_as(db, sub, &mfr, &v, &err), 0);
	CHECK_INT(v, 2);

	CHECK_INT(tr_db_may_see_version(db, &anon, P, 1, &yes, &err), 0);
	CHECK_INT(yes, 0);
	CHECK_INT(tr_db_may_see_version(db, &mfr, P, 1, &yes, &err), 0);
	CHECK_INT(yes, 1);
	CHECK_INT(tr_db_may_see_version(db, &other, P, 1, &yes, &err), 0);
	CHECK_INT(yes, 0);
	CHECK_INT(tr_db_may_see_version(db, &anon, P, 9, &yes, &err),
	    TR_ENOTFOUND);

	memset(&req, 0, sizeof(req));
	req.to = "published";
	req.reason = "fine";
	CHECK_INT(tr_db_review(db, &mfr, P, 1, &req, &err), TR_EPERM);
	CHECK_INT(tr_db_review(db, &rev, P, 1, &req, &err), TR_EPERM);
	CHECK_CONTAINS(err.msg, "has no QA run; publishing it needs "
	    "--override");
	store_qa(db, 1, "fail");
	CHECK_INT(tr_db_review(db, &rev, P, 1, &req, &err), TR_EPERM);
	CHECK_CONTAINS(err.msg, "failed QA");
	store_qa(db, 1, "warn");
	req.override_reason = "not needed";
	CHECK_INT(tr_db_review(db, &rev, P, 1, &req, &err), TR_EUSAGE);
	req.override_reason = NULL;
	req.reason = "";
	CHECK_INT(tr_db_review(db, &rev, P, 1, &req, &err), TR_EUSAGE);
	req.reason = "fine";
	CHECK_INT(tr_db_review(db, &rev, P, 1, &req, &err), 0);
	CHECK_INT(tr_db_may_see_version(db, &anon, P, 1, &yes, &err), 0);
	CHECK_INT(yes, 1);

	/* Version 2: no QA run, published with an override. */
	req.override_reason = "measured twice";
	CHECK_INT(tr_db_review(db, &adm, P, 2, &req, &err), 0);
	CHECK_INT(tr_db_version_state(db, P, 2, &vs, &err), 0);
	CHECK_STR(vs.status, "published");
	CHECK_STR(vs.manufacturer, "lumen-panels");
	CHECK_STR(vs.override_reason, "measured twice");
	CHECK(vs.withdrawn_reason == NULL);
	tr_version_state_release(&vs);

	/* Withdraw 1: the owner may; superseded by 2 by default. */
	memset(&req, 0, sizeof(req));
	req.to = "withdrawn";
	req.reason = "remeasured";
	CHECK_INT(tr_db_review(db, &other, P, 1, &req, &err), TR_EPERM);
	req.superseded_by = 1;
	CHECK_INT(tr_db_review(db, &mfr, P, 1, &req, &err), TR_EUSAGE);
	req.superseded_by = 0;
	CHECK_INT(tr_db_review(db, &mfr, P, 1, &req, &err), 0);
	CHECK_INT(tr_db_version_state(db, P, 1, &vs, &err), 0);
	CHECK_STR(vs.status, "withdrawn");
	CHECK_STR(vs.withdrawn_reason, "remeasured");
	CHECK_INT(vs.superseded_by, 2);
	CHECK(vs.override_reason == NULL);
	tr_version_state_release(&vs);
	CHECK_INT(tr_db_may_see_version(db, &anon, P, 1, &yes, &err), 0);
	CHECK_INT(yes, 1);
	CHECK_INT(tr_db_review(db, &adm, P, 1, &req, &err), TR_EPERM);

	/* The database refuses what the library would. */
	CHECK(tr_db__exec(db, "UPDATE product_version SET status = "
	    "'published' WHERE version = 1", &err) < 0);
	CHECK_CONTAINS(err.msg, "illegal status transition");
	CHECK(tr_db__exec(db, "UPDATE product_version SET status = "
	    "'submitted'", &err) < 0);
	CHECK(tr_db__exec(db, "DELETE FROM review_event", &err) < 0);
	CHECK_CONTAINS(err.msg, "append-only");
	tr_submission_free(sub);
	testdb_drop(db);
}
