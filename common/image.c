/* image.c - image.h on top of the OpenImageIO plugin.
 *
 * OpenImageIO links some two hundred shared libraries (codecs, OpenCV,
 * FFmpeg, OpenVDB, ...): linked into the program they would cost every
 * transreg command a long start-up, and one of them (libhwy) runs an
 * instruction at load time that valgrind cannot emulate.  So the
 * OpenImageIO side is a plugin, transreg-image.so (common/image.cc),
 * loaded here with dlopen when an image is first decoded or encoded, and
 * left loaded (RTLD_NODELETE): a later dlopen only finds it again, so
 * nothing is cached here.  It is looked for next to the program, then in
 * ../lib/transreg/ beside the program's directory (an installed tree,
 * wherever it was moved), then at the path 'make install' gives it
 * (TR_IMAGE_PLUGIN): common/plugin.h, which the other plugins share. */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/image.h"
#include "common/image_plugin_int.h"
#include "common/plugin.h"

#ifndef TR_IMAGE_PLUGIN
#define TR_IMAGE_PLUGIN	NULL
#endif

#define PLUGIN		"transreg-image.so"
#define PATH_LEN	TR_PLUGIN_PATH_MAX
#define ID_LEN		(PATH_LEN + 128)

/* Which plugin this process uses (tr_image_plugin_id): identified once,
 * on the first call or the first load, and again only when a load finds
 * another than the one identified (gen counts the changes).  Once a
 * plugin is loaded it stays (RTLD_NODELETE: a later dlopen of the same
 * path finds it again, whatever is on disk now), so from then on the id
 * is fixed.  Process-wide because the loaded plugin is. */
static struct {
	pthread_mutex_t	 lock;
	int		 state;		/* 0 unknown, 1 identified, 2 loaded */
	unsigned long	 gen;
	char		 id[ID_LEN];
} ident = { PTHREAD_MUTEX_INITIALIZER, 0, 0, "" };

static int	file_id(const char *path, char *buf, size_t len);
static void	identify_loaded(const char *path, int ok);

struct plugin {
	void				*dl;
	int	(*decode)(const char *, const unsigned char *, size_t, size_t,
		    int, size_t *, size_t *, float **, char *, size_t);
	int	(*encode)(const char *, const float *, size_t, size_t, int,
		    unsigned char **, size_t *, char *, size_t);
};

static int
plugin_open(struct plugin *p, struct tr_err *err)
{
	char path[TR_PLUGIN_PATH_MAX];
	int rc;

	memset(p, 0, sizeof(*p));
	rc = tr_plugin_open("no image support", PLUGIN, TR_IMAGE_PLUGIN,
	    "tr_image_plugin_abi", TR_IMAGE_PLUGIN_ABI, &p->dl, path,
	    sizeof(path), err);
	/* A file loaded is identified, even one of another interface. */
	identify_loaded(path[0] ? path : NULL, path[0] != '\0');
	if (rc < 0)
		return rc;
	if (tr_plugin_sym(p->dl, "tr_image_plugin_decode", &p->decode) < 0 ||
	    tr_plugin_sym(p->dl, "tr_image_plugin_encode", &p->encode) < 0) {
		dlclose(p->dl);
		return tr_err_set(err, TR_ENOTFOUND, "no image support: %s is "
		    "not a plugin of this transreg (interface %d expected)",
		    PLUGIN, TR_IMAGE_PLUGIN_ABI);
	}
	return 0;
}

int
tr_image_decode(const char *name, const unsigned char *data, size_t len,
    size_t max_side, int flags, struct tr_image *out, struct tr_err *err)
{
	struct plugin p;
	char msg[sizeof(err->msg)] = "";
	int rc;

	memset(out, 0, sizeof(*out));
	if (max_side == 0 || max_side > TR_IMAGE_MAX_SIDE)
		max_side = TR_IMAGE_MAX_SIDE;
	if (len == 0)
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "empty image file");
	if ((rc = plugin_open(&p, err)) < 0)
		return rc;
	rc = p.decode(name, data, len, max_side, flags, &out->width,
	    &out->height, &out->pix, msg, sizeof(msg));
	dlclose(p.dl);
	if (rc < 0) {
		tr_image_release(out);
		return rc == TR_ENOMEM ? tr_err_set(err, rc, "out of memory") :
		    tr_err_at(err, rc, name, 0, 0, "%s", msg);
	}
	return 0;
}

void
tr_image_release(struct tr_image *im)
{
	if (im == NULL)
		return;
	free(im->pix);
	im->pix = NULL;
	im->width = im->height = 0;
}

