/* test_sign.c - minisign signatures and keys (common/sign.h) and the
 * registry's key list (db/keys.h).  The numbers come from outside: RFC
 * 8032's first Ed25519 test vector, RFC 7693's BLAKE2b-512 of "abc",
 * key ids worked out by hand; that the real minisign agrees is checked
 * by tests/cli/t_sign.sh.  Also the store of mirrored exports
 * (db/mirror.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sodium.h>

#include "common/sign.h"
#include "db/keys.h"
#include "db/mirror.h"
#include "tests/unit/test.h"
#include "tests/unit/testdb.h"

static void
unhex(const char *hex, unsigned char *out, size_t n)
{
	size_t got = 0;

	if (sodium_hex2bin(out, n, hex, strlen(hex), NULL, &got, NULL) != 0 ||
	    got != n)
		test_fail(__FILE__, __LINE__, "bad hex in the test: %s", hex);
}

/* RFC 8032, 7.1, TEST 1: secret seed, public key, the signature of the
 * empty message. */
static const char rfc_seed[] =
    "9d61b19deffd5a60ba844af492ec2cc44449c5697b326919703bac031cae7f60";
static const char rfc_pk[] =
    "d75a980182b10ab7d54bfed3c964073a0ee172f3daa62325af021a68f707511a";
static const char rfc_sig[] =
    "e5564300c360ac729086e2cc806e828a84877f1eb8e5d974d873e065224901555fb882"
    "1590a33bacc61e39701cf9b46bd25bf5f0595bbe24655141438e7a100b";
/* RFC 7693, appendix A: BLAKE2b-512("abc"). */
static const char blake_abc[] =
    "ba80a53f981c4d0d6a2797b69f12f6e94c212f14685ac4b74b12bb6fdbffa2d17d87c5"
    "392aab792dc252d5de4533cc9518d38aa8dbf1925ab92386edd4009923";

static void
rfc_key(struct tr_sign_key *k)
{
	unsigned char seed[32], pk[32];
	int i;

	unhex(rfc_seed, seed, 32);
	CHECK_INT(crypto_sign_seed_keypair(pk, k->sk, seed), 0);
	for (i = 0; i < 8; i++)
		k->id[i] = (unsigned char)(i + 1);
}

void
sign_key_id_is_printed_as_minisign_does(void)
{
	unsigned char id[8] = { 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
	    0x08 };
	unsigned char id2[8] = { 0xd8, 0xe1, 0x64, 0xcd, 0x58, 0x4d, 0xf5,
	    0xb2 };
	char hex[TR_SIGN_ID_HEX];

	/* The bytes as a little-endian number, upper-case. */
	tr_sign_id_hex(id, hex);
	CHECK_STR(hex, "0807060504030201");
	tr_sign_id_hex(id2, hex);
	CHECK_STR(hex, "B2F54D58CD64E1D8");
}

void
sign_public_key_round_trip(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_sign_key k;
	struct tr_sign_pub p, q;
	unsigned char pk[32];
	char b64[TR_SIGN_PUB_B64];

	rfc_key(&k);
	tr_sign_key_pub(&k, &p);
	unhex(rfc_pk, pk, 32);
	CHECK(memcmp(p.pk, pk, 32) == 0);
	tr_sign_pub_b64(&p, b64);
	CHECK_INT(strlen(b64), 56);
	/* base64 of "Ed" and 0x01: "RWQB". */
	CHECK(strncmp(b64, "RWQB", 4) == 0);
	CHECK_INT(tr_sign_pub_parse(b64, &q, &err), 0);
	CHECK(memcmp(&p, &q, sizeof(p)) == 0);
	b64[1] = 'X';			/* "RX..": not "Ed" */
	CHECK_INT(tr_sign_pub_parse(b64, &q, &err), TR_EPARSE);
	CHECK_INT(tr_sign_pub_parse("RWQB", &q, &err), TR_EPARSE);
	CHECK_INT(tr_sign_pub_parse("not base64!", &q, &err), TR_EPARSE);
	tr_sign_key_wipe(&k);
}

/* A .minisig of the legacy kind ("Ed": the message itself signed) made
 * of RFC 8032's signature of the empty message. */
