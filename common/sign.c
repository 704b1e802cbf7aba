/* sign.c - Ed25519 signatures in minisign's format, through libsodium
 * (sign.h).  Written from minisign's published format description. */
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sodium.h>

#include "common/sign.h"

_Static_assert(crypto_sign_SECRETKEYBYTES == 64, "Ed25519 secret key size");
_Static_assert(crypto_sign_PUBLICKEYBYTES == 32, "Ed25519 public key size");
_Static_assert(crypto_sign_BYTES == 64, "Ed25519 signature size");

/* minisign's secret key: "Ed", KDF "\0\0" (none: unencrypted), checksum
 * "B2", salt 32, opslimit 8, memlimit 8, key id 8, secret key 64,
 * checksum 32 (BLAKE2b-256 of "Ed", key id and secret key). */
#define SK_BYTES	(2 + 2 + 2 + 32 + 8 + 8 + 8 + 64 + 32)
#define SK_OFF_ID	(2 + 2 + 2 + 32 + 8 + 8)
#define SK_FILE_MAX	4096
#define PUB_BYTES	(2 + 8 + 32)
#define SIG_BYTES	(2 + 8 + 64)

static const char untrusted_prefix[] = "untrusted comment: ";
static const char trusted_prefix[] = "trusted comment: ";

int
tr_sign_keygen(struct tr_sign_key *k, struct tr_err *err)
{
	unsigned char pk[32];

	if (sodium_init() < 0)
		return tr_err_set(err, TR_ERROR, "cannot initialise libsodium");
	randombytes_buf(k->id, sizeof(k->id));
	if (crypto_sign_keypair(pk, k->sk) != 0)
		return tr_err_set(err, TR_ERROR, "cannot make a key pair");
	return 0;
}

void
tr_sign_key_wipe(struct tr_sign_key *k)
{
	sodium_memzero(k, sizeof(*k));
}

void
tr_sign_key_pub(const struct tr_sign_key *k, struct tr_sign_pub *p)
{
	memcpy(p->id, k->id, sizeof(p->id));
	crypto_sign_ed25519_sk_to_pk(p->pk, k->sk);
}

void
tr_sign_id_hex(const unsigned char id[TR_SIGN_ID_BYTES],
    char hex[TR_SIGN_ID_HEX])
{
	uint64_t v = 0;
	int i;

	for (i = TR_SIGN_ID_BYTES - 1; i >= 0; i--)
		v = v << 8 | id[i];
	snprintf(hex, TR_SIGN_ID_HEX, "%016llX", (unsigned long long)v);
}

void
tr_sign_pub_b64(const struct tr_sign_pub *p, char b64[TR_SIGN_PUB_B64])
{
	unsigned char raw[PUB_BYTES];

	memcpy(raw, "Ed", 2);
	memcpy(raw + 2, p->id, 8);
	memcpy(raw + 10, p->pk, 32);
	sodium_bin2base64(b64, TR_SIGN_PUB_B64, raw, sizeof(raw),
	    sodium_base64_VARIANT_ORIGINAL);
}

/* Decode one base64 line of exactly want bytes. */
static int
b64_exact(const char *s, size_t slen, unsigned char *out, size_t want)
{
	size_t got = 0;

	if (sodium_base642bin(out, want, s, slen, NULL, &got, NULL,
	    sodium_base64_VARIANT_ORIGINAL) != 0 || got != want)
		return -1;
	return 0;
}

int
tr_sign_pub_parse(const char *b64, struct tr_sign_pub *p, struct tr_err *err)
{
	unsigned char raw[PUB_BYTES];

	if (b64 == NULL || b64_exact(b64, strlen(b64), raw, sizeof(raw)) < 0 ||
	    memcmp(raw, "Ed", 2) != 0)
		return tr_err_set(err, TR_EPARSE, "not a minisign public key "
		    "(base64 of \"Ed\", an 8-byte key id and 32 bytes)");
	memcpy(p->id, raw + 2, 8);
	memcpy(p->pk, raw + 10, 32);
	return 0;
}

