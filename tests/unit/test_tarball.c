/* test_tarball.c - the upload unpacker on archives written in memory by
 * libarchive's own writer: files come out byte for byte, every unsafe
 * entry is refused by name, the caps hold while streaming, and what is
 * not a tar or tar.gz is refused. */
#include <archive.h>
#include <archive_entry.h>
#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "ingest/tarball.h"
#include "tests/unit/test.h"

#define ARCHIVE_ROOM	(16u << 20)

/* One entry to write.  data NULL with len > 0 writes len zero bytes. */
struct ent {
	const char	*path;
	int		 type;		/* AE_IFREG, AE_IFDIR, ... */
	const char	*data;
	size_t		 len;
	const char	*hardlink;
	const char	*symlink;
	int		 perm;
};

struct fixture {
	char	base[64];		/* mkdtemp; holds out/ */
	char	out[80];
};

static void
fx_open(struct fixture *f)
{
	snprintf(f->base, sizeof(f->base), "/tmp/tr-tarball.XXXXXX");
	CHECK(mkdtemp(f->base) != NULL);
	snprintf(f->out, sizeof(f->out), "%s/out", f->base);
	CHECK(mkdir(f->out, 0700) == 0);
}

static void
fx_close(struct fixture *f)
{
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(tr_tarball_remove(f->base, &err), 0);
	CHECK(access(f->base, F_OK) != 0);
}

/* An archive of ents in format fmt (ARCHIVE_FORMAT_*) with filter
 * (ARCHIVE_FILTER_NONE, _GZIP, _BZIP2); *len its size.  Caller frees. */
static unsigned char *
build(int fmt, int filter, const struct ent *ents, size_t n, size_t *len)
{
	static const char zeros[4096];
	struct archive *a;
	struct archive_entry *e;
	unsigned char *buf;
	size_t i, left, k;

	*len = 0;
	if ((buf = malloc(ARCHIVE_ROOM)) == NULL || (a = archive_write_new())
	    == NULL) {
		free(buf);
		return NULL;
	}
	CHECK_INT(archive_write_set_format(a, fmt), ARCHIVE_OK);
	if (filter != ARCHIVE_FILTER_NONE)
		CHECK_INT(archive_write_add_filter(a, filter), ARCHIVE_OK);
	CHECK_INT(archive_write_open_memory(a, buf, ARCHIVE_ROOM, len),
	    ARCHIVE_OK);
	for (i = 0; i < n; i++) {
		e = archive_entry_new();
		archive_entry_set_pathname(e, ents[i].path);
		archive_entry_set_filetype(e, (unsigned)ents[i].type);
		archive_entry_set_perm(e, ents[i].perm ? ents[i].perm : 0600);
		archive_entry_set_uid(e, 1234);
		archive_entry_set_mtime(e, 1000000000, 0);
		if (ents[i].hardlink != NULL)
			archive_entry_set_hardlink(e, ents[i].hardlink);
		if (ents[i].symlink != NULL)
			archive_entry_set_symlink(e, ents[i].symlink);
		if (ents[i].type == AE_IFCHR)
			archive_entry_set_rdev(e, makedev(1, 3));
		archive_entry_set_size(e, ents[i].type == AE_IFREG &&
		    ents[i].hardlink == NULL ? (la_int64_t)ents[i].len : 0);
		CHECK_INT(archive_write_header(a, e), ARCHIVE_OK);
		if (ents[i].data != NULL)
			CHECK_INT(archive_write_data(a, ents[i].data,
			    ents[i].len), (long long)ents[i].len);
		else if (ents[i].type == AE_IFREG && ents[i].hardlink == NULL)
			for (left = ents[i].len; left > 0; left -= k) {
				k = left < sizeof(zeros) ? left : sizeof(zeros);
				CHECK_INT(archive_write_data(a, zeros, k),
				    (long long)k);
			}
		archive_entry_free(e);
	}
	CHECK_INT(archive_write_close(a), ARCHIVE_OK);
	archive_write_free(a);
	return buf;
}

