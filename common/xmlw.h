/* xmlw.h - the one place where text is escaped for XML, HTML and Markdown
 * output, and a small writer that builds such a file in memory.
 *
 * The writer keeps the first error: every call after a failure is a
 * no-op, so a page is built with plain calls and the error is looked at
 * once, when the file is written.  Numbers go through a formatter of its
 * own (%d, %zu, %.Nf), which never consults the locale. */
#ifndef TR_COMMON_XMLW_H
#define TR_COMMON_XMLW_H

#include <stddef.h>

#include "common/buf.h"
#include "common/err.h"

#define TR_XMLW_MAX_BYTES	(64UL << 20)	/* one output file */
#define TR_XMLW_NUM_MAX		48		/* tr_xmlw_fixed's buffer */

/* Flags of tr_xmlw_escape. */
enum tr_xmlw_flags {
	TR_XMLW_MD = 1 << 0,		/* also | * ` [ ] \ as character
					 * references, tabs and newlines as
					 * spaces: safe in a Markdown table
					 * cell or link text (an underscore
					 * inside a word is no emphasis) */
	TR_XMLW_LINE = 1 << 1		/* one line (SVG text, titles): tabs,
					 * newlines, NEL and U+2028/9 as
					 * spaces, DEL and C1 controls as
					 * U+FFFD, as common/textw.h's
					 * sanitizer does; implied by MD */
};

struct tr_xmlw {
	struct tr_buf	 buf;
	int		 rc;		/* first error, 0 while none */
	struct tr_err	*err;		/* the caller's, filled on error */
};

/* Append s to b escaped as XML character data or an attribute value:
 * & < > " ' become references; control characters other than tab and
 * newline, and bytes that are not valid UTF-8, become U+FFFD.  NULL is
 * the empty string.  Returns 0 or TR_ETOOBIG / TR_ENOMEM. */
int	tr_xmlw_escape(struct tr_buf *b, const char *s, int flags,
	    struct tr_err *err);

/* Format v with prec (0..9) decimals into out (TR_XMLW_NUM_MAX bytes):
 * "-0.125", never "-0.000" (a value that rounds to zero has no sign),
 * always '.' whatever the locale.  A non-finite v gives "nan". */
void	tr_xmlw_fixed(char out[TR_XMLW_NUM_MAX], double v, int prec);
/* As tr_xmlw_fixed, without trailing zeros (and then '.'): "30", "12.5". */
void	tr_xmlw_fixed_trim(char out[TR_XMLW_NUM_MAX], double v, int prec);
/* As tr_xmlw_fixed, "-" for a non-finite v (a table's empty cell). */
void	tr_xmlw_fixed_or_dash(char out[TR_XMLW_NUM_MAX], double v, int prec);
/* v as printf's %.{digits}g (digits 1..17), '.' for the decimal point
 * whatever the locale, zero without a sign. */
void	tr_xmlw_g(char out[TR_XMLW_NUM_MAX], double v, int digits);
/* The double printf's %.{digits}g of v reads back as (strtod): what
 * tr_xmlw_g(.., v, digits)'s text reads back as, but that -0 stays -0. */
double	tr_xmlw_g_value(double v, int digits);
/* v as a signed percentage with 2 decimals ("+2.62%", "-7.78%", a value
 * that rounds to zero "+0.00%"), "-" for a non-finite v. */
void	tr_xmlw_pct(char out[TR_XMLW_NUM_MAX], double v);

/* Start an empty document in w; errors will be filled into err. */
void	tr_xmlw_init(struct tr_xmlw *w, struct tr_err *err);
void	tr_xmlw_release(struct tr_xmlw *w);	/* NULL is a no-op */

/* Append markup.  fmt is literal text with %% and the directives %s
 * (a string copied as it is: markup, never user text), %d (int), %zu
 * (size_t) and %.Nf (double, N = 0..9, as tr_xmlw_fixed).  Anything else
 * is a programming error (assert; TR_EUSAGE without asserts). */
void	tr_xmlw_printf(struct tr_xmlw *w, const char *fmt, ...)
	    __attribute__((format(printf, 2, 3)));
/* Append s through tr_xmlw_escape with flags. */
void	tr_xmlw_text(struct tr_xmlw *w, const char *s, int flags);

/* Write the document to path atomically (tr_file_write_atomic).  Returns
 * the first error of the writer, or of the write. */
int	tr_xmlw_write(struct tr_xmlw *w, const char *path);

#endif
