#!/usr/bin/env python3
# plotshot.py - look at a plot in a browser screenshot (t_browser.sh).
#
# Usage: plotshot.py SHOT.ppm MINW MAXW NTH XSTRIP YSTRIP
#
# SHOT.ppm is the screenshot converted by oiiotool (binary PPM, P6).  The
# plot is found as the NTH (1-based) block of rows, from the top, whose
# white (#ffffff) pixels span MINW..MAXW, from the first to the last, and
# fill at least a third of that: a figure of the catalog has a white
# background on the grey page, and a width of its own (tables span the
# page).  Then, relative to the block's top left:
#   XSTRIP = X0,X1,Y0,Y1: a strip holding the y-axis (or colour bar) tick
#     labels; the clusters of rows holding dark (text) pixels are counted;
#   YSTRIP = X0,X1,Y0,Y1: a strip holding the x-axis tick labels; the
#     clusters of columns holding dark pixels (10 px apart) are counted.
# Prints one line: "block X Y W H std S ylabels N h H xlabels M", with S
# the standard deviation of the luminance inside the block (0: uniform),
# H the smallest height of a y label, in pixels.  Exits 1 when no block is
# found.  The PPM is read with the standard library only; the PNG itself
# was decoded by OpenImageIO (oiiotool).
import sys


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            while data[pos:pos + 1] not in (b"\n", b""):
                pos += 1
            continue
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    if fields[0] != b"P6" or int(fields[3]) != 255:
        sys.exit("plotshot: %s: not an 8-bit binary PPM" % path)
    w, h = int(fields[1]), int(fields[2])
    return w, h, data[pos + 1:pos + 1 + 3 * w * h]


def lum(px, w, x, y):
    i = 3 * (y * w + x)
    return (0.2126 * px[i] + 0.7152 * px[i + 1] + 0.0722 * px[i + 2]) / 255


def white_span(px, w, y):
    """(first, width) of the row's white pixels, 0 width when too sparse."""
    row = px[3 * y * w:3 * (y + 1) * w]
    first = last = -1
    n = 0
    for x in range(w):
        if row[3 * x] == 255 and row[3 * x + 1] == 255 and row[3 * x + 2] == 255:
            if first < 0:
                first = x
            last = x
            n += 1
    if first < 0 or 3 * n < last - first + 1:
        return first, 0
    return first, last - first + 1


def clusters(flags, gap):
    n, last, start, sizes = 0, None, None, []
    for i, f in enumerate(flags):
        if f:
            if last is None or i - last > gap:
                if last is not None:
                    sizes.append(last - start + 1)
                n += 1
                start = i
            last = i
    if last is not None:
        sizes.append(last - start + 1)
    return n, sizes


def main():
    path, minw, maxw, nth = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    xs = [int(v) for v in sys.argv[5].split(",")]
    ys = [int(v) for v in sys.argv[6].split(",")]
    w, h, px = read_ppm(path)
    # Rows of the blocks: a block is a run of rows whose longest white run
    # is in range; short interruptions (a dark line of a frame) of up to
    # 3 rows are bridged.
    blocks, y = [], 0
    while y < h:
        if minw <= white_span(px, w, y)[1] <= maxw:
            top, miss = y, 0
            while y < h and miss <= 3:
                if minw <= white_span(px, w, y)[1] <= maxw:
                    miss = 0
                else:
                    miss += 1
                y += 1
            bottom = y - miss
            if bottom - top > 50:
                blocks.append((top, bottom))
        y += 1
    if len(blocks) < nth:
        print("no block %d of width %d..%d (found %d)" % (nth, minw, maxw, len(blocks)))
        return 1
    top, bottom = blocks[nth - 1]
    left, bw = white_span(px, w, top + 5)
    n = s = ss = 0
    for yy in range(top, bottom, 2):
        for xx in range(left, min(w, left + bw), 2):
            v = lum(px, w, xx, yy)
            n += 1
            s += v
            ss += v * v
    std = (max(0.0, ss / n - (s / n) ** 2)) ** 0.5 if n else 0
    x0, x1, y0, y1 = xs
    rows = [any(lum(px, w, left + xx, top + yy) < 0.45 for xx in range(x0, x1))
            for yy in range(y0, y1)]
    ny, hs = clusters(rows, 2)
    x0, x1, y0, y1 = ys
    cols = [any(lum(px, w, left + xx, top + yy) < 0.45 for yy in range(y0, y1))
            for xx in range(x0, x1)]
    nx, _ = clusters(cols, 10)
    print("block %d %d %d %d std %.4f ylabels %d h %d xlabels %d" % (
        left, top, bw, bottom - top, std, ny, min(hs) if hs else 0, nx))
    return 0


if __name__ == "__main__":
    sys.exit(main())
