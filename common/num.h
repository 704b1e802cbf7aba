/* num.h - strict number parsing: the whole token, finite, in range. */
#ifndef TR_COMMON_NUM_H
#define TR_COMMON_NUM_H

#include <stddef.h>

/* Parse tok (NUL-terminated) as a double in [min, max].  On success store
 * it in *out and return 0.  On failure return -1 and set *why to a static
 * string: "empty", "not a number", "not finite", "out of range". */
int	tr_parse_double(const char *tok, double min, double max, double *out,
	    const char **why);

/* Same for a token of len bytes that need not be NUL-terminated (at most
 * 63 bytes; longer is "too long"). */
int	tr_parse_double_n(const char *tok, size_t len, double min, double max,
	    double *out, const char **why);

/* Parse a decimal integer in [min, max]; same contract. */
int	tr_parse_long(const char *tok, long min, long max, long *out,
	    const char **why);

/* Nonzero if x is finite. */
int	tr_isfinite(double x);

#endif
