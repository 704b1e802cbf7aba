/* xmlw.c - escaping for XML, HTML and Markdown output, a locale-free
 * number formatter, and the in-memory document writer (xmlw.h). */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/textw.h"
#include "common/xmlw.h"

#define REPLACEMENT	"\xef\xbf\xbd"	/* U+FFFD in UTF-8 */

/* Length of the valid UTF-8 sequence at p (1..4), or 0 when it is not
 * one, or is a character XML does not allow (U+FFFE/F). */
static size_t
utf8_len(const unsigned char *p)
{
	unsigned long c;
	size_t n = tr_utf8_decode(p, strnlen((const char *)p, 4), &c);

	if (n == 0 || c == 0xfffe || c == 0xffff)
		return 0;
	return n;
}

int
tr_xmlw_escape(struct tr_buf *b, const char *s, int flags,
    struct tr_err *err)
{
	const unsigned char *p = (const unsigned char *)(s ? s : "");
	const unsigned char *run = p;
	int md = (flags & TR_XMLW_MD) != 0, rc;
	int line = (flags & (TR_XMLW_MD | TR_XMLW_LINE)) != 0;

	while (*p != '\0') {
		const char *rep = NULL;
		char ref[16];
		size_t n = 1;

		switch (*p) {
		case '&': rep = "&amp;"; break;
		case '<': rep = "&lt;"; break;
		case '>': rep = "&gt;"; break;
		case '"': rep = "&quot;"; break;
		case '\'': rep = "&#39;"; break;
		case '|': case '*': case '`': case '[': case ']': case '\\':
			if (md) {
				snprintf(ref, sizeof(ref), "&#%d;", *p);
				rep = ref;
			}
			break;
		case '\t': case '\n': case '\r':
			if (line || *p == '\r')
				rep = " ";
			break;
		default:
			if (*p < 0x20)
				rep = REPLACEMENT;
			else if ((n = utf8_len(p)) == 0) {
				rep = REPLACEMENT;
				n = 1;
			} else if (line && *p == 0x7f)
				rep = REPLACEMENT;
			else if (line && n == 2 && p[0] == 0xc2 &&
			    p[1] <= 0x9f)	/* C1; NEL is U+0085 */
				rep = p[1] == 0x85 ? " " : REPLACEMENT;
			else if (line && n == 3 && p[0] == 0xe2 &&
			    p[1] == 0x80 && (p[2] == 0xa8 || p[2] == 0xa9))
				rep = " ";	/* U+2028, U+2029 */
			break;
		}
		if (rep == NULL) {
			p += n;
			continue;
		}
		if ((rc = tr_buf_add(b, run, (size_t)(p - run), err)) < 0 ||
		    (rc = tr_buf_puts(b, rep, err)) < 0)
			return rc;
		p += n;
		run = p;
	}
	return tr_buf_add(b, run, (size_t)(p - run), err);
}

void
tr_xmlw_fixed(char out[TR_XMLW_NUM_MAX], double v, int prec)
{
	static const long long p10[] = {
		1LL, 10LL, 100LL, 1000LL, 10000LL, 100000LL, 1000000LL,
		10000000LL, 100000000LL, 1000000000LL
	};
	long long q;
	int neg, n;

	assert(prec >= 0 && prec <= 9);
	if (prec < 0 || prec > 9)
		prec = 3;
	if (!isfinite(v)) {
		snprintf(out, TR_XMLW_NUM_MAX, "nan");
		return;
	}
	/* Above 9e15 the scaled value no longer fits exactly: lose decimals
	 * (and past 9e18 clamp) rather than overflow. */
	while (prec > 0 && fabs(v) * (double)p10[prec] > 9e15)
		prec--;
	if (fabs(v) > 9e18)
		v = v < 0 ? -9e18 : 9e18;
	q = llround(v * (double)p10[prec]);
	neg = q < 0;
	if (neg)
		q = -q;
	/* At most a sign, 19 digits, a point and 9 decimals: it fits. */
	if (prec == 0)
		n = snprintf(out, TR_XMLW_NUM_MAX, "%s%lld", neg ? "-" : "", q);
	else
		n = snprintf(out, TR_XMLW_NUM_MAX, "%s%lld.%0*lld",
		    neg ? "-" : "", q / p10[prec], prec, q % p10[prec]);
	assert(n > 0 && n < TR_XMLW_NUM_MAX);
	(void)n;
}

void
tr_xmlw_fixed_trim(char out[TR_XMLW_NUM_MAX], double v, int prec)
{
	size_t n;

	tr_xmlw_fixed(out, v, prec);
	if (strchr(out, '.') == NULL)
		return;
	n = strlen(out);
	while (n > 0 && out[n - 1] == '0')
		out[--n] = '\0';
	if (n > 0 && out[n - 1] == '.')
		out[--n] = '\0';
}

