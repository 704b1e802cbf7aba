/* num.c - strict number parsing (after tmux compat/strtonum.c).
 *
 * strtod alone is too lenient for measurement files: it skips leading
 * blanks and takes "inf", "nan" and hexadecimal floats.  Only plain
 * decimal notation is accepted here. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "common/num.h"

int
tr_isfinite(double x)
{
	return isfinite(x);
}

/* Does s (after an optional sign) spell inf, infinity or nan? */
static int
spells_nonfinite(const char *s)
{
	if (*s == '+' || *s == '-')
		s++;
	return strcasecmp(s, "inf") == 0 || strcasecmp(s, "infinity") == 0 ||
	    strncasecmp(s, "nan", 3) == 0;
}

int
tr_parse_double(const char *tok, double min, double max, double *out,
    const char **why)
{
	const char *p;
	char *end;
	double v;
	int digits = 0;

	if (tok == NULL || *tok == '\0') {
		*why = "empty";
		return -1;
	}
	for (p = tok; *p != '\0'; p++) {
		if (*p >= '0' && *p <= '9')
			digits++;
		else if (!(*p == '+' || *p == '-' || *p == '.' || *p == 'e' ||
		    *p == 'E')) {
			*why = spells_nonfinite(tok) ? "not finite" :
			    "not a number";
			return -1;
		}
	}
	if (digits == 0) {
		*why = "not a number";
		return -1;
	}
	errno = 0;
	v = strtod(tok, &end);
	if (end == tok || *end != '\0') {
		*why = "not a number";
		return -1;
	}
	if (!isfinite(v) || (errno == ERANGE && fabs(v) > 1.0)) {
		*why = "not finite";
		return -1;
	}
	if (v < min || v > max) {
		*why = "out of range";
		return -1;
	}
	*out = v;
	return 0;
}

int
tr_parse_double_n(const char *tok, size_t len, double min, double max,
    double *out, const char **why)
{
	char buf[64];

	if (len >= sizeof(buf)) {
		*why = "too long";
		return -1;
	}
	memcpy(buf, tok, len);
	buf[len] = '\0';
	return tr_parse_double(buf, min, max, out, why);
}

int
tr_parse_long(const char *tok, long min, long max, long *out,
    const char **why)
{
	const char *p = tok;
	char *end;
	long v;

	if (tok == NULL || *tok == '\0') {
		*why = "empty";
		return -1;
	}
	if (*p == '-' || *p == '+')
		p++;
	if (*p < '0' || *p > '9') {
		*why = "not an integer";
		return -1;
	}
	errno = 0;
	v = strtol(tok, &end, 10);
	if (*end != '\0') {
		*why = "not an integer";
		return -1;
	}
	if (errno == ERANGE || v < min || v > max) {
		*why = "out of range";
		return -1;
	}
	*out = v;
	return 0;
}