/* The bytes of file rel under dir, or NULL; *len its size. */
static unsigned char *
slurp(const char *dir, const char *rel, size_t *len)
{
	char path[512];
	unsigned char *buf;
	struct stat st;
	ssize_t r;
	int fd;

	snprintf(path, sizeof(path), "%s/%s", dir, rel);
	if ((fd = open(path, O_RDONLY | O_NOFOLLOW)) < 0)
		return NULL;
	if (fstat(fd, &st) < 0 || (buf = malloc((size_t)st.st_size + 1)) ==
	    NULL) {
		close(fd);
		return NULL;
	}
	r = read(fd, buf, (size_t)st.st_size + 1);
	close(fd);
	if (r != st.st_size) {
		free(buf);
		return NULL;
	}
	*len = (size_t)r;
	return buf;
}

static int
mode_of(const char *dir, const char *rel)
{
	char path[512];
	struct stat st;

	snprintf(path, sizeof(path), "%s/%s", dir, rel);
	if (lstat(path, &st) < 0)
		return -1;
	return (int)(st.st_mode & 07777) | (S_ISDIR(st.st_mode) ? 01000000 : 0);
}

/* Number of names in dir (without . and ..), -1 if it cannot be read. */
static int
count_dir(const char *dir)
{
	struct dirent *de;
	DIR *d;
	int n = 0;

	if ((d = opendir(dir)) == NULL)
		return -1;
	while ((de = readdir(d)) != NULL)
		if (strcmp(de->d_name, ".") != 0 && strcmp(de->d_name, "..") != 0)
			n++;
	closedir(d);
	return n;
}

static const char manifest[] = "{\"product\": \"lumen-sandwich-70\"}\n";
static const char csv[] = "theta_deg,value\n0,0.24\n10,0.239\n";

static void
bytes256(char *b)
{
	int i;

	for (i = 0; i < 256; i++)
		b[i] = (char)(255 - i);
}

static void
check_extracted(const char *out, const char *bin)
{
	unsigned char *got;
	size_t len = 0;

	got = slurp(out, "manifest.json", &len);
	CHECK(got != NULL && len == strlen(manifest) &&
	    memcmp(got, manifest, len) == 0);
	free(got);
	got = slurp(out, "data/sphere.csv", &len);
	CHECK(got != NULL && len == strlen(csv) && memcmp(got, csv, len) == 0);
	free(got);
	got = slurp(out, "data/sub/all-bytes.bin", &len);
	CHECK(got != NULL && len == 256 && memcmp(got, bin, 256) == 0);
	free(got);
	/* Modes as documented, whatever the archive said. */
	CHECK_INT(mode_of(out, "manifest.json"), 0644);
	CHECK_INT(mode_of(out, "data/sub/all-bytes.bin"), 0644);
	CHECK_INT(mode_of(out, "data"), 01000000 | 0755);
	CHECK_INT(mode_of(out, "data/sub"), 01000000 | 0755);
	CHECK_INT(count_dir(out), 2);
}

void
tarball_extracts_files(void)
{
	static const int fmts[] = { ARCHIVE_FORMAT_TAR_PAX_RESTRICTED,
	    ARCHIVE_FORMAT_TAR_USTAR, ARCHIVE_FORMAT_TAR_GNUTAR };
	static const int filters[] = { ARCHIVE_FILTER_GZIP,
	    ARCHIVE_FILTER_NONE };
	struct tr_err err = TR_ERR_INIT;
	struct fixture f;
	char bin[256];
	unsigned char *buf;
	size_t len, i, j;

	bytes256(bin);
	{
		/* "./" first, as 'tar -C dir -czf x.tgz .' writes; data/sub
		 * only implied by its file; an executable file. */
		const struct ent ents[] = {
			{ "./", AE_IFDIR, NULL, 0, NULL, NULL, 0700 },
			{ "./manifest.json", AE_IFREG, manifest,
			    strlen(manifest), NULL, NULL, 0755 },
			{ "./data/", AE_IFDIR, NULL, 0, NULL, NULL, 0700 },
			{ "./data/sphere.csv", AE_IFREG, csv, strlen(csv),
			    NULL, NULL, 0 },
			{ "data/sub/all-bytes.bin", AE_IFREG, bin, 256,
			    NULL, NULL, 04777 },
		};

		for (i = 0; i < 3; i++)
			for (j = 0; j < 2; j++) {
				fx_open(&f);
				buf = build(fmts[i], filters[j], ents, 5, &len);
				CHECK(buf != NULL && len > 0);
				CHECK_INT(tr_tarball_extract(buf, len, f.out,
				    NULL, &err), 0);
				if (err.code != 0)
					fprintf(stderr, "  %s: %s\n",
					    err.where, err.msg);
				check_extracted(f.out, bin);
				free(buf);
				fx_close(&f);
			}
	}
}

