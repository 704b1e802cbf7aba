/* bcache.h - a small bounded cache of built files, least recently used
 * out first: each entry a body with its media type, file name and tag
 * (an HTTP ETag), under a string key.  Not locked: each owner (a server
 * worker thread) has its own, so that no state is shared. */
#ifndef TR_COMMON_BCACHE_H
#define TR_COMMON_BCACHE_H

#include <stddef.h>

#include "common/buf.h"

#define TR_BCACHE_MAX_ENTRIES	16	/* the most any cache holds */
#define TR_BCACHE_KEY_MAX	320
#define TR_BCACHE_NAME_MAX	200
#define TR_BCACHE_TAG_MAX	80

struct tr_bcache_entry {
	char		 key[TR_BCACHE_KEY_MAX];
	struct tr_buf	 body;
	const char	*ctype;			/* static, the caller's */
	char		 name[TR_BCACHE_NAME_MAX];
	char		 tag[TR_BCACHE_TAG_MAX];
	unsigned long	 used;			/* the cache's clock at the
						 * last get or put */
};

struct tr_bcache {
	size_t			 max_entries;	/* 1..TR_BCACHE_MAX_ENTRIES */
	size_t			 max_bytes;	/* of all bodies */
	size_t			 n;
	size_t			 bytes;
	unsigned long		 clock;
	struct tr_bcache_entry	 e[TR_BCACHE_MAX_ENTRIES];
};

/* An empty cache of at most max_entries (clamped to 1..
 * TR_BCACHE_MAX_ENTRIES) entries and max_bytes of bodies.  No alloc. */
void	tr_bcache_init(struct tr_bcache *c, size_t max_entries,
	    size_t max_bytes);
/* Free every body; the cache is left empty, its limits kept. */
void	tr_bcache_release(struct tr_bcache *c);

/* The entry of key, now the most recently used, or NULL.  Borrowed from
 * the cache until the next tr_bcache_put or tr_bcache_release. */
const struct tr_bcache_entry *tr_bcache_get(struct tr_bcache *c,
	    const char *key);

/* Store e under e->key, taking its body (e->body is left empty): an
 * entry of the same key is replaced, then the least recently used
 * others go until the cache holds at most max_entries and max_bytes.
 * An entry larger than max_bytes on its own is still kept, alone.
 * Returns the stored entry, borrowed as from tr_bcache_get. */
const struct tr_bcache_entry *tr_bcache_put(struct tr_bcache *c,
	    struct tr_bcache_entry *e);

#endif
