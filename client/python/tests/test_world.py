"""vts_client.World on its own: loading (a path, or text and map bytes as GetWorld gives them),
episodes (reset, step, max_steps, the end), the draws it makes when none are given, the sensor's
rounding rule, and the proto observation it builds. The rules themselves are checked against the
C++ domain in test_world_golden.py."""
import concurrent.futures
import contextlib
import importlib.util
import io
import json
import os
import tempfile
import unittest

import grpc
import numpy as np
from vts.v1 import planner_pb2, planner_pb2_grpc

from vts_client import PlannerClient, World, WorldError, encode_png
from vts_client.world import ImageNoise, world_digest

TWO_ROOMS = {
    "format": "vts.world/v1", "name": "two_rooms", "bounds": [0, 0, 2, 1],
    "walls": [[0.95, 0.0, 1.05, 0.4], [0.95, 0.6, 1.05, 1.0]],
    "start": [[0.1, 0.1, 0.9, 0.9], [1.1, 0.1, 1.9, 0.9]],
    "goals": [{"rect": [0.0, 0.8, 0.1, 1.0], "reward": 100}],
    "traps": [{"rect": [1.9, 0.8, 2.0, 1.0], "reward": -100}],
    "step_reward": -1, "discount": 0.95, "max_steps": 100,
    "actions": {"directions": 8, "step": 0.05}, "motion_noise": 0.005,
    "sensor": {"type": "range", "beams": 8, "max_range": 1.0, "noise": 0.02,
               "noise_regions": [{"rect": [0.4, 0.0, 0.6, 1.0], "noise": 0.002}]}}


def map_png() -> bytes:
    rgb = np.zeros((20, 40, 3), np.uint8)
    rgb[:, :20] = (255, 0, 0)
    rgb[:, 20:] = (0, 0, 255)
    rgb[2:8, 2:8] = (0, 255, 0)
    return encode_png(rgb.tobytes(), 20, 40)


PAINTED = dict(TWO_ROOMS, name="painted", walls=[[0.9, 0.3, 1.1, 0.7]],
               start=[[0.2, 0.2, 1.8, 0.8]], max_steps=5,
               traps=[{"rect": [0.0, 0.0, 0.1, 0.1], "reward": -10, "terminal": True}],
               sensor={"type": "image", "map": "map.png", "view": 0.4, "pixels": 8,
                       "noise": 0.05})


class Loading(unittest.TestCase):
    def test_from_text_and_from_a_file_agree(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "painted.json")
            with open(path, "w") as f:
                json.dump(PAINTED, f)
            with open(os.path.join(d, "map.png"), "wb") as f:
                f.write(map_png())
            a = World.load(path)
        b = World.from_text(json.dumps(PAINTED), map_png(), "map.png")
        self.assertEqual(a.spec.digest(), b.spec.digest())
        self.assertTrue(np.array_equal(a.spec.image.map_rgb, b.spec.image.map_rgb))
        self.assertEqual(a.observation_shape, (8, 8, 3))
        self.assertEqual(tuple(a.spec.image.map_rgb[0, 0]), (255, 0, 0))

    def test_refusals_name_the_path(self):
        with self.assertRaisesRegex(WorldError, r"^walls\[0\]: x_max 0\.2 is below x_min 0\.5$"):
            World.from_text(json.dumps(dict(TWO_ROOMS, walls=[[0.5, 0, 0.2, 1]])))
        with self.assertRaisesRegex(WorldError, r'^sensor\.type: "lidar" is not one of range, '
                                                r'image$'):
            World.from_text(json.dumps(dict(TWO_ROOMS, sensor={"type": "lidar"})))
        with self.assertRaisesRegex(WorldError, r"^sensor\.map: no map picture given"):
            World.from_text(json.dumps(PAINTED))
        with self.assertRaisesRegex(WorldError, r"^sensor\.map: the map picture given is"):
            World.from_text(json.dumps(PAINTED), map_png(), "other.png")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "w.json")
            with open(path, "w") as f:
                json.dump(dict(TWO_ROOMS, discount=1), f)
            with self.assertRaisesRegex(WorldError, "^" + path + r": discount: 1 is outside "
                                                                 r"\(0, 1\)$"):
                World.load(path)
            with self.assertRaisesRegex(WorldError, r"^cannot read '"):
                World.load(os.path.join(d, "missing.json"))

    def test_get_world_response_digest_is_checked(self):
        class Response:
            world_json = json.dumps(PAINTED)
            map_name = "map.png"
            map_png = map_png()
            digest = ""
        world = World.from_get_world(Response)
        self.assertEqual(world.spec.digest(),
                         world_digest(Response.world_json.encode(), Response.map_png))
        Response.digest = world.spec.digest()
        World.from_get_world(Response)
        Response.digest = "0" * 16
        with self.assertRaisesRegex(WorldError, "digest"):
            World.from_get_world(Response)

    def test_digest_is_fnv1a_64(self):
        self.assertEqual(world_digest(b""), "cbf29ce484222325")
        self.assertEqual(world_digest(b"a"), "af63dc4c8601ec8c")