/* The same archive from a file descriptor (as the server streams an
 * upload to a temporary file): the same files, and an empty file is
 * refused as an empty upload. */
void
tarball_extracts_from_fd(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct fixture f;
	char bin[256], path[128];
	unsigned char *buf;
	size_t len;
	int fd;
	const struct ent ents[] = {
		{ "manifest.json", AE_IFREG, manifest, strlen(manifest), NULL,
		    NULL, 0644 },
		{ "data/sphere.csv", AE_IFREG, csv, strlen(csv), NULL, NULL,
		    0644 },
		{ "data/sub/all-bytes.bin", AE_IFREG, bin, 256, NULL, NULL,
		    0644 },
	};

	bytes256(bin);
	fx_open(&f);
	buf = build(ARCHIVE_FORMAT_TAR_PAX_RESTRICTED, ARCHIVE_FILTER_GZIP,
	    ents, 3, &len);
	CHECK(buf != NULL && len > 0);
	snprintf(path, sizeof(path), "%s/body-XXXXXX", f.base);
	fd = mkstemp(path);
	CHECK(fd >= 0);
	unlink(path);
	CHECK(write(fd, buf, len) == (ssize_t)len);
	CHECK(lseek(fd, 0, SEEK_SET) == 0);
	CHECK_INT(tr_tarball_extract_fd(fd, f.out, NULL, &err), 0);
	check_extracted(f.out, bin);
	close(fd);
	free(buf);
	fx_close(&f);

	fx_open(&f);
	snprintf(path, sizeof(path), "%s/empty-XXXXXX", f.base);
	fd = mkstemp(path);
	CHECK(fd >= 0);
	unlink(path);
	CHECK_INT(tr_tarball_extract_fd(fd, f.out, NULL, &err), TR_EPARSE);
	CHECK_CONTAINS(err.msg, "empty upload");
	close(fd);
	fx_close(&f);
}

void
tarball_long_names(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct fixture f;
	unsigned char *buf, *got;
	char name[300], deep[2 * TR_TARBALL_MAX_DEPTH + 8];
	size_t len, glen = 0, i;

	/* 200 bytes: beyond ustar's 100, through a pax header. */
	memset(name, 'n', 200);
	memcpy(name, "d/", 2);
	name[200] = '\0';
	memset(deep, 0, sizeof(deep));
	for (i = 0; i < TR_TARBALL_MAX_DEPTH; i++)
		memcpy(deep + 2 * i, i + 1 < TR_TARBALL_MAX_DEPTH ? "a/" :
		    "f", 2);
	{
		const struct ent ents[] = {
			{ name, AE_IFREG, csv, strlen(csv), NULL, NULL, 0 },
			{ deep, AE_IFREG, csv, 3, NULL, NULL, 0 },
		};

		fx_open(&f);
		buf = build(ARCHIVE_FORMAT_TAR_PAX_RESTRICTED,
		    ARCHIVE_FILTER_GZIP, ents, 2, &len);
		CHECK_INT(tr_tarball_extract(buf, len, f.out, NULL, &err), 0);
		got = slurp(f.out, name, &glen);
		CHECK(got != NULL && glen == strlen(csv));
		free(got);
		got = slurp(f.out, deep, &glen);
		CHECK(got != NULL && glen == 3 && memcmp(got, "the", 3) == 0);
		free(got);
		free(buf);
		fx_close(&f);
	}
}

/* Extract a one-entry (or two-entry) archive that must be refused with
 * code, where "upload.tar.gz: entry 'shown'" and msg containing why;
 * nothing may appear next to out/. */
