/* tarball.h - unpacking an uploaded .tar or .tar.gz (libarchive) into a
 * directory, safely: regular files and directories only, every path
 * checked before anything is written, nothing followed, sizes capped
 * while streaming. */
#ifndef TR_INGEST_TARBALL_H
#define TR_INGEST_TARBALL_H

#include <stddef.h>
#include <stdint.h>

#include "common/err.h"

/* How errors name the archive: "upload.tar.gz: entry 'a/b': ...". */
#define TR_TARBALL_NAME		"upload.tar.gz"

/* Limits on a pathname, fixed (not in tr_tarball_limits). */
#define TR_TARBALL_MAX_PATH	1024	/* bytes */
#define TR_TARBALL_MAX_DEPTH	32	/* components */

struct tr_tarball_limits {
	size_t		max_entries;	/* headers, directories included */
	uint64_t	max_total;	/* uncompressed bytes, all files */
	uint64_t	max_file;	/* uncompressed bytes, one file */
};

/* The defaults: TR_MAX_FILES + 1024 entries, TR_MAX_FILE_BYTES per
 * file, 4 times that in all. */
void	tr_tarball_limits_default(struct tr_tarball_limits *l);

/* Extract the .tar/.tar.gz in buf into directory dir (must exist,
 * empty): regular files and directories only; refuses absolute paths,
 * "..", symlinks, hard links, devices, duplicate names, and limits;
 * names the entry in err. Returns 0 or TR_EPARSE/TR_ETOOBIG/TR_EIO. On
 * error dir may hold partial files: the caller removes dir.
 * "." components and a leading "./" are dropped.  Files are 0644,
 * directories 0755; owners, times and extended attributes are ignored.
 * lim NULL means the defaults.  A dir that is not empty is TR_EUSAGE;
 * out of memory is TR_ENOMEM. */
int	tr_tarball_extract(const void *buf, size_t len, const char *dir,
	    const struct tr_tarball_limits *lim, struct tr_err *err);

/* The same for the archive read from fd (from where it stands, to its
 * end; a regular file, whose size says whether it is empty): an upload
 * streamed to a temporary file, never held in memory. */
int	tr_tarball_extract_fd(int fd, const char *dir,
	    const struct tr_tarball_limits *lim, struct tr_err *err);

/* Remove dir and everything under it without following symbolic links
 * (for the caller's clean-up after tr_tarball_extract).  A dir that
 * does not exist is not an error.  Returns 0 or TR_EIO. */
int	tr_tarball_remove(const char *dir, struct tr_err *err);

#endif