static void
sk_checksum(const unsigned char id[8], const unsigned char sk[64],
    unsigned char chk[32])
{
	crypto_generichash_state st;

	crypto_generichash_init(&st, NULL, 0, 32);
	crypto_generichash_update(&st, (const unsigned char *)"Ed", 2);
	crypto_generichash_update(&st, id, 8);
	crypto_generichash_update(&st, sk, 64);
	crypto_generichash_final(&st, chk, 32);
}

static int
write_all(int fd, const void *p, size_t n)
{
	const char *c = p;
	ssize_t w;

	while (n > 0) {
		if ((w = write(fd, c, n)) < 0) {
			if (errno == EINTR)
				continue;
			return -1;
		}
		c += w;
		n -= (size_t)w;
	}
	return 0;
}

int
tr_sign_key_write(const char *path, const struct tr_sign_key *k,
    struct tr_err *err)
{
	unsigned char raw[SK_BYTES];
	char b64[sodium_base64_ENCODED_LEN(SK_BYTES,
	    sodium_base64_VARIANT_ORIGINAL)], head[128], hex[TR_SIGN_ID_HEX];
	int fd, rc = 0;

	memset(raw, 0, sizeof(raw));
	memcpy(raw, "Ed", 2);			/* KDF: none, salt/limits 0 */
	memcpy(raw + 4, "B2", 2);
	memcpy(raw + SK_OFF_ID, k->id, 8);
	memcpy(raw + SK_OFF_ID + 8, k->sk, 64);
	sk_checksum(k->id, k->sk, raw + SK_OFF_ID + 8 + 64);
	sodium_bin2base64(b64, sizeof(b64), raw, sizeof(raw),
	    sodium_base64_VARIANT_ORIGINAL);
	tr_sign_id_hex(k->id, hex);
	snprintf(head, sizeof(head), "%stransreg registry secret key %s "
	    "(unencrypted: keep it private)\n", untrusted_prefix, hex);
	if ((fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC,
	    0600)) < 0) {
		rc = tr_err_sys(err, errno == EEXIST ? TR_EEXISTS : TR_EIO,
		    path, errno == EEXIST ? "exists; a key file is never "
		    "overwritten" : "cannot create the key file");
		goto done;
	}
	if (fchmod(fd, 0600) != 0 || write_all(fd, head, strlen(head)) < 0 ||
	    write_all(fd, b64, strlen(b64)) < 0 || write_all(fd, "\n", 1) < 0 ||
	    fsync(fd) != 0) {
		rc = tr_err_sys(err, TR_EIO, path, "cannot write the key file");
		close(fd);
		unlink(path);
		goto done;
	}
	if (close(fd) != 0) {
		rc = tr_err_sys(err, TR_EIO, path, "cannot write the key file");
		unlink(path);
	}
done:
	sodium_memzero(raw, sizeof(raw));
	sodium_memzero(b64, sizeof(b64));
	return rc;
}

