/* reqparse.c - reading request bodies: the review decision's JSON.  Kept
 * apart from the handlers, with no dependency on libmicrohttpd or the
 * database, so that the libFuzzer target tests/fuzz/fuzz_review.c can
 * build it alone. */
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "server/reqparse.h"

static const char *
action_status(const char *a)
{
	if (a == NULL)
		return NULL;
	if (strcmp(a, "approve") == 0)
		return "published";
	if (strcmp(a, "reject") == 0)
		return "rejected";
	if (strcmp(a, "withdraw") == 0)
		return "withdrawn";
	return NULL;
}

static int
fail(char *msg, size_t len, const char *what)
{
	snprintf(msg, len, "body: %s", what);
	return -1;
}

int
tr_srv__parse_review(const void *data, size_t n, struct tr_review_req *req,
    json_t **root, char *msg, size_t len)
{
	json_error_t je;
	json_t *v;
	const char *key;

	memset(req, 0, sizeof(*req));
	*root = NULL;
	if (n > TR_REQPARSE_MAX)
		return fail(msg, len, "larger than the review body cap");
	*root = json_loadb(data, n, JSON_REJECT_DUPLICATES, &je);
	if (*root == NULL) {
		snprintf(msg, len, "body:%d:%d: %s", je.line, je.column,
		    je.text);
		return -1;
	}
	if (!json_is_object(*root))
		return fail(msg, len, "want a JSON object");
	json_object_foreach(*root, key, v) {
		if (strcmp(key, "action") == 0 || strcmp(key, "reason") == 0 ||
		    strcmp(key, "override") == 0) {
			if (!json_is_string(v)) {
				snprintf(msg, len, "body: '%s' must be a string",
				    key);
				return -1;
			}
			if (strlen(json_string_value(v)) > TR_REASON_MAX) {
				snprintf(msg, len, "body: '%s' is longer than "
				    "%d bytes", key, TR_REASON_MAX);
				return -1;
			}
		} else if (strcmp(key, "superseded_by") == 0) {
			json_int_t k = json_integer_value(v);

			if (!json_is_integer(v) || k < 1 || k > 1000000)
				return fail(msg, len, "'superseded_by' must be "
				    "a version number");
			req->superseded_by = (int)k;
		} else {
			snprintf(msg, len, "body: unknown key '%.40s'", key);
			return -1;
		}
	}
	if ((req->to = action_status(json_string_value(json_object_get(*root,
	    "action")))) == NULL)
		return fail(msg, len, "'action' must be approve, reject or "
		    "withdraw");
	req->reason = json_string_value(json_object_get(*root, "reason"));
	if (req->reason == NULL || req->reason[0] == '\0')
		return fail(msg, len, "'reason' is required");
	req->override_reason = json_string_value(json_object_get(*root,
	    "override"));
	return 0;
}
