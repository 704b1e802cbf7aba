/* lex.c - line splitting, fields and numbers for the text readers. */
#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "common/model.h"
#include "common/num.h"
#include "ingest/lex_int.h"

static int
is_blank(char c)
{
	return c == ' ' || c == '\t';
}

/* Line and column of byte off, both 1-based. */
static void
locate(const unsigned char *data, size_t off, long *line, long *col)
{
	size_t i, start = 0;

	*line = 1;
	for (i = 0; i < off; i++) {
		if (data[i] == '\n') {
			(*line)++;
			start = i + 1;
		}
	}
	*col = (long)(off - start) + 1;
}

int
tr_ingest__lex_init(struct tr_ingest__lex *lx, const char *name,
    const unsigned char *data, size_t len, struct tr_err *err)
{
	const unsigned char *nul;
	long line, col;

	lx->name = name != NULL ? name : "";
	lx->data = data;
	lx->len = len;
	lx->off = 0;
	lx->line = 0;
	lx->n = 0;
	lx->buf[0] = '\0';
	if (len > TR_MAX_FILE_BYTES)
		return tr_err_at(err, TR_ETOOBIG, lx->name, 0, 0,
		    "file is %zu bytes, above the cap of %lu bytes", len,
		    TR_MAX_FILE_BYTES);
	if (len == 0)
		return tr_err_at(err, TR_EPARSE, lx->name, 0, 0, "empty file");
	assert(data != NULL);
	if ((nul = memchr(data, '\0', len)) != NULL) {
		locate(data, (size_t)(nul - data), &line, &col);
		return tr_err_at(err, TR_EPARSE, lx->name, line, col,
		    "NUL byte in a text file");
	}
	if (len >= 3 && memcmp(data, "\xef\xbb\xbf", 3) == 0)
		lx->off = 3;			/* UTF-8 byte order mark */
	return 0;
}

#define ONES	0x0101010101010101u
#define HIGHS	0x8080808080808080u

/* buf[from..to) = p[from..to) with each control byte but tab as '?'. */
static void
unctrl(char *buf, const unsigned char *p, size_t from, size_t to)
{
	size_t i;

	for (i = from; i < to; i++)
		buf[i] = (p[i] < 0x20 && p[i] != '\t') || p[i] == 0x7f ? '?' :
		    (char)p[i];
}

int
tr_ingest__lex_next(struct tr_ingest__lex *lx, struct tr_err *err)
{
	const unsigned char *p, *nl;
	size_t n, i;

	if (lx->off >= lx->len)
		return 0;
	p = lx->data + lx->off;
	nl = memchr(p, '\n', lx->len - lx->off);
	n = nl != NULL ? (size_t)(nl - p) : lx->len - lx->off;
	lx->off += n + (nl != NULL);
	lx->line++;
	if (n > 0 && p[n - 1] == '\r')
		n--;
	if (n > TR_INGEST__LINE_MAX)
		return tr_err_at(err, TR_ETOOBIG, lx->name, lx->line,
		    TR_INGEST__LINE_MAX + 1, "line is longer than %d bytes",
		    TR_INGEST__LINE_MAX);
	/* Control bytes become '?'.  Eight bytes at a time: a word with
	 * no byte below 0x20 and none equal to 0x7f is copied as it is,
	 * the others (and the tail) byte by byte. */
	memcpy(lx->buf, p, n);
	for (i = 0; i + 8 <= n; i += 8) {
		uint64_t x, d;

		memcpy(&x, p + i, 8);
		d = x ^ (ONES * 0x7f);
		if ((((x - ONES * 0x20) & ~x) | ((d - ONES) & ~d)) & HIGHS)
			unctrl(lx->buf, p, i, i + 8);
	}
	unctrl(lx->buf, p, i, n);
	lx->buf[n] = '\0';
	lx->n = n;
	return 1;
}

int
tr_ingest__lex_blank(const struct tr_ingest__lex *lx)
{
	size_t i;

	for (i = 0; i < lx->n; i++)
		if (!is_blank(lx->buf[i]))
			return 0;
	return 1;
}

int
tr_ingest__lex_comment(const struct tr_ingest__lex *lx)
{
	size_t i = 0;

	while (i < lx->n && is_blank(lx->buf[i]))
		i++;
	return i < lx->n && lx->buf[i] == '#';
}

int
tr_ingest__lex_word(struct tr_ingest__lex *lx, size_t *pos,
    struct tr_ingest__field *f)
{
	size_t i = *pos, start;

	while (i < lx->n && is_blank(lx->buf[i]))
		i++;
	if (i >= lx->n) {
		*pos = i;
		return 0;
	}
	start = i;
	while (i < lx->n && !is_blank(lx->buf[i]))
		i++;
	f->s = lx->buf + start;
	f->col = (long)start + 1;
	if (i < lx->n)
		lx->buf[i++] = '\0';
	*pos = i;
	return 1;
}

size_t
tr_ingest__lex_csv(struct tr_ingest__lex *lx, struct tr_ingest__field *f,
    size_t max)
{
	size_t i = 0, k = 0, start, end, stop;

	for (;;) {
		start = i;
		while (i < lx->n && lx->buf[i] != ',')
			i++;
		stop = i;
		end = i;
		while (start < end && is_blank(lx->buf[start]))
			start++;
		while (end > start && is_blank(lx->buf[end - 1]))
			end--;
		lx->buf[end] = '\0';
		if (k < max) {
			f[k].s = lx->buf + start;
			f[k].col = (long)start + 1;
		}
		k++;
		if (stop >= lx->n)
			return k;
		i = stop + 1;
	}
}

