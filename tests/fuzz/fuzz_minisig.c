/* fuzz_minisig.c - libFuzzer target for the .minisig reader
 * (common/sign.c): any input parses or fails with a message; what
 * parses has a one-line trusted comment, and checking it against a
 * fixed key and file never crashes (and, for random input, fails). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/sign.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_sign_sig s;
	struct tr_sign_pub p;

	if (tr_sign_parse(data, size, &s, &err) == 0) {
		if (!tr_sign_comment_ok(s.trusted))
			abort();
		memset(&p, 0, sizeof(p));
		memcpy(p.id, s.id, sizeof(p.id));
		p.pk[0] = 1;
		/* No input can be a good signature by this made-up key. */
		if (tr_sign_verify(&s, &p, "x", 1, &err) == 0)
			abort();
	} else if (err.msg[0] == '\0')
		abort();
	return 0;
}
