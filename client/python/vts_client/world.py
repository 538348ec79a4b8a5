"""vts_client.World: a user's own `vts.world/v1` world (docs/worlds.md), simulated in numpy with
the C++ World domain's rules, so that a robot's stand-in in Python sees the very world a served
world model plans in.

    world = World.load("worlds/two_rooms.json")      # or World.from_text(text, map_png, map_name)
    state = world.reset(seed=1)
    while True:
        action = session.step(world.observation(world.sense()))
        result = world.step(action)
        if result.done:
            break

What matches the C++ code (core/domain/world_spec.cc, world_geometry.cc, world_sensor.cc,
world.cc), checked exactly against it on golden cases the C++ side writes
(tests/test_world_golden.py):
- the parser's rules, in the same order, with the same messages and JSON paths
  ("walls[3]: x_max 0.2 is below x_min 0.5"), numbers printed as absl::StrCat prints them;
- a move, computed in double from the float32 state: the displacement plus its noise, the first
  face of the solid (the interior of the union of the walls and the outside of the bounds) met on
  the way, the stop on that face, the end stored as float32 nudged ulp by ulp towards the start
  while rounding put it in the solid; the rewards (step_reward, the first goal holding the stored
  end, every trap entered) and the episode's end (goal, terminal trap, max_steps);
- the sensors given the same draws: a range reading is float32(float32(ray) + sigma * z) with
  sigma from the first noise region holding the robot; an image pixel is the map pixel holding its
  centre (black off the map), replaced by the given uniform colour when its flag is set, else
  round-half-away(c + pixel_sigma * z) clipped to 0..255.
What differs: the random draws themselves (numpy's generator, not the C++ Rng), so a seed gives
another episode than vts-eval's; and World.Create's check that a goal can be reached from the
start area (a geodesic field) is not repeated here: a served world has passed it.
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import PurePosixPath
from typing import Any, Callable, Dict, List, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np

from vts_client.png import PngError, decode_png

FORMAT = "vts.world/v1"
PI = 3.14159265358979323846


class Limits:
    """world_spec.h's WorldLimits."""
    MAX_FILE_BYTES = 1 << 20
    MAX_MAP_BYTES = 16 << 20
    MAX_MAP_SIDE = 4096
    MAX_SIDE = 1000.0
    MAX_WALLS = 256
    MAX_START_RECTS = 64
    MAX_GOALS = 16
    MAX_TRAPS = 64
    MAX_NOISE_REGIONS = 64
    MAX_ACTIONS = 32
    MAX_BEAMS = 1024
    MIN_PIXELS = 8
    MAX_PIXELS = 64
    MAX_STEPS = 10000
    MAX_REWARD = 1e6


class WorldError(ValueError):
    """A world file broke a rule; the message is the JSON path and the rule, as the C++ parser
    words it ("sensor.type: \"lidar\" is not one of range, image")."""


class ReadError(Exception):
    """A reader could not supply a file the world names (its message becomes the refusal's)."""


# A reader: the bytes of the file the world file names (its map picture), or ReadError.
Reader = Callable[[str], bytes]
State = Union[Sequence[float], np.ndarray]


@dataclasses.dataclass(frozen=True)
class Rect:
    x_min: float
    y_min: float
    x_max: float
    y_max: float

    def contains(self, x: float, y: float) -> bool:
        """Closed: goals, traps, noise regions and start areas."""
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max

    def interior_contains(self, x: float, y: float) -> bool:
        """Open: wall interiors."""
        return self.x_min < x < self.x_max and self.y_min < y < self.y_max

    @property
    def width(self) -> float:
        return self.x_max - self.x_min

    @property
    def height(self) -> float:
        return self.y_max - self.y_min

    def as_list(self) -> List[float]:
        return [self.x_min, self.y_min, self.x_max, self.y_max]


@dataclasses.dataclass(frozen=True)
class Goal:
    rect: Rect
    reward: float  # > 0


@dataclasses.dataclass(frozen=True)
class Trap:
    rect: Rect
    reward: float  # <= 0, paid on entry
    terminal: bool = False


@dataclasses.dataclass(frozen=True)
class NoiseRegion:
    rect: Rect
    noise: float


@dataclasses.dataclass
class RangeSensor:
    angles: List[float]  # radians, counter-clockwise from +x
    max_range: float
    noise: float  # std. dev. of a reading, metres


@dataclasses.dataclass
class ImageSensor:
    map: str  # the file name the world file gives
    map_width: int
    map_height: int
    map_rgb: np.ndarray  # (map_height, map_width, 3) uint8, row 0 at the top
    map_png: bytes
    view: float  # metres a side
    pixels: int  # observation side
    noise: float  # probability that a pixel is replaced by a uniform colour
    pixel_sigma: float = 8.0


@dataclasses.dataclass
class WorldSpec:
    """A parsed, checked world file (world_spec.h's WorldSpec)."""
    name: str
    description: str
    bounds: Rect
    walls: List[Rect]
    start: List[Rect]
    goals: List[Goal]
    traps: List[Trap]
    step_reward: float
    discount: float
    max_steps: int
    actions: List[Tuple[float, float]]
    motion_noise: float
    sensor: str  # "range" or "image"
    range: Optional[RangeSensor]
    image: Optional[ImageSensor]
    noise_regions: List[NoiseRegion]
    source: bytes  # the world file's text, as read

    def digest(self) -> str:
        """The 16 hex digits a world bundle's manifest and GetWorld carry (world_bundle.h's
        WorldDigest: FNV-1a 64 over the file's text, then the map's bytes)."""
        return world_digest(self.source, self.image.map_png if self.image else b"")


