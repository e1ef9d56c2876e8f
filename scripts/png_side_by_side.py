#!/usr/bin/env python3
"""Puts PNG pictures side by side (the docs' flat/lit comparison), optionally cropped first.

    png_side_by_side.py OUT.png IN.png[:X,Y,W,H] IN.png[:X,Y,W,H] ...

Each input is cropped to the rectangle after the colon (pixels, origin top-left) when one is
given; the pictures are put left to right, top-aligned, 8 white pixels apart, on white. Reads
8-bit RGB and RGBA PNGs (what Qt writes), writes RGB. Only the standard library: no ImageMagick
or Pillow needed.
"""
import struct
import sys
import zlib


def read_png(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG file")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace != 0:
                sys.exit(f"{path}: only 8-bit RGB or RGBA, not interlaced, is read here")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        prev = line
        if channels == 4:
            line = bytearray(v for k, v in enumerate(line) if k % 4 != 3)
        rows.append(line)
    return width, height, rows


def write_png(path, width, height, rows):
    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    pictures = []
    for arg in sys.argv[2:]:
        path, _, rect = arg.partition(":")
        width, height, rows = read_png(path)
        if rect:
            x, y, w, h = (int(v) for v in rect.split(","))
            if x < 0 or y < 0 or w <= 0 or h <= 0 or x + w > width or y + h > height:
                sys.exit(f"{arg}: the rectangle is not inside the {width} x {height} picture")
            rows = [r[3 * x:3 * (x + w)] for r in rows[y:y + h]]
            width, height = w, h
        pictures.append((width, height, rows))
    gap = 8
    out_w = sum(p[0] for p in pictures) + gap * (len(pictures) - 1)
    out_h = max(p[1] for p in pictures)
    out = [bytearray(b"\xff" * 3 * out_w) for _ in range(out_h)]
    x0 = 0
    for width, height, rows in pictures:
        for y in range(height):
            out[y][3 * x0:3 * (x0 + width)] = rows[y]
        x0 += width + gap
    write_png(sys.argv[1], out_w, out_h, out)


if __name__ == "__main__":
    main()
