/* mirror.c - the exports this registry mirrors ('transreg mirror pull',
 * db/mirror.h): served at the origin's URLs, the same bytes and the
 * same .minisig, for a product that is not this registry's own. */
#include <stdio.h>
#include <string.h>

#include "common/hash.h"
#include "db/mirror.h"
#include "server/server_int.h"

/* The stored media type as one of the static strings the server sends
 * (a response keeps the pointer). */
static const char *
media_type(const char *t)
{
	static const char *const known[] = { "application/gzip",
	    "application/json", "application/xml", "text/html",
	    "text/markdown", "text/plain", NULL };
	size_t i;

	for (i = 0; known[i] != NULL; i++)
		if (strcmp(t, known[i]) == 0)
			return known[i];
	return "application/octet-stream";
}

int
tr_srv_mirror_export(struct tr_req *r, struct tr_resp *resp,
    const char *slug, int version, const char *format, int sig)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db_mirror_file f;
	int rc;

	rc = tr_db_mirror_get(r->db, slug, version, format, NULL, &f, &err);
	if (rc == TR_ENOTFOUND)
		return 0;
	if (rc < 0) {
		tr_srv__from_err(resp, &err);
		return 1;
	}
	resp->cache = "no-cache";
	if (sig) {
		char hex[TR_SHA256_HEX];

		tr_sha256_hex(f.signature, strlen(f.signature), hex);
		snprintf(resp->etag, sizeof(resp->etag), "\"%s\"", hex);
	} else
		snprintf(resp->etag, sizeof(resp->etag), "\"%s\"", f.sha256);
	if (tr_srv__etag_matches(tr_srv__header(r, "If-None-Match"),
	    resp->etag))
		resp->status = 304;
	else if ((sig ? tr_srv__copy(resp, 200, "text/plain; charset=us-ascii",
	    f.signature, strlen(f.signature)) : tr_srv__copy(resp, 200,
	    media_type(f.media_type), f.body.data ? (const void *)f.body.data : "",
	    f.body.len)) == 0)
		snprintf(resp->disposition, sizeof(resp->disposition),
		    "attachment; filename=\"%.200s%s\"", f.file_name,
		    sig ? ".minisig" : "");
	tr_db_mirror_file_release(&f);
	return 1;
}
