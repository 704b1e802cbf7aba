/* fuzz_detect.c - libFuzzer target for the data-file guesser behind
 * 'transreg manifest init' (ingest/detect.c), which runs the PAB-Opto
 * reader on what looks like one, and for the one sanitizer and text
 * check (common/textw.h): whatever comes in, the sanitized line passes
 * the strictest check. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/textw.h"
#include "ingest/ingest.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_ingest_guess g;
	char *s, out[512];

	(void)tr_ingest_detect("fuzz", data, size, &g);
	if ((s = malloc(size + 1)) == NULL)
		return 0;
	memcpy(s, data, size);
	s[size] = '\0';
	(void)tr_text_check(s, size, 0, out, sizeof(out));
	(void)tr_text_check(s, size, TR_TEXT_MULTILINE, NULL, 0);
	tr_text_line_str(out, sizeof(out), s);
	if (tr_text_check(out, strlen(out), 0, NULL, 0) != -1)
		abort();
	free(s);
	return 0;
}