int
tr_sign_key_read(const char *path, struct tr_sign_key *k, struct tr_err *err)
{
	unsigned char raw[SK_BYTES], chk[32], pk[32], sk2[64];
	char text[SK_FILE_MAX + 1], *line, *end;
	struct stat st;
	ssize_t n;
	size_t len = 0;
	int fd, rc = 0;

	if ((fd = open(path, O_RDONLY | O_CLOEXEC)) < 0)
		return tr_err_sys(err, errno == ENOENT ? TR_ENOTFOUND : TR_EIO,
		    path, "cannot open the key file");
	if (fstat(fd, &st) != 0) {
		close(fd);
		return tr_err_sys(err, TR_EIO, path, "cannot stat the key file");
	}
	if (!S_ISREG(st.st_mode) || (st.st_mode & 077) != 0) {
		close(fd);
		return tr_err_at(err, TR_EPERM, path, 0, 0, "a secret key file "
		    "must be a regular file only its owner may read (mode "
		    "0600); this one is %04o", (unsigned)(st.st_mode & 07777));
	}
	while (len < SK_FILE_MAX && (n = read(fd, text + len,
	    SK_FILE_MAX - len)) != 0) {
		if (n < 0) {
			if (errno == EINTR)
				continue;
			close(fd);
			return tr_err_sys(err, TR_EIO, path, "cannot read the "
			    "key file");
		}
		len += (size_t)n;
	}
	close(fd);
	text[len] = '\0';
	/* The second line is the key; the first a comment. */
	line = strchr(text, '\n');
	if (strncmp(text, untrusted_prefix, strlen(untrusted_prefix)) != 0 ||
	    line == NULL) {
		rc = tr_err_at(err, TR_EPARSE, path, 1, 0, "not a minisign "
		    "secret key file (no untrusted comment line)");
		goto done;
	}
	line++;
	if ((end = strchr(line, '\n')) == NULL)
		end = line + strlen(line);
	if (end > line && end[-1] == '\r')
		end--;
	if (b64_exact(line, (size_t)(end - line), raw, sizeof(raw)) < 0 ||
	    memcmp(raw, "Ed", 2) != 0 || memcmp(raw + 4, "B2", 2) != 0) {
		rc = tr_err_at(err, TR_EPARSE, path, 2, 0, "not a minisign "
		    "Ed25519 secret key");
		goto done;
	}
	if (raw[2] != 0 || raw[3] != 0) {
		rc = tr_err_at(err, TR_EPARSE, path, 2, 0, "the key is "
		    "encrypted with a password; transreg needs an "
		    "unencrypted key (its file's mode protects it)");
		goto done;
	}
	sk_checksum(raw + SK_OFF_ID, raw + SK_OFF_ID + 8, chk);
	if (sodium_memcmp(chk, raw + SK_OFF_ID + 8 + 64, 32) != 0) {
		rc = tr_err_at(err, TR_EVERIFY, path, 2, 0, "the key's "
		    "checksum does not match: the file is damaged");
		goto done;
	}
	memcpy(k->id, raw + SK_OFF_ID, 8);
	memcpy(k->sk, raw + SK_OFF_ID + 8, 64);
	/* The public half is stored in the secret key: check it. */
	crypto_sign_ed25519_sk_to_seed(chk, k->sk);
	if (crypto_sign_seed_keypair(pk, sk2, chk) != 0 ||
	    sodium_memcmp(pk, k->sk + 32, 32) != 0) {
		tr_sign_key_wipe(k);
		rc = tr_err_at(err, TR_EVERIFY, path, 2, 0, "the key's public "
		    "half does not belong to its secret half");
	}
done:
	sodium_memzero(raw, sizeof(raw));
	sodium_memzero(chk, sizeof(chk));
	sodium_memzero(sk2, sizeof(sk2));
	sodium_memzero(text, sizeof(text));
	return rc;
}

int
tr_sign_comment_ok(const char *s)
{
	size_t i;

	for (i = 0; s[i] != '\0'; i++)
		if ((unsigned char)s[i] < 0x20 || (unsigned char)s[i] > 0x7e)
			return 0;
	return i < TR_SIGN_COMMENT_MAX;
}

/* b64 of n bytes appended to out, and a newline. */
static int
add_b64(struct tr_buf *out, const unsigned char *p, size_t n,
    struct tr_err *err)
{
	char b64[sodium_base64_ENCODED_LEN(SIG_BYTES,
	    sodium_base64_VARIANT_ORIGINAL)];

	if (n > SIG_BYTES)
		return tr_err_set(err, TR_EUSAGE, "base64: too long");
	sodium_bin2base64(b64, sizeof(b64), p, n,
	    sodium_base64_VARIANT_ORIGINAL);
	if (tr_buf_puts(out, b64, err) < 0 || tr_buf_puts(out, "\n", err) < 0)
		return err->code;
	return 0;
}