static void
refused(const struct ent *ents, size_t n, int fmt, int code,
    const char *shown, const char *why, const struct tr_tarball_limits *lim)
{
	struct tr_err err = TR_ERR_INIT;
	struct fixture f;
	unsigned char *buf;
	char where[256];
	size_t len;

	fx_open(&f);
	buf = build(fmt, ARCHIVE_FILTER_GZIP, ents, n, &len);
	CHECK(buf != NULL);
	CHECK_INT(tr_tarball_extract(buf, len, f.out, lim, &err), code);
	snprintf(where, sizeof(where), "upload.tar.gz: entry '%s'", shown);
	CHECK_STR(err.where, where);
	CHECK_CONTAINS(err.msg, why);
	CHECK_INT(count_dir(f.base), 1);	/* out/ alone */
	free(buf);
	fx_close(&f);
}

void
tarball_refuses_paths(void)
{
	static const struct {
		const char *path, *shown, *why;
	} bad[] = {
		{ "../x", "../x", "path leaves the archive" },
		{ "/etc/x", "/etc/x", "path leaves the archive" },
		{ "a/../../x", "a/../../x", "path leaves the archive" },
		{ "a/../b", "a/../b", "path leaves the archive" },
		{ "a/..", "a/..", "path leaves the archive" },
		{ "a\\b", "a\\x5cb", "backslash" },
		{ "a\nb", "a\\x0ab", "control character" },
		{ "a\033[2Jb", "a\\x1b[2Jb", "control character" },
		{ "a\xe2\x80\xa8" "b", "a\\xe2\\x80\\xa8" "b",
		    "line separator U+2028" },
		{ "a\xc2\x85" "b", "a\\xc2\\x85" "b",
		    "control character in path (control character U+0085)" },
	};
	size_t i;

	for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		const struct ent ents[] = {
			{ "ok.txt", AE_IFREG, csv, 4, NULL, NULL, 0 },
			{ bad[i].path, AE_IFREG, csv, 4, NULL, NULL, 0 },
		};

		/* ustar: names that are not ASCII go in as bytes. */
		refused(ents, 2, (unsigned char)bad[i].path[1] >= 0x80 ?
		    ARCHIVE_FORMAT_TAR_USTAR : ARCHIVE_FORMAT_TAR_PAX_RESTRICTED,
		    TR_EPARSE, bad[i].shown, bad[i].why, NULL);
	}
}

void
tarball_refuses_types(void)
{
	const struct ent sym[] = {
		{ "link", AE_IFLNK, NULL, 0, NULL, "/etc/passwd", 0777 },
	};
	const struct ent hard[] = {
		{ "a.txt", AE_IFREG, csv, 4, NULL, NULL, 0 },
		{ "b.txt", AE_IFREG, NULL, 0, "a.txt", NULL, 0 },
	};
	const struct ent dev[] = {
		{ "dev/null", AE_IFCHR, NULL, 0, NULL, NULL, 0666 },
	};
	const struct ent fifo[] = {
		{ "pipe", AE_IFIFO, NULL, 0, NULL, NULL, 0666 },
	};

	refused(sym, 1, ARCHIVE_FORMAT_TAR_USTAR, TR_EPARSE, "link",
	    "is a symbolic link; only regular files and directories", NULL);
	refused(hard, 2, ARCHIVE_FORMAT_TAR_USTAR, TR_EPARSE, "b.txt",
	    "is a hard link", NULL);
	refused(dev, 1, ARCHIVE_FORMAT_TAR_USTAR, TR_EPARSE, "dev/null",
	    "is a character device", NULL);
	refused(fifo, 1, ARCHIVE_FORMAT_TAR_PAX_RESTRICTED, TR_EPARSE, "pipe",
	    "is a FIFO", NULL);
}