void
sign_rfc8032_vector_verifies_as_legacy_signature(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_sign_key k;
	struct tr_sign_pub p;
	struct tr_sign_sig s;
	unsigned char raw[74], both[64 + 16], global[64];
	char b1[sodium_base64_ENCODED_LEN(74, sodium_base64_VARIANT_ORIGINAL)];
	char b2[sodium_base64_ENCODED_LEN(64, sodium_base64_VARIANT_ORIGINAL)];
	char text[512];
	static const char comment[] = "rfc8032 test 1";

	rfc_key(&k);
	tr_sign_key_pub(&k, &p);
	memcpy(raw, "Ed", 2);
	memcpy(raw + 2, k.id, 8);
	unhex(rfc_sig, raw + 10, 64);
	memcpy(both, raw + 10, 64);
	memcpy(both + 64, comment, strlen(comment));
	crypto_sign_detached(global, NULL, both, 64 + strlen(comment), k.sk);
	sodium_bin2base64(b1, sizeof(b1), raw, sizeof(raw),
	    sodium_base64_VARIANT_ORIGINAL);
	sodium_bin2base64(b2, sizeof(b2), global, sizeof(global),
	    sodium_base64_VARIANT_ORIGINAL);
	snprintf(text, sizeof(text), "untrusted comment: x\r\n%s\r\n"
	    "trusted comment: %s\r\n%s\r\n", b1, comment, b2);
	CHECK_INT(tr_sign_parse(text, strlen(text), &s, &err), 0);
	CHECK_INT(s.prehashed, 0);
	CHECK_STR(s.trusted, comment);
	CHECK_INT(tr_sign_verify(&s, &p, "", 0, &err), 0);
	CHECK_INT(tr_sign_verify(&s, &p, "x", 1, &err), TR_EVERIFY);
	CHECK_CONTAINS(err.msg, "does not match the file");
	tr_sign_key_wipe(&k);
}

void
sign_file_verifies_and_refuses_changes(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_sign_key k, other;
	struct tr_sign_pub p, po;
	struct tr_sign_sig s, s2;
	struct tr_buf b;
	unsigned char digest[64], pk[32];
	char *t;

	rfc_key(&k);
	tr_sign_key_pub(&k, &p);
	CHECK_INT(tr_sign_file(&k, "abc", 3, "product=x version=1", &b, &err),
	    0);
	CHECK(b.data != NULL);
	if (b.data == NULL)
		return;
	CHECK_INT(tr_sign_parse(b.data, b.len, &s, &err), 0);
	CHECK_INT(s.prehashed, 1);
	CHECK(memcmp(s.id, k.id, 8) == 0);
	CHECK_STR(s.trusted, "product=x version=1");
	/* The file signature is Ed25519 over BLAKE2b-512 of the file. */
	unhex(blake_abc, digest, 64);
	unhex(rfc_pk, pk, 32);
	CHECK_INT(crypto_sign_verify_detached(s.sig, digest, 64, pk), 0);
	CHECK_INT(tr_sign_verify(&s, &p, "abc", 3, &err), 0);
	CHECK_INT(tr_sign_verify(&s, &p, "abd", 3, &err), TR_EVERIFY);
	CHECK_INT(tr_sign_verify(&s, &p, "ab", 2, &err), TR_EVERIFY);
	/* An edited trusted comment. */
	s2 = s;
	s2.trusted[8] = 'y';
	CHECK_INT(tr_sign_verify(&s2, &p, "abc", 3, &err), TR_EVERIFY);
	CHECK_CONTAINS(err.msg, "trusted comment");
	/* Another key, and another key with the same id. */
	CHECK_INT(tr_sign_keygen(&other, &err), 0);
	tr_sign_key_pub(&other, &po);
	CHECK_INT(tr_sign_verify(&s, &po, "abc", 3, &err), TR_EVERIFY);
	CHECK_CONTAINS(err.msg, "signed by key 0807060504030201");
	memcpy(po.id, k.id, 8);
	CHECK_INT(tr_sign_verify(&s, &po, "abc", 3, &err), TR_EVERIFY);
	/* Deterministic: the same text again. */
	{
		struct tr_buf b2;

		CHECK_INT(tr_sign_file(&k, "abc", 3, "product=x version=1",
		    &b2, &err), 0);
		CHECK(b2.len == b.len && memcmp(b2.data, b.data, b.len) == 0);
		tr_buf_release(&b2);
	}
	/* Two lines in a trusted comment are refused. */
	tr_buf_release(&b);
	CHECK_INT(tr_sign_file(&k, "abc", 3, "one\ntwo", &b, &err),
	    TR_EUSAGE);
	CHECK(b.data == NULL);
	/* A flipped bit in the encoded signature. */
	CHECK_INT(tr_sign_file(&k, "abc", 3, "c", &b, &err), 0);
	if ((t = strchr((char *)b.data, '\n')) != NULL) {
		t[20] = t[20] == 'A' ? 'B' : 'A';
		CHECK_INT(tr_sign_parse(b.data, b.len, &s, &err), 0);
		CHECK_INT(tr_sign_verify(&s, &p, "abc", 3, &err), TR_EVERIFY);
	}
	tr_buf_release(&b);
	tr_sign_key_wipe(&k);
	tr_sign_key_wipe(&other);
}

