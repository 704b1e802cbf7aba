/* stub_image.c - common/image.h for the fuzz targets, which are built
 * from the C sources alone (no C++, no OpenImageIO): every decode fails
 * cleanly, as an unreadable image would.  The geometry behind it is
 * fuzzed directly (fuzz_lumimg.c). */
#include <stdlib.h>

#include "common/image.h"

int
tr_image_decode(const char *name, const unsigned char *data, size_t len,
    size_t max_side, int flags, struct tr_image *out, struct tr_err *err)
{
	(void)data;
	(void)len;
	(void)max_side;
	(void)flags;
	out->width = out->height = 0;
	out->pix = NULL;
	return tr_err_at(err, TR_EPARSE, name, 0, 0, "cannot read the image: "
	    "no image decoder in the fuzz build");
}

void
tr_image_release(struct tr_image *im)
{
	if (im == NULL)
		return;
	free(im->pix);
	im->pix = NULL;
}

int
tr_image_encode(const char *ext, const float *pix, size_t width,
    size_t height, int nch, unsigned char **out, size_t *len,
    struct tr_err *err)
{
	(void)pix;
	(void)width;
	(void)height;
	(void)nch;
	*out = NULL;
	*len = 0;
	return tr_err_set(err, TR_EUSAGE, "no '%s' encoder in the fuzz build",
	    ext);
}
