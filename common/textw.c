/* textw.c - the one sanitizer of registry text, and the one writer of
 * line-oriented text (textw.h says why they belong together). */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "common/textw.h"

#define WRAP_COLS	78

size_t
tr_utf8_decode(const unsigned char *p, size_t n, unsigned long *cp)
{
	unsigned long c;
	size_t len, i;

	if (p[0] < 0x80) {
		*cp = p[0];
		return 1;
	}
	if (p[0] >= 0xc2 && p[0] <= 0xdf) {
		len = 2;
		c = p[0] & 0x1f;
	} else if (p[0] >= 0xe0 && p[0] <= 0xef) {
		len = 3;
		c = p[0] & 0x0f;
	} else if (p[0] >= 0xf0 && p[0] <= 0xf4) {
		len = 4;
		c = p[0] & 0x07;
	} else
		return 0;
	if (len > n)
		return 0;
	for (i = 1; i < len; i++) {
		if ((p[i] & 0xc0) != 0x80)
			return 0;
		c = (c << 6) | (p[i] & 0x3f);
	}
	if ((len == 3 && c < 0x800) || (len == 4 && (c < 0x10000 ||
	    c > 0x10ffff)) || (c >= 0xd800 && c <= 0xdfff))
		return 0;
	*cp = c;
	return len;
}

/* What the sanitizer makes of code point c: 0 to keep it, ' ' for a line
 * break or whitespace control, '?' for any other control character. */
static int
replacement(unsigned long c)
{
	switch (c) {
	case '\t': case '\n': case '\v': case '\f': case '\r':
	case 0x85: case 0x2028: case 0x2029:
		return ' ';
	}
	if (c < 0x20 || c == 0x7f || (c >= 0x80 && c <= 0x9f))
		return '?';
	return 0;
}

long
tr_text_check(const char *s, size_t len, int flags, char *what,
    size_t whatlen)
{
	const unsigned char *p = (const unsigned char *)s;
	unsigned long c;
	size_t i = 0, n;
	char tmp[64];

	while (i < len) {
		if ((n = tr_utf8_decode(p + i, len - i, &c)) == 0) {
			snprintf(tmp, sizeof(tmp), "invalid UTF-8 (byte 0x%02x)",
			    p[i]);
			goto bad;
		}
		if ((flags & TR_TEXT_MULTILINE) && (c == '\n' || c == '\t')) {
			i += n;
			continue;
		}
		if (c == '\n')
			snprintf(tmp, sizeof(tmp), "a newline");
		else if (c == '\t')
			snprintf(tmp, sizeof(tmp), "a tab");
		else if (c == 0x2028)
			snprintf(tmp, sizeof(tmp), "line separator U+2028");
		else if (c == 0x2029)
			snprintf(tmp, sizeof(tmp), "paragraph separator "
			    "U+2029");
		else if (replacement(c) != 0)
			snprintf(tmp, sizeof(tmp), "control character U+%04lX",
			    c);
		else {
			i += n;
			continue;
		}
bad:
		if (what != NULL && whatlen > 0)
			snprintf(what, whatlen, "%s", tmp);
		return (long)i;
	}
	return -1;
}

/* Call put(arg, bytes, n) for each piece of the one-line form of s. */
static int
sanitize(const char *s, int (*put)(void *, const char *, size_t), void *arg)
{
	const unsigned char *p = (const unsigned char *)(s ? s : "");
	size_t len = strlen((const char *)p), i = 0, run = 0, n;
	unsigned long c;
	char r;
	int rc;

	while (i < len) {
		n = tr_utf8_decode(p + i, len - i, &c);
		r = n == 0 ? '?' : (char)replacement(c);
		if (r == 0) {
			i += n;
			continue;
		}
		if (i > run && (rc = put(arg, (const char *)p + run, i -
		    run)) < 0)
			return rc;
		if ((rc = put(arg, &r, 1)) < 0)
			return rc;
		i += n == 0 ? 1 : n;
		run = i;
	}
	if (i > run)
		return put(arg, (const char *)p + run, i - run);
	return 0;
}

struct buf_put {
	struct tr_buf	*b;
	struct tr_err	*err;
};

static int
put_buf(void *arg, const char *s, size_t n)
{
	struct buf_put *bp = arg;

	return tr_buf_add(bp->b, s, n, bp->err);
}

int
tr_text_line(struct tr_buf *b, const char *s, struct tr_err *err)
{
	struct buf_put bp = { b, err };

	return sanitize(s, put_buf, &bp);
}

