/* release.c - GET /api/v1/products/SLUG/versions/N/release and
 * .../release.minisig: a published version's signed release statement,
 * the exact bytes signed and their minisign signature, so that
 * 'minisign -Vm release -x release.minisig -P KEY' checks it with no
 * transreg at hand (docs/trust.md).  Seen by whoever may see the
 * version. */
#include <string.h>

#include "db/release.h"
#include "server/server_int.h"

void
tr_api_release(struct tr_req *r, struct tr_resp *resp, const char *slug,
    int version, int sig)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version_state st;
	struct tr_db_release rel;
	const char *body;

	memset(&st, 0, sizeof(st));
	memset(&rel, 0, sizeof(rel));
	if (tr_db_version_state(r->db, slug, version, &st, &err) < 0) {
		if (err.code == TR_ENOTFOUND)
			tr_srv__not_found(resp, slug, version);
		else
			tr_srv__from_err(resp, &err);
		goto done;
	}
	if (!tr_access_may_see(&r->who, st.status, st.manufacturer)) {
		tr_srv__not_found(resp, slug, version);
		goto done;
	}
	if (tr_db_release_get(r->db, slug, version, &rel, &err) < 0) {
		if (err.code == TR_ENOTFOUND)
			tr_srv__error(resp, 404, "not_found", "%s@%d has no "
			    "release statement", slug, version);
		else
			tr_srv__from_err(resp, &err);
		goto done;
	}
	body = sig ? rel.signature : rel.statement;
	if (tr_srv__copy(resp, 200, "text/plain; charset=us-ascii", body,
	    strlen(body)) < 0)
		tr_srv__error(resp, 500, "internal", "out of memory");
done:
	tr_db_release_free(&rel);
	tr_version_state_release(&st);
}
