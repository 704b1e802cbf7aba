/* testdb.h - an empty registry for a unit test: a temporary SQLite file,
 * or the PostgreSQL test database named by $TRANSREG_TEST_PG, emptied. */
#ifndef TR_TESTS_TESTDB_H
#define TR_TESTS_TESTDB_H

#include "db/db.h"

/* The PostgreSQL test database, or NULL when testing SQLite. */
const char	*testdb_pg_uri(void);
/* Open an empty registry, no schema applied; tag names the SQLite file
 * (/tmp/tr-test-TAG-PID.db).  NULL (a failed CHECK) when it cannot. */
struct tr_db	*testdb_open(const char *tag);
/* Close it and remove the SQLite files. */
void		 testdb_drop(struct tr_db *db);

#endif
