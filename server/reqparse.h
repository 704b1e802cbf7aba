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

/* ---- the request head (no libmicrohttpd either) ---- */

#define TR_REQ_MAX_SEGS		10
#define TR_REQ_MAX_PATH		1024

/* Split the path of url (its query already removed by the caller, as
 * libmicrohttpd does) into at most TR_REQ_MAX_SEGS segments, copied into
 * path (TR_REQ_MAX_PATH bytes); empty segments are dropped.  -1 when
 * there are too many or the path is too long. */
int	tr_srv__split_path(const char *url, char *path, char **seg,
	    size_t *n_seg);

/* What a route asks of the request head, known before any body. */
enum tr_route_kind {
	TR_ROUTE_OTHER = 0,	/* reads: GET/HEAD, or refused later */
	TR_ROUTE_SUBMIT,	/* POST /api/v1/submissions: a manufacturer
				 * or admin token, the body to a file */
	TR_ROUTE_REVIEW		/* POST .../versions/N/review: a token */
};
enum tr_route_kind tr_srv__route_kind(const char *method,
	    char *const *seg, size_t n_seg);

/* A Content-Length value: 0 and *v, or -1 when it is not a decimal
 * number below 2^63. */
int	tr_srv__content_length(const char *h, unsigned long long *v);

/* The token of an Authorization header "Bearer TOKEN" (spaces after
 * "Bearer " skipped), or NULL when h is not of that form. */
const char *tr_srv__bearer(const char *h);

/* s (at most max bytes of it) for a quoted field of the access log, NUL
 * terminated in out (len bytes, at least 1): control characters and
 * DEL as '?', '"' as \" and '\' as \\, so that a request can neither
 * end the field nor forge a line; cut short rather than overflow (an
 * escape is never split).  Returns the length written. */
size_t	tr_srv__log_escape(char *out, size_t len, const char *s, size_t max);

#endif
