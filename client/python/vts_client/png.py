"""PNG for the client without Pillow or OpenCV: `encode_png` writes 8-bit RGB (standard library
only), so that camera frames can be sent compressed; `decode_png` reads any PNG (every colour
type and bit depth, all five row filters, Adam7 interlacing) with zlib and numpy, so that
vts_client.World can load a world's map picture as the C++ side does (cv::imdecode with
IMREAD_UNCHANGED: `PngImage.channels` and `bit_depth` are what OpenCV would report)."""
import dataclasses
import struct
import zlib
from typing import TYPE_CHECKING, List, Optional, Tuple

if TYPE_CHECKING:  # decode_png imports numpy when it runs; encode_png needs only the stdlib
    import numpy

SIGNATURE = b"\x89PNG\r\n\x1a\n"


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
    return (SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(raw))
            + _chunk(b"IEND", b""))


class PngError(ValueError):
    """The bytes are not a PNG file that decodes."""


@dataclasses.dataclass
class PngImage:
    width: int
    height: int
    # What cv::imdecode(IMREAD_UNCHANGED) makes of the file: 1 (grey), 3 (RGB or palette) or 4
    # (with alpha, or a tRNS chunk on RGB or palette), of 8 or 16 bits.
    channels: int
    bit_depth: int
    # The pixels, (height, width, file's channels after palette expansion), uint8 or uint16, row 0
    # at the top: grey (1), grey+alpha (2), RGB (3, palettes too) or RGBA (4); a tRNS chunk is
    # not applied.
    pixels: "numpy.ndarray"

    def rgb(self) -> Optional["numpy.ndarray"]:
        """(height, width, 3) uint8 when the picture is 8-bit RGB as OpenCV would decode it."""
        if self.channels != 3 or self.bit_depth != 8:
            return None
        return self.pixels


_SAMPLES = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}  # colour type -> samples per pixel in the file
_DEPTHS = {0: (1, 2, 4, 8, 16), 2: (8, 16), 3: (1, 2, 4, 8), 4: (8, 16), 6: (8, 16)}
_ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
          (0, 1, 1, 2)]


def _chunks(data: bytes) -> List[Tuple[bytes, bytes]]:
    if not data.startswith(SIGNATURE):
        raise PngError("not a PNG file (no signature)")
    out, at = [], len(SIGNATURE)
    while at < len(data):
        if at + 12 > len(data):
            raise PngError("truncated chunk")
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        payload = data[at + 8:at + 8 + length]
        if len(payload) != length or at + 12 + length > len(data):
            raise PngError(f"truncated {kind!r} chunk")
        (crc,) = struct.unpack(">I", data[at + 8 + length:at + 12 + length])
        critical = not (kind[0] & 0x20)
        if critical and zlib.crc32(kind + payload) & 0xFFFFFFFF != crc:
            raise PngError(f"{kind!r} chunk fails its CRC")
        out.append((kind, payload))
        at += 12 + length
        if kind == b"IEND":
            break
    return out


def _paeth_rows(filtered: bytearray, prev: bytes, bpp: int, kind: int) -> bytearray:
    """Average (3) or Paeth (4): each byte depends on the one decoded bpp before it."""
    row = filtered
    n = len(row)
    if kind == 3:
        for i in range(n):
            a = row[i - bpp] if i >= bpp else 0
            row[i] = (row[i] + ((a + prev[i]) >> 1)) & 0xFF
        return row
    for i in range(n):
        if i >= bpp:
            a, c = row[i - bpp], prev[i - bpp]
        else:
            a = c = 0
        b = prev[i]
        p = a + b - c
        pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
        if pa <= pb and pa <= pc:
            pred = a
        elif pb <= pc:
            pred = b
        else:
            pred = c
        row[i] = (row[i] + pred) & 0xFF
    return row


