/* list_bsdfxml_export.h - tests of the bsdf-xml writer and its spherical
 * triangulation (test_bsdfxml_export.c). */
T(bxe_sphtri_basic)
T(bxe_lambertian)
T(bxe_lambertian_sphere)
T(bxe_lobe)
T(bxe_single_plane)
T(bxe_aniso)
T(bxe_peak)
T(bxe_both_sides)
T(bxe_reflection_filled)
T(bxe_deterministic)
T(bxe_no_btdf)
T(bxe_roundtrip)
