/* test_bcache.c - the bounded LRU cache (common/bcache.h): which entry
 * goes, by count and by bytes, worked out by hand for each sequence. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/bcache.h"
#include "tests/unit/test.h"

/* Put key with a body of n bytes, each the key's first letter. */
static const struct tr_bcache_entry *
put(struct tr_bcache *c, const char *key, size_t n)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_bcache_entry e;
	size_t i;

	memset(&e, 0, sizeof(e));
	snprintf(e.key, sizeof(e.key), "%s", key);
	snprintf(e.name, sizeof(e.name), "%s.txt", key);
	snprintf(e.tag, sizeof(e.tag), "\"tag-%s\"", key);
	e.ctype = "text/plain";
	tr_buf_init(&e.body, 0);
	for (i = 0; i < n; i++)
		if (tr_buf_add(&e.body, key, 1, &err) < 0)
			break;
	return tr_bcache_put(c, &e);
}

static int
has(struct tr_bcache *c, const char *key)
{
	size_t i;

	/* Not through tr_bcache_get: looking must not change the order. */
	for (i = 0; i < c->n; i++)
		if (strcmp(c->e[i].key, key) == 0)
			return 1;
	return 0;
}

void
bcache_evicts_least_recently_used(void)
{
	struct tr_bcache c;

	tr_bcache_init(&c, 3, 1000);
	put(&c, "a", 10);
	put(&c, "b", 10);
	put(&c, "c", 10);
	CHECK(tr_bcache_get(&c, "a") != NULL);	/* order now b, c, a */
	put(&c, "d", 10);			/* b goes */
	CHECK(!has(&c, "b"));
	CHECK(has(&c, "a") && has(&c, "c") && has(&c, "d"));
	CHECK_INT(c.n, 3);
	CHECK_INT(c.bytes, 30);
	CHECK(tr_bcache_get(&c, "b") == NULL);
	CHECK(tr_bcache_get(&c, "c") != NULL);	/* order a, d, c */
	put(&c, "e", 10);			/* a goes */
	CHECK(!has(&c, "a"));
	CHECK(has(&c, "c") && has(&c, "d") && has(&c, "e"));
	tr_bcache_release(&c);
	CHECK_INT(c.n, 0);
	CHECK_INT(c.bytes, 0);
}

void
bcache_evicts_by_bytes(void)
{
	struct tr_bcache c;

	tr_bcache_init(&c, 16, 100);
	put(&c, "a", 40);
	put(&c, "b", 40);
	put(&c, "c", 40);			/* 120 > 100: a goes */
	CHECK(!has(&c, "a"));
	CHECK_INT(c.bytes, 80);
	CHECK(tr_bcache_get(&c, "b") != NULL);	/* order c, b */
	put(&c, "d", 50);			/* 130: c goes, 90 left */
	CHECK(!has(&c, "c"));
	CHECK(has(&c, "b") && has(&c, "d"));
	CHECK_INT(c.bytes, 90);
	put(&c, "e", 60);			/* 150: b, then 110: d */
	CHECK_INT(c.n, 1);
	CHECK(has(&c, "e"));
	CHECK_INT(c.bytes, 60);
	tr_bcache_release(&c);
}

void
bcache_keeps_an_oversized_entry_alone(void)
{
	struct tr_bcache c;
	const struct tr_bcache_entry *e;

	tr_bcache_init(&c, 4, 50);
	put(&c, "a", 10);
	e = put(&c, "big", 80);
	CHECK_INT(c.n, 1);
	CHECK_INT(c.bytes, 80);
	CHECK(e != NULL && e->body.len == 80 && e->body.data[79] == 'b');
	put(&c, "c", 10);			/* big goes */
	CHECK_INT(c.n, 1);
	CHECK(has(&c, "c"));
	tr_bcache_release(&c);
	/* Limits out of range are clamped. */
	tr_bcache_init(&c, 0, 10);
	CHECK_INT(c.max_entries, 1);
	tr_bcache_init(&c, 1000, 10);
	CHECK_INT(c.max_entries, TR_BCACHE_MAX_ENTRIES);
}

void
bcache_replaces_a_key(void)
{
	struct tr_bcache c;
	const struct tr_bcache_entry *e;

	tr_bcache_init(&c, 2, 1000);
	put(&c, "a", 10);
	put(&c, "b", 5);
	e = put(&c, "a", 20);			/* no eviction of b */
	CHECK_INT(c.n, 2);
	CHECK_INT(c.bytes, 25);
	CHECK(has(&c, "b"));
	CHECK(e != NULL && e->body.len == 20);
	e = tr_bcache_get(&c, "a");
	CHECK(e != NULL && e->body.len == 20);
	tr_bcache_release(&c);
}

void
bcache_alternating_gets_are_stable(void)
{
	struct tr_bcache c;
	const struct tr_bcache_entry *e;
	unsigned char want_a[300], want_b[7];
	int i;

	memset(want_a, 'a', sizeof(want_a));
	memset(want_b, 'b', sizeof(want_b));
	tr_bcache_init(&c, 16, 64UL << 20);
	put(&c, "a", sizeof(want_a));
	put(&c, "b", sizeof(want_b));
	for (i = 0; i < 20; i++) {
		const char *k = i % 2 ? "b" : "a";

		e = tr_bcache_get(&c, k);
		CHECK(e != NULL);
		if (e == NULL)
			break;
		CHECK_STR(e->key, k);
		CHECK_STR(e->ctype, "text/plain");
		CHECK_STR(e->tag, i % 2 ? "\"tag-b\"" : "\"tag-a\"");
		CHECK_STR(e->name, i % 2 ? "b.txt" : "a.txt");
		CHECK_INT(e->body.len, i % 2 ? sizeof(want_b) :
		    sizeof(want_a));
		CHECK(memcmp(e->body.data, i % 2 ? want_b : want_a,
		    e->body.len) == 0);
	}
	CHECK_INT(c.n, 2);
	tr_bcache_release(&c);
}
