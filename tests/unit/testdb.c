/* testdb.c - an empty registry for a unit test (testdb.h). */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "db/db_int.h"
#include "tests/unit/test.h"
#include "tests/unit/testdb.h"

/* One registry per test process (each test runs in its own fork). */
static char dbpath[256];

const char *
testdb_pg_uri(void)
{
	const char *u = getenv("TRANSREG_TEST_PG");

	return u != NULL && *u != '\0' ? u : NULL;
}

struct tr_db *
testdb_open(const char *tag)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = NULL;

	if (testdb_pg_uri() != NULL)
		snprintf(dbpath, sizeof(dbpath), "%s", testdb_pg_uri());
	else {
		snprintf(dbpath, sizeof(dbpath), "/tmp/tr-test-%s-%ld.db", tag,
		    (long)getpid());
		unlink(dbpath);
	}
	CHECK_INT(tr_db_open(&db, dbpath, TR_DB_CREATE, &err), 0);
	if (db == NULL) {
		fprintf(stderr, "  %s\n", err.msg);
		return NULL;
	}
	if (testdb_pg_uri() != NULL)
		CHECK_INT(tr_db__exec(db, "DROP SCHEMA public CASCADE; "
		    "CREATE SCHEMA public", &err), 0);
	return db;
}

void
testdb_drop(struct tr_db *db)
{
	char p[300];

	tr_db_close(db);
	if (testdb_pg_uri() != NULL)
		return;
	unlink(dbpath);
	snprintf(p, sizeof(p), "%s-wal", dbpath);
	unlink(p);
	snprintf(p, sizeof(p), "%s-shm", dbpath);
	unlink(p);
}
