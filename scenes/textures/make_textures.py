#!/usr/bin/env python3
"""Writes the scenes' texture images (run once; the PNGs are committed).

checker.png: 8 x 8 squares of 32 texels, cream and slate (sRGB).
tiles_height.png: a height map of 4 x 4 rounded tiles with grooves between
them (linear greyscale: 255 high, 0 in the grooves).
"""
import math
import struct
import zlib


def png(path, width, height, rows, channels):
    color_type = {1: 0, 3: 2}[channels]
    raw = b"".join(b"\0" + bytes(row) for row in rows)
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    ihdr = struct.pack(">IIBBBBB", width, height, 8, color_type, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) +
                chunk(b"IEND", b""))


def checker():
    a, b = (236, 226, 200), (52, 62, 78)
    rows = []
    for y in range(256):
        row = []
        for x in range(256):
            row.extend(a if (x // 32 + y // 32) % 2 == 0 else b)
        rows.append(row)
    png("checker.png", 256, 256, rows, 3)


def tiles():
    rows = []
    for y in range(256):
        row = []
        for x in range(256):
            u, v = (x % 64 + 0.5) / 64, (y % 64 + 0.5) / 64
            d = min(u, 1 - u, v, 1 - v)  # distance to the tile's edge
            h = 0.0 if d < 0.04 else min(1.0, math.sin(min(1.0, (d - 0.04) / 0.12) * math.pi / 2))
            row.append(int(round(h * 255)))
        rows.append(row)
    png("tiles_height.png", 256, 256, rows, 1)


if __name__ == "__main__":
    checker()
    tiles()
