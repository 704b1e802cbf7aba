/* bench_load.c - the reference of the export rows of bench/run.sh: open
 * the registry and load one version as 'transreg export' loads it (with
 * its raw files, tr_db_load_version with TR_DB_LOAD_RAW), touch every
 * sample, and exit; no QA, no writer.
 * Usage: bench-load DB SLUG [VERSION]   (VERSION 0 or absent: latest)
 * Prints "load SLUG@V: N sets, M samples" on stdout. */
#include <stdio.h>
#include <stdlib.h>

#include "db/db.h"

int
main(int argc, char **argv)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version *v = NULL;
	struct tr_db *db = NULL;
	size_t i, k, j, n = 0;
	double sum = 0;
	int version = 0;
	char msg[1024];

	if (argc < 3 || argc > 4) {
		fprintf(stderr, "usage: bench-load DB SLUG [VERSION]\n");
		return 2;
	}
	if (argc == 4)
		version = (int)strtol(argv[3], NULL, 10);
	if (tr_db_open(&db, argv[1], 0, &err) < 0 ||
	    tr_db_load_version(db, argv[2], version, TR_DB_LOAD_RAW, &v,
	    &err) < 0) {
		tr_err_format(&err, msg, sizeof(msg));
		fprintf(stderr, "bench-load: %s\n", msg);
		tr_db_close(db);
		return 1;
	}
	for (i = 0; i < v->sub.n_sets; i++)
		for (k = 0; k < v->sub.sets[i].n_inc; k++) {
			const struct tr_incidence *inc = &v->sub.sets[i].inc[k];

			for (j = 0; j < inc->n; j++)
				sum += inc->value[j];
			n += inc->n;
		}
	printf("load %s@%d: %zu sets, %zu samples%s\n", argv[2], v->version,
	    v->sub.n_sets, n, sum < 0 ? " (negative sum)" : "");
	tr_version_free(v);
	tr_db_close(db);
	return 0;
}
