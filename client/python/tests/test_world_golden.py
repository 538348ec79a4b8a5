"""vts_client.World against the C++ World domain, on golden cases the C++ side writes with every
noise draw in them (tests/client/world_golden.cc):

- moves (World::Apply, and World::Step under a seeded Rng with its draws replayed): the stored
  end state bit for bit as float32, the reward to 1e-12, goal, ended, trap entries, blocked;
- sensor readings given the draws: range readings and image pixels exactly;
- the parser: the same refusal, word for word, for ~150 broken files, and the same verdict on
  good ones;
- map pictures: the same channels and bit depth as cv::imdecode, and the same RGB pixels, for PNGs
  of every colour type, bit depth, row filter and interlacing.

The worlds: tests/testing/test_worlds.h's two (written by world_golden), and those of
tests/client/worlds/ (VTS_WORLD_FILES): walls touching the bounds, seams, corners, overlapping
goals and traps, terminal traps, noise regions, off-origin bounds and a 13x7 map.
VTS_WORLD_GOLDEN_BIN names the world_golden binary (ctest sets both)."""
import base64
import copy
import json
import os
import shutil
import struct
import subprocess
import tempfile
import unittest
import zlib

import numpy as np

from vts_client.png import decode_png
from vts_client.world import World, WorldError, folder_reader, parse_world, Limits

GOLDEN_BIN = os.environ.get("VTS_WORLD_GOLDEN_BIN", "")
WORLD_FILES = os.environ.get("VTS_WORLD_FILES", "")
WORLDS = ["two_rooms", "painted", "edges", "painted_edges"]


def f32_bits(values) -> np.ndarray:
    return np.asarray(values, dtype=np.float32).view(np.uint32)


class Golden:
    """The C++ answers, written once per test run into a temporary folder."""
    dir = None

    @classmethod
    def get(cls, test: unittest.TestCase) -> str:
        if not GOLDEN_BIN or not os.path.exists(GOLDEN_BIN):
            test.fail(f"VTS_WORLD_GOLDEN_BIN must name the build's world_golden "
                      f"(got {GOLDEN_BIN!r})")
        if not WORLD_FILES or not os.path.isdir(WORLD_FILES):
            test.fail(f"VTS_WORLD_FILES must name tests/client/worlds (got {WORLD_FILES!r})")
        if cls.dir is None:
            cls.dir = tempfile.mkdtemp(prefix="vts-world-golden-")
            subprocess.run([GOLDEN_BIN, "test-worlds", cls.dir], check=True)
            for name in os.listdir(WORLD_FILES):
                shutil.copy(os.path.join(WORLD_FILES, name), cls.dir)
            for world in WORLDS:
                subprocess.run([GOLDEN_BIN, "cases", os.path.join(cls.dir, world + ".json"),
                                os.path.join(cls.dir, world + ".jsonl")], check=True)
        return cls.dir


class Mismatches:
    """Collects the first few differences so that one failure shows several cases."""

    def __init__(self, test: unittest.TestCase, world: str):
        self.test, self.world, self.found, self.checked = test, world, [], 0

    def check(self, ok: bool, what: str):
        self.checked += 1
        if not ok:
            self.found.append(what)

    def done(self):
        if self.found:
            self.test.fail(f"{self.world}: {len(self.found)} of {self.checked} checks differ "
                           f"from C++; first:\n  " + "\n  ".join(self.found[:8]))