void
sign_parse_refuses_malformed_files(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_sign_key k;
	struct tr_sign_sig s;
	struct tr_buf b;
	char text[TR_SIGN_FILE_MAX + 64], *l2, *l3, *l4;
	size_t n;

	rfc_key(&k);
	CHECK_INT(tr_sign_file(&k, "abc", 3, "c", &b, &err), 0);
	if (b.data == NULL || b.len >= sizeof(text))
		return;
	memcpy(text, b.data, b.len);
	n = b.len;
	tr_buf_release(&b);
	l2 = strchr(text, '\n') + 1;
	l3 = strchr(l2, '\n') + 1;
	l4 = strchr(l3, '\n') + 1;
	/* Each line cut off, in turn. */
	CHECK_INT(tr_sign_parse(text, (size_t)(l2 - text), &s, &err),
	    TR_EPARSE);
	CHECK_INT(tr_sign_parse(text, (size_t)(l3 - text), &s, &err),
	    TR_EPARSE);
	CHECK_STR(err.where, "signature:3");
	CHECK_INT(tr_sign_parse(text, (size_t)(l4 - text), &s, &err),
	    TR_EPARSE);
	CHECK_STR(err.where, "signature:4");
	CHECK_INT(tr_sign_parse(text, 0, &s, &err), TR_EPARSE);
	CHECK_STR(err.where, "signature:1");
	/* Another first line. */
	text[0] = 'U';
	CHECK_INT(tr_sign_parse(text, n, &s, &err), TR_EPARSE);
	text[0] = 'u';
	/* Another algorithm: base64 "RU" is "E"+...; "SU" is not. */
	l2[0] = 'S';
	CHECK_INT(tr_sign_parse(text, n, &s, &err), TR_EPARSE);
	CHECK_STR(err.where, "signature:2");
	l2[0] = 'R';
	CHECK_INT(tr_sign_parse(text, n, &s, &err), 0);
	/* A NUL inside a line. */
	l3[5] = '\0';
	CHECK_INT(tr_sign_parse(text, n, &s, &err), TR_EPARSE);
	l3[5] = 'e';
	/* A trusted comment with a control character. */
	l3[17] = '\t';
	CHECK_INT(tr_sign_parse(text, n, &s, &err), TR_EPARSE);
	/* Too big. */
	memset(text, 'a', sizeof(text));
	CHECK_INT(tr_sign_parse(text, TR_SIGN_FILE_MAX + 1, &s, &err),
	    TR_ETOOBIG);
	tr_sign_key_wipe(&k);
}

void
sign_export_comment_is_one_safe_line(void)
{
	struct tr_err err = TR_ERR_INIT;
	char c[TR_SIGN_COMMENT_MAX], v[80];

	CHECK_INT(tr_sign_export_comment("lumen-70", 3, "json",
	    "lumen-70-v3.json", "ab12", c, sizeof(c), &err), 0);
	CHECK_STR(c, "transreg export product=lumen-70 version=3 format=json "
	    "file=lumen-70-v3.json sha256=ab12");
	CHECK_INT(tr_sign_comment_field(c, "sha256", v, sizeof(v)), 0);
	CHECK_STR(v, "ab12");
	CHECK_INT(tr_sign_comment_field(c, "version", v, sizeof(v)), 0);
	CHECK_STR(v, "3");
	CHECK_INT(tr_sign_comment_field(c, "product", v, sizeof(v)), 0);
	CHECK_STR(v, "lumen-70");
	CHECK_INT(tr_sign_comment_field(c, "ha256", v, sizeof(v)),
	    TR_ENOTFOUND);
	CHECK_INT(tr_sign_export_comment("a b", 1, "json", "f", "ab", c,
	    sizeof(c), &err), TR_EUSAGE);
	CHECK_INT(tr_sign_export_comment("a\nsha256=00", 1, "json", "f", "ab",
	    c, sizeof(c), &err), TR_EUSAGE);
	CHECK_INT(tr_sign_export_comment("a", 1, "json", "f=g", "ab", c,
	    sizeof(c), &err), TR_EUSAGE);
	CHECK_INT(tr_sign_export_comment("a", 1, "json", "f\xc3\xa9", "ab", c,
	    sizeof(c), &err), TR_EUSAGE);
	CHECK_INT(tr_sign_export_comment("a", 0, "json", "f", "ab", c,
	    sizeof(c), &err), TR_EUSAGE);
	CHECK_INT(tr_sign_comment_ok("tab\there"), 0);
	CHECK_INT(tr_sign_comment_ok("plain text, fine"), 1);
}

