/* list_ttree.h - tests of the bsdf-ttree export (test_ttree.c). */
T(ttree_example)
T(ttree_declared)
T(ttree_anisotropic)
T(ttree_steep)
T(ttree_memo_same_bits)
