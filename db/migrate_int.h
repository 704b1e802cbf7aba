/* migrate_int.h - the schema migrations compiled in from schema/ (generated
 * by tools/sql2c.sh into build/gen/schema_sql.c). */
#ifndef TR_DB_MIGRATE_INT_H
#define TR_DB_MIGRATE_INT_H

struct tr_db__migration {
	int		 version;	/* leading number of the file name */
	const char	*name;		/* file name without ".sql" */
	const char	*sql;
};

/* Terminated by an entry with name == NULL; in ascending version order. */
extern const struct tr_db__migration tr_db__migrations[];
/* The same migrations in the PostgreSQL dialect, from schema/pg/ (same
 * numbers and names; build/gen/schema_pg_sql.c). */
extern const struct tr_db__migration tr_db__migrations_pg[];

#endif