void
sign_key_file_round_trip_and_refusals(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_sign_key k, r;
	struct stat st;
	char path[128], line[512];
	FILE *fp;
	size_t n;

	snprintf(path, sizeof(path), "/tmp/tr-test-key-%ld.key", (long)getpid());
	unlink(path);
	CHECK_INT(tr_sign_keygen(&k, &err), 0);
	CHECK_INT(tr_sign_key_write(path, &k, &err), 0);
	CHECK_INT(stat(path, &st), 0);
	CHECK_INT(st.st_mode & 0777, 0600);
	CHECK_INT(tr_sign_key_read(path, &r, &err), 0);
	CHECK(memcmp(&k, &r, sizeof(k)) == 0);
	/* Never overwritten. */
	CHECK_INT(tr_sign_key_write(path, &k, &err), TR_EEXISTS);
	/* Readable by others: refused. */
	chmod(path, 0640);
	CHECK_INT(tr_sign_key_read(path, &r, &err), TR_EPERM);
	CHECK_CONTAINS(err.msg, "0640");
	chmod(path, 0600);
	/* One character of the key changed: the checksum says so. */
	if ((fp = fopen(path, "r+")) != NULL) {
		if (fgets(line, sizeof(line), fp) != NULL) {
			n = strlen(line);
			fseek(fp, (long)(n + 100), SEEK_SET);
			fputc('A', fp);
			fseek(fp, (long)(n + 101), SEEK_SET);
			fputc('B', fp);
		}
		fclose(fp);
	}
	CHECK(tr_sign_key_read(path, &r, &err) < 0);
	unlink(path);
	CHECK_INT(tr_sign_key_read(path, &r, &err), TR_ENOTFOUND);
	tr_sign_key_wipe(&k);
	tr_sign_key_wipe(&r);
}

void
sign_db_keys_rotate(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = testdb_open("sign");
	struct tr_sign_key k1, k2;
	struct tr_sign_pub p1, p2;
	struct tr_db_key cur, *list = NULL;
	char id1[TR_SIGN_ID_HEX], id2[TR_SIGN_ID_HEX];
	size_t n = 0;

	if (db == NULL)
		return;
	CHECK_INT(tr_db_migrate(db, NULL, &err), 0);
	CHECK_INT(tr_db_key_current(db, &cur, &err), TR_ENOTFOUND);
	CHECK_INT(tr_sign_keygen(&k1, &err), 0);
	CHECK_INT(tr_sign_keygen(&k2, &err), 0);
	tr_sign_key_pub(&k1, &p1);
	tr_sign_key_pub(&k2, &p2);
	tr_sign_id_hex(p1.id, id1);
	tr_sign_id_hex(p2.id, id2);
	CHECK_INT(tr_db_key_add(db, &p1, 1, "test", &err), TR_ENOTFOUND);
	CHECK_INT(tr_db_key_add(db, &p1, 0, "test", &err), 0);
	CHECK_INT(tr_db_key_add(db, &p2, 0, "test", &err), TR_EEXISTS);
	CHECK_INT(tr_db_key_current(db, &cur, &err), 0);
	CHECK_STR(cur.key_id, id1);
	CHECK_STR(cur.valid_until, "");
	CHECK_INT(tr_db_key_add(db, &p2, 1, "test", &err), 0);
	CHECK_INT(tr_db_key_current(db, &cur, &err), 0);
	CHECK_STR(cur.key_id, id2);
	CHECK_INT(tr_db_key_find(db, id1, &cur, &err), 0);
	CHECK(cur.valid_until[0] != '\0');
	CHECK_INT(tr_db_key_find(db, "0000000000000000", &cur, &err),
	    TR_ENOTFOUND);
	CHECK_INT(tr_db_key_list(db, &list, &n, &err), 0);
	CHECK_INT(n, 2);
	if (n == 2) {
		CHECK_STR(list[0].key_id, id1);
		CHECK_STR(list[1].key_id, id2);
		CHECK_STR(list[0].valid_until, list[1].valid_from);
		CHECK_STR(list[1].valid_until, "");
	}
	free(list);
	/* The same public key twice is refused, and changes nothing. */
	CHECK(tr_db_key_add(db, &p1, 1, "test", &err) < 0);
	CHECK_INT(tr_db_key_current(db, &cur, &err), 0);
	CHECK_STR(cur.key_id, id2);
	tr_sign_key_wipe(&k1);
	tr_sign_key_wipe(&k2);
	testdb_drop(db);
}

