"""Observation builders for both domains, in the layouts the server expects (see the comments of
proto/vts/v1/planner.proto).

Floor Positioning: 4 floats, the distances to the nearest wall [left, down, right, up] from the
robot, in the units of the 2x1 box, each with the sensor's N(0, 0.01^2) noise.

3D Light-Dark: one first-person RGB8 camera frame, 32x32x3 (ResetResponse.image_height/width/
channels), row-major, row 0 at the top; sent raw or PNG-encoded.
"""
from typing import Sequence, Union

from vts.v1 import planner_pb2

from vts_client.png import encode_png

FLOOR_OBSERVATION = ("left", "down", "right", "up")


def vector_observation(values: Sequence[float]) -> planner_pb2.Observation:
    return planner_pb2.Observation(vector=planner_pb2.FloatVector(values=[float(v) for v in values]))


def floor_observation(left: float, down: float, right: float, up: float) -> planner_pb2.Observation:
    """Floor Positioning's sensor reading, in the order the models were trained on."""
    return vector_observation((left, down, right, up))


def _rgb_bytes(image, height, width):
    """Accepts bytes-like RGB8 data with an explicit shape, or an array-like of shape (H, W, 3)."""
    shape = getattr(image, "shape", None)
    if shape is not None:
        if len(shape) != 3 or shape[2] != 3:
            raise ValueError(f"image array has shape {tuple(shape)}, expected (height, width, 3)")
        if str(getattr(image, "dtype", "uint8")) != "uint8":
            raise ValueError(f"image array has dtype {image.dtype}, expected uint8")
        if (height, width) not in [(None, None), (shape[0], shape[1])]:
            raise ValueError(f"height/width {height}x{width} contradict the array's {shape[:2]}")
        return image.tobytes(), int(shape[0]), int(shape[1])
    if height is None or width is None:
        raise ValueError("raw image bytes need height and width")
    return bytes(image), height, width


def image_observation(image: Union[bytes, bytearray, memoryview, "numpy.ndarray"],
                      height: int = None, width: int = None,
                      encoding: str = "png") -> planner_pb2.Observation:
    """A camera frame as an Observation: `encoding` "png" (smaller on the wire) or "raw"."""
    rgb, height, width = _rgb_bytes(image, height, width)
    if len(rgb) != height * width * 3:
        raise ValueError(f"{len(rgb)} bytes do not make a {height}x{width} RGB image")
    if encoding == "raw":
        kind, data = planner_pb2.Image.RAW_RGB8, rgb
    elif encoding == "png":
        kind, data = planner_pb2.Image.PNG, encode_png(rgb, height, width)
    else:
        raise ValueError(f"unknown image encoding {encoding!r}; use 'png' or 'raw'")
    return planner_pb2.Observation(image=planner_pb2.Image(
        encoding=kind, data=data, height=height, width=width, channels=3))