class GoldenCases(unittest.TestCase):
    """Every golden case of every world, replayed in Python."""

    def replay(self, name: str):
        folder = Golden.get(self)
        world = World.load(os.path.join(folder, name + ".json"))
        spec = world.spec
        m = Mismatches(self, name)
        counts = {k: 0 for k in ("move", "step", "sense", "blocked", "nudged", "goal",
                                 "trap", "two_traps", "goal_and_trap", "terminal_trap",
                                 "black", "replaced", "clipped")}
        with open(os.path.join(folder, name + ".jsonl")) as f:
            header = json.loads(f.readline())
            m.check(header["actions"] == [list(a) for a in spec.actions],
                    f"actions {spec.actions} != {header['actions']}")
            m.check(header["max_steps"] == spec.max_steps, "max_steps")
            m.check(header["motion_noise"] == spec.motion_noise, "motion_noise")
            m.check(header["digest"] == spec.digest(),
                    f"digest {spec.digest()} != {header['digest']}")
            if spec.sensor == "range":
                m.check(header["angles"] == spec.range.angles,
                        f"angles {spec.range.angles} != {header['angles']}")
            else:
                rgb = base64.b64decode(header["map_rgb"])
                m.check((header["map_width"], header["map_height"]) ==
                        (spec.image.map_width, spec.image.map_height), "map size")
                m.check(rgb == spec.image.map_rgb.tobytes(), "the decoded map's pixels")
            for line in f:
                case = json.loads(line)
                if case["k"] == "move":
                    self.check_move(world, case, m, counts)
                else:
                    self.check_sense(world, case, m, counts)
        m.done()
        return counts

    def check_move(self, world, case, m, counts):
        got = world.move(case["s"], case["a"], case["n"])
        where = f"move from {case['s']} action {case['a']} noise {case['n']}"
        m.check(np.array_equal(f32_bits(got.state), f32_bits(case["e"])),
                f"{where}: end {got.state.tolist()} != {case['e']}")
        m.check(abs(got.reward - case["r"]) <= 1e-12,
                f"{where}: reward {got.reward} != {case['r']}")
        flags = (got.goal, got.ended, got.trap_entries, got.blocked)
        expected = (case["g"], case["end"], case["te"], case["b"])
        m.check(flags == expected, f"{where}: goal/ended/traps/blocked {flags} != {expected}")
        counts["step" if "seed" in case else "move"] += 1
        counts["blocked"] += case["b"]
        counts["nudged"] += case["nudged"]
        counts["goal"] += case["g"]
        counts["trap"] += case["te"] > 0
        counts["two_traps"] += case["te"] > 1
        counts["goal_and_trap"] += case["g"] and case["te"] > 0
        counts["terminal_trap"] += case["end"] and not case["g"]

    def check_sense(self, world, case, m, counts):
        where = f"sense at {case['s']}"
        counts["sense"] += 1
        if world.spec.sensor == "range":
            clean = world.clean(case["s"])
            m.check(np.array_equal(f32_bits(clean), f32_bits(case["clean"])),
                    f"{where}: clean {clean.tolist()} != {case['clean']}")
            got = world.sense(case["s"], case["z"])
            m.check(np.array_equal(f32_bits(got), f32_bits(case["o"])),
                    f"{where}: reading {got.tolist()} != {case['o']}")
            return
        n = world.spec.image.pixels
        clean = world.clean(case["s"])
        cpp_clean = np.frombuffer(base64.b64decode(case["clean"]), np.uint8).reshape(n, n, 3)
        m.check(np.array_equal(clean, cpp_clean), f"{where}: clean crop differs at "
                f"{np.argwhere(clean != cpp_clean)[:4].tolist()}")
        replace = np.array([c == "1" for c in case["replace"]]).reshape(n, n)
        colours = np.frombuffer(base64.b64decode(case["colours"]), np.uint8).reshape(n, n, 3)
        normals = np.array(case["z"], dtype=np.float64).reshape(n, n, 3)
        got = world.sense(case["s"], (replace, colours, normals))
        cpp = np.frombuffer(base64.b64decode(case["o"]), np.uint8).reshape(n, n, 3)
        m.check(np.array_equal(got, cpp),
                f"{where}: pixels differ at {np.argwhere(got != cpp)[:4].tolist()}")
        counts["black"] += bool((cpp_clean.sum(axis=2) == 0).any())
        counts["replaced"] += bool(replace.any())
        v = cpp_clean + world.spec.image.pixel_sigma * normals
        counts["clipped"] += bool((((v < -0.5) | (v > 255.5)) & ~replace[:, :, None]).any())

    def test_two_rooms(self):
        c = self.replay("two_rooms")
        for key in ("blocked", "nudged", "goal", "trap", "step"):
            self.assertGreater(c[key], 0, f"two_rooms has no {key} case: {c}")

    def test_painted(self):
        c = self.replay("painted")
        for key in ("blocked", "nudged", "goal", "terminal_trap", "black", "replaced", "clipped"):
            self.assertGreater(c[key], 0, f"painted has no {key} case: {c}")

    def test_edges(self):
        c = self.replay("edges")
        for key in ("blocked", "nudged", "goal", "trap", "two_traps", "goal_and_trap",
                    "terminal_trap", "step"):
            self.assertGreater(c[key], 0, f"edges has no {key} case: {c}")

    def test_painted_edges(self):
        c = self.replay("painted_edges")
        for key in ("blocked", "nudged", "goal", "goal_and_trap", "terminal_trap", "black",
                    "replaced", "clipped"):
            self.assertGreater(c[key], 0, f"painted_edges has no {key} case: {c}")

    def test_a_wrong_rule_is_caught(self):
        """The comparison can fail: a World whose walls' faces are moved by one ulp differs."""
        folder = Golden.get(self)
        world = World.load(os.path.join(folder, "two_rooms.json"))
        wall = world.spec.walls[0]
        world.spec.walls[0] = type(wall)(wall.x_min, wall.y_min, np.nextafter(wall.x_max, 2.0),
                                         wall.y_max)
        world._geometry = type(world._geometry)(world.spec)
        with open(os.path.join(folder, "two_rooms.jsonl")) as f:
            f.readline()
            cases = [json.loads(line) for line in f]
        differ = sum(not np.array_equal(f32_bits(world.move(c["s"], c["a"], c["n"]).state),
                                        f32_bits(c["e"])) for c in cases if c["k"] == "move")
        self.assertGreater(differ, 0)


# -- the parser ---------------------------------------------------------------------------------

def png_file(samples: np.ndarray, depth: int, colour: int, palette=None, trns=None,
             interlace: bool = False) -> bytes:
    """A PNG of `samples` ((h, w, s) ints) with every row filter in turn."""
    def paeth(a, b, c):
        p = a + b - c
        pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
        return a if pa <= pb and pa <= pc else (b if pb <= pc else c)

    def pack(rows: np.ndarray) -> list:
        h, w, s = rows.shape
        out = []
        for r in range(h):
            values = [int(v) for v in rows[r].reshape(-1)]
            if depth == 16:
                out.append(b"".join(struct.pack(">H", v) for v in values))
            elif depth == 8:
                out.append(bytes(values))
            else:
                per = 8 // depth
                values += [0] * (-len(values) % per)
                out.append(bytes(sum(v << (8 - depth * (k + 1)) for k, v in
                                     enumerate(values[i:i + per]))
                                 for i in range(0, len(values), per)))
        return out

    def filtered(rows: list, bpp: int, start: int) -> bytes:
        out, prev = b"", bytes(len(rows[0]))
        for r, row in enumerate(rows):
            kind = (start + r) % 5
            line = bytearray()
            for i, x in enumerate(row):
                a = row[i - bpp] if i >= bpp else 0
                b = prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                line.append((x - [0, a, b, (a + b) // 2, paeth(a, b, c)][kind]) % 256)
            out += bytes([kind]) + bytes(line)
            prev = row
        return out

    h, w, s = samples.shape
    bpp = max(1, s * depth // 8)
    if not interlace:
        raw = filtered(pack(samples), bpp, 0)
    else:
        raw = b""
        for k, (x0, y0, dx, dy) in enumerate([(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8),
                                              (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
                                              (0, 1, 1, 2)]):
            sub = samples[y0::dy, x0::dx]
            if sub.size:
                raw += filtered(pack(sub), bpp, k)

    def chunk(kind, payload):
        return (struct.pack(">I", len(payload)) + kind + payload
                + struct.pack(">I", zlib.crc32(kind + payload) & 0xFFFFFFFF))
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, colour, 0,
                                                               0, int(interlace)))
    if palette is not None:
        data += chunk(b"PLTE", bytes(np.asarray(palette, np.uint8).reshape(-1)))
    if trns is not None:
        data += chunk(b"tRNS", trns)
    return data + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def png_variants() -> dict:
    rng = np.random.default_rng(5)
    out = {}
    for w, h in ((11, 6), (1, 1), (9, 17)):
        for interlace in (False, True):
            tag = f"{w}x{h}{'i' if interlace else ''}"
            rgb8 = rng.integers(0, 256, (h, w, 3))
            out[f"rgb8_{tag}"] = png_file(rgb8, 8, 2, interlace=interlace)
            out[f"rgb16_{tag}"] = png_file(rng.integers(0, 65536, (h, w, 3)), 16, 2,
                                           interlace=interlace)
            out[f"rgba8_{tag}"] = png_file(rng.integers(0, 256, (h, w, 4)), 8, 6,
                                           interlace=interlace)
            out[f"ga8_{tag}"] = png_file(rng.integers(0, 256, (h, w, 2)), 8, 4,
                                         interlace=interlace)
            out[f"rgb8_trns_{tag}"] = png_file(rgb8, 8, 2, trns=b"\x00\x01\x00\x02\x00\x03",
                                               interlace=interlace)
            for depth in (1, 2, 4, 8, 16):
                out[f"grey{depth}_{tag}"] = png_file(rng.integers(0, 2 ** depth, (h, w, 1)),
                                                     depth, 0, interlace=interlace)
            for depth in (1, 2, 4, 8):
                colours = min(2 ** depth, 40)
                palette = rng.integers(0, 256, (colours, 3))
                index = rng.integers(0, colours, (h, w, 1))
                out[f"palette{depth}_{tag}"] = png_file(index, depth, 3, palette=palette,
                                                        interlace=interlace)
            out[f"palette_trns_{tag}"] = png_file(rng.integers(0, 4, (h, w, 1)), 8, 3,
                                                  palette=rng.integers(0, 256, (4, 3)),
                                                  trns=b"\x80", interlace=interlace)
    out["wide"] = png_file(np.zeros((1, Limits.MAX_MAP_SIDE + 1, 3), int), 8, 2)
    good = out["rgb8_11x6"]
    out["bad_crc"] = good[:30] + bytes([good[30] ^ 1]) + good[31:]
    out["truncated"] = good[:len(good) // 2]
    out["signature_only"] = b"\x89PNG\r\n\x1a\n"
    return out


def mutations(two_rooms: dict, painted: dict) -> list:
    """(label, text) of worlds that break one rule each, and some that break none."""
    out = []

    def edit(base, label, change):
        w = copy.deepcopy(base)
        change(w)
        out.append((label, json.dumps(w)))

    def put(base, path, value, label=None):
        def change(w):
            target = w
            for key in path[:-1]:
                target = target[key]
            if value is DELETE:
                del target[path[-1]]
            else:
                target[path[-1]] = value
        edit(base, label or f"{path}={value!r}"[:80], change)

    r, p = two_rooms, painted
    for text in ["", "{", "[1, 2]", "5", '"x"', '{"format": NaN}', '{"a": 1e400}',
                 '{"format": "vts.world/v1",}', "\ufeff" + json.dumps(r), json.dumps(r) + " ",
                 json.dumps(r) + " x"]:
        out.append((f"text {text[:20]!r}", text))
    out.append(("too long", json.dumps(dict(r, description="x" * Limits.MAX_FILE_BYTES))))
    for key, value in [("colour", 1), ("aaa", 1), ("zzz", [1, 2])]:
        put(r, [key], value)
    for path, values in [
            (["format"], [DELETE, "vts.world/v2", 1, None, ["vts.world/v1"]]),
            (["name"], [DELETE, "Two Rooms", 5, "floor", "lightdark", "", "9abc", "a" * 65,
                        "a" * 64, "a-b_c9", "x" * 50 + "é"]),
            (["description"], [5, "ok", ""]),
            (["bounds"], [DELETE, [0, 0, 2], [0, 0, "2", 1], [0, 0, -1, 1], [0, 1, 2, 0.5],
                          [0, 0, 1001, 1], [0, 0, 2, None], "box", [0, 0, 2, True],
                          [-500, 0, 500.5, 1], [0.1, 0.2, 2.123456789, 1.5e-3]]),
            (["walls"], [DELETE, "x", [[0.95, 0, 1.05]], [[1.2, 0, 1.1, 0.5]],
                         [[1.9, 0, 2.1, 0.5]], [[0, 0, 0.01, 0.01]] * 257, [], [[0, 0, 2, 1]],
                         [[0.95, 0.0, 1.05, 0.4], [-1, 0, 0.5, 0.5]]]),
            (["start"], [DELETE, [], [[3, 3, 4, 4]], [[0.96, 0.05, 1.04, 0.35]],
                         [[0.0, 0.8, 0.1, 1.0]], [[-1, -1, 0.5, 0.5]], [[0, 0, 1]],
                         [[0.95, 0.0, 1.05, 0.4], [0.0, 0.8, 0.1, 1.0]], [[1, 1, 2, 2]]]),
            (["goals"], [DELETE, [], [5], [{"rect": [0, 0.8, 0.1, 1]}],
                         [{"rect": [0, 0.8, 0.1, 1], "reward": 0}],
                         [{"rect": [0, 0.8, 0.1, 1], "reward": -5}],
                         [{"rect": [0, 0.8, 0.1, 1], "reward": 2e6}],
                         [{"rect": [0, 0.8, 0.1, 1], "reward": 1, "terminal": True}],
                         [{"rect": [0, 0.8, 0.1, 1.1], "reward": 1}],
                         [{"rect": [0.96, 0.1, 1.04, 0.3], "reward": 1}],
                         [{"rect": [0.95, 0.0, 1.05, 0.4], "reward": 1}],
                         [{"reward": 1}], [{"rect": "r", "reward": 1}],
                         [{"rect": [0, 0.8, 0.1, 1], "reward": "1"}],
                         [{"rect": [0.1, 0.1, 0.9, 0.9], "reward": 1}]]),
            (["traps"], [DELETE, [], "t", [{"rect": [1.9, 0.8, 2.0, 1.0], "reward": 1}],
                         [{"rect": [1.9, 0.8, 2.0, 1.0], "reward": -1, "terminal": "yes"}],
                         [{"rect": [1.9, 0.8, 2.0, 1.0], "reward": -1, "x": 1}],
                         [{"rect": [1.9, 0.8, 2.1, 1.0], "reward": -1}], [[1, 2]]]),
            (["step_reward"], [DELETE, 1, "x", 0, -1e6, -1e7, True]),
            (["discount"], [DELETE, 1, 0, 0.5, 1.5, -0.1, 0.9999999]),
            (["max_steps"], [DELETE, 0, 1.5, 20000, "10", 10000, 1, -3, 10.0]),
            (["actions"], [DELETE, "n", {"directions": 0, "step": 0.05}, {"directions": 8},
                           {"step": 0.1}, {"directions": 8, "step": 0},
                           {"directions": 8, "step": 5}, {"directions": 8.0, "step": 0.1},
                           {"directions": 33, "step": 0.1}, {"directions": 4, "step": 0.1, "x": 1},
                           {"directions": 3, "step": 2.2}, [], [[0, 0]], [[1]], [[0.1, "a"]],
                           [[3, 0]], [[0.1, 0]] * 33, [[0.1, 0], [0, 0]], [5], [[0.1, 0, 0]]]),
            (["motion_noise"], [DELETE, -1, 3, 0, "0.1", 2.2]),
            (["sensor"], [DELETE, "range", {}, {"type": "lidar"}, {"type": 5},
                          {"type": None}, {"type": "x" * 50}, [1]]),
            (["sensor", "beams"], [DELETE, 0, 2000, 1024, 1.5, "8"]),
            (["sensor", "max_range"], [DELETE, 0, 5000, 2000, -1, "1"]),
            (["sensor", "noise"], [DELETE, 0, 10, 1e-6, 5e-7]),
            (["sensor", "fov"], [1]),
            (["sensor", "noise_regions"], [DELETE, "x", [5], [{"rect": [0, 0, 1, 1]}],
                                           [{"noise": 0.1}],
                                           [{"rect": [0, 0, 1, 1], "noise": 0}],
                                           [{"rect": [0, 0, 1, 1], "noise": 3}],
                                           [{"rect": [1, 0, 0, 1], "noise": 0.1}],
                                           [{"rect": [0, 0, 1, 1], "noise": 0.1, "x": 2}],
                                           [{"rect": [-5, -5, 5, 5], "noise": 0.1}],
                                           [{"rect": [0, 0, 1, 1], "noise": 0.1}] * 65])]:
        for value in values:
            put(r, path, value)
    put(r, ["sensor", "angles"], [0, 1], "beams and angles")
    edit(r, "angles only", lambda w: (w["sensor"].pop("beams"),
                                      w["sensor"].update(angles=[0, 1.5, -2, 12.56])))
    edit(r, "angles empty", lambda w: (w["sensor"].pop("beams"), w["sensor"].update(angles=[])))
    edit(r, "angles too wide", lambda w: (w["sensor"].pop("beams"),
                                          w["sensor"].update(angles=[0, 100])))
    edit(r, "angles not numbers", lambda w: (w["sensor"].pop("beams"),
                                             w["sensor"].update(angles=[0, "a"])))
    edit(r, "angles not a list", lambda w: (w["sensor"].pop("beams"),
                                            w["sensor"].update(angles=3)))
    edit(r, "neither beams nor angles", lambda w: w["sensor"].pop("beams"))
    edit(r, "range sensor with a map", lambda w: w["sensor"].update(map="map.png"))
    for path, values in [
            (["sensor", "map"], [DELETE, "", 5, "nope.png", "../map.png", "/etc/hostname",
                                 "painted.json", "sub/../map.png", "corrupt.png", "big.png",
                                 "wide.png", "rgb16_11x6.png", "rgba8_11x6.png",
                                 "grey8_11x6.png", "palette4_9x17i.png", "rgb8_9x17i.png",
                                 "palette_trns_11x6.png", "rgb8_trns_11x6.png", "ga8_1x1.png",
                                 "bad_crc.png", "truncated.png", "signature_only.png"]),
            (["sensor", "view"], [DELETE, 0, -1, 4.5, 4.47, "1"]),
            (["sensor", "pixels"], [DELETE, 7, 65, 8, 64, 8.5]),
            (["sensor", "noise"], [DELETE, 1.5, -0.1, 0, 1]),
            (["sensor", "pixel_sigma"], [0.1, 0.5, 128, 129, "8"]),
            (["sensor", "fov"], [1]),
            (["sensor", "beams"], [8]),
            (["sensor", "noise_regions"], [[{"rect": [0, 0, 1, 1], "noise": 0}],
                                           [{"rect": [0, 0, 1, 1], "noise": 2}],
                                           [{"rect": [0, 0, 1, 1], "noise": 1}]])]:
        for value in values:
            put(p, path, value)
    out.append(("two_rooms as is", json.dumps(r)))
    out.append(("painted as is", json.dumps(p)))
    return out


DELETE = object()


class ParserMatchesCpp(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.mkdtemp(prefix="vts-world-parse-")
        self.addCleanup(shutil.rmtree, self.folder)
        golden = Golden.get(self)
        for name in ("map.png", "painted.json"):
            shutil.copy(os.path.join(golden, name), self.folder)
        self.pngs = png_variants()
        for name, data in self.pngs.items():
            with open(os.path.join(self.folder, name + ".png"), "wb") as f:
                f.write(data)
        with open(os.path.join(self.folder, "corrupt.png"), "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n" + b"garbage" * 10)
        with open(os.path.join(self.folder, "big.png"), "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n" + bytes(Limits.MAX_MAP_BYTES))

    def test_refusals_match_cpp_word_for_word(self):
        with open(os.path.join(Golden.get(self), "two_rooms.json")) as f:
            two_rooms = json.load(f)
        with open(os.path.join(Golden.get(self), "painted.json")) as f:
            painted = json.load(f)
        cases = mutations(two_rooms, painted)
        requests = os.path.join(self.folder, "requests.jsonl")
        with open(requests, "w") as f:
            for _, text in cases:
                f.write(json.dumps({"text": text}) + "\n")
        cpp = subprocess.run([GOLDEN_BIN, "parse", requests, self.folder], check=True,
                             stdout=subprocess.PIPE, text=True).stdout.splitlines()
        self.assertEqual(len(cpp), len(cases))
        read = folder_reader(self.folder, Limits.MAX_MAP_BYTES)
        differ, refused = [], 0
        for (label, text), line in zip(cases, cpp):
            expected = json.loads(line)["error"]
            try:
                parse_world(text, read)
                got = None
            except WorldError as e:
                got = str(e)
            refused += expected is not None
            if got != expected:
                differ.append(f"{label}:\n    C++:    {expected}\n    Python: {got}")
        self.assertFalse(differ, f"{len(differ)} of {len(cases)} verdicts differ:\n  "
                         + "\n  ".join(differ[:12]))
        self.assertGreater(refused, 150)
        self.assertGreater(len(cases) - refused, 10)

    def test_maps_decode_as_opencv_decodes_them(self):
        names = sorted(self.pngs)
        out = subprocess.run([GOLDEN_BIN, "decode"] + [os.path.join(self.folder, n + ".png")
                                                       for n in names],
                             check=True, stdout=subprocess.PIPE, text=True).stdout.splitlines()
        differ, compared = [], 0
        for name, line in zip(names, out):
            cpp = json.loads(line)
            try:
                image = decode_png(self.pngs[name])
                got = {"width": image.width, "height": image.height,
                       "channels": image.channels, "bits": image.bit_depth}
                if image.rgb() is not None:
                    got["rgb"] = base64.b64encode(image.rgb().tobytes()).decode()
            except ValueError:
                got = {"error": "does not decode"}
            compared += "rgb" in cpp
            if got != cpp:
                differ.append(f"{name}: C++ {str(cpp)[:100]}, Python {str(got)[:100]}")
        self.assertFalse(differ, "\n".join(differ))
        self.assertGreater(compared, 20)


if __name__ == "__main__":
    unittest.main()