void
sign_db_mirror_store_and_find(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_db *db = testdb_open("mirror");
	struct tr_sign_key k;
	struct tr_sign_pub p;
	struct tr_db_mirror_rec rec;
	struct tr_db_mirror_file f;
	struct tr_db_key *keys = NULL, key;
	static const unsigned char body[] = { 'a', 0, 'b', 0xff, '\n' };
	char id[TR_SIGN_ID_HEX], origin[64];
	size_t n = 0;
	int have = -1;

	if (db == NULL)
		return;
	CHECK_INT(tr_db_migrate(db, NULL, &err), 0);
	CHECK_INT(tr_sign_keygen(&k, &err), 0);
	tr_sign_key_pub(&k, &p);
	tr_sign_id_hex(p.id, id);
	memset(&rec, 0, sizeof(rec));
	rec.product = "far-panel";
	rec.version = 2;
	rec.format = "json";
	rec.file_name = "far-panel-v2.json";
	rec.media_type = "application/json";
	rec.body = body;
	rec.len = sizeof(body);
	rec.sha256 = "00ff";
	rec.signature = "untrusted comment: x\n";
	rec.key_id = id;
	CHECK_INT(tr_db_mirror_have(db, "http://o", "far-panel", 2, "json",
	    &have, &err), 0);
	CHECK_INT(have, 0);
	CHECK_INT(tr_db_mirror_store(db, "http://o", &p, 1, &rec, 1, &err), 0);
	CHECK_INT(tr_db_mirror_have(db, "http://o", "far-panel", 2, "json",
	    &have, &err), 0);
	CHECK_INT(have, 1);
	CHECK_INT(tr_db_mirror_have(db, "http://o", "far-panel", 1, "json",
	    &have, &err), 0);
	CHECK_INT(have, 0);
	/* Stored again: kept as it was, nothing twice. */
	CHECK_INT(tr_db_mirror_store(db, "http://o", &p, 1, &rec, 1, &err), 0);
	/* By product, version and format, and by hash: the bytes as given,
	 * NUL and 0xff included. */
	CHECK_INT(tr_db_mirror_get(db, "far-panel", 2, "json", NULL, &f, &err),
	    0);
	CHECK_INT(f.body.len, sizeof(body));
	CHECK(f.body.data != NULL && memcmp(f.body.data, body,
	    sizeof(body)) == 0);
	CHECK_STR(f.origin, "http://o");
	CHECK_STR(f.signature, "untrusted comment: x\n");
	tr_db_mirror_file_release(&f);
	CHECK_INT(tr_db_mirror_get(db, NULL, 0, NULL, "00ff", &f, &err), 0);
	CHECK_STR(f.product, "far-panel");
	CHECK_INT(f.version, 2);
	tr_db_mirror_file_release(&f);
	CHECK_INT(tr_db_mirror_get(db, "far-panel", 2, "xml", NULL, &f, &err),
	    TR_ENOTFOUND);
	/* The key, trusted for that origin. */
	CHECK_INT(tr_db_mirror_keys(db, "http://o", &keys, &n, &err), 0);
	CHECK_INT(n, 1);
	if (n == 1)
		CHECK_STR(keys[0].key_id, id);
	free(keys);
	CHECK_INT(tr_db_mirror_keys(db, "http://other", &keys, &n, &err), 0);
	CHECK_INT(n, 0);
	free(keys);
	CHECK_INT(tr_db_mirror_key_find(db, id, &key, origin, sizeof(origin),
	    &err), 0);
	CHECK_STR(origin, "http://o");
	CHECK_INT(tr_db_mirror_key_find(db, "0000000000000000", &key, origin,
	    sizeof(origin), &err), TR_ENOTFOUND);
	tr_sign_key_wipe(&k);
	testdb_drop(db);
}
