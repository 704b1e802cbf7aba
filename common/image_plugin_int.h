/* image_plugin_int.h - the entry points of transreg-image.so, the
 * OpenImageIO plugin (common/image.cc) that common/image.c loads with
 * dlopen and dlsym.  Plain C types only: the plugin calls nothing of
 * libtransreg, and reports a failure as a TR_E* code with its message in
 * msg.  Internal (not installed); the entry points keep their
 * tr_image_plugin_* names, which dlsym looks up. */
#ifndef TR_COMMON_IMAGE_PLUGIN_INT_H
#define TR_COMMON_IMAGE_PLUGIN_INT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#include "common/err.h"		/* the TR_E* codes */

#define TR_IMAGE_PLUGIN_ABI	1	/* bumped when a signature changes */

/* TR_IMAGE_PLUGIN_ABI of the plugin. */
int	tr_image_plugin_abi(void);

/* As tr_image_decode (image.h), its checks of the arguments done: *pix
 * (malloc'ed) of *w x *h floats. */
int	tr_image_plugin_decode(const char *name, const unsigned char *data,
	    size_t len, size_t max_side, int flags, size_t *w, size_t *h,
	    float **pix, char *msg, size_t msglen);

/* As tr_image_encode, its checks of the arguments done. */
int	tr_image_plugin_encode(const char *ext, const float *pix,
	    size_t width, size_t height, int nch, unsigned char **out,
	    size_t *len, char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif

#endif
