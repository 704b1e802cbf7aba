#!/usr/bin/env python3
# realxml_read.py - an independent reader of BSDF XML (Python's own XML
# parser, none of transreg's code) for tests/cli/t_unseenxml.sh:
#
#   realxml_read.py t0 FILE BAND DIRECTION
#       T or R at normal incidence from the file itself: for a Klems
#       matrix the column sum sum_o M[o][0] Lambda_o, Lambda from the
#       file's own AngleBasis bounds and nPhis (bsdf-xml.md 3.3); for a
#       tensor tree the exact integral over the outgoing cells (the
#       Shirley-Chiu map keeps area: a cell of area a is pi a of
#       projected solid angle) at the incident cells around normal
#       incidence, averaged.
#   realxml_read.py same ORIGINAL EXPORT
#       every block of ORIGINAL (by Layer, LayerNumber, Wavelength with
#       its unit and type, direction) is in EXPORT with the same values
#       and its WavelengthData's Comments:
#       matrices as M[o][i] (Rows transposed), trees leaf for leaf with
#       the same nesting; prints "N blocks, M values equal", exit 1 on
#       the first difference.
import math
import re
import sys
import xml.etree.ElementTree as ET


def local(tag):
    return tag.rsplit("}", 1)[-1]


def kids(e, name):
    return [c for c in e if local(c.tag) == name]


def kid(e, name):
    k = kids(e, name)
    return k[0] if k else None


def text(e):
    return "".join(e.itertext()).strip() if e is not None else None


NUM = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def numbers(e):
    """The numbers of ScatteringData, comments skipped (ElementTree drops
    them), separators: white space and commas."""
    t = "".join(e.itertext())
    toks = [x for x in re.split(r"[\s,]+", t) if x]
    for x in toks:
        if not NUM.fullmatch(x):
            raise SystemExit("not a number: %r" % x)
    return [float(x) for x in toks]


def tree_tokens(e):
    t = "".join(e.itertext())
    return re.findall(r"[{}]|[^\s,{}]+", t)


def parse_tree(toks, at, dim):
    """A node: ('leaf', [values]) or ('node', [children])."""
    assert toks[at] == "{"
    at += 1
    vals, ch = [], []
    while toks[at] != "}":
        if toks[at] == "{":
            c, at = parse_tree(toks, at, dim)
            ch.append(c)
        else:
            vals.append(float(toks[at]))
            at += 1
    at += 1
    if ch and vals:
        raise SystemExit("tree node with values and children")
    if ch:
        assert len(ch) == 2 ** dim
        return ("node", ch), at
    return ("leaf", vals), at


def bases(layer):
    out = {}
    dd = kid(layer, "DataDefinition")
    for ab in kids(dd, "AngleBasis"):
        name = text(kid(ab, "AngleBasisName"))
        lam = []
        for blk in kids(ab, "AngleBasisBlock"):
            n = int(text(kid(blk, "nPhis")))
            tb = kid(blk, "ThetaBounds")
            lo = float(text(kid(tb, "LowerTheta")))
            hi = float(text(kid(tb, "UpperTheta")))
            l = math.pi * (math.cos(math.radians(lo)) ** 2 -
                           math.cos(math.radians(hi)) ** 2) / n
            lam += [l] * n
        out[name] = lam
    return out


def blocks(path):
    root = ET.parse(path).getroot()
    assert local(root.tag) == "WindowElement", root.tag
    out = []
    opt = kid(root, "Optical")
    for li, layer in enumerate(kids(opt, "Layer")):
        dd = kid(layer, "DataDefinition")
        struct = text(kid(dd, "IncidentDataStructure"))
        lams = bases(layer)
        for w in kids(layer, "WavelengthData"):
            wl = kid(w, "Wavelength")
            ln = text(kid(w, "LayerNumber"))
            for b in kids(w, "WavelengthDataBlock"):
                d = text(kid(b, "WavelengthDataDirection"))
                sd = kid(b, "ScatteringData")
                key = (li, ln or "System", text(wl), wl.get("unit"),
                       wl.get("type"), d)
                blk = {"key": key, "struct": struct,
                       "comments": text(kid(w, "Comments"))}
                if struct.startswith("TensorTree"):
                    dim = int(struct[-1])
                    blk["tree"], _ = parse_tree(tree_tokens(sd), 0, dim)
                    blk["dim"] = dim
                else:
                    v = numbers(sd)
                    col = text(kid(b, "ColumnAngleBasis"))
                    lam = lams.get(col)
                    n = len(lam)
                    if len(v) == n * n:
                        if struct == "Rows":    # line k: incident k
                            m = [[v[i * n + o] for i in range(n)]
                                 for o in range(n)]
                        else:
                            m = [v[o * n:(o + 1) * n] for o in range(n)]
                    else:
                        m = [v]                # absorptance: one row
                    blk["m"] = m
                    blk["lam"] = lam
                out.append(blk)
    return out