class Episodes(unittest.TestCase):
    def setUp(self):
        self.world = World.from_text(json.dumps(TWO_ROOMS))

    def test_start_states_are_free_start_points_and_seeded(self):
        starts = [self.world.reset(seed) for seed in range(200)]
        for s in starts:
            self.assertEqual(s.dtype, np.float32)
            self.assertTrue(self.world.is_start_point(float(s[0]), float(s[1])), s)
        self.assertTrue(any(s[0] < 0.95 for s in starts) and any(s[0] > 1.05 for s in starts))
        self.assertTrue(np.array_equal(self.world.reset(7), World.from_text(
            json.dumps(TWO_ROOMS)).reset(np.random.default_rng(7))))

    def test_an_episode_reaches_the_goal_and_ends(self):
        self.world.reset(state=(0.2, 0.85))
        west = 4
        result = None
        while not self.world.done:
            result = self.world.step(west, noise=(0.0, 0.0))
        self.assertTrue(result.goal and result.success and result.ended and result.done)
        self.assertEqual(result.reward, -1 + 100)
        self.assertEqual(result.steps, 3)
        with self.assertRaisesRegex(RuntimeError, "reset"):
            self.world.step(west)

    def test_max_steps_end_the_episode_not_as_a_success(self):
        self.world.reset(state=(0.5, 0.5))
        results = [self.world.step(0 if k % 2 else 4) for k in range(100)]
        self.assertTrue(results[-1].done)
        self.assertFalse(any(r.done for r in results[:-1]))
        self.assertFalse(results[-1].goal or results[-1].ended)

    def test_blocked_on_the_wall_face_and_nudged_out_of_it(self):
        # From the east at x = 1.075 a step west stops on the wall's face x = 1.05, which float32
        # rounds into the wall: the stored state is the next float east of it.
        self.world.reset(state=(1.075, 0.2))
        result = self.world.step(4, noise=(0.0, 0.0))
        self.assertTrue(result.blocked)
        self.assertGreater(float(result.state[0]), 1.05)
        self.assertEqual(result.state[0], np.nextafter(np.float32(1.05), np.float32(2)))
        self.assertTrue(self.world.is_free_point(*result.state))

    def test_drawn_noise_is_the_motion_noise(self):
        self.world.reset(1, state=(0.5, 0.5))
        moves = []
        for _ in range(400):
            self.world.reset(state=(0.5, 0.5))
            moves.append(self.world.step(0).state - np.float32([0.55, 0.5]))
        spread = np.std(np.array(moves), axis=0)
        self.assertTrue(np.all(np.abs(spread - 0.005) < 0.001), spread)

    def test_range_readings_and_their_noise(self):
        clean = self.world.clean((0.5, 0.2))
        self.assertEqual(clean.dtype, np.float32)
        self.assertAlmostEqual(float(clean[0]), 0.45, places=6)  # east to the wall at 0.95
        self.assertAlmostEqual(float(clean[2]), 0.8, places=6)  # north to the bound
        self.assertEqual(float(self.world.clean((0.5, 0.5))[0]), 1.0)  # the door: max_range
        z = np.arange(8, dtype=np.float64)
        reading = self.world.sense((0.5, 0.2), z)  # inside the lit strip: sigma 0.002
        self.assertTrue(np.array_equal(reading, (clean.astype(np.float64) + 0.002 * z)
                                       .astype(np.float32)))
        drawn = np.array([self.world.sense((0.2, 0.5)) for _ in range(300)])
        self.assertAlmostEqual(float(np.std(drawn[:, 0] - self.world.clean((0.2, 0.5))[0])),
                               0.02, delta=0.004)
        with self.assertRaisesRegex(ValueError, "shape"):
            self.world.sense((0.5, 0.5), [0.0] * 3)

    def test_observation_message(self):
        o = self.world.observation(self.world.sense((0.5, 0.5)))
        self.assertEqual(len(o.vector.values), 8)


