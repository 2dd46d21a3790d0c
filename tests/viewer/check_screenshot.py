#!/usr/bin/env python3
"""Checks a browser screenshot of the ezlift viewer: not blank, and the expected colours present.

Usage: check_screenshot.py FILE.png COLOUR:MIN_PIXELS...   (COLOUR: red, blue, orange, green, dark)
Colours are classified by hue (the 3D view shades them), so "red" is any strongly saturated
red pixel: the zones; "blue" the first path; "green" the second; "orange" the highlighted zone;
"dark" near-black pixels (domain outline, start/goal, text). Exit 0 when every colour has at
least MIN_PIXELS pixels and the picture has at least 2 % non-white pixels; 1 otherwise, with
the counts on stdout. Uses Pillow when present, else its own small PNG decoder (8-bit RGB/RGBA,
not interlaced).
"""
import colorsys
import struct
import sys
import zlib


def read_png(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, width, height, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise ValueError(f"{path}: unsupported PNG (depth {depth}, colour type {ctype}, interlace {interlace})")
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        ftype = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ftype == 1:
                line[i] = (line[i] + a) & 255
            elif ftype == 2:
                line[i] = (line[i] + b) & 255
            elif ftype == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, bpp, rows


def classify(r, g, b):
    h, s, v = colorsys.rgb_to_hsv(r / 255, g / 255, b / 255)
    h *= 360
    if v < 0.25:
        return "dark"
    if s < 0.45 or v < 0.35:
        return None
    if h < 12 or h >= 340:
        return "red"
    if 25 <= h < 45:
        return "orange"
    if 100 <= h < 150:
        return "green"
    if 195 <= h < 218:
        return "blue"
    return None


def main():
    path, wanted = sys.argv[1], {}
    for spec in sys.argv[2:]:
        name, n = spec.split(":")
        wanted[name] = int(n)
    try:  # Pillow (Debian's python3-pil, a dependency of python3-matplotlib) decodes ten times faster
        from PIL import Image
        with Image.open(path) as im:
            rgb = im.convert("RGB")
            width, height, bpp = rgb.width, rgb.height, 3
            flat = rgb.tobytes()
            rows = [flat[y * width * 3:(y + 1) * width * 3] for y in range(height)]
    except ImportError:
        width, height, bpp, rows = read_png(path)
    counts = {k: 0 for k in ("red", "orange", "green", "blue", "dark")}
    non_white = 0
    cache = {}
    for line in rows:
        for x in range(0, width * bpp, bpp):
            rgb = (line[x], line[x + 1], line[x + 2])
            if rgb != (255, 255, 255):
                non_white += 1
            k = cache.get(rgb, 0)
            if k == 0:
                k = cache[rgb] = classify(*rgb)
            if k:
                counts[k] += 1
    total = width * height
    ok = non_white >= 0.02 * total and all(counts.get(k, 0) >= n for k, n in wanted.items())
    print(f"{path}: {width}x{height}, non-white {non_white / total:.1%}, " +
          ", ".join(f"{k} {v}" for k, v in counts.items()) + ("" if ok else f"  (wanted {wanted})"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
