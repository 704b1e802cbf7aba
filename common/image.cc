/* image.cc - the OpenImageIO side of image.h, built as the plugin
 * transreg-image.so that common/image.c loads on first use (image.h says
 * why).  It exports the two entry points of image_plugin.h and calls
 * nothing of libtransreg: failures come back as a code and a message.
 *
 * Decoding reads from memory through an IOMemReader, scanlines in chunks
 * converted to float by OpenImageIO, so that an RGBA image never needs
 * more than a chunk beyond the one-channel result.  Encoding writes to an
 * IOVecOutput.  Every exception, and every OpenImageIO error, stops here
 * and becomes a message. */
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "common/image.h"
#include "common/image_plugin_int.h"

using OIIO::ImageInput;
using OIIO::ImageOutput;
using OIIO::ImageSpec;
using OIIO::TypeDesc;

namespace {

const size_t CHUNK_ROWS = 64;

/* Every call works in its caller's thread: OpenImageIO's guidance for a
 * program (the server) that calls it from many threads, and no pool of
 * worker threads is left running.  Set once, when the plugin is loaded;
 * both are OpenImageIO's own process-wide settings, and constant. */
__attribute__((constructor)) void
single_threaded(void)
{
	try {
		OIIO::attribute("threads", 1);
		OIIO::attribute("exr_threads", -1);
	} catch (...) {
	}
}

/* The plugin's error report: code and message. */
struct fail {
	char	*msg;
	size_t	 len;
};

int say(struct fail *f, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

int
say(struct fail *f, int code, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	std::vsnprintf(f->msg, f->len, fmt, ap);
	va_end(ap);
	return code;
}

/* OpenImageIO's messages end with a newline and may run over lines. */
std::string
tidy(std::string s)
{
	for (char &c : s)
		if (c == '\n' || c == '\r')
			c = ' ';
	while (!s.empty() && s.back() == ' ')
		s.pop_back();
	if (s.empty())
		s = "no reason given";
	return s;
}

bool
is_float(TypeDesc t)
{
	return t.basetype == TypeDesc::HALF || t.basetype == TypeDesc::FLOAT ||
	    t.basetype == TypeDesc::DOUBLE;
}

int
decode(const char *name, const unsigned char *data, size_t len,
    size_t max_side, int flags, size_t *out_w, size_t *out_h, float **out,
    struct fail *f)
{
	OIIO::Filesystem::IOMemReader proxy(data, len);
	std::unique_ptr<ImageInput> in = ImageInput::open(name, nullptr,
	    &proxy);

	if (!in)
		return say(f, TR_EPARSE, "cannot read the "
		    "image: %s", tidy(OIIO::geterror()).c_str());
	in->threads(1);
	const ImageSpec &spec = in->spec();
	if (spec.deep)
		return say(f, TR_EPARSE, "deep images are "
		    "not supported");
	if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1)
		return say(f, TR_EPARSE, "image has no "
		    "pixels or is a volume (%d x %d x %d)", spec.width,
		    spec.height, spec.depth);
	if ((size_t)spec.width > max_side || (size_t)spec.height > max_side)
		return say(f, TR_ETOOBIG, "image is %d x %d "
		    "pixels, above the cap of %zu x %zu", spec.width,
		    spec.height, max_side, max_side);
	int nch = spec.nchannels;
	if (nch < 1 || nch > 4)
		return say(f, TR_EPARSE, "image has %d "
		    "channels: expected 1 (luminance), 2 (with alpha), 3 (RGB) "
		    "or 4 (RGBA)", nch);
	if ((flags & TR_IMAGE_FLOAT) && !is_float(spec.format))
		return say(f, TR_EPARSE, "image has %s "
		    "pixels: a luminance image must be floating point (half, "
		    "float)", spec.format.c_str());
	size_t w = (size_t)spec.width, h = (size_t)spec.height;
	float *pix = static_cast<float *>(std::malloc(w * h * sizeof(float)));
	if (pix == nullptr)
		return say(f, TR_ENOMEM, "out of memory");
	std::vector<float> buf(w * CHUNK_ROWS * (size_t)nch);
	for (size_t y = 0; y < h; y += CHUNK_ROWS) {
		size_t n = h - y < CHUNK_ROWS ? h - y : CHUNK_ROWS;
		int y0 = spec.y + (int)y;

		if (!in->read_scanlines(0, 0, y0, y0 + (int)n, 0, 0, nch,
		    TypeDesc::FLOAT, buf.data())) {
			std::free(pix);
			return say(f, TR_EPARSE, "cannot "
			    "decode rows %zu..%zu: %s", y, y + n - 1,
			    tidy(in->geterror()).c_str());
		}
		for (size_t k = 0; k < n * w; k++) {
			const float *p = &buf[k * (size_t)nch];

			pix[y * w + k] = nch >= 3 ? 0.2126f * p[0] +
			    0.7152f * p[1] + 0.0722f * p[2] : p[0];
		}
	}
	in->close();
	*out_w = w;
	*out_h = h;
	*out = pix;
	return 0;
}

int
encode(const char *ext, const float *pix, size_t width, size_t height,
    int nch, unsigned char **out, size_t *len, struct fail *f)
{
	std::string fname = std::string("image.") + ext;
	OIIO::Filesystem::IOVecOutput proxy;
	std::unique_ptr<ImageOutput> o = ImageOutput::create(fname, &proxy);
	TypeDesc t = TypeDesc::FLOAT;

	if (!o)
		return say(f, TR_ERROR, "no image writer for '%s': %s",
		    ext, tidy(OIIO::geterror()).c_str());
	o->threads(1);
	if (std::strcmp(ext, "png") == 0)
		t = TypeDesc::UINT8;
	ImageSpec spec((int)width, (int)height, nch, t);
	if (std::strcmp(ext, "exr") == 0) {
		spec.attribute("compression", "zip");
		spec.attribute("DateTime", "");
	} else if (std::strcmp(ext, "tif") == 0)
		spec.attribute("compression", "none");
	else if (std::strcmp(ext, "png") == 0)
		spec.attribute("png:compressionLevel", 6);
	/* Radiance pictures are RGB: grey goes into all three. */
	std::vector<float> rgb;
	if (std::strcmp(ext, "hdr") == 0 && nch == 1) {
		rgb.resize(width * height * 3);
		for (size_t i = 0; i < width * height; i++)
			rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = pix[i];
		pix = rgb.data();
		spec = ImageSpec((int)width, (int)height, 3, t);
	}
	if (!o->open(fname, spec) ||
	    !o->write_image(TypeDesc::FLOAT, pix) || !o->close())
		return say(f, TR_ERROR, "cannot encode the %s image: "
		    "%s", ext, tidy(o->geterror()).c_str());
	const std::vector<unsigned char> &b = proxy.buffer();
	unsigned char *p = static_cast<unsigned char *>(
	    std::malloc(b.size() ? b.size() : 1));
	if (p == nullptr)
		return say(f, TR_ENOMEM, "out of memory");
	if (!b.empty())
		std::memcpy(p, b.data(), b.size());
	*out = p;
	*len = b.size();
	return 0;
}

} /* namespace */

