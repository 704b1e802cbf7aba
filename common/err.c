/* err.c - filling in struct tr_err. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "common/err.h"

static void vset(struct tr_err *err, int code, const char *fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));

static void
vset(struct tr_err *err, int code, const char *fmt, va_list ap)
{
	err->code = code;
	vsnprintf(err->msg, sizeof(err->msg), fmt, ap);
}

int
tr_err_set(struct tr_err *err, int code, const char *fmt, ...)
{
	va_list ap;

	if (err == NULL)
		return code;
	err->where[0] = '\0';
	err->sys_errno = 0;
	va_start(ap, fmt);
	vset(err, code, fmt, ap);
	va_end(ap);
	return code;
}

int
tr_err_at(struct tr_err *err, int code, const char *file, long line,
    long col, const char *fmt, ...)
{
	va_list ap;

	if (err == NULL)
		return code;
	if (file == NULL)
		file = "";
	if (line > 0 && col > 0)
		snprintf(err->where, sizeof(err->where), "%s:%ld:%ld", file,
		    line, col);
	else if (line > 0)
		snprintf(err->where, sizeof(err->where), "%s:%ld", file, line);
	else
		snprintf(err->where, sizeof(err->where), "%s", file);
	err->sys_errno = 0;
	va_start(ap, fmt);
	vset(err, code, fmt, ap);
	va_end(ap);
	return code;
}

int
tr_err_field(struct tr_err *err, int code, const char *file,
    const char *field, const char *fmt, ...)
{
	va_list ap;

	if (err == NULL)
		return code;
	if (file != NULL && field != NULL)
		snprintf(err->where, sizeof(err->where), "%s: %s", file, field);
	else if (file != NULL)
		snprintf(err->where, sizeof(err->where), "%s", file);
	else if (field != NULL)
		snprintf(err->where, sizeof(err->where), "%s", field);
	else
		err->where[0] = '\0';
	err->sys_errno = 0;
	va_start(ap, fmt);
	vset(err, code, fmt, ap);
	va_end(ap);
	return code;
}

int
tr_err_sys(struct tr_err *err, int code, const char *path,
    const char *fmt, ...)
{
	va_list ap;
	int saved = errno;

	if (err == NULL)
		return code;
	snprintf(err->where, sizeof(err->where), "%s", path ? path : "");
	err->sys_errno = saved;
	va_start(ap, fmt);
	vset(err, code, fmt, ap);
	va_end(ap);
	return code;
}

void
tr_err_format(const struct tr_err *err, char *buf, unsigned long len)
{
	const char *sys = err->sys_errno ? strerror(err->sys_errno) : NULL;

	if (len == 0)
		return;
	if (err->where[0] != '\0' && sys != NULL)
		snprintf(buf, len, "%s: %s: %s", err->where, err->msg, sys);
	else if (err->where[0] != '\0')
		snprintf(buf, len, "%s: %s", err->where, err->msg);
	else if (sys != NULL)
		snprintf(buf, len, "%s: %s", err->msg, sys);
	else
		snprintf(buf, len, "%s", err->msg);
}

void
tr_err_clear(struct tr_err *err)
{
	if (err == NULL)
		return;
	err->code = 0;
	err->sys_errno = 0;
	err->where[0] = '\0';
	err->msg[0] = '\0';
}
