/* list_sign.h - tests of minisign signatures and keys (test_sign.c). */
T(sign_key_id_is_printed_as_minisign_does)
T(sign_public_key_round_trip)
T(sign_rfc8032_vector_verifies_as_legacy_signature)
T(sign_file_verifies_and_refuses_changes)
T(sign_parse_refuses_malformed_files)
T(sign_export_comment_is_one_safe_line)
T(sign_key_file_round_trip_and_refusals)
T(sign_db_keys_rotate)
