/* hash.c - SHA-256 through Nettle (its x86-64 SHA extensions where the
 * processor has them: about four times libsodium's portable code, which
 * was 9 % of a submit's CPU hashing the raw files; docs/performance.md).
 * libsodium stays for the signatures (common/sign.c) and hex output. */
#include <assert.h>
#include <string.h>

#include <nettle/sha2.h>
#include <sodium.h>

#include "common/hash.h"

_Static_assert(sizeof(struct sha256_ctx) <=
    sizeof(((struct tr_sha256 *)0)->state), "sha256 state too small");
_Static_assert(SHA256_DIGEST_SIZE == 32, "sha256 digest size");

static struct sha256_ctx *
ctx(struct tr_sha256 *h)
{
	return (struct sha256_ctx *)(void *)h->state;
}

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
	sha256_init(ctx(h));
}

void
tr_sha256_update(struct tr_sha256 *h, const void *p, size_t n)
{
	if (n > 0)
		sha256_update(ctx(h), n, p);
}

void
tr_sha256_final_hex(struct tr_sha256 *h, char hex[TR_SHA256_HEX])
{
	unsigned char md[SHA256_DIGEST_SIZE];

	sha256_digest(ctx(h), sizeof(md), md);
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
