/* resp.c - building answers: JSON bodies, JSON errors with their stable
 * codes (docs/server.md), and the one mapping from the library's TR_E*
 * codes to HTTP statuses. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "server/server_int.h"

static void
set_body(struct tr_resp *resp, unsigned status, const char *ctype,
    unsigned char *data, size_t len)
{
	free(resp->data);
	resp->status = status;
	resp->ctype = ctype;
	resp->data = data;
	resp->len = len;
}

void
tr_srv__json(struct tr_resp *resp, unsigned status, json_t *j)
{
	char *s = j ? json_dumps(j, JSON_INDENT(1) | JSON_REAL_PRECISION(10))
	    : NULL;
	size_t n;

	json_decref(j);
	if (s == NULL) {
		static const char oom[] = "{\"error\": {\"code\": \"internal\", "
		    "\"message\": \"out of memory\"}}\n";

		tr_srv__copy(resp, 500, "application/json", oom,
		    sizeof(oom) - 1);
		return;
	}
	n = strlen(s);
	/* A newline at the end, as a terminal wants; s has room for it
	 * after the NUL only after a realloc. */
	{
		char *t = realloc(s, n + 2);

		if (t != NULL) {
			s = t;
			s[n++] = '\n';
			s[n] = '\0';
		}
	}
	set_body(resp, status, "application/json", (unsigned char *)s, n);
}

void
tr_srv__error(struct tr_resp *resp, unsigned status, const char *code,
    const char *fmt, ...)
{
	char msg[1024];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	tr_srv__json(resp, status, json_pack("{s:{s:s, s:s}}", "error", "code",
	    code, "message", msg));
	if (status == 401)
		resp->www_auth = 1;
}

void
tr_srv__from_err(struct tr_resp *resp, const struct tr_err *err)
{
	static const struct {
		int		 code;
		unsigned	 status;
		const char	*name;
	} map[] = {
		{ TR_EPARSE,	422, "invalid_submission" },
		{ TR_ERANGE,	422, "invalid_submission" },
		{ TR_ETOOBIG,	413, "payload_too_large" },
		{ TR_ENOTFOUND,	404, "not_found" },
		{ TR_EEXISTS,	409, "conflict" },
		{ TR_EPERM,	403, "forbidden" },
		{ TR_EUSAGE,	400, "bad_request" },
		{ TR_EBUSY,	503, "busy" },
	};
	char msg[1024];
	size_t i;

	tr_err_format(err, msg, sizeof(msg));
	for (i = 0; i < sizeof(map) / sizeof(map[0]); i++)
		if (map[i].code == err->code) {
			tr_srv__error(resp, map[i].status, map[i].name, "%s",
			    msg);
			return;
		}
	tr_srv__error(resp, 500, "internal", "%s", msg);
}

void
tr_srv__take(struct tr_resp *resp, unsigned status, const char *ctype,
    struct tr_buf *b)
{
	set_body(resp, status, ctype, b->data, b->len);
	b->data = NULL;
	b->len = b->cap = 0;
}

int
tr_srv__copy(struct tr_resp *resp, unsigned status, const char *ctype,
    const void *p, size_t n)
{
	unsigned char *d = malloc(n ? n : 1);

	if (d == NULL) {
		set_body(resp, 500, "text/plain", NULL, 0);
		return -1;
	}
	memcpy(d, p, n);
	set_body(resp, status, ctype, d, n);
	return 0;
}

int
tr_srv__parse_version(const char *s)
{
	long v = 0;
	size_t i;

	if (s == NULL || s[0] < '1' || s[0] > '9' || strlen(s) > 7)
		return -1;
	for (i = 0; s[i] != '\0'; i++) {
		if (s[i] < '0' || s[i] > '9')
			return -1;
		v = v * 10 + (s[i] - '0');
	}
	return v <= 1000000 ? (int)v : -1;
}

/* Whether If-None-Match names etag (or is "*"). */
int
tr_srv__etag_matches(const char *inm, const char *etag)
{
	const char *p;
	size_t n = strlen(etag);

	if (inm == NULL)
		return 0;
	if (strcmp(inm, "*") == 0)
		return 1;
	for (p = strstr(inm, etag); p != NULL; p = strstr(p + 1, etag))
		if (p[n] == '\0' || p[n] == ',' || p[n] == ' ')
			return 1;
	return 0;
}
