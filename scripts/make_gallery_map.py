#!/usr/bin/python3
"""Writes worlds/gallery.png, the map picture of worlds/gallery.json: a 2 x 2 m floor of 0.5 m
tiles whose west and east halves repeat each other, one yellow landmark in the north-east, at
1 cm per pixel. Pure numpy + zlib, so that it needs nothing beyond Debian's python3-numpy."""
import pathlib
import struct
import zlib

import numpy as np

TILES = [  # rows from the north; the west half (columns 0-1) repeats in the east (2-3)
    [(200, 60, 60), (60, 120, 200), (200, 60, 60), (60, 120, 200)],
    [(60, 170, 90), (150, 90, 170), (60, 170, 90), (150, 90, 170)],
    [(150, 90, 170), (230, 150, 60), (150, 90, 170), (230, 150, 60)],
    [(60, 120, 200), (60, 170, 90), (60, 120, 200), (60, 170, 90)],
]


def png(rgb):
    height, width, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[r].tobytes() for r in range(height))
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    return (b"\x89PNG\r\n\x1a\n" +
            chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main():
    rgb = np.zeros((200, 200, 3), np.uint8)
    for r, row in enumerate(TILES):
        for c, colour in enumerate(row):
            rgb[r * 50:(r + 1) * 50, c * 50:(c + 1) * 50] = colour
            # A white cross on every tile: texture that tells positions within a tile apart.
            rgb[r * 50 + 24:r * 50 + 26, c * 50 + 10:c * 50 + 40] = 255
            rgb[r * 50 + 10:r * 50 + 40, c * 50 + 24:c * 50 + 26] = 255
    rgb[10:40, 160:190] = (240, 230, 40)  # the landmark, north-east only
    out = pathlib.Path(__file__).resolve().parent.parent / "worlds" / "gallery.png"
    out.write_bytes(png(rgb))
    print(out)


if __name__ == "__main__":
    main()
