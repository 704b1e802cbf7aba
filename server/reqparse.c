/* reqparse.c - reading requests: the review decision's JSON, and the
 * request head's path, route, Content-Length, bearer token and the
 * access log's escaping.  Kept apart from the handlers, with no
 * dependency on libmicrohttpd or the database, so that the libFuzzer
 * targets tests/fuzz/fuzz_review.c and fuzz_request.c can build it
 * alone. */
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
	if (strcmp(a, "retract") == 0)
		return "retracted";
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
		} else if (strcmp(key, "exports") == 0) {
			/* approve: false makes no exports at publication */
			if (!json_is_boolean(v))
				return fail(msg, len, "'exports' must be true "
				    "or false");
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

/* ---- the request head ------------------------------------------- */

int
tr_srv__split_path(const char *url, char *path, char **seg, size_t *n_seg)
{
	char *p, *q;
	size_t n = strlen(url);

	*n_seg = 0;
	if (n >= TR_REQ_MAX_PATH)
		return -1;
	memcpy(path, url, n + 1);
	for (p = path; *p != '\0'; p = q) {
		while (*p == '/')
			*p++ = '\0';
		if (*p == '\0')
			break;
		for (q = p; *q != '\0' && *q != '/'; q++)
			;
		if (*n_seg == TR_REQ_MAX_SEGS)
			return -1;
		seg[(*n_seg)++] = p;
	}
	return 0;
}

static int
is(char *const *seg, size_t n, size_t i, const char *s)
{
	return i < n && strcmp(seg[i], s) == 0;
}

enum tr_route_kind
tr_srv__route_kind(const char *method, char *const *seg, size_t n)
{
	if (strcmp(method, "POST") != 0 || !is(seg, n, 0, "api") ||
	    !is(seg, n, 1, "v1"))
		return TR_ROUTE_OTHER;
	if (n == 3 && is(seg, n, 2, "submissions"))
		return TR_ROUTE_SUBMIT;
	if (n == 7 && is(seg, n, 2, "products") && is(seg, n, 4, "versions") &&
	    is(seg, n, 6, "review"))
		return TR_ROUTE_REVIEW;
	return TR_ROUTE_OTHER;
}

int
tr_srv__content_length(const char *h, unsigned long long *v)
{
	unsigned long long x = 0;
	size_t i;

	*v = 0;
	for (i = 0; h[i] >= '0' && h[i] <= '9'; i++) {
		if (x > ((1ULL << 63) - 10) / 10)
			return -1;
		x = x * 10 + (unsigned long long)(h[i] - '0');
	}
	if (i == 0 || h[i] != '\0')
		return -1;
	*v = x;
	return 0;
}

const char *
tr_srv__bearer(const char *h)
{
	if (strncmp(h, "Bearer ", 7) != 0)
		return NULL;
	h += 7;
	while (*h == ' ')
		h++;
	return h;
}

size_t
tr_srv__log_escape(char *out, size_t len, const char *s, size_t max)
{
	size_t i, o = 0;

	for (i = 0; s[i] != '\0' && i < max; i++) {
		unsigned char c = (unsigned char)s[i];
		int esc = c == '"' || c == '\\';

		if (o + (esc ? 2 : 1) + 1 > len)
			break;
		if (esc)
			out[o++] = '\\';
		out[o++] = c < 0x20 || c == 0x7f ? '?' : (char)c;
	}
	out[o] = '\0';
	return o;
}
