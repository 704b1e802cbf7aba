T(manifest_reads_example)
T(manifest_hash_is_stable)
T(manifest_names_fields)