/* "PATH SIZE MTIME_NS" into buf when path is a file; else 0. */
static int
file_id(const char *path, char *buf, size_t len)
{
	struct stat st;

	if (stat(path, &st) != 0 || !S_ISREG(st.st_mode))
		return 0;
	snprintf(buf, len, "%s %lld %lld.%09ld", path, (long long)st.st_size,
	    (long long)st.st_mtim.tv_sec, (long)st.st_mtim.tv_nsec);
	return 1;
}

/* The plugin on disk now, as tr_image_plugin_id names it. */
static void
identify_on_disk(char *buf, size_t len)
{
	char path[TR_PLUGIN_PATH_MAX];
	int i, rc;

	for (i = 0; (rc = tr_plugin_candidate(PLUGIN, TR_IMAGE_PLUGIN, i, path,
	    sizeof(path))) >= 0; i++)
		if (rc == 0 && file_id(path, buf, len))
			return;
	snprintf(buf, len, "none");
}

/* After a load of path (ok) or a failed load of every candidate: the
 * identity becomes what was loaded ("none" when nothing could be), and
 * gen moves on when that is not what was identified before. */
static void
identify_loaded(const char *path, int ok)
{
	char id[ID_LEN];

	pthread_mutex_lock(&ident.lock);
	if (ident.state == 2) {			/* loaded before: it stays */
		pthread_mutex_unlock(&ident.lock);
		return;
	}
	pthread_mutex_unlock(&ident.lock);
	/* The file that was opened, stat'ed after the open: replaced
	 * between the two, the id names the newer file, and a key made
	 * with it is only another key (a miss), never a stale entry. */
	if (!ok || !file_id(path, id, sizeof(id)))
		snprintf(id, sizeof(id), "none");
	pthread_mutex_lock(&ident.lock);
	if (ident.state != 2) {
		if (ident.state == 0 || strcmp(ident.id, id) != 0) {
			snprintf(ident.id, sizeof(ident.id), "%s", id);
			ident.gen++;
		}
		ident.state = ok ? 2 : 1;
	}
	pthread_mutex_unlock(&ident.lock);
}

unsigned long
tr_image_plugin_id(char *buf, size_t len)
{
	char id[ID_LEN];
	unsigned long gen;

	pthread_mutex_lock(&ident.lock);
	if (ident.state == 0) {
		pthread_mutex_unlock(&ident.lock);
		identify_on_disk(id, sizeof(id));
		pthread_mutex_lock(&ident.lock);
		if (ident.state == 0) {		/* no other thread was first */
			snprintf(ident.id, sizeof(ident.id), "%s", id);
			ident.gen++;
			ident.state = 1;
		}
	}
	snprintf(buf, len, "%s", ident.id);
	gen = ident.gen;
	pthread_mutex_unlock(&ident.lock);
	return gen;
}

int
tr_image_available(struct tr_err *err)
{
	struct plugin p;
	int rc;

	if ((rc = plugin_open(&p, err)) < 0)
		return rc;
	dlclose(p.dl);
	return 0;
}

int
tr_image_encode(const char *ext, const float *pix, size_t width,
    size_t height, int nch, unsigned char **out, size_t *len,
    struct tr_err *err)
{
	struct plugin p;
	char msg[sizeof(err->msg)] = "";
	int rc;

	*out = NULL;
	*len = 0;
	/* Up to twice the decoding cap, so that tests can make an image
	 * above it. */
	if (width == 0 || height == 0 || width > 2 * TR_IMAGE_MAX_SIDE ||
	    height > 2 * TR_IMAGE_MAX_SIDE ||
	    nch < 1 || nch > 8)
		return tr_err_set(err, TR_EUSAGE, "cannot encode a %zu x %zu "
		    "image of %d channels", width, height, nch);
	if (strcmp(ext, "png") != 0 && strcmp(ext, "exr") != 0 &&
	    strcmp(ext, "hdr") != 0 && strcmp(ext, "tif") != 0)
		return tr_err_set(err, TR_EUSAGE, "unknown image format '%s' "
		    "(png, exr, hdr, tif)", ext);
	if ((rc = plugin_open(&p, err)) < 0)
		return rc;
	rc = p.encode(ext, pix, width, height, nch, out, len, msg,
	    sizeof(msg));
	dlclose(p.dl);
	if (rc < 0) {
		free(*out);
		*out = NULL;
		*len = 0;
		return tr_err_set(err, rc, "%s", msg);
	}
	return 0;
}
