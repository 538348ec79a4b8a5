"""Observation builders: layouts, encodings and the errors for malformed input."""
import struct
import unittest
import zlib

from vts.v1 import planner_pb2

from vts_client import encode_png, floor_observation, image_observation


def decode_png_rgb(png):
    """Decodes the encoder's own output (filter 0 rows) back into RGB bytes and a shape."""
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, shape = 8, b"", None
    while pos < len(png):
        length, kind = struct.unpack(">I4s", png[pos:pos + 8])
        payload = png[pos + 8:pos + 8 + length]
        crc = struct.unpack(">I", png[pos + 8 + length:pos + 12 + length])[0]
        assert crc == zlib.crc32(kind + payload) & 0xFFFFFFFF, kind
        if kind == b"IHDR":
            width, height = struct.unpack(">II", payload[:8])
            shape = (height, width)
        elif kind == b"IDAT":
            idat += payload
        pos += 12 + length
    raw, row = zlib.decompress(idat), shape[1] * 3 + 1
    assert all(raw[r * row] == 0 for r in range(shape[0]))
    return b"".join(raw[r * row + 1:(r + 1) * row] for r in range(shape[0])), shape


class Observations(unittest.TestCase):
    def test_floor_values_keep_their_order(self):
        o = floor_observation(0.25, 0.5, 0.75, 1.0)
        self.assertEqual(list(o.vector.values), [0.25, 0.5, 0.75, 1.0])

    def test_png_round_trips(self):
        rgb = bytes((i * 7) % 256 for i in range(5 * 3 * 3))
        self.assertEqual(decode_png_rgb(encode_png(rgb, 5, 3)), (rgb, (5, 3)))

    def test_image_encodings(self):
        rgb = bytes(range(2 * 2 * 3))
        raw = image_observation(rgb, 2, 2, "raw").image
        self.assertEqual((raw.encoding, raw.data, raw.height, raw.width, raw.channels),
                         (planner_pb2.Image.RAW_RGB8, rgb, 2, 2, 3))
        png = image_observation(rgb, 2, 2).image
        self.assertEqual(png.encoding, planner_pb2.Image.PNG)
        self.assertEqual(decode_png_rgb(png.data)[0], rgb)

    def test_numpy_frames(self):
        import numpy as np
        frame = np.arange(4 * 2 * 3, dtype=np.uint8).reshape(4, 2, 3)
        image = image_observation(frame, encoding="raw").image
        self.assertEqual((image.data, image.height, image.width), (frame.tobytes(), 4, 2))
        with self.assertRaises(ValueError):
            image_observation(frame.astype(np.float32))
        with self.assertRaises(ValueError):
            image_observation(frame[:, :, :2])

    def test_malformed_images_say_what_is_wrong(self):
        with self.assertRaisesRegex(ValueError, "do not make a 2x2"):
            image_observation(bytes(11), 2, 2)
        with self.assertRaisesRegex(ValueError, "need height and width"):
            image_observation(bytes(12))
        with self.assertRaisesRegex(ValueError, "unknown image encoding"):
            image_observation(bytes(12), 2, 2, "gif")


if __name__ == "__main__":
    unittest.main()
