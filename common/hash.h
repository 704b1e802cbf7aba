/* hash.h - SHA-256 (Nettle), as lowercase hex. */
#ifndef TR_COMMON_HASH_H
#define TR_COMMON_HASH_H

#include <stddef.h>

#include "common/err.h"

#define TR_SHA256_HEX	65		/* 64 hex digits + NUL */

struct tr_sha256 {
	_Alignas(16) unsigned char state[128];	/* Nettle's sha256_ctx, opaque */
};

/* Initialise libsodium; safe to call many times and from many threads. */
int	tr_hash_global_init(struct tr_err *err);

void	tr_sha256_init(struct tr_sha256 *h);
void	tr_sha256_update(struct tr_sha256 *h, const void *p, size_t n);
void	tr_sha256_final_hex(struct tr_sha256 *h, char hex[TR_SHA256_HEX]);
/* One shot. */
void	tr_sha256_hex(const void *p, size_t n, char hex[TR_SHA256_HEX]);

#endif