def tree_t0(tree, dim):
    """Hemispherical value at normal incidence: the mean over the incident
    cells touching (0.5, 0.5) of sum(value * pi * outgoing cell area)."""
    eps = 1e-9
    if dim == 3:            # x0 = 0.5 - 0.5 sin(theta_in): [0, 0.5)
        pts = [(0.5 - eps,)]
    else:
        pts = [(0.5 + sx * eps, 0.5 + sy * eps) for sx in (-1, 1)
               for sy in (-1, 1)]
    tot = 0.0
    for p in pts:
        tot += integrate(tree, dim, [0.0] * dim, 1.0, p)
    return tot / len(pts)


def integrate(node, dim, lo, size, p):
    kind, c = node
    if kind == "node":
        s = 0.0
        h = size / 2
        for n, ch in enumerate(c):
            bit = [(n >> d) & 1 for d in range(dim)]
            clo = [lo[d] + h * bit[d] for d in range(dim)]
            ni = dim - 2            # incident coordinates: 2 (4-D), 1 (3-D)
            if all(clo[d] <= p[d] < clo[d] + h for d in range(ni)):
                s += integrate(ch, dim, clo, h, p)
        return s
    # a leaf grid of g^dim values, last coordinate fastest
    nv = len(c)
    g = round(nv ** (1.0 / dim))
    assert g ** dim == nv
    cell = size / g
    s = 0.0
    ni = dim - 2
    for k, v in enumerate(c):
        j = []
        r = k
        for d in range(dim):
            j.append(r // (g ** (dim - 1 - d)))
            r %= g ** (dim - 1 - d)
        clo = [lo[d] + cell * j[d] for d in range(dim)]
        if all(clo[d] <= p[d] < clo[d] + cell for d in range(ni)):
            s += v * math.pi * cell * cell
    return s


def t0(path, band, direction):
    for b in blocks(path):
        if b["key"][0] == 0 and b["key"][2] == band and \
                b["key"][5] == direction:
            if "tree" in b:
                return tree_t0(b["tree"], b["dim"])
            m, lam = b["m"], b["lam"]
            return sum(m[o][0] * lam[o] for o in range(len(lam)))
    raise SystemExit("no %s %s block in %s" % (band, direction, path))


def flat(node):
    kind, c = node
    if kind == "leaf":
        return ["{"] + c + ["}"]
    out = ["{"]
    for ch in c:
        out += flat(ch)
    return out + ["}"]


def same(a_path, b_path):
    a = blocks(a_path)
    b = {x["key"]: x for x in blocks(b_path)}
    nv = 0
    if len(b) != len(a):
        raise SystemExit("%d blocks in the original, %d in the export" %
                         (len(a), len(b)))
    for x in a:
        y = b.get(x["key"])
        if y is None:
            raise SystemExit("block %r is not in the export" % (x["key"],))
        if x["comments"] != y["comments"]:
            raise SystemExit("the Comments of %r differ" % (x["key"],))
        if "tree" in x:
            fa, fb = flat(x["tree"]), flat(y.get("tree", ("leaf", [])))
            if fa != fb:
                raise SystemExit("tree %r differs" % (x["key"],))
            nv += sum(1 for t in fa if t not in ("{", "}"))
            continue
        if x["m"] != y.get("m"):
            raise SystemExit("matrix %r differs" % (x["key"],))
        nv += sum(len(r) for r in x["m"])
    print("%d blocks, %d values equal" % (len(a), nv))


if __name__ == "__main__":
    if sys.argv[1] == "t0":
        print("%.6f" % t0(sys.argv[2], sys.argv[3], sys.argv[4]))
    elif sys.argv[1] == "same":
        same(sys.argv[2], sys.argv[3])
    else:
        raise SystemExit("usage: t0 FILE BAND DIR | same A B")
