/* lex_int.h - what the text readers in ingest/ share (library-internal).
 *
 * A lexer walks a buffer in memory line by line, with the checks every
 * reader needs: the file-size cap, NUL bytes, the line-length cap, CR LF
 * line ends.  Each line is copied into the lexer's own buffer, so that it
 * can be split in place into NUL-terminated fields that remember their
 * 1-based byte column.  Numbers go through tr_parse_double with error
 * messages that name the field, the line and the column. */
#ifndef TR_INGEST_LEX_INT_H
#define TR_INGEST_LEX_INT_H

#include <stddef.h>

#include "common/err.h"

#define TR_INGEST__LINE_MAX	4096	/* bytes per line, without CR LF */

struct tr_ingest__lex {
	const char		*name;	/* file name, for messages */
	const unsigned char	*data;
	size_t			 len;
	size_t			 off;	/* where the next line starts */
	long			 line;	/* current line, 1-based; 0 before */
	size_t			 n;	/* bytes in buf, without CR LF */
	char			 buf[TR_INGEST__LINE_MAX + 1];
};

/* One field of the current line: NUL-terminated inside lx->buf. */
struct tr_ingest__field {
	char	*s;
	long	 col;			/* 1-based byte column */
};

/* Start reading len bytes at data, after a UTF-8 byte order mark if the
 * input starts with one (spreadsheets and some editors write it).  Fails,
 * naming the file, on an empty input or one above TR_MAX_FILE_BYTES, and
 * on a NUL byte, naming its line and column.  Returns 0 or a negative
 * TR_E* code. */
int	tr_ingest__lex_init(struct tr_ingest__lex *lx, const char *name,
	    const unsigned char *data, size_t len, struct tr_err *err);

/* Read the next line into lx->buf, NUL-terminated, without its LF or
 * CR LF; other control characters than tab become '?' in the copy, so
 * that messages quoting the line cannot carry them (no number or name
 * contains one, so what is accepted does not change).  Returns 1 for a
 * line, 0 at the end of the input, or TR_ETOOBIG for a line longer than
 * TR_INGEST__LINE_MAX. */
int	tr_ingest__lex_next(struct tr_ingest__lex *lx, struct tr_err *err);

/* Is the current line empty or only spaces and tabs? */
int	tr_ingest__lex_blank(const struct tr_ingest__lex *lx);

/* Is the current line a comment (first character other than a space or
 * tab is '#')? */
int	tr_ingest__lex_comment(const struct tr_ingest__lex *lx);

/* The next word of the current line at or after byte *pos; words are
 * separated by spaces and tabs.  The word is NUL-terminated in place and
 * *pos moves past it.  Returns 1, or 0 when the line has no more words. */
int	tr_ingest__lex_word(struct tr_ingest__lex *lx, size_t *pos,
	    struct tr_ingest__field *f);

/* Split the current line at commas into fields, each trimmed of spaces
 * and tabs and NUL-terminated in place.  Fills at most max fields and
 * returns how many fields the line has (possibly more than max). */
size_t	tr_ingest__lex_csv(struct tr_ingest__lex *lx,
	    struct tr_ingest__field *f, size_t max);

/* Check that the current line has want fields (it has n, split by
 * tr_ingest__lex_csv into f with room for more than want); if not, report
 * "row has n fields, expected want".  Returns 0 or TR_EPARSE. */
int	tr_ingest__lex_fields(const struct tr_ingest__lex *lx,
	    const struct tr_ingest__field *f, size_t n, size_t want,
	    struct tr_err *err);

/* Check that the n fields f of the current line are exactly the n_names
 * names (a CSV header; f as split by tr_ingest__lex_csv with room for
 * n_names + 1 fields, n the line's count), without regard to case; one message names every
 * field that differs, is missing or is one too many, and the expected
 * header.  A line of numbers is reported as a missing header.  Returns 0
 * or TR_EPARSE. */
int	tr_ingest__lex_header(const struct tr_ingest__lex *lx,
	    const struct tr_ingest__field *f, size_t n,
	    const char *const *names, size_t n_names, struct tr_err *err);

/* Parse field f, called what in messages, as a double within [min, max].
 * Errors name the field's line and column: "empty field 'what'",
 * "what 'x' is not a number", "what 'nan' is not finite", "what '7' is
 * out of range (min to max)", with "percent?" for a fraction (0 to 1)
 * given as 1.5 to 100.  Returns 0, TR_EPARSE or TR_ERANGE. */
int	tr_ingest__lex_number(const struct tr_ingest__lex *lx,
	    const struct tr_ingest__field *f, const char *what, double min,
	    double max, double *out, struct tr_err *err);

/* Make room for need elements of size bytes in array p of *cap
 * elements, doubling up to max (need <= max).  Returns the array, moved
 * perhaps, or NULL when out of memory (p is then still valid). */
void	*tr_ingest__grow(void *p, size_t *cap, size_t need, size_t size,
	    size_t max);

#endif
