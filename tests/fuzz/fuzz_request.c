/* fuzz_request.c - libFuzzer target for the server's request path as far
 * as it is ours (server/reqparse.c), built alone like fuzz_review: the
 * input is a request's method, URL with its query string, Authorization
 * and Content-Length headers and body, separated by newlines.  It drives
 * the path split and route classification that decide, from the head
 * alone, what a request may send; Content-Length and bearer parsing; the
 * catalog's numeric query arguments as the API parses them
 * (tr_parse_double, tr_parse_long); the access log's escaping; and the
 * review body reader.  Every result is checked against what it must
 * mean: segments non-empty, without '/', that rejoin to the path; an
 * escaped field that unescapes to its input; numbers within range. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/num.h"
#include "server/reqparse.c"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Field i (0-based) of the input: a NUL-terminated copy into out. */
static void
field(const uint8_t *data, size_t size, int i, char *out, size_t len)
{
	size_t a = 0, b, n;

	while (i-- > 0) {
		while (a < size && data[a] != '\n')
			a++;
		if (a < size)
			a++;
	}
	for (b = a; b < size && data[b] != '\n'; b++)
		;
	n = b - a < len - 1 ? b - a : len - 1;
	memcpy(out, data + a, n);
	out[n] = '\0';
}

/* The rest of the input after field 4: the body. */
static const uint8_t *
body_of(const uint8_t *data, size_t size, size_t *n)
{
	size_t a = 0;
	int i;

	for (i = 0; i < 4; i++) {
		while (a < size && data[a] != '\n')
			a++;
		if (a < size)
			a++;
	}
	*n = size - a;
	return data + a;
}

static void
check_split(const char *url)
{
	char path[TR_REQ_MAX_PATH], join[TR_REQ_MAX_PATH + 16], *seg[TR_REQ_MAX_SEGS];
	size_t n, i, o = 0, k;
	const char *p;

	if (tr_srv__split_path(url, path, seg, &n) < 0) {
		if (strlen(url) < TR_REQ_MAX_PATH) {
			/* only too many segments may fail then */
			for (k = 0, p = url; *p; ) {
				while (*p == '/')
					p++;
				if (*p)
					k++;
				while (*p && *p != '/')
					p++;
			}
			if (k <= TR_REQ_MAX_SEGS)
				abort();
		}
		return;
	}
	if (n > TR_REQ_MAX_SEGS)
		abort();
	for (i = 0; i < n; i++) {
		if (seg[i][0] == '\0' || strchr(seg[i], '/') != NULL)
			abort();
		join[o++] = '/';
		memcpy(join + o, seg[i], strlen(seg[i]));
		o += strlen(seg[i]);
	}
	join[o] = '\0';
	/* The url with its runs of '/' squeezed and a trailing one dropped. */
	{
		char sq[TR_REQ_MAX_PATH + 2];
		size_t m = 0;

		for (p = url; *p; p++)
			if (*p != '/' || m == 0 || sq[m - 1] != '/')
				sq[m++] = *p;
		if (m > 0 && sq[m - 1] == '/')
			m--;
		sq[m] = '\0';
		if (sq[0] != '/' && m > 0) {
			memmove(sq + 1, sq, m + 1);
			sq[0] = '/';
		}
		if (strcmp(sq, join) != 0)
			abort();
	}
	(void)tr_srv__route_kind("POST", seg, n);
	if (tr_srv__route_kind("GET", seg, n) != TR_ROUTE_OTHER)
		abort();
}

static void
check_escape(const char *s)
{
	char out[64], big[4 * 1024 + 8];
	size_t n, i, o;

	n = tr_srv__log_escape(out, sizeof(out), s, 300);
	if (n >= sizeof(out) || out[n] != '\0')
		abort();
	n = tr_srv__log_escape(big, sizeof(big), s, 2000);
	/* Unescape: it must give s with control characters as '?'. */
	for (i = 0, o = 0; i < n; i++, o++) {
		char c = big[i];

		if ((unsigned char)c < 0x20 || c == 0x7f)
			abort();
		if (c == '"')
			abort();		/* never unescaped */
		if (c == '\\') {
			if (++i == n || (big[i] != '\\' && big[i] != '"'))
				abort();
			c = big[i];
		}
		if (s[o] == '\0')
			abort();
		if ((unsigned char)s[o] < 0x20 || s[o] == 0x7f ?
		    c != '?' : c != s[o])
			abort();
	}
	if (s[o] != '\0' && o < 2000)
		abort();			/* nothing dropped */
}

static void
check_query(char *q)
{
	char *tok, *save = NULL;

	for (tok = strtok_r(q, "&", &save); tok != NULL;
	    tok = strtok_r(NULL, "&", &save)) {
		char *eq = strchr(tok, '=');
		const char *why;
		double d;
		long l;

		if (eq == NULL)
			continue;
		*eq = '\0';
		if (strncmp(tok, "t0_", 3) == 0 || strncmp(tok, "tdd_", 4) == 0) {
			if (tr_parse_double(eq + 1, 0, 1, &d, &why) == 0 &&
			    !(d >= 0 && d <= 1))
				abort();
		} else if (strcmp(tok, "limit") == 0 ||
		    strcmp(tok, "offset") == 0) {
			if (tr_parse_long(eq + 1, 0, 1000000, &l, &why) == 0 &&
			    (l < 0 || l > 1000000))
				abort();
		}
	}
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char method[32], url[TR_REQ_MAX_PATH + 512], auth[512], cl[64];
	char *q;
	const uint8_t *body;
	size_t nbody;
	unsigned long long v;
	struct tr_review_req req;
	json_t *root = NULL;
	char msg[600];
	const char *tok;

	field(data, size, 0, method, sizeof(method));
	field(data, size, 1, url, sizeof(url));
	field(data, size, 2, auth, sizeof(auth));
	field(data, size, 3, cl, sizeof(cl));
	body = body_of(data, size, &nbody);

	check_escape(method);
	check_escape(url);
	if ((q = strchr(url, '?')) != NULL)
		*q++ = '\0';
	check_split(url);
	if (q != NULL)
		check_query(q);
	if ((tok = tr_srv__bearer(auth)) != NULL &&
	    (tok < auth + 7 || strncmp(auth, "Bearer ", 7) != 0))
		abort();
	if (tr_srv__content_length(cl, &v) == 0) {
		size_t i;

		if (cl[0] == '\0' || v != strtoull(cl, NULL, 10))
			abort();
		for (i = 0; cl[i]; i++)
			if (cl[i] < '0' || cl[i] > '9')
				abort();
	}
	if (tr_srv__parse_review(body, nbody, &req, &root, msg,
	    sizeof(msg)) == 0 && (req.to == NULL || req.reason == NULL))
		abort();
	json_decref(root);
	return 0;
}
