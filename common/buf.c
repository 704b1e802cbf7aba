/* buf.c - capped buffers and file I/O. */
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/buf.h"

void
tr_buf_init(struct tr_buf *b, size_t max)
{
	b->data = NULL;
	b->len = 0;
	b->cap = 0;
	b->max = max;
}

void
tr_buf_release(struct tr_buf *b)
{
	if (b == NULL)
		return;
	free(b->data);
	tr_buf_init(b, b->max);
}

int
tr_buf_grow(struct tr_buf *b, size_t extra, struct tr_err *err)
{
	size_t need, ncap;
	unsigned char *p;

	if (extra > (size_t)-1 - b->len - 1)
		return tr_err_set(err, TR_ETOOBIG, "buffer size overflow");
	need = b->len + extra + 1;
	if (b->max != 0 && need - 1 > b->max)
		return tr_err_set(err, TR_ETOOBIG,
		    "data larger than the cap of %zu bytes", b->max);
	if (need <= b->cap)
		return 0;
	ncap = b->cap ? b->cap : 256;
	while (ncap < need)
		ncap = ncap > (size_t)-1 / 2 ? need : ncap * 2;
	if (b->max != 0 && ncap > b->max + 1)
		ncap = b->max + 1;
	if ((p = realloc(b->data, ncap)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	b->data = p;
	b->cap = ncap;
	return 0;
}

int
tr_buf_add(struct tr_buf *b, const void *p, size_t n, struct tr_err *err)
{
	int rc;

	if ((rc = tr_buf_grow(b, n, err)) < 0)
		return rc;
	if (n > 0)
		memcpy(b->data + b->len, p, n);
	b->len += n;
	b->data[b->len] = '\0';
	return 0;
}

int
tr_buf_puts(struct tr_buf *b, const char *s, struct tr_err *err)
{
	return tr_buf_add(b, s, strlen(s), err);
}

int
tr_buf_printf(struct tr_buf *b, struct tr_err *err, const char *fmt, ...)
{
	va_list ap;
	int n, rc;

	va_start(ap, fmt);
	n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	if (n < 0)
		return tr_err_set(err, TR_ERROR, "bad format");
	if ((rc = tr_buf_grow(b, (size_t)n, err)) < 0)
		return rc;
	va_start(ap, fmt);
	vsnprintf((char *)b->data + b->len, (size_t)n + 1, fmt, ap);
	va_end(ap);
	b->len += (size_t)n;
	return 0;
}

int
tr_buf_add_f64le(struct tr_buf *b, const double *v, size_t n,
    struct tr_err *err)
{
	size_t i;
	int k, rc;

	if (n > ((size_t)-1) / 16)
		return tr_err_set(err, TR_ETOOBIG, "array too large");
	if ((rc = tr_buf_grow(b, 8 * n, err)) < 0)
		return rc;
	for (i = 0; i < n; i++) {
		unsigned long long u;

		memcpy(&u, &v[i], 8);
		for (k = 0; k < 8; k++)
			b->data[b->len++] = (unsigned char)(u >> (8 * k));
	}
	b->data[b->len] = '\0';
	return 0;
}

void
tr_f64le_decode(const unsigned char *p, size_t n, double *out)
{
	size_t i;
	int k;

	for (i = 0; i < n; i++) {
		unsigned long long u = 0;

		for (k = 7; k >= 0; k--)
			u = (u << 8) | p[8 * i + (size_t)k];
		memcpy(&out[i], &u, 8);
	}
}

int
tr_file_read(const char *path, size_t max, struct tr_buf *b,
    struct tr_err *err)
{
	FILE *fp = NULL;
	struct stat st;
	size_t n;
	int fd, rc = 0;

	if (max == 0)
		max = b->max;
	/* O_NONBLOCK: a FIFO must not hang the reader before fstat. */
	if ((fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC)) < 0)
		return tr_err_sys(err, TR_EIO, path, "cannot open file");
	if (fstat(fd, &st) < 0) {
		rc = tr_err_sys(err, TR_EIO, path, "cannot stat file");
		close(fd);
		return rc;
	}
	if (!S_ISREG(st.st_mode)) {
		close(fd);
		return tr_err_at(err, TR_EIO, path, 0, 0, "not a regular file");
	}
	if (max != 0 && (unsigned long long)st.st_size > max) {
		close(fd);
		return tr_err_at(err, TR_ETOOBIG, path, 0, 0,
		    "file is %lld bytes, above the cap of %zu bytes",
		    (long long)st.st_size, max);
	}
	if ((fp = fdopen(fd, "rb")) == NULL) {
		rc = tr_err_sys(err, TR_EIO, path, "cannot open file");
		close(fd);
		return rc;
	}
	b->len = 0;
	b->max = max;
	if ((rc = tr_buf_grow(b, (size_t)st.st_size, err)) < 0)
		goto done;
	for (;;) {
		unsigned char chunk[65536];

		n = fread(chunk, 1, sizeof(chunk), fp);
		if (n > 0 && (rc = tr_buf_add(b, chunk, n, err)) < 0) {
			if (rc == TR_ETOOBIG)
				tr_err_at(err, TR_ETOOBIG, path, 0, 0,
				    "file is above the cap of %zu bytes", max);
			goto done;
		}
		if (n < sizeof(chunk))
			break;
	}
	if (ferror(fp)) {
		rc = tr_err_sys(err, TR_EIO, path, "read error");
		goto done;
	}
	if (b->data == NULL && (rc = tr_buf_grow(b, 0, err)) < 0)
		goto done;
	b->data[b->len] = '\0';
	/* A file is read whole and kept: give back the doubling's slack
	 * (up to half the buffer; a submission holds all its files). */
	if (b->cap - b->len - 1 > 4096) {
		unsigned char *p = realloc(b->data, b->len + 1);

		if (p != NULL) {
			b->data = p;
			b->cap = b->len + 1;
		}
	}
done:
	fclose(fp);
	return rc;
}

int
tr_file_write_atomic(const char *path, const void *data, size_t len,
    struct tr_err *err)
{
	char tmp[4096];
	FILE *fp;
	int n;

	n = snprintf(tmp, sizeof(tmp), "%s.tmp", path);
	if (n < 0 || (size_t)n >= sizeof(tmp))
		return tr_err_at(err, TR_EIO, path, 0, 0, "path too long");
	if ((fp = fopen(tmp, "wb")) == NULL)
		return tr_err_sys(err, TR_EIO, tmp, "cannot create file");
	if ((len > 0 && fwrite(data, 1, len, fp) != len) || fflush(fp) != 0 ||
	    fsync(fileno(fp)) != 0) {
		tr_err_sys(err, TR_EIO, tmp, "write failed");
		fclose(fp);
		unlink(tmp);
		return TR_EIO;
	}
	if (fclose(fp) != 0) {
		tr_err_sys(err, TR_EIO, tmp, "write failed");
		unlink(tmp);
		return TR_EIO;
	}
	if (rename(tmp, path) != 0) {
		tr_err_sys(err, TR_EIO, path, "cannot rename '%s'", tmp);
		unlink(tmp);
		return TR_EIO;
	}
	return 0;
}
