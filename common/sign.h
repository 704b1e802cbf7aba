/* sign.h - the registry's signing key (Ed25519, libsodium) and
 * signatures in minisign's format, so that 'minisign -Vm FILE -P KEY'
 * verifies an export with no transreg at hand (docs/trust.md).
 *
 * A public key is minisign's: base64 of "Ed", the 8-byte key id and the
 * 32-byte Ed25519 public key.  A signature file (.minisig) is four
 * lines: an untrusted comment; base64 of "ED", the key id and the
 * Ed25519 signature of the file's BLAKE2b-512 hash; the trusted comment;
 * base64 of the Ed25519 signature of the first signature's 64 bytes
 * followed by the trusted comment's text.  The secret key file is
 * minisign's unencrypted secret key format, so that minisign itself can
 * sign with it.  No state: every function works on what it is given. */
#ifndef TR_COMMON_SIGN_H
#define TR_COMMON_SIGN_H

#include <stddef.h>

#include "common/buf.h"
#include "common/err.h"

#define TR_SIGN_ID_BYTES	8
#define TR_SIGN_ID_HEX		17	/* 16 hex digits, as minisign prints
					 * them, + NUL */
#define TR_SIGN_PUB_B64		57	/* base64 of 42 bytes + NUL */
#define TR_SIGN_COMMENT_MAX	1024	/* a trusted comment, NUL included */
#define TR_SIGN_FILE_MAX	8192	/* a .minisig file */

/* A secret key: the key id and libsodium's 64-byte Ed25519 secret key
 * (seed and public key).  Wipe it with tr_sign_key_wipe. */
struct tr_sign_key {
	unsigned char	id[TR_SIGN_ID_BYTES];
	unsigned char	sk[64];
};

struct tr_sign_pub {
	unsigned char	id[TR_SIGN_ID_BYTES];
	unsigned char	pk[32];
};

/* A parsed .minisig file. */
struct tr_sign_sig {
	int		prehashed;		/* "ED" (1) or legacy "Ed" (0) */
	unsigned char	id[TR_SIGN_ID_BYTES];
	unsigned char	sig[64];
	char		trusted[TR_SIGN_COMMENT_MAX];
	unsigned char	global[64];
};

/* A new random key pair. */
int	tr_sign_keygen(struct tr_sign_key *k, struct tr_err *err);
void	tr_sign_key_wipe(struct tr_sign_key *k);
void	tr_sign_key_pub(const struct tr_sign_key *k, struct tr_sign_pub *p);

/* The key id as minisign prints it: the 8 bytes as a little-endian
 * 64-bit number, 16 upper-case hex digits. */
void	tr_sign_id_hex(const unsigned char id[TR_SIGN_ID_BYTES],
	    char hex[TR_SIGN_ID_HEX]);

/* The public key's base64 line, and back (TR_EPARSE naming what). */
void	tr_sign_pub_b64(const struct tr_sign_pub *p,
	    char b64[TR_SIGN_PUB_B64]);
int	tr_sign_pub_parse(const char *b64, struct tr_sign_pub *p,
	    struct tr_err *err);

/* Write k to path, mode 0600, as minisign's unencrypted secret key
 * file.  The file must not exist (O_EXCL): a key is never overwritten.
 * Read it back; a file others may read or write is refused. */
int	tr_sign_key_write(const char *path, const struct tr_sign_key *k,
	    struct tr_err *err);
int	tr_sign_key_read(const char *path, struct tr_sign_key *k,
	    struct tr_err *err);

/* Whether s can be a trusted comment: one line of printable ASCII,
 * shorter than TR_SIGN_COMMENT_MAX. */
int	tr_sign_comment_ok(const char *s);

/* The .minisig text of the n bytes at data, signed by k, with the
 * trusted comment given (tr_sign_comment_ok, else TR_EUSAGE) and an
 * untrusted comment naming the key.  out is initialised here. */
int	tr_sign_file(const struct tr_sign_key *k, const void *data, size_t n,
	    const char *trusted, struct tr_buf *out, struct tr_err *err);

/* Parse a .minisig file's text (TR_EPARSE with the line). */
int	tr_sign_parse(const void *text, size_t n, struct tr_sign_sig *s,
	    struct tr_err *err);

/* Check s against the n bytes at data and the public key p, as minisign
 * -V does: the key ids must agree, the file signature and the trusted
 * comment's signature must both verify.  0, or TR_EVERIFY saying which
 * part failed. */
int	tr_sign_verify(const struct tr_sign_sig *s, const struct tr_sign_pub *p,
	    const void *data, size_t n, struct tr_err *err);

/* The trusted comment of an export of slug@version in format fmt, the
 * file called name with SHA-256 sha256 (hex):
 * "transreg export product=SLUG version=N format=F file=NAME sha256=HEX".
 * TR_EUSAGE if a part holds a space, '=' or anything
 * tr_sign_comment_ok refuses. */
int	tr_sign_export_comment(const char *slug, int version,
	    const char *fmt, const char *name, const char *sha256,
	    char *buf, size_t len, struct tr_err *err);

/* The value of field key ("sha256") in a trusted comment of the form
 * above, copied into buf; 0, or TR_ENOTFOUND. */
int	tr_sign_comment_field(const char *comment, const char *key, char *buf,
	    size_t len);

#endif
