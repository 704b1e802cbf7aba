/* keys.c - GET /api/v1/keys: the registry's public signing keys, the
 * current one and the retired ones, each with its validity, so that a
 * signature made by any of them can be checked with minisign
 * (docs/trust.md).  Public to everyone, as public keys are. */
#include <stdlib.h>

#include <jansson.h>

#include "db/keys.h"
#include "server/server_int.h"

void
tr_api_keys(struct tr_req *r, struct tr_resp *resp)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db_key *keys;
	json_t *arr;
	size_t i, n;

	if (tr_db_key_list(r->db, &keys, &n, &err) < 0) {
		tr_srv__from_err(resp, &err);
		return;
	}
	arr = json_array();
	for (i = 0; i < n; i++) {
		const struct tr_db_key *k = &keys[i];

		json_array_append_new(arr, json_pack("{s:s, s:s, s:s, s:s, s:o, "
		    "s:b}", "key_id", k->key_id, "algorithm", "Ed25519 "
		    "(minisign)", "public_key", k->public_key, "valid_from",
		    k->valid_from, "valid_until", k->valid_until[0] ?
		    json_string(k->valid_until) : json_null(), "current",
		    k->valid_until[0] == '\0'));
	}
	free(keys);
	tr_srv__json(resp, 200, json_pack("{s:o}", "keys", arr));
}