void
tr_xmlw_fixed_or_dash(char out[TR_XMLW_NUM_MAX], double v, int prec)
{
	if (!isfinite(v))
		snprintf(out, TR_XMLW_NUM_MAX, "-");
	else
		tr_xmlw_fixed(out, v, prec);
}

/* The powers of ten a double holds exactly. */
static const double exact10[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7,
    1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19,
    1e20, 1e21, 1e22 };

/* |v| rounded to p (1..9) significant decimal digits as printf rounds it
 * (the exact binary value, to nearest): m (p digits, 10^(p-1) <= m <
 * 10^p) times 10^(x - p + 1).  y = |v| 10^k is carried as hi + lo, two
 * doubles: exact for k >= 0 (10^k is exact up to 10^22 and fma gives
 * the product's rounding error), within 2^-100 or so of y for k < 0
 * (the quotient and its exact remainder); that is far below the 10^-6 of
 * a digit within which this gives up (-1), so that a value at or next to
 * a tie, whose rounding only the exact decimal expansion can settle,
 * goes to printf.  0, or -1 for printf to do it. */
static int
round_sig(double v, int p, uint64_t *m, int *x)
{
	double hi, lo, q, r, f, pw;
	int e, k, b, tries;
	int64_t n;

	v = fabs(v);
	if (!isfinite(v) || v < 1e-290 || v > 1e290 || p < 1 || p > 9)
		return -1;
	(void)frexp(v, &b);		/* 2^(b-1) <= v < 2^b */
	e = (int)floor((b - 1) * 0.30102999566398120);	/* within 1 */
	for (tries = 0; tries < 3; tries++) {
		k = p - 1 - e;
		if (k > 22 || k < -22)
			return -1;
		pw = exact10[k < 0 ? -k : k];
		if (k >= 0) {
			hi = v * pw;
			lo = fma(v, pw, -hi);
		} else {
			q = v / pw;
			r = fma(-q, pw, v);	/* v - q pw, exactly */
			hi = q;
			lo = r / pw;
		}
		if (hi < exact10[p - 1] && hi + lo < exact10[p - 1]) {
			e--;
			continue;
		}
		if (hi >= exact10[p] && hi + lo >= exact10[p]) {
			e++;
			continue;
		}
		n = (int64_t)hi;		/* hi < 2^31: exact, = floor */
		f = (hi - (double)n) + lo;	/* hi - n exact */
		if (f < 0) {
			n--;
			f += 1;
		} else if (f >= 1) {
			n++;
			f -= 1;
		}
		if (fabs(f - 0.5) < 1e-6 || n < (int64_t)exact10[p - 1] - 1 ||
		    n >= (int64_t)exact10[p])
			return -1;
		*m = (uint64_t)n + (f > 0.5);
		*x = e;
		if (*m < (uint64_t)exact10[p - 1])	/* hi rounded up */
			return -1;
		if (*m >= (uint64_t)exact10[p]) {	/* 99999.7 -> 100000 */
			*m = (uint64_t)exact10[p - 1];
			(*x)++;
		}
		return 0;
	}
	return -1;
}

/* v as %.{p}g from its rounding (round_sig), '.' the point. */
static void
put_g(char out[TR_XMLW_NUM_MAX], int neg, uint64_t m, int x, int p)
{
	char d[12];
	size_t n = 0;
	int i, last, ax;

	for (i = p - 1; i >= 0; i--, m /= 10)
		d[i] = (char)('0' + m % 10);
	for (last = p - 1; last > 0 && d[last] == '0'; last--)
		;			/* the last digit kept: no trailing 0 */
	if (neg)
		out[n++] = '-';
	if (x >= -4 && x < p) {
		if (x < 0) {
			out[n++] = '0';
			out[n++] = '.';
			for (i = 0; i < -x - 1; i++)
				out[n++] = '0';
			for (i = 0; i <= last; i++)
				out[n++] = d[i];
		} else {
			for (i = 0; i <= x; i++)
				out[n++] = d[i];
			if (last > x) {
				out[n++] = '.';
				for (i = x + 1; i <= last; i++)
					out[n++] = d[i];
			}
		}
	} else {
		out[n++] = d[0];
		if (last > 0) {
			out[n++] = '.';
			for (i = 1; i <= last; i++)
				out[n++] = d[i];
		}
		out[n++] = 'e';
		out[n++] = x < 0 ? '-' : '+';
		ax = x < 0 ? -x : x;
		if (ax >= 100)
			out[n++] = (char)('0' + ax / 100);
		out[n++] = (char)('0' + ax / 10 % 10);
		out[n++] = (char)('0' + ax % 10);
	}
	out[n] = '\0';
}

