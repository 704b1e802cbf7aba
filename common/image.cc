/* image.cc - the OpenImageIO side of image.h.
 *
 * Decoding reads from memory through an IOMemReader, scanlines in chunks
 * converted to float by OpenImageIO, so that an RGBA image never needs
 * more than a chunk beyond the one-channel result.  Encoding writes to an
 * IOVecOutput.  Every exception, and every OpenImageIO error, stops here
 * and becomes a message. */
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "common/image.h"

using OIIO::ImageInput;
using OIIO::ImageOutput;
using OIIO::ImageSpec;
using OIIO::TypeDesc;

namespace {

const size_t CHUNK_ROWS = 64;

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
    size_t max_side, int flags, struct tr_image *out, struct tr_err *err)
{
	OIIO::Filesystem::IOMemReader proxy(data, len);
	std::unique_ptr<ImageInput> in = ImageInput::open(name, nullptr,
	    &proxy);

	if (!in)
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "cannot read the "
		    "image: %s", tidy(OIIO::geterror()).c_str());
	const ImageSpec &spec = in->spec();
	if (spec.deep)
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "deep images are "
		    "not supported");
	if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1)
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "image has no "
		    "pixels or is a volume (%d x %d x %d)", spec.width,
		    spec.height, spec.depth);
	if ((size_t)spec.width > max_side || (size_t)spec.height > max_side)
		return tr_err_at(err, TR_ETOOBIG, name, 0, 0, "image is %d x %d "
		    "pixels, above the cap of %zu x %zu", spec.width,
		    spec.height, max_side, max_side);
	int nch = spec.nchannels;
	if (nch < 1 || nch > 4)
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "image has %d "
		    "channels: expected 1 (luminance), 2 (with alpha), 3 (RGB) "
		    "or 4 (RGBA)", nch);
	if ((flags & TR_IMAGE_FLOAT) && !is_float(spec.format))
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "image has %s "
		    "pixels: a luminance image must be floating point (half, "
		    "float)", spec.format.c_str());
	size_t w = (size_t)spec.width, h = (size_t)spec.height;
	float *pix = static_cast<float *>(std::malloc(w * h * sizeof(float)));
	if (pix == nullptr)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	std::vector<float> buf(w * CHUNK_ROWS * (size_t)nch);
	for (size_t y = 0; y < h; y += CHUNK_ROWS) {
		size_t n = h - y < CHUNK_ROWS ? h - y : CHUNK_ROWS;
		int y0 = spec.y + (int)y;

		if (!in->read_scanlines(0, 0, y0, y0 + (int)n, 0, 0, nch,
		    TypeDesc::FLOAT, buf.data())) {
			std::free(pix);
			return tr_err_at(err, TR_EPARSE, name, 0, 0, "cannot "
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
	out->width = w;
	out->height = h;
	out->pix = pix;
	return 0;
}

int
encode(const char *ext, const float *pix, size_t width, size_t height,
    int nch, unsigned char **out, size_t *len, struct tr_err *err)
{
	std::string fname = std::string("image.") + ext;
	OIIO::Filesystem::IOVecOutput proxy;
	std::unique_ptr<ImageOutput> o = ImageOutput::create(fname, &proxy);
	TypeDesc t = TypeDesc::FLOAT;

	if (!o)
		return tr_err_set(err, TR_ERROR, "no image writer for '%s': %s",
		    ext, tidy(OIIO::geterror()).c_str());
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
		return tr_err_set(err, TR_ERROR, "cannot encode the %s image: "
		    "%s", ext, tidy(o->geterror()).c_str());
	const std::vector<unsigned char> &b = proxy.buffer();
	unsigned char *p = static_cast<unsigned char *>(
	    std::malloc(b.size() ? b.size() : 1));
	if (p == nullptr)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if (!b.empty())
		std::memcpy(p, b.data(), b.size());
	*out = p;
	*len = b.size();
	return 0;
}

} /* namespace */

extern "C" int
tr_image_decode(const char *name, const unsigned char *data, size_t len,
    size_t max_side, int flags, struct tr_image *out, struct tr_err *err)
{
	out->width = out->height = 0;
	out->pix = nullptr;
	if (max_side == 0 || max_side > TR_IMAGE_MAX_SIDE)
		max_side = TR_IMAGE_MAX_SIDE;
	if (len == 0)
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "empty image file");
	try {
		return decode(name, data, len, max_side, flags, out, err);
	} catch (const std::bad_alloc &) {
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	} catch (const std::exception &e) {
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "cannot read the "
		    "image: %s", tidy(e.what()).c_str());
	} catch (...) {
		return tr_err_at(err, TR_EPARSE, name, 0, 0, "cannot read the "
		    "image");
	}
}

extern "C" void
tr_image_release(struct tr_image *im)
{
	if (im == nullptr)
		return;
	std::free(im->pix);
	im->pix = nullptr;
	im->width = im->height = 0;
}

extern "C" int
tr_image_encode(const char *ext, const float *pix, size_t width,
    size_t height, int nch, unsigned char **out, size_t *len,
    struct tr_err *err)
{
	*out = nullptr;
	*len = 0;
	/* Up to twice the decoding cap, so that tests can make an image
	 * above it. */
	if (width == 0 || height == 0 || width > 2 * TR_IMAGE_MAX_SIDE ||
	    height > 2 * TR_IMAGE_MAX_SIDE ||
	    !(nch == 1 || nch == 3 || nch == 4))
		return tr_err_set(err, TR_EUSAGE, "cannot encode a %zu x %zu "
		    "image of %d channels", width, height, nch);
	if (std::strcmp(ext, "png") != 0 && std::strcmp(ext, "exr") != 0 &&
	    std::strcmp(ext, "hdr") != 0 && std::strcmp(ext, "tif") != 0)
		return tr_err_set(err, TR_EUSAGE, "unknown image format '%s' "
		    "(png, exr, hdr, tif)", ext);
	try {
		return encode(ext, pix, width, height, nch, out, len, err);
	} catch (const std::bad_alloc &) {
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	} catch (const std::exception &e) {
		return tr_err_set(err, TR_ERROR, "cannot encode the %s image: %s",
		    ext, tidy(e.what()).c_str());
	} catch (...) {
		return tr_err_set(err, TR_ERROR, "cannot encode the %s image",
		    ext);
	}
}
