/* tarball.c - unpack an uploaded .tar/.tar.gz with libarchive, refusing
 * anything that could write outside the target directory or fill the
 * disk.  Only the gzip filter and the tar formats (ustar, pax, GNU) are
 * enabled: every other reader libarchive has is attack surface we do not
 * need.  Paths are checked as strings before anything is created, and
 * then created one component at a time with openat(O_NOFOLLOW) and
 * mkdirat() below a directory descriptor, so a symbolic link on disk is
 * never followed either. */
#include <archive.h>
#include <archive_entry.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/model.h"
#include "common/textw.h"
#include "ingest/tarball.h"

#define CHUNK		(64 * 1024)	/* bytes per archive_read_data */
#define MAX_COMPONENT	255		/* bytes, NAME_MAX on Linux */
#define SHOWN		80		/* bytes of a name quoted in errors */
#define MAX_RM_DEPTH	256		/* directory levels tr_tarball_remove */
/* Header and padding bytes allowed per entry on top of max_total, to
 * bound how far the decompressed stream may run (pax headers included). */
#define ENTRY_OVERHEAD	8192

/* A set of the normalised names seen, to refuse duplicates: open
 * addressing, at most half full; bounded by max_entries. */
struct names {
	char	**slot;
	size_t	  cap;
	size_t	  n;
};

struct xt {
	struct archive			*a;
	int				 root;
	const struct tr_tarball_limits	*lim;
	struct tr_err			*err;
	struct names			 seen;
	uint64_t			 total;		/* file bytes written */
	uint64_t			 max_stream;	/* decompressed cap */
	size_t				 entries;
	char				 shown[SHOWN * 4 + 8];
	char				 path[TR_TARBALL_MAX_PATH + 1];
	char				 split[TR_TARBALL_MAX_PATH + 1];
	const char			*comp[TR_TARBALL_MAX_DEPTH];
	size_t				 ncomp;
	unsigned char			*chunk;
};

