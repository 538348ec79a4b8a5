"""FloorWorld (pure Python) against the C++ Floor Positioning world run by vts-world: the same
start state and actions give bit-identical states, rewards, goal flags and wall distances."""
import random
import unittest

from vts_client import WorldProcess, floor
from vts_client.floor import FloorWorld, f32, wall_distances

from tests import servers


class FloorWorldMatchesCpp(unittest.TestCase):
    def setUp(self):
        servers.require_binaries(self)
        self.world = WorldProcess(servers.WORLD_BIN, "floor")
        self.addCleanup(self.world.close)

    def check_episode(self, seed, rng):
        cpp = self.world.reset(seed)
        py = FloorWorld(0)
        py.set_state(*cpp["state"])
        self.assertEqual(wall_distances(py.x, py.y), cpp["clean"])
        for _ in range(floor.MAX_STEPS):
            # Mostly one direction at a time, so that walls, traps and goals are actually hit.
            action = rng.choice([rng.randrange(8), rng.randrange(8), 0, 4])
            reward, done = py.step(action)
            cpp = self.world.step(action)
            where = f"seed {seed}, step {cpp['step']}, action {action}"
            self.assertEqual([py.x, py.y], cpp["state"], where)
            self.assertEqual(reward, cpp["reward"], where)
            self.assertEqual(py.reached_goal, cpp["reached_goal"], where)
            self.assertEqual(done, cpp["done"], where)
            self.assertEqual(wall_distances(py.x, py.y), cpp["clean"], where)
            if done:
                return py.reached_goal
        self.fail(f"seed {seed}: no end after {floor.MAX_STEPS} steps")

    def test_random_walks_match(self):
        rng = random.Random(7)
        outcomes = [self.check_episode(seed, rng) for seed in range(1, 41)]
        self.assertIn(True, outcomes, "no walk reached a goal; the goal rule went untested")

    def test_walls_traps_and_boundaries_match(self):
        # On walls, band edges, the middle wall, trap and goal rims, the box's sides.
        xs = [0.0, 0.05, 0.35, 0.4, 0.45, 1.15, 1.2, 1.25, 1.9, 1.95, 2.0]
        ys = [0.0, 0.05, 0.1, 0.15, 0.25, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.75, 0.9, 0.95, 1.0]
        self.world.reset(1)
        for x in xs:
            for y in ys:
                for action in range(8):
                    cpp = self.world.set_state([x, y])
                    self.assertEqual(wall_distances(f32(x), f32(y)), cpp["clean"], (x, y))
                    nx, ny, reward, goal, _ = floor.move(f32(x), f32(y), action)
                    cpp = self.world.step(action)
                    where = f"({x}, {y}) action {action}"
                    self.assertEqual([nx, ny], cpp["state"], where)
                    self.assertEqual(reward, cpp["reward"], where)
                    self.assertEqual(goal, cpp["reached_goal"], where)


if __name__ == "__main__":
    unittest.main()
