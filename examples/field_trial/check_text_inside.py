#!/usr/bin/env python3
"""Checks that every text element of the demo's SVG figures lies inside the canvas.

For each SVG: a copy that keeps only the text (every other drawing element removed) is rendered by
rsvg-convert on a canvas enlarged by a margin on every side; any ink in that margin is text that
would be cut off. Each figure must also show some text ink at all, so the check can fail. A self-test
first runs the check on two made-up figures, one with text inside and one with text past the edge.

Usage: check_text_inside.py DIR   (exit 0: all inside; 1: a figure fails; 77: rsvg-convert absent)
Python 3 standard library only: the PNG is decoded with zlib.
"""
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zlib

SVG_NS = "http://www.w3.org/2000/svg"
MARGIN = 100  # px of extra canvas on every side
KEEP = {"svg", "text", "tspan", "g", "style", "defs", "clipPath"}  # text and what can position or clip it


def local(tag):
    return tag.rsplit("}", 1)[-1]


def text_only(root):
    """Remove every element that is not text or a container of text (clip paths keep their shapes)."""
    for parent in list(root.iter()):
        if local(parent.tag) == "clipPath":
            continue
        for child in list(parent):
            if local(child.tag) not in KEEP:
                parent.remove(child)


def view_box(root):
    if "viewBox" in root.attrib:
        x, y, w, h = (float(v) for v in root.attrib["viewBox"].replace(",", " ").split())
        return x, y, w, h
    return 0.0, 0.0, float(root.attrib["width"]), float(root.attrib["height"])


def padded_text_svg(svg_path, out_path):
    """Writes the text-only copy on the padded canvas; returns the original (width, height) in px."""
    ET.register_namespace("", SVG_NS)
    tree = ET.parse(svg_path)
    root = tree.getroot()
    x, y, w, h = view_box(root)
    text_only(root)
    root.set("viewBox", f"{x - MARGIN} {y - MARGIN} {w + 2 * MARGIN} {h + 2 * MARGIN}")
    root.set("width", str(w + 2 * MARGIN))
    root.set("height", str(h + 2 * MARGIN))
    tree.write(out_path)
    return w, h


def read_png_alpha(path):
    """(width, height, rows of alpha values) of an 8-bit RGBA or grey+alpha PNG."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, width, height, colour, depth = 8, b"", 0, 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            if depth != 8 or colour not in (4, 6) or interlace:
                raise ValueError(f"{path}: expected 8-bit non-interlaced RGBA or grey+alpha")
        elif kind == b"IDAT":
            idat += chunk
        elif kind == b"IEND":
            break
    bpp = 4 if colour == 6 else 2
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for r in range(height):
        filt = raw[r * (stride + 1)]
        line = bytearray(raw[r * (stride + 1) + 1:(r + 1) * (stride + 1)])
        for i in range(stride):  # undo the PNG filters (paeth etc.), byte by byte
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if filt == 1:
                line[i] = (line[i] + a) & 0xFF
            elif filt == 2:
                line[i] = (line[i] + b) & 0xFF
            elif filt == 3:
                line[i] = (line[i] + (a + b) // 2) & 0xFF
            elif filt == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 0xFF
        rows.append(bytes(line[bpp - 1::bpp]))
        prev = line
    return width, height, rows


def check(svg_path, work):
    """None when all text is inside and some text is drawn; otherwise what is wrong."""
    name = os.path.basename(svg_path)
    text_svg = os.path.join(work, name + ".text.svg")
    png = os.path.join(work, name + ".png")
    w, h = padded_text_svg(svg_path, text_svg)
    subprocess.run(["rsvg-convert", "-o", png, text_svg], check=True)
    width, height, rows = read_png_alpha(png)
    inside = outside = 0
    x0, y0, x1, y1 = MARGIN, MARGIN, MARGIN + w, MARGIN + h
    for y, row in enumerate(rows):
        for x, alpha in enumerate(row):
            if alpha == 0:
                continue
            if x0 <= x < x1 and y0 <= y < y1:
                inside += 1
            else:
                outside += 1
    if inside == 0:
        return f"{name}: no text ink at all (the check would pass vacuously)"
    if outside:
        return f"{name}: {outside} px of text ink outside the {w:g} x {h:g} canvas"
    return None


def self_test(work):
    """The check must pass a figure with its text inside and fail one whose label runs past the edge."""
    head = f"<svg xmlns='{SVG_NS}' width='200' height='100'><rect width='200' height='100' fill='black'/>"
    good = head + "<text x='20' y='50' font-size='12'>inside</text></svg>"
    bad = head + "<text x='150' y='50' font-size='12'>runs past the edge</text></svg>"
    paths = {}
    for label, body in (("good", good), ("bad", bad)):
        paths[label] = os.path.join(work, f"self_test_{label}.svg")
        with open(paths[label], "w") as f:
            f.write(body)
    if check(paths["good"], work) is not None or check(paths["bad"], work) is None:
        return "self-test: the check does not tell a good figure from a bad one"
    return None


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    if shutil.which("rsvg-convert") is None:
        print("SKIP: rsvg-convert not installed (Debian: apt-get install librsvg2-bin)")
        return 77
    figures = sorted(f for f in os.listdir(sys.argv[1]) if f.endswith(".svg"))
    if not figures:
        print(f"no .svg files in {sys.argv[1]}", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory() as work:
        errors = [e for e in [self_test(work)] + [check(os.path.join(sys.argv[1], f), work) for f in figures] if e]
    for e in errors:
        print(e, file=sys.stderr)
    print(f"{len(figures) - len(errors)} of {len(figures)} figures keep every text inside the canvas")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