int
tr_sign_file(const struct tr_sign_key *k, const void *data, size_t n,
    const char *trusted, struct tr_buf *out, struct tr_err *err)
{
	unsigned char hash[crypto_generichash_BYTES_MAX], raw[SIG_BYTES];
	unsigned char both[64 + TR_SIGN_COMMENT_MAX], global[64];
	char hex[TR_SIGN_ID_HEX];
	size_t tlen;

	tr_buf_init(out, TR_SIGN_FILE_MAX);
	if (!tr_sign_comment_ok(trusted))
		return tr_err_set(err, TR_EUSAGE, "a trusted comment must be "
		    "one line of printable ASCII, under %d bytes",
		    TR_SIGN_COMMENT_MAX);
	if (sodium_init() < 0)
		return tr_err_set(err, TR_ERROR, "cannot initialise libsodium");
	/* "ED": the signature of the file's BLAKE2b-512 hash. */
	crypto_generichash(hash, sizeof(hash), data ? data : (const void *)"",
	    n, NULL, 0);
	memcpy(raw, "ED", 2);
	memcpy(raw + 2, k->id, 8);
	crypto_sign_detached(raw + 10, NULL, hash, sizeof(hash), k->sk);
	/* The global signature: the file signature, then the comment. */
	tlen = strlen(trusted);
	memcpy(both, raw + 10, 64);
	memcpy(both + 64, trusted, tlen);
	crypto_sign_detached(global, NULL, both, 64 + tlen, k->sk);
	tr_sign_id_hex(k->id, hex);
	if (tr_buf_printf(out, err, "%ssignature from transreg registry key "
	    "%s\n", untrusted_prefix, hex) < 0 ||
	    add_b64(out, raw, sizeof(raw), err) < 0 ||
	    tr_buf_printf(out, err, "%s%s\n", trusted_prefix, trusted) < 0 ||
	    add_b64(out, global, sizeof(global), err) < 0) {
		tr_buf_release(out);
		return err->code;
	}
	return 0;
}

/* The next line of text[*pos..n) into line (NUL-terminated, no CR/LF);
 * -1 if there is none or it is longer than cap - 1. */
static int
next_line(const char *text, size_t n, size_t *pos, char *line, size_t cap)
{
	size_t i = *pos, len;

	if (i >= n)
		return -1;
	while (i < n && text[i] != '\n')
		i++;
	len = i - *pos;
	if (len > 0 && text[*pos + len - 1] == '\r')
		len--;
	if (len >= cap || memchr(text + *pos, '\0', len) != NULL)
		return -1;
	memcpy(line, text + *pos, len);
	line[len] = '\0';
	*pos = i < n ? i + 1 : i;
	return 0;
}

int
tr_sign_parse(const void *text, size_t n, struct tr_sign_sig *s,
    struct tr_err *err)
{
	const char *t = text;
	char line[TR_SIGN_COMMENT_MAX + 32];
	unsigned char raw[SIG_BYTES];
	size_t pos = 0, plen = strlen(trusted_prefix);

	memset(s, 0, sizeof(*s));
	if (n > TR_SIGN_FILE_MAX)
		return tr_err_set(err, TR_ETOOBIG, "a signature file is at most "
		    "%d bytes", TR_SIGN_FILE_MAX);
	if (next_line(t, n, &pos, line, sizeof(line)) < 0 ||
	    strncmp(line, untrusted_prefix, strlen(untrusted_prefix)) != 0)
		return tr_err_at(err, TR_EPARSE, "signature", 1, 0, "want "
		    "'%s...'", untrusted_prefix);
	if (next_line(t, n, &pos, line, sizeof(line)) < 0 ||
	    b64_exact(line, strlen(line), raw, sizeof(raw)) < 0 ||
	    (memcmp(raw, "ED", 2) != 0 && memcmp(raw, "Ed", 2) != 0))
		return tr_err_at(err, TR_EPARSE, "signature", 2, 0, "not a "
		    "minisign Ed25519 signature");
	s->prehashed = raw[1] == 'D';
	memcpy(s->id, raw + 2, 8);
	memcpy(s->sig, raw + 10, 64);
	if (next_line(t, n, &pos, line, sizeof(line)) < 0 ||
	    strncmp(line, trusted_prefix, plen) != 0 ||
	    !tr_sign_comment_ok(line + plen))
		return tr_err_at(err, TR_EPARSE, "signature", 3, 0, "want "
		    "'%s...', one line under %d bytes", trusted_prefix,
		    TR_SIGN_COMMENT_MAX);
	memcpy(s->trusted, line + plen, strlen(line + plen) + 1);
	if (next_line(t, n, &pos, line, sizeof(line)) < 0 ||
	    b64_exact(line, strlen(line), s->global, sizeof(s->global)) < 0)
		return tr_err_at(err, TR_EPARSE, "signature", 4, 0, "not the "
		    "64-byte signature of the trusted comment");
	return 0;
}

