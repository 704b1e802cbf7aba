/* fuzz_tarball.c - libFuzzer target for the upload unpacker: each input
 * is extracted into a fresh mkdtemp directory (small caps, so that a
 * bomb stops quickly), which must then hold only regular files and
 * directories, with nothing beside it; then it is removed. */
#include <dirent.h>
#include <fcntl.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ingest/tarball.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Abort unless everything below dir is a regular file or directory. */
static void
walk(int dir, int depth)
{
	struct dirent *de;
	struct stat st;
	DIR *d;
	int fd;

	if (depth > TR_TARBALL_MAX_DEPTH + 1)
		abort();
	if ((d = fdopendir(dir)) == NULL)
		abort();
	while ((de = readdir(d)) != NULL) {
		if (strcmp(de->d_name, ".") == 0 ||
		    strcmp(de->d_name, "..") == 0)
			continue;
		if (fstatat(dirfd(d), de->d_name, &st,
		    AT_SYMLINK_NOFOLLOW) < 0)
			abort();
		if (S_ISDIR(st.st_mode)) {
			fd = openat(dirfd(d), de->d_name, O_RDONLY |
			    O_DIRECTORY | O_NOFOLLOW);
			if (fd < 0)
				abort();
			walk(fd, depth + 1);
		} else if (!S_ISREG(st.st_mode) || (st.st_mode & 07777) !=
		    0644) {
			abort();
		}
	}
	closedir(d);
}

static int
count(const char *dir)
{
	struct dirent *de;
	DIR *d;
	int n = 0;

	if ((d = opendir(dir)) == NULL)
		abort();
	while ((de = readdir(d)) != NULL)
		n++;
	closedir(d);
	return n;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_tarball_limits lim;
	struct tr_err err = TR_ERR_INIT;
	char base[64], out[80];
	int fd;

	snprintf(base, sizeof(base), "%s/fuzz-tarball.XXXXXX",
	    getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
	if (mkdtemp(base) == NULL)
		abort();
	snprintf(out, sizeof(out), "%s/out", base);
	if (mkdir(out, 0700) < 0)
		abort();
	lim.max_entries = 256;
	lim.max_file = 1u << 20;
	lim.max_total = 4u << 20;
	(void)tr_tarball_extract(data, size, out, &lim, &err);
	if (count(base) != 3)			/* ".", "..", "out" */
		abort();
	if ((fd = open(out, O_RDONLY | O_DIRECTORY | O_NOFOLLOW)) < 0)
		abort();
	walk(fd, 0);
	if (tr_tarball_remove(base, &err) < 0)
		abort();
	return 0;
}
