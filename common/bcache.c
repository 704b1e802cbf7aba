/* bcache.c - the bounded LRU cache of built files (bcache.h).  At most
 * TR_BCACHE_MAX_ENTRIES entries, so a linear scan finds a key or the
 * least recently used entry faster than any index would pay back. */
#include <string.h>

#include "common/bcache.h"

void
tr_bcache_init(struct tr_bcache *c, size_t max_entries, size_t max_bytes)
{
	memset(c, 0, sizeof(*c));
	if (max_entries < 1)
		max_entries = 1;
	if (max_entries > TR_BCACHE_MAX_ENTRIES)
		max_entries = TR_BCACHE_MAX_ENTRIES;
	c->max_entries = max_entries;
	c->max_bytes = max_bytes;
}

void
tr_bcache_release(struct tr_bcache *c)
{
	size_t i;

	for (i = 0; i < c->n; i++)
		tr_buf_release(&c->e[i].body);
	c->n = 0;
	c->bytes = 0;
}

/* Drop entry i: the last one takes its place. */
static void
drop(struct tr_bcache *c, size_t i)
{
	c->bytes -= c->e[i].body.len;
	tr_buf_release(&c->e[i].body);
	if (i != c->n - 1)
		c->e[i] = c->e[c->n - 1];
	c->n--;
}

static size_t
find(const struct tr_bcache *c, const char *key)
{
	size_t i;

	for (i = 0; i < c->n; i++)
		if (strcmp(c->e[i].key, key) == 0)
			return i;
	return c->n;
}

const struct tr_bcache_entry *
tr_bcache_get(struct tr_bcache *c, const char *key)
{
	size_t i = find(c, key);

	if (i == c->n)
		return NULL;
	c->e[i].used = ++c->clock;
	return &c->e[i];
}

const struct tr_bcache_entry *
tr_bcache_put(struct tr_bcache *c, struct tr_bcache_entry *e)
{
	size_t i, lru, len = e->body.len;

	if ((i = find(c, e->key)) < c->n)
		drop(c, i);
	while (c->n > 0 && (c->n >= c->max_entries ||
	    c->bytes + len > c->max_bytes)) {
		for (lru = 0, i = 1; i < c->n; i++)
			if (c->e[i].used < c->e[lru].used)
				lru = i;
		drop(c, lru);
	}
	i = c->n++;
	c->e[i] = *e;
	c->e[i].key[sizeof(c->e[i].key) - 1] = '\0';
	c->e[i].used = ++c->clock;
	c->bytes += len;
	e->body.data = NULL;		/* moved */
	e->body.len = e->body.cap = 0;
	return &c->e[i];
}