int
tr_ingest__lex_fields(const struct tr_ingest__lex *lx,
    const struct tr_ingest__field *f, size_t n, size_t want,
    struct tr_err *err)
{
	long col = n > want ? f[want].col : (long)lx->n + 1;

	if (n == want)
		return 0;
	return tr_err_at(err, TR_EPARSE, lx->name, lx->line, col,
	    "row has %zu fields, expected %zu", n, want);
}

/* names joined by commas into buf, for messages. */
static void
join(char *buf, size_t len, const char *const *names, size_t n)
{
	size_t i, used = 0;
	int w;

	buf[0] = '\0';
	for (i = 0; i < n && used < len; i++) {
		w = snprintf(buf + used, len - used, "%s%s", i ? "," : "",
		    names[i]);
		if (w < 0)
			return;
		used += (size_t)w;
	}
}

int
tr_ingest__lex_header(const struct tr_ingest__lex *lx,
    const struct tr_ingest__field *f, size_t n, const char *const *names,
    size_t n_names, struct tr_err *err)
{
	char want[256], what[1024];
	/* f holds at most n_names + 1 of the line's n fields */
	size_t nf = n < n_names + 1 ? n : n_names + 1;
	size_t i, used = 0, nbad = 0;
	long col = 0;
	const char *why;
	double x;
	int w;

	join(want, sizeof(want), names, n_names);
	/* A first line of numbers is data: the header is missing. */
	for (i = 0; i < nf && tr_parse_double(f[i].s, -HUGE_VAL, HUGE_VAL, &x,
	    &why) == 0; i++)
		;
	if (nf > 0 && i == nf)
		return tr_err_at(err, TR_EPARSE, lx->name, lx->line, 1,
		    "no header: the first line holds numbers; the file must "
		    "start with the header '%s'", want);
	/* Every difference at once, so that one run shows them all; names
	 * are compared without regard to case. */
	what[0] = '\0';
	for (i = 0; i < (nf > n_names ? nf : n_names); i++) {
		if (i < nf && i < n_names && strcasecmp(f[i].s, names[i]) == 0)
			continue;
		if (col == 0)
			col = i < nf ? f[i].col : (nf > 0 ? f[nf - 1].col : 1);
		if (i >= nf)
			w = snprintf(what + used, sizeof(what) - used, "%s"
			    "field %zu '%s' is missing", nbad ? "; " : "",
			    i + 1, names[i]);
		else if (i >= n_names)
			w = snprintf(what + used, sizeof(what) - used, "%s"
			    "field %zu '%.40s' is one too many", nbad ? "; " :
			    "", i + 1, f[i].s);
		else
			w = snprintf(what + used, sizeof(what) - used, "%s"
			    "field %zu is '%.40s', expected '%s'", nbad ? "; " :
			    "", i + 1, f[i].s, names[i]);
		nbad++;
		if (w > 0 && (size_t)w < sizeof(what) - used)
			used += (size_t)w;
	}
	if (n > nf)
		(void)snprintf(what + used, sizeof(what) - used, " (the line has "
		    "%zu fields, %zu too many)", n, n - n_names);
	if (nbad > 0)
		return tr_err_at(err, TR_EPARSE, lx->name, lx->line, col,
		    "bad header: %s (expected '%s'; case does not matter)",
		    what, want);
	return 0;
}

int
tr_ingest__lex_number(const struct tr_ingest__lex *lx,
    const struct tr_ingest__field *f, const char *what, double min,
    double max, double *out, struct tr_err *err)
{
	const char *why = "";

	if (tr_parse_double(f->s, min, max, out, &why) == 0)
		return 0;
	if (strcmp(why, "empty") == 0)
		return tr_err_at(err, TR_EPARSE, lx->name, lx->line, f->col,
		    "empty field '%s'", what);
	if (strcmp(why, "not finite") == 0)
		return tr_err_at(err, TR_ERANGE, lx->name, lx->line, f->col,
		    "%s '%.32s' is not finite", what, f->s);
	if (strcmp(why, "out of range") == 0 && min == 0 && max == 1 &&
	    tr_parse_double(f->s, 1.5, 100, out, &why) == 0)
		return tr_err_at(err, TR_ERANGE, lx->name, lx->line, f->col,
		    "%s '%.32s' is out of range (%g to %g): percent? (the "
		    "values are fractions: %g %% is %g)", what, f->s, min, max,
		    *out, *out / 100);
	if (strcmp(why, "out of range") == 0)
		return tr_err_at(err, TR_ERANGE, lx->name, lx->line, f->col,
		    "%s '%.32s' is out of range (%g to %g)", what, f->s, min,
		    max);
	return tr_err_at(err, TR_EPARSE, lx->name, lx->line, f->col,
	    "%s '%.32s' is not a number", what, f->s);
}

void *
tr_ingest__grow(void *p, size_t *cap, size_t need, size_t size, size_t max)
{
	size_t c = *cap ? 2 * *cap : 64;
	void *np;

	assert(need <= max);
	if (need <= *cap)
		return p;
	if (c > max)
		c = max;
	if (c < need)
		c = need;
	if ((np = realloc(p, c * size)) == NULL)
		return NULL;
	*cap = c;
	return np;
}