double
tr_xmlw_g_value(double v, int digits)
{
	char tmp[48];
	uint64_t m;
	int x, j;

	if (v == 0)
		return v;		/* what strtod gives for printf's "0" or "-0" */
	if (round_sig(v, digits, &m, &x) == 0) {
		j = x - digits + 1;
		if (j >= 0 && j <= 22)
			return (v < 0 ? -1 : 1) * ((double)m * exact10[j]);
		if (j < 0 && -j <= 22)
			return (v < 0 ? -1 : 1) * ((double)m / exact10[-j]);
	}
	snprintf(tmp, sizeof(tmp), "%.*g", digits < 1 || digits > 17 ? 17 :
	    digits, v);
	return strtod(tmp, NULL);
}

void
tr_xmlw_g(char out[TR_XMLW_NUM_MAX], double v, int digits)
{
	char tmp[48];
	const char *p;
	size_t n = 0;
	uint64_t m;
	int dot = 0, x;

	if (v == 0)
		v = 0;			/* -0 */
	if (digits < 1 || digits > 17)
		digits = 17;
	/* The exports print millions of numbers: printf's exact conversion
	 * only where the rounding needs it (the same text either way). */
	if (v != 0 && round_sig(v, digits, &m, &x) == 0) {
		put_g(out, v < 0, m, x, digits);
		return;
	}
	snprintf(tmp, sizeof(tmp), "%.*g", digits, v);
	for (p = tmp; *p != '\0' && n + 1 < TR_XMLW_NUM_MAX; p++) {
		if ((*p >= '0' && *p <= '9') || *p == '-' || *p == '+' ||
		    *p == 'e') {
			out[n++] = *p;
			dot = 0;
		} else if (!dot) {
			out[n++] = '.';	/* the locale's point, any bytes */
			dot = 1;
		}
	}
	out[n] = '\0';
}

void
tr_xmlw_pct(char out[TR_XMLW_NUM_MAX], double v)
{
	char num[TR_XMLW_NUM_MAX];

	if (!isfinite(v)) {
		snprintf(out, TR_XMLW_NUM_MAX, "-");
		return;
	}
	tr_xmlw_fixed(num, fabs(v) * 100, 2);
	snprintf(out, TR_XMLW_NUM_MAX, "%s%.40s%%", v < 0 && strcmp(num,
	    "0.00") != 0 ? "-" : "+", num);
}

void
tr_xmlw_init(struct tr_xmlw *w, struct tr_err *err)
{
	tr_buf_init(&w->buf, TR_XMLW_MAX_BYTES);
	w->rc = 0;
	w->err = err;
}

void
tr_xmlw_release(struct tr_xmlw *w)
{
	if (w == NULL)
		return;
	tr_buf_release(&w->buf);
	w->rc = 0;
}

static void
add(struct tr_xmlw *w, const char *p, size_t n)
{
	if (w->rc == 0)
		w->rc = tr_buf_add(&w->buf, p, n, w->err);
}

void
tr_xmlw_printf(struct tr_xmlw *w, const char *fmt, ...)
{
	char num[TR_XMLW_NUM_MAX];
	const char *p = fmt, *s;
	va_list ap;

	va_start(ap, fmt);
	while (*p != '\0' && w->rc == 0) {
		if ((s = strchr(p, '%')) == NULL) {
			add(w, p, strlen(p));
			break;
		}
		add(w, p, (size_t)(s - p));
		p = s + 1;
		if (*p == '%') {
			add(w, "%", 1);
			p++;
		} else if (*p == 's') {
			s = va_arg(ap, const char *);
			add(w, s ? s : "", s ? strlen(s) : 0);
			p++;
		} else if (*p == 'd') {
			snprintf(num, sizeof(num), "%d", va_arg(ap, int));
			add(w, num, strlen(num));
			p++;
		} else if (p[0] == 'z' && p[1] == 'u') {
			snprintf(num, sizeof(num), "%zu", va_arg(ap, size_t));
			add(w, num, strlen(num));
			p += 2;
		} else if (p[0] == '.' && p[1] >= '0' && p[1] <= '9' &&
		    p[2] == 'f') {
			tr_xmlw_fixed(num, va_arg(ap, double), p[1] - '0');
			add(w, num, strlen(num));
			p += 3;
		} else {
			assert(!"tr_xmlw_printf: unsupported directive");
			w->rc = tr_err_set(w->err, TR_EUSAGE,
			    "unsupported directive in '%.40s'", fmt);
		}
	}
	va_end(ap);
}

void
tr_xmlw_text(struct tr_xmlw *w, const char *s, int flags)
{
	if (w->rc == 0)
		w->rc = tr_xmlw_escape(&w->buf, s, flags, w->err);
}

int
tr_xmlw_write(struct tr_xmlw *w, const char *path)
{
	if (w->rc < 0)
		return w->rc;
	return tr_file_write_atomic(path, w->buf.data, w->buf.len, w->err);
}
