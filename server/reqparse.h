/* reqparse.h - request bodies into library structs (server/reqparse.c):
 * no libmicrohttpd, no database, so that it can be fuzzed alone. */
#ifndef TR_SERVER_REQPARSE_H
#define TR_SERVER_REQPARSE_H

#include <stddef.h>

#include <jansson.h>

#include "db/db.h"

#define TR_REQPARSE_MAX	(64UL << 10)	/* = TR_SERVER_JSON_BODY_MAX */

/* Read a review body {"action": "approve|reject|withdraw", "reason":
 * "...", "override": "...", "superseded_by": N} of n bytes into *req,
 * whose strings point into *root (the caller releases it with
 * json_decref, also on error; NULL when nothing was parsed).  Unknown
 * keys, wrong types, duplicate keys, a missing action or reason and
 * reasons above TR_REASON_MAX are errors: -1 with a message ("body:L:C:
 * ..." for JSON syntax) in msg (len bytes).  Returns 0. */
int	tr_srv__parse_review(const void *data, size_t n,
	    struct tr_review_req *req, json_t **root, char *msg, size_t len);

#endif
