/* image.h - decoding and encoding raster images with OpenImageIO: the
 * luminance images of camera-based goniophotometry (ingest/lumimg.c) and
 * the report's maps (export/btdfmap.c).  A C interface to common/image.cc,
 * which is built as the plugin transreg-image.so and loaded on first use
 * (common/image.c says why and where from); without it every call fails
 * with TR_ENOTFOUND "no image support: ...".  No C++ exception crosses
 * it, every failure is a message in err.
 *
 * Everything works on memory, never on paths: the bytes decoded are the
 * bytes the registry stores, and an encoded image is a buffer the caller
 * writes or bundles.  Pixels are float, row 0 at the top, channels
 * interleaved.  Nothing here holds state between calls. */
#ifndef TR_COMMON_IMAGE_H
#define TR_COMMON_IMAGE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#include "common/err.h"		/* no guards of its own for C++ */

#define TR_IMAGE_MAX_SIDE	8192	/* pixels, width or height */

/* A decoded single-channel image: width * height floats, row-major. */
struct tr_image {
	size_t	 width, height;
	float	*pix;			/* malloc'ed */
};

enum tr_image_flags {
	/* The file must hold floating-point pixels (half, float, double):
	 * a calibrated luminance image, not an 8- or 16-bit picture. */
	TR_IMAGE_FLOAT = 1 << 0
};

/* Decode the image of len bytes at data; name (its file name, whose
 * extension picks the reader, e.g. ".exr", ".hdr", ".tif", ".png") is
 * used in messages.  One channel is taken as it is; two (grey, alpha)
 * as their first; three or four (RGB, RGBA) become the photometric
 * luminance Y = 0.2126 R + 0.7152 G + 0.0722 B (Rec. 709 primaries);
 * other channel counts are refused.  Integer pixels are scaled to 0..1
 * by OpenImageIO.  Only the first subimage is read.  A side above
 * max_side (at most TR_IMAGE_MAX_SIDE; 0 means that) is TR_ETOOBIG.
 * On success *out owns its pixels (tr_image_release); on error it is
 * zeroed.  Returns 0, TR_EPARSE (not an image, unreadable, wrong
 * channels or pixel type), TR_ETOOBIG, TR_ENOMEM or TR_ENOTFOUND (no
 * plugin). */
int	tr_image_decode(const char *name, const unsigned char *data,
	    size_t len, size_t max_side, int flags, struct tr_image *out,
	    struct tr_err *err);
void	tr_image_release(struct tr_image *im);	/* NULL is a no-op */

/* Encode width * height pixels of nch (1 to 8; 1, 3 and 4 for every
 * format, more where the format takes them) interleaved channels
 * as format ext: "png" (8 bits per channel, values 0..1 clamped and
 * rounded), "exr" (32-bit float, ZIP compression, no time stamp),
 * "hdr" (Radiance RGBE; one channel becomes grey RGB) or "tif" (32-bit
 * float, no compression).  The
 * output holds nothing but the pixels and the format's fixed header, so
 * equal pixels give equal bytes.  On success *out (malloc'ed, free()) of
 * *len bytes; returns 0, TR_EUSAGE (bad arguments), TR_ERROR (the
 * encoder failed), TR_ENOMEM or TR_ENOTFOUND (no plugin).  A side may be
 * up to twice TR_IMAGE_MAX_SIDE (so that tests can make an image above
 * the cap). */
int	tr_image_encode(const char *ext, const float *pix, size_t width,
	    size_t height, int nch, unsigned char **out, size_t *len,
	    struct tr_err *err);

/* Whether the plugin can be loaded, as the first call of the two above
 * would find it: 0, or TR_ENOTFOUND "no image support: ..." as they
 * would fail.  For a caller that names images it does not encode yet
 * (export/report.c), so that it says what a full encode would. */
int	tr_image_available(struct tr_err *err);

/* Which plugin this process uses for the calls above, as "PATH SIZE
 * MTIME_NS" or "none", into buf: once one is loaded, the one loaded (it
 * stays loaded for the life of the process, whatever is on disk now);
 * before that, the first candidate file that existed (the order
 * plugin_open tries them) when this process first asked, without loading
 * it.  Found once per process: later calls make no system call.  Returns
 * the identity's generation, which changes (and only then) when a load
 * found another plugin than the one identified before (put in place,
 * removed or replaced meanwhile): an output keyed with an older
 * generation's id is not to be kept under that key.  For a key of what
 * an output depends on (app/export.c).  buf NULL (len 0): the
 * generation alone. */
unsigned long	tr_image_plugin_id(char *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif
