#!/usr/bin/env python3
# realxml_gen.py - BSDF XML documents of the kinds real tools write
# (WINDOW 6/7, IGSDB, Radiance's wrapBSDF/genBSDF) that the four real
# fixtures of ../shared/fixtures/bsdf-xml/ do not cover, for
# tests/cli/t_unseenxml.sh.  Written from the format notes
# (../shared/formats/bsdf-xml.md and BSDF-v1.7.7.xsd), not from transreg.
#
#   python3 realxml_gen.py OUTDIR
#
# writes one file per case into OUTDIR and a list "cases" of
# "FILE WAVELENGTH DIRECTIONS STRUCTURE" lines.  The values are smooth,
# non-reciprocal and different in every block (so a swapped, transposed
# or dropped block is seen), with a through/mirror peak on the diagonal.
import math
import os
import sys

BASES = {
    "LBNL/Klems Full": [(0, 0, 5, 1), (10, 5, 15, 8), (20, 15, 25, 16),
                        (30, 25, 35, 20), (40, 35, 45, 24), (50, 45, 55, 24),
                        (60, 55, 65, 24), (70, 65, 75, 16), (82.5, 75, 90, 12)],
    "LBNL/Klems Half": [(0, 0, 6.5, 1), (13, 6.5, 19.5, 8), (26, 19.5, 32.5, 12),
                        (39, 32.5, 45.5, 16), (52, 45.5, 58.5, 20),
                        (65, 58.5, 71.5, 12), (80.75, 71.5, 90, 8)],
    "LBNL/Klems Quarter": [(0, 0, 9, 1), (18, 9, 27, 8), (36, 27, 45, 12),
                           (54, 45, 63, 12), (76.5, 63, 90, 8)],
}

DIRS = ["Transmission Front", "Transmission Back", "Reflection Front",
        "Reflection Back"]


def patches(basis):
    out = []
    for theta, lo, hi, n in BASES[basis]:
        for k in range(n):
            lam = math.pi * (math.cos(math.radians(lo)) ** 2 -
                             math.cos(math.radians(hi)) ** 2) / n
            out.append((theta, k * 360.0 / n, lam))
    return out


def matrix(basis, seed):
    """M[o][i] (sr^-1): a diffuse part that varies with incidence and a
    peak on the diagonal; seed makes each block different."""
    p = patches(basis)
    n = len(p)
    a = 0.05 + 0.03 * (seed % 7)          # diffuse fraction
    s = 0.02 + 0.01 * (seed % 5)          # through / mirror fraction
    m = [[0.0] * n for _ in range(n)]
    for i in range(n):
        ti, pi, li = p[i]
        ci = math.cos(math.radians(ti))
        for o in range(n):
            to, po, lo = p[o]
            co = math.cos(math.radians(to))
            v = a * (0.6 + 0.4 * ci) * (0.8 + 0.2 * co) / math.pi
            v *= 1 + 0.1 * math.cos(math.radians(po - 30 * seed))
            v *= 1 + 0.05 * math.sin(0.37 * i + 0.11 * o + seed)
            if o == i:
                v += s * (0.5 + 0.5 * ci) / li
            m[o][i] = v
    return m


def fmt(v, style):
    if style == "window":
        return "%f" % v
    if style == "radiance":
        return "%.3e" % v
    if style == "g":
        return "%.7g" % v
    return repr(v)


