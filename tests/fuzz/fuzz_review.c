/* fuzz_review.c - libFuzzer target for the server's review-body reader
 * (server/reqparse.c), built alone: it needs jansson and nothing of the
 * server or the database.  A parse that succeeds must give a known
 * target status and a non-empty reason. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "server/reqparse.c"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_review_req req;
	json_t *root = NULL;
	char msg[600];

	if (tr_srv__parse_review(data, size, &req, &root, msg,
	    sizeof(msg)) == 0) {
		if (req.to == NULL || req.reason == NULL ||
		    req.reason[0] == '\0' || (strcmp(req.to, "published") != 0 &&
		    strcmp(req.to, "rejected") != 0 &&
		    strcmp(req.to, "withdrawn") != 0 &&
		    strcmp(req.to, "retracted") != 0))
			abort();
	} else if (memchr(msg, '\0', sizeof(msg)) == NULL)
		abort();
	json_decref(root);
	return 0;
}