struct str_put {
	char	*dst;
	size_t	 len, used;
	int	 full;
};

/* Whole characters only: the pieces sanitize() hands over may end inside
 * none, but a piece may be longer than what is left. */
static int
put_str(void *arg, const char *s, size_t n)
{
	struct str_put *sp = arg;
	const unsigned char *p = (const unsigned char *)s;
	unsigned long c;
	size_t i = 0, k;

	while (!sp->full && i < n) {
		k = tr_utf8_decode(p + i, n - i, &c);
		if (k == 0)
			k = 1;		/* the '?' replacement itself */
		if (sp->used + k >= sp->len) {
			sp->full = 1;
			break;
		}
		memcpy(sp->dst + sp->used, s + i, k);
		sp->used += k;
		i += k;
	}
	return 0;
}

char *
tr_text_line_str(char *dst, size_t len, const char *s)
{
	struct str_put sp = { dst, len, 0, 0 };

	if (len == 0)
		return dst;
	(void)sanitize(s, put_str, &sp);
	dst[sp.used] = '\0';
	return dst;
}

/* --- the writer -------------------------------------------------------- */

void
tr_textw_init(struct tr_textw *w, struct tr_buf *b, struct tr_err *err)
{
	w->b = b;
	w->err = err;
	w->rc = 0;
}

static void
vput(struct tr_textw *w, const char *fmt, va_list ap)
{
	va_list aq;
	int n;

	if (w->rc < 0)
		return;
	va_copy(aq, ap);
	n = vsnprintf(NULL, 0, fmt, aq);
	va_end(aq);
	if (n < 0) {
		w->rc = tr_err_set(w->err, TR_ERROR, "bad format");
		return;
	}
	if ((w->rc = tr_buf_grow(w->b, (size_t)n, w->err)) < 0)
		return;
	vsnprintf((char *)w->b->data + w->b->len, (size_t)n + 1, fmt, ap);
	w->b->len += (size_t)n;
}

void
tr_textw_printf(struct tr_textw *w, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vput(w, fmt, ap);
	va_end(ap);
}

void
tr_textw_text(struct tr_textw *w, const char *s)
{
	if (w->rc == 0)
		w->rc = tr_text_line(w->b, s, w->err);
}

/* Append n bytes of s, '~' (a space that never breaks) as ' '. */
static void
put_word(struct tr_textw *w, const char *s, size_t n)
{
	size_t i;

	for (i = 0; i < n && w->rc == 0; i++) {
		char c = s[i] == '~' ? ' ' : s[i];

		w->rc = tr_buf_add(w->b, &c, 1, w->err);
	}
}

void
tr_textw_para(struct tr_textw *w, const char *prefix, const char *fmt, ...)
{
	char text[4096];
	const char *line = text, *end, *s;
	size_t col, ind, wl, gap, plen = strlen(prefix);
	va_list ap;
	int n, first;

	if (w->rc < 0)
		return;
	va_start(ap, fmt);
	n = vsnprintf(text, sizeof(text), fmt, ap);
	va_end(ap);
	if (n < 0 || (size_t)n >= sizeof(text)) {
		w->rc = tr_err_set(w->err, TR_ETOOBIG, "a comment paragraph "
		    "is longer than %zu bytes", sizeof(text) - 1);
		return;
	}
	while (*line != '\0') {
		end = line + strcspn(line, "\n");
		for (ind = 0; line + ind < end && line[ind] == ' '; ind++)
			;
		s = line + ind;
		first = 1;
		do {
			col = plen + ind + (first || ind == 0 ? 0 : 2);
			tr_textw_printf(w, "%s%*s", prefix, (int)(col - plen),
			    "");
			first = 0;
			wl = strcspn(s, " \n");
			put_word(w, s, wl);
			col += wl;
			s += wl;
			for (;;) {
				for (gap = 0; s + gap < end && s[gap] == ' ';
				    gap++)
					;
				if (s + gap >= end)
					break;
				wl = strcspn(s + gap, " \n");
				if (col + gap + wl > WRAP_COLS)
					break;
				put_word(w, s, gap + wl);
				col += gap + wl;
				s += gap + wl;
			}
			while (s < end && *s == ' ')
				s++;
			tr_textw_printf(w, "\n");
		} while (s < end);
		line = *end != '\0' ? end + 1 : end;
	}
}
