/* hash.c - SHA-256 through libsodium. */
#include <assert.h>
#include <string.h>

#include <sodium.h>

#include "common/hash.h"

_Static_assert(sizeof(crypto_hash_sha256_state) <=
    sizeof(((struct tr_sha256 *)0)->state), "sha256 state too small");

int
tr_hash_global_init(struct tr_err *err)
{
	if (sodium_init() < 0)
		return tr_err_set(err, TR_ERROR, "cannot initialise libsodium");
	return 0;
}

void
tr_sha256_init(struct tr_sha256 *h)
{
	crypto_hash_sha256_init((crypto_hash_sha256_state *)(void *)h->state);
}

void
tr_sha256_update(struct tr_sha256 *h, const void *p, size_t n)
{
	crypto_hash_sha256_update((crypto_hash_sha256_state *)(void *)h->state,
	    p, n);
}

void
tr_sha256_final_hex(struct tr_sha256 *h, char hex[TR_SHA256_HEX])
{
	unsigned char md[crypto_hash_sha256_BYTES];

	crypto_hash_sha256_final((crypto_hash_sha256_state *)(void *)h->state,
	    md);
	sodium_bin2hex(hex, TR_SHA256_HEX, md, sizeof(md));
}

void
tr_sha256_hex(const void *p, size_t n, char hex[TR_SHA256_HEX])
{
	struct tr_sha256 h;

	tr_sha256_init(&h);
	tr_sha256_update(&h, p, n);
	tr_sha256_final_hex(&h, hex);
}