static int entry_err(struct xt *x, int code, int sys, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

void
tr_tarball_limits_default(struct tr_tarball_limits *l)
{
	l->max_entries = TR_MAX_FILES + 1024;
	l->max_file = TR_MAX_FILE_BYTES;
	l->max_total = 4 * (uint64_t)TR_MAX_FILE_BYTES;
}

/* Quote raw for a message: printable ASCII as is, other bytes as \xNN,
 * cut after SHOWN bytes. */
static void
show(char *out, size_t outlen, const char *raw)
{
	static const char hex[] = "0123456789abcdef";
	size_t i, o = 0;
	unsigned char c;

	for (i = 0; raw[i] != '\0' && o + 8 < outlen; i++) {
		if (i == SHOWN) {
			memcpy(out + o, "...", 3);
			o += 3;
			break;
		}
		c = (unsigned char)raw[i];
		if (c >= 0x20 && c < 0x7f && c != '\\') {
			out[o++] = (char)c;
		} else {
			out[o++] = '\\';
			out[o++] = 'x';
			out[o++] = hex[c >> 4];
			out[o++] = hex[c & 15];
		}
	}
	out[o] = '\0';
}

/* Fail naming the current entry: "upload.tar.gz: entry 'x': msg". */
static int
entry_err(struct xt *x, int code, int sys, const char *fmt, ...)
{
	char field[sizeof(x->shown) + 16], msg[400];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	if (x->shown[0] != '\0')
		snprintf(field, sizeof(field), "entry '%s'", x->shown);
	else
		snprintf(field, sizeof(field), "entry %zu", x->entries);
	tr_err_field(x->err, code, TR_TARBALL_NAME, field, "%s", msg);
	if (x->err != NULL)
		x->err->sys_errno = sys;
	return code;
}

static uint64_t
hash(const char *s)
{
	uint64_t h = 14695981039346656037ULL;	/* FNV-1a */

	while (*s != '\0')
		h = (h ^ (unsigned char)*s++) * 1099511628211ULL;
	return h;
}

/* Add s: 0 if new, 1 if already there, TR_ENOMEM. */
static int
names_add(struct names *ns, const char *s)
{
	char **old, **nslot;
	size_t i, j, ncap, oldcap;

	if (2 * (ns->n + 1) > ns->cap) {
		ncap = ns->cap ? 2 * ns->cap : 64;
		if ((nslot = calloc(ncap, sizeof(*nslot))) == NULL)
			return TR_ENOMEM;
		old = ns->slot;
		oldcap = ns->cap;
		for (i = 0; i < oldcap; i++) {
			if (old[i] == NULL)
				continue;
			for (j = hash(old[i]) & (ncap - 1); nslot[j] != NULL;
			    j = (j + 1) & (ncap - 1))
				;
			nslot[j] = old[i];
		}
		free(old);
		ns->slot = nslot;
		ns->cap = ncap;
	}
	for (j = hash(s) & (ns->cap - 1); ns->slot[j] != NULL;
	    j = (j + 1) & (ns->cap - 1))
		if (strcmp(ns->slot[j], s) == 0)
			return 1;
	if ((ns->slot[j] = strdup(s)) == NULL)
		return TR_ENOMEM;
	ns->n++;
	return 0;
}

static void
names_free(struct names *ns)
{
	size_t i;

	for (i = 0; i < ns->cap; i++)
		free(ns->slot[i]);
	free(ns->slot);
}

/* Check raw and split it into x->comp; x->path becomes the normalised
 * name.  Returns 0, 1 for the archive's root itself ("./"), or an
 * error. */
static int
normalise(struct xt *x, const char *raw)
{
	size_t len, i, start, o = 0;
	char what[64];
	int dots;

	x->ncomp = 0;
	x->path[0] = '\0';
	if (raw == NULL)
		return entry_err(x, TR_EPARSE, 0, "pathname cannot be read");
	if ((len = strlen(raw)) == 0)
		return entry_err(x, TR_EPARSE, 0, "empty path");
	if (len > TR_TARBALL_MAX_PATH)
		return entry_err(x, TR_EPARSE, 0, "path longer than %d bytes",
		    TR_TARBALL_MAX_PATH);
	if (raw[0] == '/')
		return entry_err(x, TR_EPARSE, 0,
		    "path leaves the archive (absolute path)");
	if (tr_text_check(raw, len, 0, what, sizeof(what)) >= 0)
		return strncmp(what, "invalid", 7) == 0 ?
		    entry_err(x, TR_EPARSE, 0, "path is not UTF-8") :
		    entry_err(x, TR_EPARSE, 0, "control character in path (%s)",
		    what);
	if (strchr(raw, '\\') != NULL)
		return entry_err(x, TR_EPARSE, 0, "backslash in path");
	memcpy(x->split, raw, len + 1);
	for (start = 0; start <= len; start = i + 1) {
		for (i = start; i < len && x->split[i] != '/'; i++)
			;
		x->split[i] = '\0';
		if (i == start)
			continue;		/* "a//b", a trailing "/" */
		dots = i - start <= 2 && strspn(x->split + start, ".") ==
		    i - start;
		if (dots && i - start == 1)
			continue;		/* "." */
		if (dots)
			return entry_err(x, TR_EPARSE, 0,
			    "path leaves the archive ('..' component)");
		if (i - start > MAX_COMPONENT)
			return entry_err(x, TR_EPARSE, 0,
			    "path component longer than %d bytes",
			    MAX_COMPONENT);
		if (x->ncomp == TR_TARBALL_MAX_DEPTH)
			return entry_err(x, TR_EPARSE, 0,
			    "path deeper than %d components",
			    TR_TARBALL_MAX_DEPTH);
		x->comp[x->ncomp++] = x->split + start;
		if (o > 0)
			x->path[o++] = '/';
		memcpy(x->path + o, x->split + start, i - start);
		o += i - start;
		x->path[o] = '\0';
	}
	return x->ncomp == 0 ? 1 : 0;
}

/* Open directory name below dir, creating it (0755) when absent; never
 * through a symbolic link.  *created says whether it was made here. */
static int
subdir(struct xt *x, int dir, const char *name, int *fdp, int *created)
{
	int fd;

	*created = 0;
	for (;;) {
		fd = openat(dir, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW |
		    O_CLOEXEC);
		if (fd >= 0)
			break;
		if (errno == ENOTDIR || errno == ELOOP)
			return entry_err(x, TR_EPARSE, 0, "'%.*s' is in the "
			    "archive as a file, not a directory", SHOWN,
			    name);
		if (errno != ENOENT || *created)
			return entry_err(x, TR_EIO, errno,
			    "cannot open directory");
		if (mkdirat(dir, name, 0755) < 0 && errno != EEXIST)
			return entry_err(x, TR_EIO, errno,
			    "cannot create directory");
		*created = 1;
	}
	if (*created && fchmod(fd, 0755) < 0) {
		close(fd);
		return entry_err(x, TR_EIO, errno, "cannot set mode");
	}
	*fdp = fd;
	return 0;
}

/* The directory holding the last component, opened (or x->root). */
static int
parent(struct xt *x, int *fdp)
{
	int cur = x->root, next, created, rc;
	size_t i;

	for (i = 0; i + 1 < x->ncomp; i++) {
		rc = subdir(x, cur, x->comp[i], &next, &created);
		if (cur != x->root)
			close(cur);
		if (rc < 0)
			return rc;
		cur = next;
	}
	*fdp = cur;
	return 0;
}

static int
write_all(int fd, const unsigned char *p, size_t n)
{
	ssize_t w;

	while (n > 0) {
		if ((w = write(fd, p, n)) < 0) {
			if (errno == EINTR)
				continue;
			return -1;
		}
		p += w;
		n -= (size_t)w;
	}
	return 0;
}

static int
stream_cap(struct xt *x)
{
	if ((uint64_t)archive_filter_bytes(x->a, 0) > x->max_stream)
		return entry_err(x, TR_ETOOBIG, 0, "the archive expands to "
		    "more than %llu bytes",
		    (unsigned long long)x->max_stream);
	return 0;
}

static int
make_dir(struct xt *x)
{
	int dir, fd, created, rc;

	if ((rc = parent(x, &dir)) < 0)
		return rc;
	rc = subdir(x, dir, x->comp[x->ncomp - 1], &fd, &created);
	if (dir != x->root)
		close(dir);
	if (rc < 0)
		return rc;
	/* Made earlier as a parent of a file: set its mode as listed. */
	if (!created && fchmod(fd, 0755) < 0)
		rc = entry_err(x, TR_EIO, errno, "cannot set mode");
	close(fd);
	return rc;
}

static int
make_file(struct xt *x, struct archive_entry *e)
{
	const struct tr_tarball_limits *lim = x->lim;
	uint64_t size = 0;
	la_ssize_t n;
	int dir, fd, rc;

	if (archive_entry_size_is_set(e) && archive_entry_size(e) >= 0 &&
	    (uint64_t)archive_entry_size(e) > lim->max_file)
		return entry_err(x, TR_ETOOBIG, 0, "file of %lld bytes is "
		    "above the limit of %llu", (long long)archive_entry_size(e),
		    (unsigned long long)lim->max_file);
	if ((rc = parent(x, &dir)) < 0)
		return rc;
	fd = openat(dir, x->comp[x->ncomp - 1], O_WRONLY | O_CREAT | O_EXCL |
	    O_NOFOLLOW | O_CLOEXEC, 0644);
	if (fd < 0) {
		rc = errno == EEXIST ? entry_err(x, TR_EPARSE, 0, "a directory "
		    "of that name is in the archive") : entry_err(x, TR_EIO,
		    errno, "cannot create file");
		goto done;
	}
	if (fchmod(fd, 0644) < 0) {
		rc = entry_err(x, TR_EIO, errno, "cannot set mode");
		goto done;
	}
	/* Count while streaming: the header's size is not trusted. */
	while ((n = archive_read_data(x->a, x->chunk, CHUNK)) > 0) {
		size += (uint64_t)n;
		x->total += (uint64_t)n;
		if (size > lim->max_file) {
			rc = entry_err(x, TR_ETOOBIG, 0, "file above the limit "
			    "of %llu bytes", (unsigned long long)lim->max_file);
			goto done;
		}
		if (x->total > lim->max_total) {
			rc = entry_err(x, TR_ETOOBIG, 0, "files above the limit "
			    "of %llu bytes in all",
			    (unsigned long long)lim->max_total);
			goto done;
		}
		if (write_all(fd, x->chunk, (size_t)n) < 0) {
			rc = entry_err(x, TR_EIO, errno, "cannot write file");
			goto done;
		}
		if ((rc = stream_cap(x)) < 0)
			goto done;
	}
	if (n < 0) {
		rc = entry_err(x, TR_EPARSE, 0, "truncated or corrupt: %s",
		    archive_error_string(x->a) ? archive_error_string(x->a) :
		    "read error");
		goto done;
	}
	rc = close(fd) < 0 ? entry_err(x, TR_EIO, errno, "cannot write "
	    "file") : 0;
	fd = -1;
done:
	if (fd >= 0)
		close(fd);
	if (dir != x->root)
		close(dir);
	return rc;
}

static const char *
refused_type(struct archive_entry *e)
{
	if (archive_entry_hardlink(e) != NULL)
		return "a hard link";
	switch (archive_entry_filetype(e)) {
	case AE_IFREG:	return archive_entry_sparse_count(e) > 0 ?
			    "a sparse file" : NULL;
	case AE_IFDIR:	return NULL;
	case AE_IFLNK:	return "a symbolic link";
	case AE_IFCHR:	return "a character device";
	case AE_IFBLK:	return "a block device";
	case AE_IFIFO:	return "a FIFO";
	case AE_IFSOCK:	return "a socket";
	default:	return "of an unknown type";
	}
}

static int
entry(struct xt *x, struct archive_entry *e)
{
	const char *raw, *what;
	int rc;

	/* The bytes of the name; pax names are UTF-8 already. */
	raw = archive_entry_pathname(e);

	show(x->shown, sizeof(x->shown), raw ? raw : "");
	if (++x->entries > x->lim->max_entries)
		return entry_err(x, TR_ETOOBIG, 0, "more than %zu entries",
		    x->lim->max_entries);
	if ((rc = normalise(x, raw)) < 0)
		return rc;
	if ((what = refused_type(e)) != NULL)
		return entry_err(x, TR_EPARSE, 0, "is %s; only regular files "
		    "and directories are allowed", what);
	if (rc == 1) {
		if (archive_entry_filetype(e) != AE_IFDIR)
			return entry_err(x, TR_EPARSE, 0, "empty path");
		return 0;			/* "./": the target itself */
	}
	if ((rc = names_add(&x->seen, x->path)) < 0)
		return tr_err_set(x->err, rc, "out of memory");
	if (rc == 1)
		return entry_err(x, TR_EPARSE, 0, "duplicate name");
	if (archive_entry_filetype(e) == AE_IFDIR)
		return make_dir(x);
	return make_file(x, e);
}

static int
is_empty(struct xt *x, const char *dir)
{
	struct dirent *de;
	DIR *d;
	int fd, found = 0;

	if ((fd = dup(x->root)) < 0)
		return tr_err_sys(x->err, TR_EIO, dir, "cannot read directory");
	if ((d = fdopendir(fd)) == NULL) {
		close(fd);
		return tr_err_sys(x->err, TR_EIO, dir, "cannot read directory");
	}
	while ((de = readdir(d)) != NULL)
		if (strcmp(de->d_name, ".") != 0 && strcmp(de->d_name, "..") != 0)
			found = 1;
	closedir(d);
	if (found)
		return tr_err_field(x->err, TR_EUSAGE, dir, NULL,
		    "directory is not empty");
	return 0;
}

/* The archive in buf (len bytes), or when buf is NULL read from fd. */
static int
extract(const void *buf, size_t len, int fd, const char *dir,
    const struct tr_tarball_limits *lim, struct tr_err *err)
{
	struct tr_tarball_limits def;
	struct archive_entry *e;
	struct xt x;
	int rc, r;

	if (lim == NULL) {
		tr_tarball_limits_default(&def);
		lim = &def;
	}
	memset(&x, 0, sizeof(x));
	x.lim = lim;
	x.err = err;
	x.root = -1;
	x.max_stream = lim->max_total + (uint64_t)lim->max_entries *
	    ENTRY_OVERHEAD + (1u << 20);
	if (len == 0)
		return tr_err_field(err, TR_EPARSE, TR_TARBALL_NAME, NULL,
		    "empty upload, not a tar or tar.gz archive");
	if ((x.root = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC)) < 0)
		return tr_err_sys(err, TR_EIO, dir, "cannot open directory");
	if ((rc = is_empty(&x, dir)) < 0)
		goto done;
	if ((x.chunk = malloc(CHUNK)) == NULL ||
	    (x.a = archive_read_new()) == NULL) {
		rc = tr_err_set(err, TR_ENOMEM, "out of memory");
		goto done;
	}
	/* ARCHIVE_WARN here would mean an external gzip program. */
	if (archive_read_support_filter_gzip(x.a) != ARCHIVE_OK ||
	    archive_read_support_format_tar(x.a) != ARCHIVE_OK) {
		rc = tr_err_set(err, TR_ERROR, "libarchive: %s",
		    archive_error_string(x.a) ? archive_error_string(x.a) :
		    "no built-in gzip or tar support");
		goto done;
	}
	if ((buf != NULL ? archive_read_open_memory(x.a, buf, len) :
	    archive_read_open_fd(x.a, fd, CHUNK)) != ARCHIVE_OK) {
		rc = tr_err_field(err, TR_EPARSE, TR_TARBALL_NAME, NULL,
		    "not a tar or tar.gz archive: %s",
		    archive_error_string(x.a) ? archive_error_string(x.a) :
		    "unrecognised");
		goto done;
	}
	for (;;) {
		r = archive_read_next_header(x.a, &e);
		if (r == ARCHIVE_EOF)
			break;
		/* A warning is mostly a pax (UTF-8) name that libarchive
		 * cannot convert to our C locale; it leaves the bytes, which
		 * entry() checks like any other name (and for UTF-8). */
		if (r == ARCHIVE_WARN && archive_entry_pathname(e) != NULL)
			r = ARCHIVE_OK;
		if (r != ARCHIVE_OK) {
			const char *why = archive_error_string(x.a);

			if (why == NULL)
				why = "unreadable header";
			if (x.entries == 0)
				rc = tr_err_field(err, TR_EPARSE,
				    TR_TARBALL_NAME, NULL, "not a tar or "
				    "tar.gz archive, or corrupt: %s", why);
			else
				rc = entry_err(&x, TR_EPARSE, 0, "truncated or "
				    "corrupt after this entry: %s", why);
			goto done;
		}
		if ((rc = entry(&x, e)) < 0 || (rc = stream_cap(&x)) < 0)
			goto done;
	}
	rc = 0;
done:
	if (x.a != NULL)
		archive_read_free(x.a);
	free(x.chunk);
	names_free(&x.seen);
	if (x.root >= 0)
		close(x.root);
	return rc;
}