void
tarball_refuses_duplicates(void)
{
	const struct ent twice[] = {
		{ "m.json", AE_IFREG, csv, 4, NULL, NULL, 0 },
		{ "./m.json", AE_IFREG, csv, 5, NULL, NULL, 0 },
	};
	const struct ent dirs[] = {
		{ "d/", AE_IFDIR, NULL, 0, NULL, NULL, 0 },
		{ "d", AE_IFDIR, NULL, 0, NULL, NULL, 0 },
	};
	const struct ent file_dir[] = {
		{ "d/f", AE_IFREG, csv, 4, NULL, NULL, 0 },
		{ "d", AE_IFREG, csv, 4, NULL, NULL, 0 },
	};
	const struct ent dir_file[] = {
		{ "f", AE_IFREG, csv, 4, NULL, NULL, 0 },
		{ "f/g", AE_IFREG, csv, 4, NULL, NULL, 0 },
	};

	refused(twice, 2, ARCHIVE_FORMAT_TAR_USTAR, TR_EPARSE, "./m.json",
	    "duplicate name", NULL);
	refused(dirs, 2, ARCHIVE_FORMAT_TAR_USTAR, TR_EPARSE, "d/",
	    "duplicate name", NULL);
	refused(file_dir, 2, ARCHIVE_FORMAT_TAR_USTAR, TR_EPARSE, "d",
	    "a directory of that name", NULL);
	refused(dir_file, 2, ARCHIVE_FORMAT_TAR_USTAR, TR_EPARSE, "f/g",
	    "'f' is in the archive as a file", NULL);
}

void
tarball_limits(void)
{
	struct tr_tarball_limits lim;
	const struct ent four[] = {
		{ "1", AE_IFREG, csv, 1, NULL, NULL, 0 },
		{ "d/", AE_IFDIR, NULL, 0, NULL, NULL, 0 },
		{ "d/3", AE_IFREG, csv, 1, NULL, NULL, 0 },
		{ "4", AE_IFREG, csv, 1, NULL, NULL, 0 },
	};
	const struct ent bomb[] = {
		{ "manifest.json", AE_IFREG, manifest, strlen(manifest), NULL,
		    NULL, 0 },
		{ "zeros.bin", AE_IFREG, NULL, 8u << 20, NULL, NULL, 0 },
	};
	/* Each under max_file, together over max_total: caught while
	 * streaming the third. */
	const struct ent many[] = {
		{ "a", AE_IFREG, NULL, 600u << 10, NULL, NULL, 0 },
		{ "b", AE_IFREG, NULL, 600u << 10, NULL, NULL, 0 },
		{ "c", AE_IFREG, NULL, 600u << 10, NULL, NULL, 0 },
	};
	struct tr_err err = TR_ERR_INIT;
	struct fixture f;
	unsigned char *buf;
	struct stat st;
	char path[128];
	size_t len;

	tr_tarball_limits_default(&lim);
	CHECK(lim.max_entries >= 8192 && lim.max_file >= (64u << 20) &&
	    lim.max_total >= lim.max_file);
	lim.max_entries = 3;
	refused(four, 4, ARCHIVE_FORMAT_TAR_USTAR, TR_ETOOBIG, "4",
	    "more than 3 entries", &lim);

	tr_tarball_limits_default(&lim);
	lim.max_file = 1u << 20;
	fx_open(&f);
	buf = build(ARCHIVE_FORMAT_TAR_PAX_RESTRICTED, ARCHIVE_FILTER_GZIP,
	    bomb, 2, &len);
	CHECK(len < 64 * 1024);			/* over 100:1 */
	CHECK_INT(tr_tarball_extract(buf, len, f.out, &lim, &err), TR_ETOOBIG);
	CHECK_STR(err.where, "upload.tar.gz: entry 'zeros.bin'");
	CHECK_CONTAINS(err.msg, "above the limit of 1048576");
	snprintf(path, sizeof(path), "%s/zeros.bin", f.out);
	CHECK(stat(path, &st) < 0 || st.st_size <= (off_t)lim.max_file);
	free(buf);
	fx_close(&f);

	lim.max_total = 3u << 19;		/* 1.5 MiB */
	fx_open(&f);
	buf = build(ARCHIVE_FORMAT_TAR_USTAR, ARCHIVE_FILTER_GZIP, many, 3,
	    &len);
	CHECK_INT(tr_tarball_extract(buf, len, f.out, &lim, &err), TR_ETOOBIG);
	CHECK_STR(err.where, "upload.tar.gz: entry 'c'");
	CHECK_CONTAINS(err.msg, "in all");
	snprintf(path, sizeof(path), "%s/c", f.out);
	/* Stopped at the cap: c holds at most 1536 - 2 * 600 KiB. */
	CHECK(stat(path, &st) < 0 || st.st_size <= (off_t)(336u << 10));
	free(buf);
	fx_close(&f);
}