int
tr_sign_verify(const struct tr_sign_sig *s, const struct tr_sign_pub *p,
    const void *data, size_t n, struct tr_err *err)
{
	unsigned char hash[crypto_generichash_BYTES_MAX];
	unsigned char both[64 + TR_SIGN_COMMENT_MAX];
	char a[TR_SIGN_ID_HEX], b[TR_SIGN_ID_HEX];
	size_t tlen = strlen(s->trusted);
	int bad;

	if (sodium_init() < 0)
		return tr_err_set(err, TR_ERROR, "cannot initialise libsodium");
	if (memcmp(s->id, p->id, 8) != 0) {
		tr_sign_id_hex(s->id, a);
		tr_sign_id_hex(p->id, b);
		return tr_err_set(err, TR_EVERIFY, "signed by key %s, not by "
		    "key %s", a, b);
	}
	if (data == NULL)
		data = "";
	if (s->prehashed) {
		crypto_generichash(hash, sizeof(hash), data, n, NULL, 0);
		bad = crypto_sign_verify_detached(s->sig, hash, sizeof(hash),
		    p->pk);
	} else
		bad = crypto_sign_verify_detached(s->sig, data, n, p->pk);
	if (bad)
		return tr_err_set(err, TR_EVERIFY, "the signature does not "
		    "match the file: it was changed after signing, or signed "
		    "by another key");
	if (tlen >= TR_SIGN_COMMENT_MAX)
		return tr_err_set(err, TR_EVERIFY, "trusted comment too long");
	memcpy(both, s->sig, 64);
	memcpy(both + 64, s->trusted, tlen);
	if (crypto_sign_verify_detached(s->global, both, 64 + tlen, p->pk))
		return tr_err_set(err, TR_EVERIFY, "the trusted comment's "
		    "signature does not verify: the comment was changed");
	return 0;
}

/* A value fit for "key=value" in a trusted comment. */
static int
plain_value(const char *s)
{
	size_t i;

	if (s == NULL || *s == '\0')
		return 0;
	for (i = 0; s[i] != '\0'; i++)
		if ((unsigned char)s[i] <= 0x20 || (unsigned char)s[i] > 0x7e ||
		    s[i] == '=')
			return 0;
	return 1;
}

int
tr_sign_export_comment(const char *slug, int version, const char *fmt,
    const char *name, const char *sha256, char *buf, size_t len,
    struct tr_err *err)
{
	int n;

	if (!plain_value(slug) || !plain_value(fmt) || !plain_value(name) ||
	    !plain_value(sha256) || version < 1)
		return tr_err_set(err, TR_EUSAGE, "a signed export's product, "
		    "format, file name and hash must be printable ASCII "
		    "without spaces or '='");
	n = snprintf(buf, len, "transreg export product=%s version=%d "
	    "format=%s file=%s sha256=%s", slug, version, fmt, name, sha256);
	if (n < 0 || (size_t)n >= len || (size_t)n >= TR_SIGN_COMMENT_MAX)
		return tr_err_set(err, TR_ETOOBIG, "trusted comment too long");
	return 0;
}

int
tr_sign_comment_field(const char *comment, const char *key, char *buf,
    size_t len)
{
	size_t klen = strlen(key), n;
	const char *p = comment, *e;

	while ((p = strstr(p, key)) != NULL) {
		if ((p == comment || p[-1] == ' ') && p[klen] == '=') {
			p += klen + 1;
			e = strchr(p, ' ');
			n = e ? (size_t)(e - p) : strlen(p);
			if (n >= len)
				return TR_ETOOBIG;
			memcpy(buf, p, n);
			buf[n] = '\0';
			return 0;
		}
		p += klen;
	}
	return TR_ENOTFOUND;
}