class ImageSensor(unittest.TestCase):
    def setUp(self):
        self.world = World.from_text(json.dumps(PAINTED), map_png(), "map.png", rng=3)

    def test_crop_overhanging_the_map_is_black(self):
        crop = self.world.clean((0.05, 0.5))
        self.assertEqual(crop.shape, (8, 8, 3))
        self.assertTrue(np.all(crop[:, :3] == 0))  # west of the map
        self.assertTrue(np.all(crop[4:, 3:] == (255, 0, 0)))
        self.assertTrue(np.all(crop[:2, 5:] == (0, 255, 0)))

    def test_rounding_is_half_away_from_zero_and_clipped(self):
        clean = self.world.clean((0.5, 0.5))
        self.assertEqual((tuple(clean[0, 0]), tuple(clean[7, 7])), ((0, 255, 0), (255, 0, 0)))
        normals = np.zeros((8, 8, 3))
        normals[0, 0] = (0.5 / 8, -0.5 / 8, 2.5 / 8)  # c + 8 z = 0.5, 254.5, 2.5: std::round
        normals[7, 7] = (-1.0, 100.0, -100.0)
        replace = np.zeros((8, 8), bool)
        replace[1, 1] = True
        colours = np.full((8, 8, 3), 7)
        got = self.world.sense((0.5, 0.5), ImageNoise(replace, colours, normals))
        self.assertEqual(got.dtype, np.uint8)
        self.assertEqual(tuple(got[0, 0]), (1, 255, 3))  # half-even would give 0, 254, 2
        self.assertEqual(tuple(got[7, 7]), (247, 255, 0))
        self.assertEqual(tuple(got[1, 1]), (7, 7, 7))
        self.assertEqual(tuple(got[2, 2]), tuple(clean[2, 2]))

    def test_terminal_trap_and_image_message(self):
        self.world.reset(state=(0.15, 0.15))
        result = self.world.step(5, noise=(-0.03, -0.03))  # south-west into the terminal trap
        self.assertTrue(result.ended and result.done and not result.goal)
        self.assertEqual(result.trap_entries, 1)
        self.assertEqual(result.reward, -1 - 10)
        o = self.world.observation(self.world.sense(), encoding="raw")
        self.assertEqual((o.image.height, o.image.width, len(o.image.data)), (8, 8, 192))


EXAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples",
                       "own_world.py")


@unittest.skipUnless(hasattr(planner_pb2, "GetWorldRequest"), "planner.proto has no GetWorld yet")
class GetWorldExample(unittest.TestCase):
    """examples/own_world.py's RPC part against a stand-in server that answers GetWorld and
    ListModels as proto/vts/v1/planner.proto says (the real one is tested by the service
    tests)."""

    def setUp(self):
        if not os.path.exists(EXAMPLE):
            self.skipTest(f"{EXAMPLE} is not beside the tests")
        spec = importlib.util.spec_from_file_location("own_world", EXAMPLE)
        self.example = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(self.example)
        text, png = json.dumps(PAINTED), map_png()
        digest = world_digest(text.encode(), png)
        self.digest = digest

        class Servicer(planner_pb2_grpc.PlannerServiceServicer):
            def GetWorld(self, request, context):
                if request.model != "painted/v1":
                    context.abort(grpc.StatusCode.INVALID_ARGUMENT, "no such model")
                return planner_pb2.GetWorldResponse(model="painted/v1", world_json=text,
                                                    map_name="map.png", map_png=png,
                                                    digest=digest)

            def ListModels(self, request, context):
                return planner_pb2.ListModelsResponse(models=[planner_pb2.ModelInfo(
                    name="painted/v1", num_actions=8, image_height=8, image_width=8,
                    image_channels=3, world_digest=digest)])

        self.server = grpc.server(concurrent.futures.ThreadPoolExecutor(max_workers=2))
        planner_pb2_grpc.add_PlannerServiceServicer_to_server(Servicer(), self.server)
        port = self.server.add_insecure_port("127.0.0.1:0")
        self.server.start()
        self.addCleanup(self.server.stop, None)
        self.client = PlannerClient(f"127.0.0.1:{port}")
        self.addCleanup(self.client.close)

    def test_fetches_and_checks_the_served_world(self):
        world = self.example.fetch_world(self.client, "painted/v1")
        self.assertEqual((world.name, world.spec.digest()), ("painted", self.digest))
        self.assertEqual(tuple(world.spec.image.map_rgb[0, 0]), (255, 0, 0))
        with contextlib.redirect_stdout(io.StringIO()) as out:
            self.example.check_model(self.client, "painted/v1", world)
        self.assertIn("world 'painted'", out.getvalue())
        other = World.from_text(json.dumps(dict(PAINTED, step_reward=-2)), map_png(), "map.png")
        with self.assertRaisesRegex(SystemExit, "plans in world"):
            self.example.check_model(self.client, "painted/v1", other)
        with self.assertRaises(grpc.RpcError):
            self.example.fetch_world(self.client, "nope/v1")


if __name__ == "__main__":
    unittest.main()
