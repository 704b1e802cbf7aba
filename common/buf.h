/* buf.h - growable byte buffers with a hard maximum, and whole-file reads. */
#ifndef TR_COMMON_BUF_H
#define TR_COMMON_BUF_H

#include <stddef.h>

#include "common/err.h"

struct tr_buf {
	unsigned char	*data;		/* always NUL-terminated when non-NULL */
	size_t		 len;
	size_t		 cap;		/* allocated */
	size_t		 max;		/* growth limit; 0 = unlimited */
};

#define TR_BUF_INIT { NULL, 0, 0, 0 }

void	tr_buf_init(struct tr_buf *b, size_t max);
void	tr_buf_release(struct tr_buf *b);
/* Ensure room for extra more bytes (+ NUL).  TR_ETOOBIG past max. */
int	tr_buf_grow(struct tr_buf *b, size_t extra, struct tr_err *err);
int	tr_buf_add(struct tr_buf *b, const void *p, size_t n,
	    struct tr_err *err);
int	tr_buf_puts(struct tr_buf *b, const char *s, struct tr_err *err);
int	tr_buf_printf(struct tr_buf *b, struct tr_err *err, const char *fmt,
	    ...) __attribute__((format(printf, 3, 4)));
/* Append n doubles as 8-byte little-endian IEEE values. */
int	tr_buf_add_f64le(struct tr_buf *b, const double *v, size_t n,
	    struct tr_err *err);
/* Decode n doubles from 8n little-endian bytes. */
void	tr_f64le_decode(const unsigned char *p, size_t n, double *out);

/* Read all of path into b (b->max is the cap; 0 uses max).  An empty
 * file is allowed here; a file above the cap is TR_ETOOBIG, naming it. */
int	tr_file_read(const char *path, size_t max, struct tr_buf *b,
	    struct tr_err *err);

/* Write data to path atomically: path.tmp, fsync, fclose, rename. */
int	tr_file_write_atomic(const char *path, const void *data, size_t len,
	    struct tr_err *err);

#endif
