"""Floor Positioning's world (true state, walls, sensor, rewards), simulated in Python exactly as
core/domain/floor_positioning.cc does: every arithmetic step is rounded to float32 as the C++ code
computes it, so a state, a reward and a wall distance here equal the C++ ones bit for bit (tested
against vts-world). Only the random draws (start state, sensor noise) differ from the C++ RNG.
"""
import random
import struct
from typing import List, Tuple


def f32(v: float) -> float:
    """v rounded to the nearest float32 (a single float32 +, -, * computed in double and rounded
    once equals the float32 operation)."""
    return struct.unpack("f", struct.pack("f", v))[0]


WIDTH, HEIGHT, MIDDLE = f32(2.0), f32(1.0), f32(0.5)
STEP, NOISE, RADIUS = f32(0.05), 0.01, f32(0.1)
SHORT_WALLS = [(f32(0.4), f32(0.0), f32(0.1)), (f32(0.4), f32(0.4), f32(0.5)),
               (f32(1.2), f32(0.5), f32(0.6)), (f32(1.2), f32(0.9), f32(1.0))]
# Actions 0..7: E, NE, N, NW, W, SW, S, SE; each moves 0.05 along both of its axes.
COMPASS = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]
ACTION_VECTORS = [(f32(STEP * dx), f32(STEP * dy)) for dx, dy in COMPASS]
GOALS = [(f32(2.0), f32(0.25), RADIUS), (f32(0.0), f32(0.75), RADIUS)]  # lower, upper floor
TRAPS = [(f32(0.0), f32(0.25), RADIUS), (f32(2.0), f32(0.75), RADIUS)]
MAX_STEPS = 200
EPSILON = f32(1e-6)


def in_disc(disc, x: float, y: float) -> bool:
    dx, dy = f32(x - disc[0]), f32(y - disc[1])
    return f32(f32(f32(dx * dx) + f32(dy * dy)) + EPSILON) < f32(disc[2] * disc[2])


def is_upper_floor(y: float) -> bool:
    return y >= MIDDLE


def collides(x: float, y: float, nx: float, ny: float) -> bool:
    if nx < 0.0 or nx > WIDTH or ny < 0.0 or ny > HEIGHT:
        return True
    if (y < MIDDLE) != (ny < MIDDLE):
        return True
    for wx, lo, hi in SHORT_WALLS:
        crosses = (x < wx) != (nx < wx)
        in_band = (lo < y < hi) or (lo < ny < hi)
        if crosses and in_band:
            return True
    return False


def wall_distances(x: float, y: float) -> List[float]:
    """Noise-free [left, down, right, up] distances to the nearest wall."""
    left, right = x, f32(WIDTH - x)
    for wx, lo, hi in SHORT_WALLS:
        if lo < y < hi:
            if wx <= x:
                left = min(left, f32(x - wx))
            if wx >= x:
                right = min(right, f32(wx - x))
    upper = is_upper_floor(y)
    down = f32(y - MIDDLE) if upper else y
    up = f32(HEIGHT - y) if upper else f32(MIDDLE - y)
    return [left, down, right, up]


def move(x: float, y: float, action: int, goals=GOALS, traps=TRAPS) -> Tuple[float, float, float,
                                                                               bool, bool]:
    """One environment step: (x', y', reward, reached_goal, blocked)."""
    ax, ay = ACTION_VECTORS[action]
    nx, ny = f32(x + ax), f32(y + ay)
    reward = sum(-100.0 for t in traps if not in_disc(t, x, y) and in_disc(t, nx, ny))
    if in_disc(goals[1 if is_upper_floor(y) else 0], nx, ny):
        return nx, ny, reward + 100.0, True, False
    if collides(x, y, nx, ny):
        return x, y, reward, False, True
    return nx, ny, reward, False, False


class FloorWorld:
    """A robot's world for Floor Positioning episodes: the true state stays here; the planner only
    ever sees `sense()`'s readings."""

    def __init__(self, seed: int):
        self.rng = random.Random(seed)
        self.x = f32(self.rng.uniform(0.8, 1.2))
        self.y = f32(self.rng.uniform(0.1, 0.4) + (0.5 if self.rng.random() < 0.5 else 0.0))
        self.steps = 0
        self.reached_goal = False

    def set_state(self, x: float, y: float):
        self.x, self.y = f32(x), f32(y)

    def sense(self) -> List[float]:
        """[left, down, right, up] with the sensor's N(0, 0.01^2) noise on each."""
        return [f32(d + f32(self.rng.gauss(0.0, NOISE))) for d in wall_distances(self.x, self.y)]

    def step(self, action: int) -> Tuple[float, bool]:
        """Moves by `action` (0..7); returns (reward, done)."""
        if not 0 <= action < len(COMPASS):
            raise ValueError(f"Floor Positioning action {action} is not in 0..7")
        self.x, self.y, reward, self.reached_goal, _ = move(self.x, self.y, action)
        self.steps += 1
        return reward, self.reached_goal or self.steps >= MAX_STEPS
