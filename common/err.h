/* err.h - error reporting: 0 or a negative TR_E* code, details in a
 * struct tr_err the caller owns.  Never allocates. */
#ifndef TR_COMMON_ERR_H
#define TR_COMMON_ERR_H

#include <stdarg.h>

enum tr_errcode {
	TR_OK		= 0,
	TR_ERROR	= -1,	/* generic failure */
	TR_ENOMEM	= -2,	/* out of memory */
	TR_EIO		= -3,	/* read, write, open failed (sys_errno set) */
	TR_EPARSE	= -4,	/* malformed input */
	TR_ERANGE	= -5,	/* value out of range, NaN or inf */
	TR_ETOOBIG	= -6,	/* input above a documented cap */
	TR_ENOTFOUND	= -7,	/* no such product, version, file */
	TR_EEXISTS	= -8,	/* already there */
	TR_EDB		= -9,	/* database engine error */
	TR_EBUSY	= -10,	/* database locked beyond the busy timeout */
	TR_EPERM	= -11,	/* not allowed (ownership, role) */
	TR_EVERIFY	= -12,	/* stored data fails its hash */
	TR_EUSAGE	= -13	/* bad arguments to a library call */
};

struct tr_err {
	int	code;
	int	sys_errno;		/* errno, when code is TR_EIO */
	char	where[256];		/* "file:line:col", "file: field", or "" */
	char	msg[512];
};

#define TR_ERR_INIT { 0, 0, "", "" }

/* Set code and message (printf-style).  Returns code. */
int	tr_err_set(struct tr_err *err, int code, const char *fmt, ...)
	    __attribute__((format(printf, 3, 4)));

/* As tr_err_set, with where = "file:line:col" (line, col <= 0 omitted). */
int	tr_err_at(struct tr_err *err, int code, const char *file, long line,
	    long col, const char *fmt, ...)
	    __attribute__((format(printf, 6, 7)));

/* As tr_err_set, with where = "file: field" (file or field may be NULL). */
int	tr_err_field(struct tr_err *err, int code, const char *file,
	    const char *field, const char *fmt, ...)
	    __attribute__((format(printf, 5, 6)));

/* As tr_err_set, records errno as sys_errno and where = path. */
int	tr_err_sys(struct tr_err *err, int code, const char *path,
	    const char *fmt, ...) __attribute__((format(printf, 4, 5)));

/* Format "where: msg[: strerror]" into buf (always NUL-terminated). */
void	tr_err_format(const struct tr_err *err, char *buf, unsigned long len);

void	tr_err_clear(struct tr_err *err);

#endif
