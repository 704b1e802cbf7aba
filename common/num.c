/* num.c - strict number parsing (after tmux compat/strtonum.c).
 *
 * strtod alone is too lenient for measurement files: it skips leading
 * blanks and takes "inf", "nan" and hexadecimal floats.  Only plain
 * decimal notation is accepted here. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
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

/* The value of a plain decimal tok in *out when it is exactly what strtod
 * gives, cheaply: [+-] digits [. digits] [(e|E) [+-] digits], the whole
 * token, with at most 19 significant digits making an integer w <= 2^53
 * and a power of ten 10^e, |e| <= 22.  Both are then exact doubles, so
 * w * 10^e (or w / 10^-e) rounded once is the correctly rounded value of
 * the decimal, which is strtod's (Clinger's fast path).  Returns 0, or -1
 * when tok is anything else (then strtod decides, and any error is its
 * and the checks' below). */
static int
fast_decimal(const char *s, double *out)
{
	static const double p10[] = {
		1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
		1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21,
		1e22
	};
	uint64_t w = 0;
	long e10 = 0, x;
	int neg = 0, eneg, nd = 0, any = 0;
	double v;

	if (*s == '+' || *s == '-')
		neg = *s++ == '-';
	for (; *s >= '0' && *s <= '9'; s++) {
		any = 1;
		if (w == 0 && *s == '0')
			continue;	/* a leading zero */
		if (++nd > 19)
			return -1;
		w = w * 10 + (uint64_t)(*s - '0');
	}
	if (*s == '.')
		for (s++; *s >= '0' && *s <= '9'; s++) {
			any = 1;
			e10--;
			if (w == 0 && *s == '0')
				continue;
			if (++nd > 19)
				return -1;
			w = w * 10 + (uint64_t)(*s - '0');
		}
	if (!any)
		return -1;
	if (*s == 'e' || *s == 'E') {
		s++;
		eneg = 0;
		if (*s == '+' || *s == '-')
			eneg = *s++ == '-';
		if (!(*s >= '0' && *s <= '9'))
			return -1;
		for (x = 0; *s >= '0' && *s <= '9'; s++) {
			if (x > 100000)
				return -1;
			x = x * 10 + (*s - '0');
		}
		e10 += eneg ? -x : x;
	}
	if (*s != '\0' || w > (uint64_t)1 << 53)
		return -1;
	if (w == 0)
		v = 0;
	else if (e10 >= 0 && e10 <= 22)
		v = (double)w * p10[e10];
	else if (e10 < 0 && e10 >= -22)
		v = (double)w / p10[-e10];
	else
		return -1;
	*out = neg ? -v : v;
	return 0;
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
	if (fast_decimal(tok, &v) == 0) {
		if (v < min || v > max) {
			*why = "out of range";
			return -1;
		}
		*out = v;
		return 0;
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