extern "C" int
tr_image_plugin_abi(void)
{
	return TR_IMAGE_PLUGIN_ABI;
}

extern "C" int
tr_image_plugin_decode(const char *name, const unsigned char *data,
    size_t len, size_t max_side, int flags, size_t *w, size_t *h,
    float **pix, char *msg, size_t msglen)
{
	struct fail f = { msg, msglen };

	*w = *h = 0;
	*pix = nullptr;
	try {
		return decode(name, data, len, max_side, flags, w, h, pix, &f);
	} catch (const std::bad_alloc &) {
		return say(&f, TR_ENOMEM, "out of memory");
	} catch (const std::exception &e) {
		return say(&f, TR_EPARSE, "cannot read the image: %s",
		    tidy(e.what()).c_str());
	} catch (...) {
		return say(&f, TR_EPARSE, "cannot read the image");
	}
}

extern "C" int
tr_image_plugin_encode(const char *ext, const float *pix, size_t width,
    size_t height, int nch, unsigned char **out, size_t *len, char *msg,
    size_t msglen)
{
	struct fail f = { msg, msglen };

	*out = nullptr;
	*len = 0;
	try {
		return encode(ext, pix, width, height, nch, out, len, &f);
	} catch (const std::bad_alloc &) {
		return say(&f, TR_ENOMEM, "out of memory");
	} catch (const std::exception &e) {
		return say(&f, TR_ERROR, "cannot encode the %s image: %s", ext,
		    tidy(e.what()).c_str());
	} catch (...) {
		return say(&f, TR_ERROR, "cannot encode the %s image", ext);
	}
}
