/* list_bsdfdoc.h - real BSDF XML files through the store and back out
 * (test_bsdfdoc.c). */
T(bsdfdoc_sa1)
T(bsdfdoc_ec60)
T(bsdfdoc_blinds30)
T(bsdfdoc_tensortree3)
T(bsdfdoc_tree)
T(bsdfdoc_summary_of_data)