def _unfilter(raw: memoryview, height: int, row_bytes: int, bpp: int) -> "numpy.ndarray":
    import numpy as np
    out = np.zeros((height, row_bytes), dtype=np.uint8)
    prev = np.zeros(row_bytes, dtype=np.uint8)
    stride = row_bytes + 1
    if len(raw) < height * stride:
        raise PngError("image data is shorter than the picture")
    for r in range(height):
        kind = raw[r * stride]
        line = np.frombuffer(raw[r * stride + 1:(r + 1) * stride], dtype=np.uint8)
        if kind == 0:
            cur = line.copy()
        elif kind == 1:
            pad = (-row_bytes) % bpp
            cells = np.concatenate([line, np.zeros(pad, np.uint8)]).reshape(-1, bpp)
            cur = (np.cumsum(cells, axis=0, dtype=np.uint64) & 0xFF).astype(np.uint8)
            cur = cur.reshape(-1)[:row_bytes]
        elif kind == 2:
            cur = line + prev  # uint8 wraps
        elif kind in (3, 4):
            cur = np.frombuffer(_paeth_rows(bytearray(line), bytes(prev), bpp, kind),
                                dtype=np.uint8)
        else:
            raise PngError(f"row {r} has unknown filter type {kind}")
        out[r] = cur
        prev = out[r]
    return out


def _samples(rows: "numpy.ndarray", width: int, depth: int, samples: int) -> "numpy.ndarray":
    """Unfiltered rows -> (height, width, samples) of uint8 (depth <= 8) or uint16."""
    import numpy as np
    height = rows.shape[0]
    if depth == 16:
        values = rows.view(">u2").astype(np.uint16)
    elif depth == 8:
        values = rows
    else:
        per_byte = 8 // depth
        shifts = np.arange(per_byte - 1, -1, -1, dtype=np.uint8) * depth
        values = ((rows[:, :, None] >> shifts) & ((1 << depth) - 1)).reshape(height, -1)
    return np.ascontiguousarray(values[:, :width * samples]).reshape(height, width, samples)


def decode_png(data: bytes) -> PngImage:
    """Decodes a PNG file; PngError when it is not one or does not decode."""
    import numpy as np
    chunks = _chunks(bytes(data))
    if not chunks or chunks[0][0] != b"IHDR" or len(chunks[0][1]) != 13:
        raise PngError("the first chunk is not IHDR")
    width, height, depth, colour, compression, filtering, interlace = struct.unpack(
        ">IIBBBBB", chunks[0][1])
    if width < 1 or height < 1 or width > 2 ** 31 - 1 or height > 2 ** 31 - 1:
        raise PngError(f"picture size {width}x{height}")
    if colour not in _SAMPLES or depth not in _DEPTHS[colour]:
        raise PngError(f"colour type {colour} with bit depth {depth}")
    if compression != 0 or filtering != 0 or interlace not in (0, 1):
        raise PngError("unknown compression, filter or interlace method")
    kinds = [k for k, _ in chunks]
    if b"IEND" not in kinds or b"IDAT" not in kinds:
        raise PngError("no image data or no end")
    palette = None
    transparency = False
    for kind, payload in chunks:
        if kind == b"PLTE":
            if len(payload) % 3 or not payload:
                raise PngError("palette length is not a multiple of 3")
            palette = np.frombuffer(payload, dtype=np.uint8).reshape(-1, 3)
        elif kind == b"tRNS":
            transparency = len(payload) > 0
    if colour == 3 and palette is None:
        raise PngError("palette picture without PLTE")
    try:
        raw = zlib.decompress(b"".join(p for k, p in chunks if k == b"IDAT"))
    except zlib.error as e:
        raise PngError(f"image data does not inflate: {e}") from None
    samples = _SAMPLES[colour]
    bits = samples * depth
    bpp = max(1, bits // 8)
    view = memoryview(raw)
    if interlace == 0:
        row_bytes = (width * bits + 7) // 8
        pixels = _samples(_unfilter(view, height, row_bytes, bpp), width, depth, samples)
    else:
        pixels = np.zeros((height, width, samples), np.uint16 if depth == 16 else np.uint8)
        at = 0
        for x0, y0, dx, dy in _ADAM7:
            w = (width - x0 + dx - 1) // dx if width > x0 else 0
            h = (height - y0 + dy - 1) // dy if height > y0 else 0
            if w == 0 or h == 0:
                continue
            row_bytes = (w * bits + 7) // 8
            rows = _unfilter(view[at:], h, row_bytes, bpp)
            at += h * (row_bytes + 1)
            pixels[y0::dy, x0::dx] = _samples(rows, w, depth, samples)
    if colour == 3:
        index = pixels[:, :, 0]
        if int(index.max()) >= len(palette):
            raise PngError("a pixel's palette index is beyond the palette")
        pixels = palette[index]
    if colour in (2, 3):
        channels = 4 if transparency else 3
    elif colour == 0:
        channels = 1
    else:
        channels = 4
    bit_depth = 16 if depth == 16 else 8
    return PngImage(width, height, channels, bit_depth, pixels)