int
tr_tarball_extract(const void *buf, size_t len, const char *dir,
    const struct tr_tarball_limits *lim, struct tr_err *err)
{
	return extract(buf != NULL ? buf : "", len, -1, dir, lim, err);
}

int
tr_tarball_extract_fd(int fd, const char *dir,
    const struct tr_tarball_limits *lim, struct tr_err *err)
{
	struct stat sb;

	if (fstat(fd, &sb) < 0)
		return tr_err_sys(err, TR_EIO, TR_TARBALL_NAME, "cannot read "
		    "the upload");
	return extract(NULL, (size_t)sb.st_size, fd, dir, lim, err);
}

/* Remove name below dir (recursively when a directory), never following
 * a symbolic link. */
static int
rm_at(int dir, const char *name, int depth, const char *top,
    struct tr_err *err)
{
	struct dirent *de;
	struct stat st;
	DIR *d;
	int fd, rc = 0;

	if (fstatat(dir, name, &st, AT_SYMLINK_NOFOLLOW) < 0)
		return errno == ENOENT ? 0 : tr_err_sys(err, TR_EIO, top,
		    "cannot remove");
	if (!S_ISDIR(st.st_mode))
		return unlinkat(dir, name, 0) < 0 && errno != ENOENT ?
		    tr_err_sys(err, TR_EIO, top, "cannot remove") : 0;
	if (depth == MAX_RM_DEPTH) {
		errno = ELOOP;
		return tr_err_sys(err, TR_EIO, top, "cannot remove");
	}
	fd = openat(dir, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
	if (fd < 0 || (d = fdopendir(fd)) == NULL) {
		rc = tr_err_sys(err, TR_EIO, top, "cannot remove");
		if (fd >= 0)
			close(fd);
		return rc;
	}
	while (rc == 0 && (de = readdir(d)) != NULL)
		if (strcmp(de->d_name, ".") != 0 && strcmp(de->d_name, "..") != 0)
			rc = rm_at(fd, de->d_name, depth + 1, top, err);
	closedir(d);
	if (rc == 0 && unlinkat(dir, name, AT_REMOVEDIR) < 0 && errno != ENOENT)
		rc = tr_err_sys(err, TR_EIO, top, "cannot remove");
	return rc;
}

int
tr_tarball_remove(const char *dir, struct tr_err *err)
{
	return rm_at(AT_FDCWD, dir, 0, dir, err);
}