void
tarball_refuses_junk(void)
{
	const struct ent ents[] = {
		{ "manifest.json", AE_IFREG, manifest, strlen(manifest), NULL,
		    NULL, 0 },
		{ "big.bin", AE_IFREG, NULL, 100000, NULL, NULL, 0 },
		{ "data.csv", AE_IFREG, csv, strlen(csv), NULL, NULL, 0 },
	};
	struct tr_err err = TR_ERR_INIT;
	struct fixture f;
	unsigned char *buf, junk[4096];
	size_t len, i, cut;
	uint32_t s = 12345;

	/* Truncated inside the second entry, with and without gzip. */
	for (i = 0; i < 2; i++) {
		fx_open(&f);
		buf = build(ARCHIVE_FORMAT_TAR_USTAR, i ? ARCHIVE_FILTER_GZIP :
		    ARCHIVE_FILTER_NONE, ents, 3, &len);
		cut = i ? len / 2 : 512 + 512 + 512 + 5000;
		CHECK_INT(tr_tarball_extract(buf, cut, f.out, NULL, &err),
		    TR_EPARSE);
		CHECK_CONTAINS(err.where, "upload.tar.gz");
		CHECK_CONTAINS(err.msg, "truncated");
		free(buf);
		fx_close(&f);
	}

	/* Garbage. */
	for (i = 0; i < sizeof(junk); i++) {
		s = s * 1664525u + 1013904223u;
		junk[i] = (unsigned char)(s >> 24);
	}
	fx_open(&f);
	CHECK_INT(tr_tarball_extract(junk, sizeof(junk), f.out, NULL, &err),
	    TR_EPARSE);
	CHECK_STR(err.where, "upload.tar.gz");
	CHECK_CONTAINS(err.msg, "not a tar or tar.gz archive");
	CHECK_INT(tr_tarball_extract(junk, 0, f.out, NULL, &err), TR_EPARSE);
	CHECK_CONTAINS(err.msg, "empty upload");
	CHECK_INT(count_dir(f.out), 0);

	/* Zip, and a bzip2 tar: formats and filters not enabled. */
	buf = build(ARCHIVE_FORMAT_ZIP, ARCHIVE_FILTER_NONE, ents, 1, &len);
	CHECK_INT(tr_tarball_extract(buf, len, f.out, NULL, &err), TR_EPARSE);
	CHECK_CONTAINS(err.msg, "not a tar or tar.gz archive");
	free(buf);
	buf = build(ARCHIVE_FORMAT_TAR_USTAR, ARCHIVE_FILTER_BZIP2, ents, 1,
	    &len);
	CHECK_INT(tr_tarball_extract(buf, len, f.out, NULL, &err), TR_EPARSE);
	CHECK_CONTAINS(err.msg, "not a tar or tar.gz archive");
	free(buf);
	CHECK_INT(count_dir(f.out), 0);
	fx_close(&f);
}

void
tarball_target_dir(void)
{
	const struct ent ents[] = {
		{ "m.json", AE_IFREG, manifest, strlen(manifest), NULL, NULL,
		    0 },
	};
	struct tr_err err = TR_ERR_INIT;
	struct fixture f;
	unsigned char *buf;
	char path[128];
	size_t len;

	fx_open(&f);
	buf = build(ARCHIVE_FORMAT_TAR_USTAR, ARCHIVE_FILTER_GZIP, ents, 1,
	    &len);
	CHECK_INT(tr_tarball_extract(buf, len, f.base, NULL, &err), TR_EUSAGE);
	CHECK_CONTAINS(err.msg, "not empty");
	snprintf(path, sizeof(path), "%s/none", f.base);
	CHECK_INT(tr_tarball_extract(buf, len, path, NULL, &err), TR_EIO);
	free(buf);
	fx_close(&f);
}