def data_text(m, style="window", rows=False, messy=False):
    """The text of ScatteringData: row = outgoing (Columns), or each line
    one incident direction (Rows)."""
    n_o, n_i = len(m), len(m[0])
    lines = []
    if rows:
        seq = [[m[o][i] for o in range(n_o)] for i in range(n_i)]
    else:
        seq = m
    if style == "window":
        for r in seq:
            lines.append("  " + ",  ".join(fmt(v, style) for v in r) + ", ")
        return "\n" + "\n".join(lines) + "\n"
    if not messy:
        for r in seq:
            lines.append("\t" + " ".join(fmt(v, style) for v in r))
        return "\n" + "\n".join(lines) + "\n"
    # Every separator real files use: tabs, runs of spaces, a comma with
    # and without a space after it, values wrapped at odd places, blank
    # lines, a comment between two values, no newline before the tag.
    flat = [v for r in seq for v in r]
    out = ["\n\n"]
    for k, v in enumerate(flat):
        t = fmt(v, "g")
        if k % 11 == 3:
            out.append(t + ",\t")
        elif k % 11 == 5:
            out.append(t + " ,  ")
        elif k % 11 == 7:
            out.append(t + "\n")
        elif k % 97 == 50:
            out.append(t + " <!-- row %d -->\n\t" % (k // n_i))
        elif k % 13 == 0:
            out.append(t + ",")
        else:
            out.append(t + "  ")
    return "".join(out).rstrip() + ","


def basis_xml(name, window_order=True):
    b = ["<AngleBasis>", "<AngleBasisName>%s</AngleBasisName>" % name]
    for theta, lo, hi, n in BASES[name]:
        tb = ("<ThetaBounds><LowerTheta>%g</LowerTheta>"
              "<UpperTheta>%g</UpperTheta></ThetaBounds>" % (lo, hi))
        if window_order:
            b.append("<AngleBasisBlock><Theta>%g</Theta>%s<nPhis>%d</nPhis>"
                     "</AngleBasisBlock>" % (theta, tb, n))
        else:
            b.append("<AngleBasisBlock>\n\t<Theta>%g</Theta>\n\t<nPhis>%d"
                     "</nPhis>\n\t%s\n</AngleBasisBlock>" % (theta, n, tb))
    b.append("</AngleBasis>")
    return "\n".join(b)


def wd(wl, unit, direction, basis, text, layer="System", wtype=None,
       src="CIE Illuminant D65 1nm.ssp", det="ASTM E308 1931 Y.dsp",
       dtype="BTDF", reorder=False):
    t = ' type="%s"' % wtype if wtype else ""
    parts = ["<WavelengthData>"]
    if layer is not None:
        parts.append("<LayerNumber>%s</LayerNumber>" % layer)
    parts.append('<Wavelength unit="%s"%s>%s</Wavelength>' % (unit, t, wl))
    if src:
        parts.append("<SourceSpectrum>%s</SourceSpectrum>" % src)
    if det:
        parts.append("<DetectorSpectrum>%s</DetectorSpectrum>" % det)
    parts.append("<WavelengthDataBlock>")
    parts.append("<WavelengthDataDirection>%s</WavelengthDataDirection>" %
                 direction)
    if basis == "tree":
        parts.append("<AngleBasis>LBNL/Shirley-Chiu</AngleBasis>")
    else:
        parts.append("<ColumnAngleBasis>%s</ColumnAngleBasis>" % basis)
        parts.append("<RowAngleBasis>%s</RowAngleBasis>" % basis)
    if dtype:
        parts.append("<ScatteringDataType>%s</ScatteringDataType>" % dtype)
    parts.append("<ScatteringData>%s</ScatteringData>" % text)
    parts.append("</WavelengthDataBlock>")
    parts.append("</WavelengthData>")
    if reorder:
        # The schema's choice groups leave the order free: the block
        # first, its data before its bases and direction, LayerNumber
        # last.
        head = [x for x in parts[1:] if not x.startswith("<WavelengthDataBlock>")
                and x.startswith(("<LayerNumber", "<Wavelength ",
                                  "<SourceSpectrum", "<DetectorSpectrum"))]
        blk = [x for x in parts if x not in head and x not in (
            "<WavelengthData>", "</WavelengthData>",
            "<WavelengthDataBlock>", "</WavelengthDataBlock>")]
        blk.reverse()
        head.reverse()
        parts = (["<WavelengthData>", "<WavelengthDataBlock>"] + blk +
                 ["</WavelengthDataBlock>"] + head + ["</WavelengthData>"])
    return "\n".join(parts)


def material(name, extra=""):
    return ("<Material>\n<Name>%s</Name>\n<Manufacturer>Unseen Labs"
            "</Manufacturer>\n<Thickness unit=\"Millimeter\">2</Thickness>\n"
            "<DeviceType>Other</DeviceType>\n%s</Material>" % (name, extra))


ROOT = ('<WindowElement xmlns="http://windows.lbl.gov" '
        'xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
        'xsi:schemaLocation="http://windows.lbl.gov BSDF-v1.4.xsd">')


def doc(layers, root=ROOT, head="<WindowElementType>System</WindowElementType>",
        decl='<?xml version="1.0" encoding="UTF-8"?>', end="</WindowElement>"):
    body = "\n".join("<Layer>\n%s\n</Layer>" % l for l in layers)
    return "%s\n%s\n%s\n<Optical>\n%s\n</Optical>\n%s\n" % (
        decl, root, head, body, end)


def layer(structure, bases, blocks, mat):
    dd = ["<DataDefinition>",
          "<IncidentDataStructure>%s</IncidentDataStructure>" % structure]
    dd += [basis_xml(b, w) for b, w in bases]
    dd.append("</DataDefinition>")
    return "\n".join(([mat] if mat else []) + dd + blocks)


def klems_blocks(basis, bands, style="window", rows=False, messy=False,
                 seed0=0, layer_no="System", wtype=None, reorder=False):
    out = []
    seed = seed0
    for wl, unit in bands:
        src = "CIE Illuminant D65 1nm.ssp" if wl == "Visible" else \
            "ASTM E891 Table 1 Direct AM1_5.ssp"
        det = "ASTM E308 1931 Y.dsp" if wl == "Visible" else "None"
        for d in DIRS:
            seed += 1
            out.append(wd(wl, unit, d, basis,
                          data_text(matrix(basis, seed), style, rows, messy),
                          layer=layer_no, wtype=wtype, src=src, det=det,
                          reorder=reorder))
    return out


# --- tensor tree --------------------------------------------------------

def tt4_text(seed):
    """An anisotropic TensorTree4: a root of 16 nodes (one per half of
    each of x0..x3), each a 4^4 leaf grid (last coordinate fastest).
    Near normal incidence (the incident cells touching (0.5, 0.5)) the
    values depend only on the outgoing cell; elsewhere on both."""
    nodes = []
    for c in range(16):
        b = [(c >> d) & 1 for d in range(4)]     # bit d <-> x_d upper half
        vals = []
        for g in range(256):
            j = [(g >> 6) & 3, (g >> 4) & 3, (g >> 2) & 3, g & 3]  # x0..x3
            x = [0.5 * b[d] + 0.125 * j[d] + 0.0625 for d in range(4)]
            near = abs(x[0] - 0.5) < 0.13 and abs(x[1] - 0.5) < 0.13
            v = 0.05 + 0.04 * (1 + math.sin(3 * x[2] + 5 * x[3] + seed))
            v += 0.03 * x[2] * x[2]
            if not near:
                v *= 0.6 + 0.5 * x[0] + 0.2 * x[1]
            vals.append("%.6g" % v)
        rows = [" ".join(vals[k:k + 16]) for k in range(0, 256, 16)]
        nodes.append("  {\n    " + "\n    ".join(rows) + "\n  }")
    return "\n{\n" + "\n".join(nodes) + "\n}\n"


def tt3_text(seed):
    """An isotropic TensorTree3 as genBSDF writes one: a root of 8 nodes
    (one per half of x0, x1, x2), those of the upper half of x0 (which
    Radiance never reaches) a single 0, the others 4^3 leaf grids (last
    coordinate fastest), with a comment inside."""
    nodes = []
    for c in range(8):
        if c & 1:
            nodes.append("  { 0 }")
            continue
        b = [(c >> d) & 1 for d in range(3)]
        vals = []
        for g in range(64):
            j = [(g >> 4) & 3, (g >> 2) & 3, g & 3]
            x = [0.5 * b[d] + 0.125 * j[d] + 0.0625 for d in range(3)]
            r2 = (x[1] - 0.5) ** 2 + (x[2] - 0.5) ** 2
            v = 0.08 + 0.3 * math.exp(-8 * r2) * (0.5 + x[0]) + 0.01 * seed
            vals.append("%.5e" % v)
        rows = [" ".join(vals[k:k + 16]) for k in range(0, 64, 16)]
        nodes.append("  {\n    " + "\n    ".join(rows) + "\n  }")
    nodes.insert(3, "  <!-- genBSDF: tree of depth 3 -->")
    return "\n{\n" + "\n".join(nodes) + "\n}\n"


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    cases = []

    def put(name, text, *rest, raw=None):
        if rest[0] is None:
            rest = rest[1:]
        wl, dirs, structure = rest
        with open(os.path.join(out, name), "wb") as f:
            f.write(raw if raw is not None else text.encode("utf-8"))
        cases.append("%s %s %s %s" % (name, wl, dirs, structure))

    vs = [("Visible", "Integral"), ("Solar", "Integral")]

    # WINDOW 6 style, Klems Half: ThetaBounds before nPhis, a comma after
    # every value, no FileType; a WavelengthData with its Comments (two
    # lines, the second indented by a tab).
    bl = klems_blocks("LBNL/Klems Half", vs)
    bl[0] = bl[0].replace("<WavelengthDataBlock>", "<Comments>Measured "
                          "2019 &amp; smoothed &lt;5%\n\tsecond line: "
                          "kept as written</Comments>\n"
                          "<WavelengthDataBlock>", 1)
    put("klems-half.xml", doc([layer("Columns", [("LBNL/Klems Half", True)],
        bl,
        material("Half basis shade", "<ThermalConductivity>0.12"
                 "</ThermalConductivity>\n<EmissivityFront>0.84"
                 "</EmissivityFront>\n<EmissivityBack>0.83</EmissivityBack>\n"
                 "<TIR>0.05</TIR>\n"))]), None, "Visible", 4, "Columns")

    # Radiance wrapBSDF style, Klems Quarter: FileType, Theta/nPhis/
    # ThetaBounds, %.3e separated by spaces, a lowercase unit.
    rad_mat = ("<Material>\n<Name>Quarter basis panel</Name>\n"
               "<Manufacturer>Unseen Labs</Manufacturer>\n"
               "<Thickness unit=\"meter\">0.004</Thickness>\n"
               "<Width unit=\"meter\">1</Width>\n<Height unit=\"meter\">1"
               "</Height>\n</Material>")
    put("klems-quarter.xml", doc([layer("Columns",
        [("LBNL/Klems Quarter", False)],
        klems_blocks("LBNL/Klems Quarter", [("Visible", "Integral")],
                     style="radiance", seed0=10), rad_mat)],
        head="<WindowElementType>System</WindowElementType>\n"
             "<FileType>BSDF</FileType>"), None, "Visible", 4, "Columns")

    # IncidentDataStructure Rows (Radiance): each line one incident
    # direction, non-reciprocal values so a transposition shows; the
    # children of WavelengthData and of each block in another order.
    put("rows-half.xml", doc([layer("Rows", [("LBNL/Klems Half", False)],
        klems_blocks("LBNL/Klems Half", [("Visible", "Integral")],
                     style="g", rows=True, seed0=20, reorder=True),
        rad_mat)]),
        None, "Visible", 4, "Rows")

    # A system of two layers in the schema's shape: one Layer holding a
    # Material per layer of the system (Material maxOccurs unbounded,
    # with its LayerNumber attribute), T and R of the system (LayerNumber
    # System) and the absorptance per layer (LayerNumber 1 and 2, one
    # value per incidence: the schema's "for the absorbed fraction we
    # need to provide it per layer").
    blocks = klems_blocks("LBNL/Klems Quarter", vs, seed0=30)
    for ln in ("1", "2"):
        for side in ("Front", "Back"):
            vals = ", ".join("%.6f" % (0.05 + 0.01 * int(ln) + 0.001 * k)
                             for k in range(41))
            b = wd("Solar", "Integral", "Absorbed " + side,
                   "LBNL/Klems Quarter", "\n" + vals + "\n",
                   layer=ln, src="ASTM E891 Table 1 Direct AM1_5.ssp",
                   det="None", dtype=None)
            if ln == "2":
                # a vector names its incident basis only (the schema's
                # choice group does not ask for RowAngleBasis)
                b = b.replace("<RowAngleBasis>LBNL/Klems Quarter"
                              "</RowAngleBasis>\n", "")
            blocks.append(b)
    mats = ('<Material LayerNumber="1">\n<Name>Clear 6 mm</Name>\n'
            '<Thickness unit="Millimeter">6</Thickness>\n'
            '<DeviceType>Specular glass</DeviceType>\n</Material>\n'
            '<Material LayerNumber="2">\n<Name>Screen 3 %</Name>\n'
            '<Thickness unit="Millimeter">0.8</Thickness>\n'
            '<DeviceType>Woven shade</DeviceType>\n<EmissivityFront>0.9'
            '</EmissivityFront>\n</Material>')
    put("w7-system.xml", doc([layer("Columns",
        [("LBNL/Klems Quarter", True)], blocks, mats)],
        decl='<?xml version="1.0" encoding="utf-8" standalone="yes"?>'),
        None, "Visible", 4, "Columns")

    # More than one Layer element: Radiance reads the first; the schema
    # allows one (Optical is an xsd:all of one Layer), so this file is
    # not schema-valid, and neither can its faithful export be.
    l1 = layer("Columns", [("LBNL/Klems Quarter", True)],
               klems_blocks("LBNL/Klems Quarter", [("Visible", "Integral")],
                            seed0=40, layer_no="1"), material("Outer pane"))
    l2 = layer("Columns", [("LBNL/Klems Quarter", True)],
               klems_blocks("LBNL/Klems Quarter", [("Visible", "Integral")],
                            seed0=50, layer_no="2"), material("Inner shade"))
    put("two-layers.xml", doc([l1, l2]), None, "Visible", 4, "Columns")

    # Spectral bands: several wavelengths in nanometres (type
    # "Wavelength"), beside the integral Visible band.
    bands = [("Visible", "Integral")]
    blocks = klems_blocks("LBNL/Klems Quarter", bands, seed0=60)
    for k, nm in enumerate(("450", "550", "650")):
        blocks += klems_blocks("LBNL/Klems Quarter", [(nm, "Nanometer")],
                               seed0=70 + 4 * k, wtype="Wavelength")
    put("spectral.xml", doc([layer("Columns",
        [("LBNL/Klems Quarter", True)], blocks,
        material("Spectral film"))]), None, "Visible", 4, "Columns")

    # NIR and Solar only: no Visible band.
    put("nir-solar.xml", doc([layer("Columns",
        [("LBNL/Klems Quarter", True)],
        klems_blocks("LBNL/Klems Quarter", [("Solar", "Integral"),
                                            ("NIR", "Integral")], seed0=90),
        material("Solar control film"))]), None, "Solar", 4, "Columns")

    # Separators of every kind and comments inside the data, CRLF.
    t = doc([layer("Columns", [("LBNL/Klems Quarter", True)],
        klems_blocks("LBNL/Klems Quarter", [("Visible", "Integral")],
                     style="g", messy=True, seed0=100),
        material("Messy separators"))])
    put("separators-crlf.xml", None, "Visible", 4, "Columns",
        raw=t.replace("\n", "\r\n").encode("utf-8"))

    # A namespace prefix, a UTF-8 byte order mark, an IGSDB-like root
    # with version attributes and xml:lang, non-ASCII text.
    t = doc([layer("Columns", [("LBNL/Klems Quarter", True)],
        klems_blocks("LBNL/Klems Quarter", [("Visible", "Integral")],
                     seed0=110), material("Rollo Blickdicht \u00e9cru "
                                          "\u00b5-perforiert"))],
        root='<bsdf:WindowElement xmlns:bsdf="http://windows.lbl.gov" '
             'xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
             'version="1.7.7" xml:lang="de" '
             'xsi:schemaLocation="http://windows.lbl.gov BSDF-v1.7.7.xsd">',
        end="</bsdf:WindowElement>")
    # prefix every element of the windows.lbl.gov namespace
    import re
    t = re.sub(r"<(/?)(?!bsdf:|\?|!)([A-Za-z])", r"<\1bsdf:\2", t)
    put("prefix-bom.xml", None, "Visible", 4, "Columns",
        raw=b"\xef\xbb\xbf" + t.encode("utf-8"))

    # WINDOW 6 files declaring ISO-8859-1, with a Latin-1 byte.
    t = doc([layer("Columns", [("LBNL/Klems Quarter", True)],
        klems_blocks("LBNL/Klems Quarter", [("Visible", "Integral")],
                     seed0=120), material("Store v\u00e9nitien"))],
        decl='<?xml version="1.0" encoding="ISO-8859-1"?>')
    put("latin1.xml", None, "Visible", 4, "Columns",
        raw=t.encode("iso-8859-1"))

    # UTF-16 (little-endian, with its byte order mark), as Windows
    # programs save XML.
    t = doc([layer("Columns", [("LBNL/Klems Quarter", True)],
        klems_blocks("LBNL/Klems Quarter", [("Visible", "Integral")],
                     seed0=125), material("Wide panel"))],
        decl='<?xml version="1.0" encoding="UTF-16"?>')
    put("utf16.xml", None, "Visible", 4, "Columns",
        raw=t.replace("\n", "\r\n").encode("utf-16"))

    # No Material at all; no LayerNumber, Source/DetectorSpectrum or
    # ScatteringDataType (all optional).
    bl = []
    for k, d in enumerate(DIRS[:2]):
        bl.append(wd("Visible", "Integral", d, "LBNL/Klems Quarter",
                     data_text(matrix("LBNL/Klems Quarter", 130 + k)),
                     layer=None, src=None, det=None, dtype=None))
    put("no-material.xml", doc([layer("Columns",
        [("LBNL/Klems Quarter", True)], bl, None)]), None, "Visible", 2,
        "Columns")

    # TensorTree4 (anisotropic), front transmission and reflection.
    bl = [wd("Visible", "Integral", d, "tree", tt4_text(k))
          for k, d in enumerate(("Transmission Front", "Reflection Front"))]
    put("tt4.xml", doc([layer("TensorTree4", [], bl,
        material("Anisotropic prism film"))],
        head="<WindowElementType>System</WindowElementType>\n"
             "<FileType>BSDF</FileType>"), None, "Visible", 2, "TensorTree4")

    # TensorTree3 (isotropic), Visible and Solar, front transmission.
    bl = [wd(wl, "Integral", "Transmission Front", "tree", tt3_text(k))
          for k, wl in enumerate(("Visible", "Solar"))]
    put("tt3.xml", doc([layer("TensorTree3", [], bl,
        material("Isotropic light shelf film"))],
        head="<WindowElementType>System</WindowElementType>\n"
             "<FileType>BSDF</FileType>"), None, "Visible", 1, "TensorTree3")

    with open(os.path.join(out, "cases"), "w") as f:
        f.write("\n".join(cases) + "\n")


if __name__ == "__main__":
    main()
