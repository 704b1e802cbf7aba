#!/bin/sh
# mkimages.sh - write the images of the luminance-image example into DIR,
# with a copy of manifest.json beside them, so that
#   sh examples/camera-panel/mkimages.sh /tmp/cam
#   transreg submit /tmp/cam/manifest.json
# submits it.  No image tool is needed: the images are written byte by
# byte.  img-*.hdr: 64 x 64 flat Radiance RGBE pictures, every pixel
# R = G = B = 250 x 2^(137 - 136) = 500 cd/m2 (Y = 500), which at the
# manifest's 1000 pi lx is a Lambertian BTDF of 0.5 / pi (T = 0.5).
# mask.pgm: a 64 x 64 PGM mask that leaves every pixel in.
set -eu
if [ $# -ne 1 ]; then
	echo "usage: sh mkimages.sh DIR" >&2
	exit 2
fi
dir=$1
here=$(dirname "$0")
mkdir -p "$dir"

# rows FILE HEADER PIXEL: HEADER, then 64 rows of 64 PIXELs (printf
# escapes).
rows() {
	{
		printf "$2"
		row=
		i=0
		while [ $i -lt 64 ]; do row="$row$3"; i=$((i + 1)); done
		i=0
		while [ $i -lt 64 ]; do printf "$row"; i=$((i + 1)); done
	} >"$1"
}
for f in img-00-000.hdr img-30-090.hdr; do
	rows "$dir/$f" '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 64 +X 64\n' \
	    '\372\372\372\211'
done
rows "$dir/mask.pgm" 'P5\n64 64\n255\n' '\377'
if [ ! "$here/manifest.json" -ef "$dir/manifest.json" ]; then
	cp "$here/manifest.json" "$dir/manifest.json"
fi