void
tarball_remove_keeps_link_targets(void)
{
	struct tr_err err = TR_ERR_INIT;
	struct fixture f, keep;
	char path[128];
	size_t len;
	unsigned char *got;

	/* A symbolic link in the tree is removed, not followed. */
	fx_open(&f);
	fx_open(&keep);
	snprintf(path, sizeof(path), "%s/out/kept", keep.base);
	CHECK(close(open(path, O_WRONLY | O_CREAT, 0644)) == 0);
	snprintf(path, sizeof(path), "%s/out/up", f.base);
	CHECK(symlink(keep.out, path) == 0);
	snprintf(path, sizeof(path), "%s/out/d/e", f.base);
	CHECK(mkdir(path, 0755) < 0);		/* d absent */
	CHECK_INT(tr_tarball_remove(f.base, &err), 0);
	CHECK(access(f.base, F_OK) != 0);
	got = slurp(keep.out, "kept", &len);
	CHECK(got != NULL && len == 0);
	free(got);
	CHECK_INT(tr_tarball_remove(f.base, &err), 0);	/* gone: fine */
	fx_close(&keep);
}

/* A ustar header block by hand (POSIX pax, "ustar Interchange Format"). */
static void
ustar_header(unsigned char *h, const char *name, char type, size_t size)
{
	unsigned sum = 0;
	size_t i;

	memset(h, 0, 512);
	memcpy(h, name, strlen(name));
	memcpy(h + 100, "0000644", 7);
	memcpy(h + 108, "0000000", 7);
	memcpy(h + 116, "0000000", 7);
	snprintf((char *)h + 124, 12, "%011zo", size);
	memcpy(h + 136, "14000000000", 11);
	h[156] = (unsigned char)type;
	memcpy(h + 257, "ustar", 6);
	memcpy(h + 263, "00", 2);
	memset(h + 148, ' ', 8);
	for (i = 0; i < 512; i++)
		sum += h[i];
	snprintf((char *)h + 148, 8, "%06o", sum);
}

void
tarball_utf8_names(void)
{
	static const char cafe[] = "caf\303\251/\316\273.csv";	/* café/λ.csv */
	struct tr_err err = TR_ERR_INIT;
	struct fixture f;
	unsigned char buf[6 * 512], *got;
	char rec[64];
	size_t glen = 0;
	int n;
	const struct ent bad[] = {
		{ "ok", AE_IFREG, csv, 2, NULL, NULL, 0 },
		{ "\377.csv", AE_IFREG, csv, 2, NULL, NULL, 0 },
	};

	/* A pax 'x' header naming the file in UTF-8, which libarchive
	 * cannot convert to the C locale the library runs in. */
	n = (int)strlen(" path=\n") + (int)strlen(cafe);
	n += snprintf(NULL, 0, "%d", n + 2);
	snprintf(rec, sizeof(rec), "%d path=%s\n", n, cafe);
	CHECK_INT(strlen(rec), n);
	memset(buf, 0, sizeof(buf));
	ustar_header(buf, "PaxHeaders/x", 'x', strlen(rec));
	memcpy(buf + 512, rec, strlen(rec));
	ustar_header(buf + 1024, "cafe.csv", '0', strlen(csv));
	memcpy(buf + 1536, csv, strlen(csv));
	fx_open(&f);
	CHECK_INT(tr_tarball_extract(buf, sizeof(buf), f.out, NULL, &err), 0);
	if (err.code != 0)
		fprintf(stderr, "  %s: %s\n", err.where, err.msg);
	got = slurp(f.out, cafe, &glen);
	CHECK(got != NULL && glen == strlen(csv) && memcmp(got, csv, glen) == 0);
	free(got);
	CHECK_INT(count_dir(f.out), 1);
	fx_close(&f);

	refused(bad, 2, ARCHIVE_FORMAT_TAR_USTAR, TR_EPARSE, "\\xff.csv",
	    "path is not UTF-8", NULL);
}
