/* textw.h - the one sanitizer of registry text, and the one writer of
 * line-oriented text.
 *
 * Radiance scene, function and data files, sensor files, shell scripts
 * and CSV files are line-oriented: a new line is a new command (a
 * Radiance line starting with '!' runs a program when the file is
 * loaded).  Text that came from a submission (names, provenance, notes,
 * file names) may therefore enter such a file only as one line, inside a
 * comment, and only through tr_text_line(): every line break, control
 * character and invalid byte becomes harmless there.  Ingest refuses such
 * characters in the first place (tr_text_check); the sanitizer is the
 * second wall, for what an older registry already holds.
 *
 * What counts as a line break or control character here: C0 (U+0000 ..
 * U+001F, tab and newline included), DEL (U+007F), C1 (U+0080 ..
 * U+009F, NEL included) and the Unicode line and paragraph separators
 * U+2028 and U+2029.  Bytes that are not valid UTF-8 are "invalid". */
#ifndef TR_COMMON_TEXTW_H
#define TR_COMMON_TEXTW_H

#include <stddef.h>

#include "common/buf.h"
#include "common/err.h"

/* Decode the UTF-8 sequence at p (n > 0 bytes left): its length (1..4)
 * and *cp, or 0 when it is not valid UTF-8 (truncated, overlong, a
 * surrogate, beyond U+10FFFF). */
size_t	tr_utf8_decode(const unsigned char *p, size_t n, unsigned long *cp);

/* tr_text_check: tab and newline are allowed (a field documented as
 * multi-line); carriage return and the rest are still refused. */
#define TR_TEXT_MULTILINE	1

/* The byte offset of the first character in s[0 .. len) that a string
 * with these flags may not hold, or -1 when there is none.  what (of
 * whatlen bytes, may be NULL) gets its description: "a newline", "a
 * tab", "control character U+001B", "line separator U+2028",
 * "invalid UTF-8". */
long	tr_text_check(const char *s, size_t len, int flags, char *what,
	    size_t whatlen);

/* Append s (NULL is "") to b as part of one line: each line break and
 * whitespace control (tab, newline, CR, VT, FF, NEL, U+2028, U+2029)
 * becomes a space, every other control character and each invalid byte
 * '?'.  The result holds no byte below 0x20 and no DEL, and is valid
 * UTF-8. */
int	tr_text_line(struct tr_buf *b, const char *s, struct tr_err *err);

/* The same into dst (len > 0 bytes, always NUL-terminated), cut at a
 * character boundary when it does not fit; returns dst. */
char	*tr_text_line_str(char *dst, size_t len, const char *s);

/* A text being written: keeps the first error, so that a file is built
 * with plain calls and checked once (w->rc). */
struct tr_textw {
	struct tr_buf	*b;
	struct tr_err	*err;
	int		 rc;
};

void	tr_textw_init(struct tr_textw *w, struct tr_buf *b,
	    struct tr_err *err);

/* Append printf-formatted text.  The format and every %s argument must
 * be the program's own text (numbers, slugs, fixed words): registry
 * text goes through tr_textw_text. */
void	tr_textw_printf(struct tr_textw *w, const char *fmt, ...)
	    __attribute__((format(printf, 2, 3)));

/* Append registry text, made one line by tr_text_line. */
void	tr_textw_text(struct tr_textw *w, const char *s);

/* A comment paragraph: printf-formatted (the same rule for %s as
 * tr_textw_printf), then wrapped at spaces to 78 columns, every line
 * starting with prefix ("# ").  A newline in the text starts a new line;
 * its leading spaces indent it, and its continuation lines by two more.
 * A word longer than a line gets a line of its own; '~' is a space that
 * does not break. */
void	tr_textw_para(struct tr_textw *w, const char *prefix,
	    const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#endif
