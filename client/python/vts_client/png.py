"""A minimal PNG encoder for 8-bit RGB images (standard library only), so that camera frames can be
sent compressed without Pillow or OpenCV."""
import struct
import zlib


def _chunk(kind: bytes, payload: bytes) -> bytes:
    crc = zlib.crc32(kind + payload) & 0xFFFFFFFF
    return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", crc)


def encode_png(rgb: bytes, height: int, width: int) -> bytes:
    """Encodes `rgb` (height*width*3 bytes, row-major, row 0 at the top) as a PNG."""
    if height < 1 or width < 1:
        raise ValueError(f"image shape {height}x{width} must be positive")
    row = width * 3
    if len(rgb) != height * row:
        raise ValueError(f"{len(rgb)} bytes do not make a {height}x{width} RGB image "
                         f"({height * row} bytes)")
    # Filter type 0 (none) before every row.
    raw = b"".join(b"\x00" + bytes(rgb[r * row:(r + 1) * row]) for r in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # 8-bit truecolour
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(raw))
            + _chunk(b"IEND", b""))