def world_digest(text: bytes, map_png: bytes = b"") -> str:
    h = 0xCBF29CE484222325
    for byte in bytes(text) + bytes(map_png):
        h = ((h ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


# ---------------------------------------------------------------------------------------------
# The parser: world_spec.cc's rules in its order, with its messages.

def _g(v: float) -> str:
    """A double as absl::StrCat prints it (%g: six significant digits)."""
    return "%g" % v


def _quote(value: Any) -> str:
    """What the C++ parser quotes of a value: nlohmann's compact dump, at most 40 bytes."""
    text = json.dumps(value, ensure_ascii=False, separators=(",", ":"), sort_keys=True)
    raw = text.encode("utf-8")
    if len(raw) > 40:
        text = raw[:40].decode("utf-8", errors="replace") + "..."
    return text


def _refuse(path: str, rule: str) -> WorldError:
    return WorldError(f"{path}: {rule}")


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_integer(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _only_known_keys(obj: Dict[str, Any], path: str, known: Sequence[str]) -> None:
    for key in sorted(obj):
        if key not in known:
            raise _refuse(key if not path else f"{path}.{key}",
                          f"unknown field (known: {', '.join(sorted(known))})")


def _join(path: str, key: str) -> str:
    return key if not path else f"{path}.{key}"


def _number(value: Any, path: str) -> float:
    if not _is_number(value):
        raise _refuse(path, f"expected a number, got {_quote(value)}")
    v = float(value)
    if not math.isfinite(v):
        raise _refuse(path, "must be finite")
    return v


def _number_in(value: Any, path: str, lo: float, hi: float, lo_open: bool = False,
               hi_open: bool = False) -> float:
    v = _number(value, path)
    if (v <= lo if lo_open else v < lo) or (v >= hi if hi_open else v > hi):
        raise _refuse(path, f"{_g(v)} is outside {'(' if lo_open else '['}{_g(lo)}, {_g(hi)}"
                            f"{')' if hi_open else ']'}")
    return v


def _integer_in(value: Any, path: str, lo: int, hi: int) -> int:
    if not _is_integer(value):
        raise _refuse(path, f"expected an integer, got {_quote(value)}")
    if value < lo or value > hi:
        raise _refuse(path, f"{value} is outside [{lo}, {hi}]")
    return int(value)


def _required(obj: Dict[str, Any], path: str, key: str) -> Any:
    if key not in obj:
        raise _refuse(_join(path, key), "required field is missing")
    return obj[key]


def _array(value: Any, path: str, min_size: int, max_size: int) -> list:
    if not isinstance(value, list):
        raise _refuse(path, f"expected an array, got {_quote(value)}")
    if len(value) < min_size or len(value) > max_size:
        raise _refuse(path, f"has {len(value)} entries; expected {min_size} to {max_size}")
    return value


def _rect(value: Any, path: str) -> Rect:
    if not isinstance(value, list) or len(value) != 4:
        raise _refuse(path, f"a rectangle is [x_min, y_min, x_max, y_max], got {_quote(value)}")
    c = []
    for name, v in zip(("x_min", "y_min", "x_max", "y_max"), value):
        if not _is_number(v) or not math.isfinite(float(v)):
            raise _refuse(path, f"{name} must be a finite number, got {_quote(v)}")
        c.append(float(v))
    if not c[2] > c[0]:
        raise _refuse(path, f"x_max {_g(c[2])} is below x_min {_g(c[0])}")
    if not c[3] > c[1]:
        raise _refuse(path, f"y_max {_g(c[3])} is below y_min {_g(c[1])}")
    return Rect(*c)


def _inside_bounds(r: Rect, bounds: Rect, path: str) -> None:
    if (r.x_min < bounds.x_min or r.y_min < bounds.y_min or r.x_max > bounds.x_max
            or r.y_max > bounds.y_max):
        raise _refuse(path, f"[{_g(r.x_min)}, {_g(r.y_min)}, {_g(r.x_max)}, {_g(r.y_max)}] does "
                            "not lie inside the bounds")


def _rect_list(root: Dict[str, Any], key: str, min_size: int, max_size: int,
               bounds: Optional[Rect]) -> List[Rect]:
    if key not in root:
        if min_size > 0:
            raise _refuse(key, "required field is missing")
        return []
    out = []
    for i, item in enumerate(_array(root[key], key, min_size, max_size)):
        r = _rect(item, f"{key}[{i}]")
        if bounds is not None:
            _inside_bounds(r, bounds, f"{key}[{i}]")
        out.append(r)
    return out


def _diagonal(bounds: Rect) -> float:
    return float(np.hypot(bounds.width, bounds.height))  # libm's hypot, as std::hypot


def _has_free_point(walls: List[Rect], goals: List[Goal], area: Rect, exclude_goals: bool) -> bool:
    """world_spec.cc's HasFreePoint: a point of a 201x201 grid over `area` outside every wall's
    interior (each wall on its own) and, with exclude_goals, outside every goal."""
    i = np.arange(201, dtype=np.float64)
    xs = area.x_min + area.width * i / 200
    ys = area.y_min + area.height * i / 200
    x, y = np.meshgrid(xs, ys)
    free = np.ones_like(x, dtype=bool)
    for w in walls:
        free &= ~((x > w.x_min) & (x < w.x_max) & (y > w.y_min) & (y < w.y_max))
    if exclude_goals:
        for g in goals:
            r = g.rect
            free &= ~((x >= r.x_min) & (x <= r.x_max) & (y >= r.y_min) & (y <= r.y_max))
    return bool(free.any())


def _parse_actions(root: Dict[str, Any], bounds: Rect) -> List[Tuple[float, float]]:
    actions = _required(root, "", "actions")
    diagonal = _diagonal(bounds)
    out: List[Tuple[float, float]] = []
    if isinstance(actions, dict):
        _only_known_keys(actions, "actions", ("directions", "step"))
        n = _integer_in(_required(actions, "actions", "directions"), "actions.directions", 1,
                        Limits.MAX_ACTIONS)
        step = _number_in(_required(actions, "actions", "step"), "actions.step", 0, diagonal,
                          lo_open=True)
        for k in range(n):
            angle = 2.0 * PI * k / n
            out.append((step * math.cos(angle), step * math.sin(angle)))
        return out
    if not isinstance(actions, list):
        raise _refuse("actions", 'expected {"directions": N, "step": s} or a list of [dx, dy]')
    _array(actions, "actions", 1, Limits.MAX_ACTIONS)
    for k, a in enumerate(actions):
        path = f"actions[{k}]"
        if not isinstance(a, list) or len(a) != 2:
            raise _refuse(path, "an action is [dx, dy]")
        out.append((_number_in(a[0], path + "[0]", -diagonal, diagonal),
                    _number_in(a[1], path + "[1]", -diagonal, diagonal)))
    if not any(dx != 0.0 or dy != 0.0 for dx, dy in out):
        raise _refuse("actions", "every action is [0, 0]; at least one must move")
    return out


def _parse_noise_regions(sensor: Dict[str, Any], max_noise: float,
                         image: bool) -> List[NoiseRegion]:
    if "noise_regions" not in sensor:
        return []
    out = []
    regions = _array(sensor["noise_regions"], "sensor.noise_regions", 0, Limits.MAX_NOISE_REGIONS)
    for i, r in enumerate(regions):
        path = f"sensor.noise_regions[{i}]"
        if not isinstance(r, dict):
            raise _refuse(path, 'expected {"rect": [...], "noise": n}')
        _only_known_keys(r, path, ("rect", "noise"))
        rect = _rect(_required(r, path, "rect"), path + ".rect")
        noise = _number_in(_required(r, path, "noise"), path + ".noise", 0.0 if image else 1e-6,
                           max_noise)
        out.append(NoiseRegion(rect, noise))
    return out


def _parse_range(sensor: Dict[str, Any], bounds: Rect) -> Tuple[RangeSensor, List[NoiseRegion]]:
    _only_known_keys(sensor, "sensor",
                     ("type", "beams", "angles", "max_range", "noise", "noise_regions"))
    if ("beams" in sensor) == ("angles" in sensor):
        raise _refuse("sensor", "give exactly one of beams and angles")
    angles: List[float] = []
    if "beams" in sensor:
        n = _integer_in(sensor["beams"], "sensor.beams", 1, Limits.MAX_BEAMS)
        angles = [2.0 * PI * k / n for k in range(n)]
    else:
        values = _array(sensor["angles"], "sensor.angles", 1, Limits.MAX_BEAMS)
        angles = [_number_in(a, f"sensor.angles[{k}]", -4 * PI, 4 * PI)
                  for k, a in enumerate(values)]
    diagonal = _diagonal(bounds)
    max_range = _number_in(_required(sensor, "sensor", "max_range"), "sensor.max_range", 0,
                           2 * Limits.MAX_SIDE, lo_open=True)
    noise = _number_in(_required(sensor, "sensor", "noise"), "sensor.noise", 1e-6, diagonal)
    return RangeSensor(angles, max_range, noise), _parse_noise_regions(sensor, diagonal, False)


def _parse_image(sensor: Dict[str, Any], bounds: Rect,
                 read: Optional[Reader]) -> Tuple[ImageSensor, List[NoiseRegion]]:
    _only_known_keys(sensor, "sensor", ("type", "map", "view", "pixels", "noise", "pixel_sigma",
                                        "noise_regions"))
    name = _required(sensor, "sensor", "map")
    if not isinstance(name, str) or not name:
        raise _refuse("sensor.map", "expected the map picture's file name")
    if read is None:
        raise _refuse("sensor.map", f"no map picture given for '{name[:64]}'")
    try:
        png = bytes(read(name))
    except ReadError as e:
        raise _refuse("sensor.map", str(e)) from None
    if not png.startswith(b"\x89PNG\r\n\x1a\n"):
        raise _refuse("sensor.map", f"'{name[:64]}' is not a PNG file")
    try:
        picture = decode_png(png)
    except PngError:
        raise _refuse("sensor.map", "the PNG file does not decode") from None
    if picture.rgb() is None:
        raise _refuse("sensor.map", f"the picture has {picture.channels} channels of "
                                    f"{picture.bit_depth} bits; expected 8-bit RGB")
    if picture.width > Limits.MAX_MAP_SIDE or picture.height > Limits.MAX_MAP_SIDE:
        raise _refuse("sensor.map", f"the picture is {picture.width}x{picture.height}; at most "
                                    f"{Limits.MAX_MAP_SIDE} a side")
    diagonal = _diagonal(bounds)
    view = _number_in(_required(sensor, "sensor", "view"), "sensor.view", 0, 2 * diagonal, True)
    pixels = _integer_in(_required(sensor, "sensor", "pixels"), "sensor.pixels",
                         Limits.MIN_PIXELS, Limits.MAX_PIXELS)
    noise = _number_in(_required(sensor, "sensor", "noise"), "sensor.noise", 0, 1)
    sigma = 8.0
    if "pixel_sigma" in sensor:
        sigma = _number_in(sensor["pixel_sigma"], "sensor.pixel_sigma", 0.5, 128)
    image = ImageSensor(name, picture.width, picture.height, np.ascontiguousarray(picture.rgb()),
                        png, view, pixels, noise, sigma)
    return image, _parse_noise_regions(sensor, 1.0, True)


def _reward_regions(root: Dict[str, Any], key: str, min_size: int, max_size: int, bounds: Rect,
                    trap: bool) -> list:
    if key not in root:
        if min_size > 0:
            raise _refuse(key, "required field is missing")
        return []
    out = []
    for i, e in enumerate(_array(root[key], key, min_size, max_size)):
        path = f"{key}[{i}]"
        if not isinstance(e, dict):
            raise _refuse(path, 'expected {"rect": [...], "reward": r}')
        _only_known_keys(e, path, ("rect", "reward", "terminal") if trap else ("rect", "reward"))
        rect = _rect(_required(e, path, "rect"), path + ".rect")
        _inside_bounds(rect, bounds, path + ".rect")
        reward_json = _required(e, path, "reward")
        if trap:
            reward = _number_in(reward_json, path + ".reward", -Limits.MAX_REWARD, 0)
            terminal = False
            if "terminal" in e:
                if not isinstance(e["terminal"], bool):
                    raise _refuse(path + ".terminal", "expected true or false")
                terminal = e["terminal"]
            out.append(Trap(rect, reward, terminal))
        else:
            reward = _number_in(reward_json, path + ".reward", 0, Limits.MAX_REWARD, lo_open=True)
            out.append(Goal(rect, reward))
    return out


def _valid_name(name: str) -> bool:
    if not name or len(name) > 64:
        return False
    if any(not ("a" <= ch <= "z" or "0" <= ch <= "9" or ch in "_-") for ch in name):
        return False
    return "a" <= name[0] <= "z"


def is_reserved_world_name(name: str) -> bool:
    """The built-in domains' names, which a world may not take."""
    return name in ("floor", "lightdark", "lightdark-occlusion")


def _parse_float(text: str) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise ValueError("number overflow")
    return v


def _parse_int(text: str) -> Union[int, float]:
    v = int(text)
    return v if -(2 ** 63) <= v < 2 ** 64 else _parse_float(text)  # as nlohmann stores them


def _bad_constant(name: str) -> Any:
    raise ValueError(f"{name} is not JSON")


_TOP_KEYS = ("format", "name", "description", "bounds", "walls", "start", "goals", "traps",
             "step_reward", "discount", "max_steps", "actions", "motion_noise", "sensor")


def parse_world(text: Union[str, bytes], read: Optional[Reader] = None) -> WorldSpec:
    """Parses and checks a vts.world/v1 file's text; `read` fetches the map picture of an image
    world by the name the file gives. WorldError naming the JSON path and the rule of the first
    rule broken, as ParseWorldSpec does."""
    raw = text.encode("utf-8") if isinstance(text, str) else bytes(text)
    if len(raw) > Limits.MAX_FILE_BYTES:
        raise _refuse("(file)", f"{len(raw)} bytes; at most {Limits.MAX_FILE_BYTES}")
    try:
        decoded = raw.decode("utf-8")
        if decoded.startswith("\ufeff"):
            decoded = decoded[1:]  # nlohmann skips a UTF-8 byte order mark
        root = json.loads(decoded, parse_float=_parse_float, parse_int=_parse_int,
                          parse_constant=_bad_constant)
    except (ValueError, RecursionError):
        raise _refuse("(file)", "is not valid JSON") from None
    if not isinstance(root, dict):
        raise _refuse("(file)", "expected a JSON object")
    _only_known_keys(root, "", _TOP_KEYS)
    fmt = _required(root, "", "format")
    if fmt != FORMAT:
        raise _refuse("format", f"{_quote(fmt)} is not \"{FORMAT}\"")
    name_json = _required(root, "", "name")
    name = name_json if isinstance(name_json, str) else ""
    if not _valid_name(name):
        raise _refuse("name", f"{_quote(name_json)} must be 1-64 of a-z, 0-9, _ and -, starting "
                              "with a letter")
    if is_reserved_world_name(name):
        raise _refuse("name", f"\"{name}\" is a built-in domain's name")
    description = ""
    if "description" in root:
        if not isinstance(root["description"], str):
            raise _refuse("description", "expected a string")
        description = root["description"]
    bounds = _rect(_required(root, "", "bounds"), "bounds")
    if bounds.width > Limits.MAX_SIDE or bounds.height > Limits.MAX_SIDE:
        raise _refuse("bounds", f"each side at most {_g(Limits.MAX_SIDE)} m")
    walls = _rect_list(root, "walls", 0, Limits.MAX_WALLS, bounds)
    start = _rect_list(root, "start", 1, Limits.MAX_START_RECTS, None)
    goals = _reward_regions(root, "goals", 1, Limits.MAX_GOALS, bounds, trap=False)
    traps = _reward_regions(root, "traps", 0, Limits.MAX_TRAPS, bounds, trap=True)
    step_reward = _number_in(_required(root, "", "step_reward"), "step_reward",
                             -Limits.MAX_REWARD, 0)
    discount = _number_in(_required(root, "", "discount"), "discount", 0, 1, True, True)
    max_steps = _integer_in(_required(root, "", "max_steps"), "max_steps", 1, Limits.MAX_STEPS)
    actions = _parse_actions(root, bounds)
    motion_noise = 0.0
    if "motion_noise" in root:
        motion_noise = _number_in(root["motion_noise"], "motion_noise", 0, _diagonal(bounds))
    sensor = _required(root, "", "sensor")
    if not isinstance(sensor, dict):
        raise _refuse("sensor", "expected an object")
    kind_json = _required(sensor, "sensor", "type")
    kind = kind_json if isinstance(kind_json, str) else _quote(kind_json)
    range_sensor, image_sensor = None, None
    if kind == "range":
        range_sensor, regions = _parse_range(sensor, bounds)
    elif kind == "image":
        image_sensor, regions = _parse_image(sensor, bounds, read)
    else:
        short = kind.encode("utf-8")[:32].decode("utf-8", errors="replace")
        raise _refuse("sensor.type", f"\"{short}\" is not one of range, image")

    for i, goal in enumerate(goals):
        if not _has_free_point(walls, goals, goal.rect, exclude_goals=False):
            raise _refuse(f"goals[{i}]", "lies entirely inside walls")
    start_free = False
    for r in start:
        clipped = Rect(max(r.x_min, bounds.x_min), max(r.y_min, bounds.y_min),
                       min(r.x_max, bounds.x_max), min(r.y_max, bounds.y_max))
        if clipped.x_max < clipped.x_min or clipped.y_max < clipped.y_min:
            continue
        start_free = start_free or _has_free_point(walls, goals, clipped, exclude_goals=True)
    if not start_free:
        raise _refuse("start", "no wall-free area (outside goals, inside the bounds)")
    return WorldSpec(name, description, bounds, walls, start, goals, traps, step_reward, discount,
                     max_steps, actions, motion_noise, kind, range_sensor, image_sensor, regions,
                     raw)


def folder_reader(folder: str, max_bytes: int) -> Reader:
    """Serves files from `folder` as world_spec.cc's FolderReader does: plain relative names
    inside it (no "..", not absolute), at most `max_bytes` long."""
    def read(name: str) -> bytes:
        relative = PurePosixPath(name)
        if ".." in relative.parts:
            raise ReadError(f"'{name[:64]}' must stay inside the world's folder")
        if relative.is_absolute():
            raise ReadError(f"'{name[:64]}' must be relative to the world file")
        path = os.path.join(folder, name) if folder else name
        if not os.path.isfile(path):
            raise ReadError(f"cannot read '{path}'")
        size = os.path.getsize(path)
        if size > max_bytes:
            raise ReadError(f"'{path}' has {size} bytes; at most {max_bytes}")
        try:
            with open(path, "rb") as f:
                return f.read()
        except OSError:
            raise ReadError(f"cannot read '{path}'") from None
    return read


def load_world_file(path: str) -> WorldSpec:
    """parse_world of the file at `path`, its map read relative to the file's folder; the
    refusal starts with `path` (as LoadWorldFile's)."""
    folder, name = os.path.split(path)
    try:
        text = folder_reader(folder, Limits.MAX_FILE_BYTES)(name)
    except ReadError as e:
        raise WorldError(str(e)) from None
    try:
        return parse_world(text, folder_reader(folder, Limits.MAX_MAP_BYTES))
    except WorldError as e:
        raise WorldError(f"{path}: {e}") from None


# ---------------------------------------------------------------------------------------------
# Geometry (world_geometry.cc), in double; numpy over the solids.

_INF = math.inf


class _Geometry:
    """The solid of a world: its walls and the four half-planes beyond the bounds, as rows
    [x_min, y_min, x_max, y_max] (the half-planes first, reaching to infinity)."""

    def __init__(self, spec: WorldSpec):
        b = spec.bounds
        outside = [[-_INF, -_INF, b.x_min, _INF], [b.x_max, -_INF, _INF, _INF],
                   [-_INF, -_INF, _INF, b.y_min], [-_INF, b.y_max, _INF, _INF]]
        self.solids = np.array(outside + [w.as_list() for w in spec.walls], dtype=np.float64)
        self.rows = [tuple(float(v) for v in r) for r in self.solids]

    def _touching(self, x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
        s = self.solids
        keep = (s[:, 0] <= x1) & (s[:, 2] >= x0) & (s[:, 1] <= y1) & (s[:, 3] >= y0)
        return s[keep]

    @staticmethod
    def _in_interior(solids: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
        """For each point, whether the four quadrants around it are each covered near it by a
        closed rectangle that holds it."""
        px, py = px[:, None], py[:, None]
        x0, y0, x1, y1 = solids[:, 0], solids[:, 1], solids[:, 2], solids[:, 3]
        holds = (px >= x0) & (px <= x1) & (py >= y0) & (py <= y1)
        left, right, down, up = x0 < px, x1 > px, y0 < py, y1 > py
        hl, hr = holds & left, holds & right
        return ((hl & down).any(axis=1) & (hl & up).any(axis=1) & (hr & down).any(axis=1)
                & (hr & up).any(axis=1))

    def is_free(self, x: float, y: float) -> bool:
        """Not in the interior (the same quadrant rule, one point, in plain Python)."""
        quadrants = 0
        for x0, y0, x1, y1 in self.rows:
            if x0 <= x <= x1 and y0 <= y <= y1:
                if x0 < x:
                    quadrants |= (1 if y0 < y else 0) | (2 if y1 > y else 0)
                if x1 > x:
                    quadrants |= (4 if y0 < y else 0) | (8 if y1 > y else 0)
                if quadrants == 15:
                    return False
        return True

    def first_blocked_time(self, x: float, y: float, dx: float, dy: float,
                           t_max: float) -> float:
        ex, ey = x + t_max * dx, y + t_max * dy
        solids = self._touching(min(x, ex), min(y, ey), max(x, ex), max(y, ey))
        times = [np.array([0.0, t_max])]
        for d, p, columns in ((dx, x, (0, 2)), (dy, y, (1, 3))):
            if d == 0.0:
                continue
            lines = solids[:, columns].ravel()
            lines = lines[np.isfinite(lines)]
            t = (lines - p) / d
            times.append(t[(t > 0.0) & (t < t_max)])
        ts = np.unique(np.concatenate(times))  # sorted; equal times make no piece
        if len(ts) < 2:
            return t_max
        mids = 0.5 * (ts[:-1] + ts[1:])
        blocked = self._in_interior(solids, x + mids * dx, y + mids * dy)
        hit = np.flatnonzero(blocked)
        return float(ts[hit[0]]) if len(hit) else t_max


def _f32(v: float) -> np.float32:
    return np.float32(v)


# ---------------------------------------------------------------------------------------------
# The world.

class Move(NamedTuple):
    """One move as the environment judges it (World::Apply)."""
    state: np.ndarray  # (2,) float32, the stored end state
    reward: float
    goal: bool  # ended inside a goal: the episode ends as a success
    ended: bool  # goal, or a terminal trap entered
    blocked: bool  # stopped short on a face
    trap_entries: int


@dataclasses.dataclass
class StepResult:
    """What World.step returns: the move, and whether the episode is over."""
    state: np.ndarray
    reward: float
    goal: bool
    ended: bool
    blocked: bool
    trap_entries: int
    steps: int  # steps taken in this episode, this one included
    done: bool  # ended, or max_steps reached

    @property
    def success(self) -> bool:
        return self.goal


class ImageNoise(NamedTuple):
    """An image observation's draws: per pixel whether it is replaced (pixels, pixels) bool, the
    replacing colours (pixels, pixels, 3) in 0..255 (read where replaced), and standard normals
    (pixels, pixels, 3) (read elsewhere)."""
    replace: np.ndarray
    colours: np.ndarray
    normals: np.ndarray


RngLike = Union[None, int, np.random.Generator]


class World:
    """A vts.world/v1 world: its true state, its rules and its sensor, in numpy.

    The state is float32 (x, y) as the C++ domain stores it. `reset`, `step` and `sense` draw
    the noise they need from the generator `reset` was given unless the draws are passed in."""

    def __init__(self, spec: WorldSpec, rng: RngLike = None):
        self.spec = spec
        self._geometry = _Geometry(spec)
        self._rng = np.random.default_rng(rng)
        b = spec.bounds
        box = [b.x_max, b.y_max, b.x_min, b.y_min]
        for r in spec.start:
            box = [min(box[0], max(r.x_min, b.x_min)), min(box[1], max(r.y_min, b.y_min)),
                   max(box[2], min(r.x_max, b.x_max)), max(box[3], min(r.y_max, b.y_max))]
        self._start_box = Rect(*box)
        self._start_grid: Optional[List[Tuple[np.float32, np.float32]]] = None
        if spec.sensor == "range":
            self._angles = [(math.cos(a), math.sin(a)) for a in spec.range.angles]
        self.state = np.array([np.nan, np.nan], dtype=np.float32)
        self.steps = 0
        self.done = True

    # -- loading ---------------------------------------------------------------------------

    @classmethod
    def load(cls, path: str, rng: RngLike = None) -> "World":
        """The world file at `path` (its map relative to it)."""
        return cls(load_world_file(path), rng)

    @classmethod
    def from_text(cls, text: Union[str, bytes], map_png: Optional[bytes] = None,
                  map_name: Optional[str] = None, rng: RngLike = None) -> "World":
        """A world file's text and, for an image world, its map picture's bytes (`map_name`,
        when given, must be the name the file uses), as a client gets them from the server."""
        def read(name: str) -> bytes:
            if map_png is None:
                raise ReadError(f"no map picture given for '{name[:64]}'")
            if map_name and name != map_name:
                raise ReadError(f"the map picture given is '{map_name[:64]}', not '{name[:64]}'")
            return bytes(map_png)
        return cls(parse_world(text, read), rng)

    @classmethod
    def from_get_world(cls, response: Any, rng: RngLike = None) -> "World":
        """A GetWorldResponse (world_json, map_name, map_png, digest); the digest is checked when
        the response has one."""
        world = cls.from_text(response.world_json, response.map_png or None,
                              response.map_name or None, rng)
        digest = getattr(response, "digest", "")
        if digest and digest != world.spec.digest():
            raise WorldError(f"the world's digest is {world.spec.digest()}, the server said "
                             f"{digest}")
        return world

    # -- what a client needs to know ---------------------------------------------------------

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def num_actions(self) -> int:
        return len(self.spec.actions)

    @property
    def observation_shape(self) -> Tuple[int, ...]:
        """(beams,) for a range sensor, (pixels, pixels, 3) for images."""
        if self.spec.sensor == "range":
            return (len(self.spec.range.angles),)
        return (self.spec.image.pixels, self.spec.image.pixels, 3)

    def action_vector(self, action: int) -> Tuple[float, float]:
        return self.spec.actions[action]

    # -- geometry ------------------------------------------------------------------------------

    def is_free_point(self, x: float, y: float) -> bool:
        """Inside the closed bounds and outside the solid (walls' union's interior)."""
        return self._geometry.is_free(float(x), float(y))

    def travel_fraction(self, x: float, y: float, dx: float, dy: float) -> float:
        """The part of the segment (x, y) -> (x + dx, y + dy) travelled before the first face."""
        if dx == 0.0 and dy == 0.0:
            return 1.0
        return self._geometry.first_blocked_time(float(x), float(y), float(dx), float(dy), 1.0)

    def ray_distance(self, x: float, y: float, angle: float, max_range: float) -> float:
        return self._geometry.first_blocked_time(float(x), float(y), math.cos(angle),
                                                 math.sin(angle), float(max_range))

    def store_state(self, x: float, y: float, start: State) -> np.ndarray:
        """The float32 state for the free double point (x, y) reached from `start`: the nearest
        float point, nudged an ulp at a time towards `start` while it lies in the solid."""
        fx, fy = _f32(start[0]), _f32(start[1])
        sx, sy = _f32(x), _f32(y)
        for _ in range(64):
            if self._geometry.is_free(float(sx), float(sy)):
                break
            sx, sy = np.nextafter(sx, fx), np.nextafter(sy, fy)
        if self._geometry.is_free(float(sx), float(sy)):
            return np.array([sx, sy], dtype=np.float32)
        return np.array([fx, fy], dtype=np.float32)

    def in_goal(self, x: float, y: float) -> bool:
        return any(g.rect.contains(x, y) for g in self.spec.goals)

    def is_start_point(self, x: float, y: float) -> bool:
        return (any(r.contains(x, y) for r in self.spec.start) and self.is_free_point(x, y)
                and not self.in_goal(x, y))

    # -- dynamics -------------------------------------------------------------------------------

    def move(self, state: State, action: int,
             noise: Tuple[float, float] = (0.0, 0.0)) -> Move:
        """World::Apply: the move of `action` plus the displacement noise (metres) from `state`;
        pure (the world's state does not change)."""
        if not 0 <= action < self.num_actions:
            raise ValueError(f"action {action} is not in 0..{self.num_actions - 1}")
        spec = self.spec
        fx, fy = _f32(state[0]), _f32(state[1])
        x, y = float(fx), float(fy)
        dx = spec.actions[action][0] + float(noise[0])
        dy = spec.actions[action][1] + float(noise[1])
        t = self.travel_fraction(x, y, dx, dy)
        end = self.store_state(x + t * dx, y + t * dy, (fx, fy))
        ex, ey = float(end[0]), float(end[1])
        reward = spec.step_reward
        goal = False
        for g in spec.goals:
            if g.rect.contains(ex, ey):
                reward += g.reward
                goal = True
                break
        entries, terminal = 0, False
        for trap in spec.traps:
            if not trap.rect.contains(x, y) and trap.rect.contains(ex, ey):
                reward += trap.reward
                entries += 1
                terminal = terminal or trap.terminal
        return Move(end, reward, goal, goal or terminal, t < 1.0, entries)

    def sample_start(self, rng: RngLike = None) -> np.ndarray:
        """A start state: uniform over the free part of the start areas outside goals (rejection
        in the start areas' bounding box, as SampleInitialStates; a grid point when 100000 draws
        miss)."""
        gen = self._rng if rng is None else np.random.default_rng(rng)
        box = self._start_box
        tries = 0
        while tries < 100000:
            n = min(1024, 100000 - tries)
            xs = (box.x_min + (box.x_max - box.x_min) * gen.random(n)).astype(np.float32)
            ys = (box.y_min + (box.y_max - box.y_min) * gen.random(n)).astype(np.float32)
            for x, y in zip(xs, ys):
                tries += 1
                if self.is_start_point(float(x), float(y)):
                    return np.array([x, y], dtype=np.float32)
        if self._start_grid is None:
            self._start_grid = []
            for j in range(101):
                for i in range(101):
                    x = _f32(box.x_min + box.width * i / 100)
                    y = _f32(box.y_min + box.height * j / 100)
                    if self.is_start_point(float(x), float(y)):
                        self._start_grid.append((x, y))
        if not self._start_grid:
            raise WorldError("start: no wall-free area (outside goals, inside the bounds)")
        return np.array(self._start_grid[gen.integers(len(self._start_grid))], dtype=np.float32)

    def reset(self, seed: RngLike = None, state: Optional[State] = None) -> np.ndarray:
        """Starts an episode: `seed` (an int or a numpy Generator) replaces the world's generator
        when given; the start state is drawn from the start areas unless `state` is given.
        Returns the state."""
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self.state = (np.array([_f32(state[0]), _f32(state[1])], dtype=np.float32)
                      if state is not None else self.sample_start())
        self.steps = 0
        self.done = False
        return self.state.copy()

    def step(self, action: int, noise: Optional[Tuple[float, float]] = None) -> StepResult:
        """Executes `action`. `noise`: the displacement noise (dx, dy) in metres; drawn as
        N(0, motion_noise^2), dx first, when not given."""
        if self.done:
            raise RuntimeError("the episode is over (or not started): reset first")
        if noise is None:
            sigma = self.spec.motion_noise
            noise = ((sigma * self._rng.standard_normal(), sigma * self._rng.standard_normal())
                     if sigma > 0 else (0.0, 0.0))
        m = self.move(self.state, action, noise)
        self.state = m.state.copy()
        self.steps += 1
        self.done = m.ended or self.steps >= self.spec.max_steps
        return StepResult(m.state, m.reward, m.goal, m.ended, m.blocked, m.trap_entries,
                          self.steps, self.done)

    # -- the sensor ---------------------------------------------------------------------------

    def _xy(self, state: Optional[State]) -> Tuple[float, float]:
        s = self.state if state is None else state
        return float(_f32(s[0])), float(_f32(s[1]))

    def noise_at(self, state: Optional[State] = None) -> float:
        """The sensor noise in force: sigma in metres (range) or the replacement probability."""
        x, y = self._xy(state)
        for region in self.spec.noise_regions:
            if region.rect.contains(x, y):
                return region.noise
        return self.spec.range.noise if self.spec.sensor == "range" else self.spec.image.noise

    def clean(self, state: Optional[State] = None) -> np.ndarray:
        """The noise-free observation: float32 readings, or the (pixels, pixels, 3) uint8 crop."""
        x, y = self._xy(state)
        spec = self.spec
        if spec.sensor == "range":
            r = spec.range.max_range
            return np.array([self._geometry.first_blocked_time(x, y, c, s, r)
                             for c, s in self._angles], dtype=np.float32)
        image, b = spec.image, spec.bounds
        n = image.pixels
        cell = image.view / n
        sx, sy = image.map_width / b.width, image.map_height / b.height
        k = np.arange(n, dtype=np.float64)
        py = y + 0.5 * image.view - (k + 0.5) * cell
        rows = np.floor((b.y_max - py) * sy)
        px = x - 0.5 * image.view + (k + 0.5) * cell
        columns = np.floor((px - b.x_min) * sx)
        row_ok = (rows >= 0) & (rows < image.map_height)
        column_ok = (columns >= 0) & (columns < image.map_width)
        out = np.zeros((n, n, 3), dtype=np.uint8)
        ri = np.where(row_ok, rows, 0).astype(np.int64)
        ci = np.where(column_ok, columns, 0).astype(np.int64)
        crop = image.map_rgb[ri[:, None], ci[None, :]]
        inside = row_ok[:, None] & column_ok[None, :]
        out[inside] = crop[inside]
        return out

    def sense(self, state: Optional[State] = None,
              noise: Union[None, Sequence[float], np.ndarray, ImageNoise] = None) -> np.ndarray:
        """An observation at `state` (default: the world's). Range: float32 (beams,), each the
        ray's distance plus sigma * z, `noise` the standard normals z per beam. Image: uint8
        (pixels, pixels, 3); `noise` an ImageNoise (or a (replace, colours, normals) tuple).
        Drawn from the world's generator when not given."""
        clean = self.clean(state)
        rho_or_sigma = self.noise_at(state)
        if self.spec.sensor == "range":
            z = (self._rng.standard_normal(clean.shape) if noise is None
                 else np.asarray(noise, dtype=np.float64))
            if z.shape != clean.shape:
                raise ValueError(f"range noise has shape {z.shape}, expected {clean.shape}")
            return (clean.astype(np.float64) + rho_or_sigma * z).astype(np.float32)
        n = self.spec.image.pixels
        if noise is None:
            replace = self._rng.random((n, n)) < rho_or_sigma
            colours = self._rng.integers(0, 256, (n, n, 3))
            normals = self._rng.standard_normal((n, n, 3))
        else:
            replace, colours, normals = (np.asarray(v) for v in noise)
            if replace.shape != (n, n) or colours.shape != (n, n, 3) or normals.shape != (n, n, 3):
                raise ValueError(f"image noise shapes {replace.shape}, {colours.shape}, "
                                 f"{normals.shape}; expected ({n}, {n}) and ({n}, {n}, 3) twice")
        v = clean.astype(np.float64) + self.spec.image.pixel_sigma * normals.astype(np.float64)
        whole = np.trunc(v)
        rounded = whole + np.where(np.abs(v - whole) >= 0.5, np.sign(v), 0.0)  # std::round
        kept = np.clip(rounded, 0.0, 255.0).astype(np.uint8)
        return np.where(replace.astype(bool)[:, :, None], colours.astype(np.uint8), kept)

    def observation(self, observation: np.ndarray, encoding: str = "png") -> Any:
        """An observation as the service takes it (planner_pb2.Observation): a vector of the
        readings, or the image (PNG-encoded, or raw)."""
        from vts_client.observations import image_observation, vector_observation
        if self.spec.sensor == "range":
            return vector_observation([float(v) for v in observation])
        return image_observation(np.ascontiguousarray(observation, dtype=np.uint8),
                                 encoding=encoding)
