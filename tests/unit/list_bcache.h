/* list_bcache.h - tests of the bounded LRU cache (test_bcache.c). */
T(bcache_evicts_least_recently_used)
T(bcache_evicts_by_bytes)
T(bcache_keeps_an_oversized_entry_alone)
T(bcache_replaces_a_key)
T(bcache_alternating_gets_are_stable)
