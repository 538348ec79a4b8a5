"""Floor Positioning's world (true state, walls, sensor, rewards), simulated in Python exactly as
core/domain/floor_positioning.cc does: the state is stored as float32, and every move, wall and
disc test is computed in double from it (as the C++ code and the reference environment do), so a
state, a reward and a wall distance here equal the C++ ones bit for bit (tested against
vts-world). Only the random draws (start state, sensor noise) differ from the C++ RNG.
"""
import random
import struct
from typing import List, Tuple


def f32(v: float) -> float:
    """v rounded to the nearest float32 (how the C++ world stores a state)."""
    return struct.unpack("f", struct.pack("f", v))[0]


WIDTH, HEIGHT, MIDDLE = 2.0, 1.0, 0.5
STEP, NOISE, RADIUS = 0.05, 0.01, 0.1
# Vertical segments (x, y_lo, y_hi): they block and are seen only strictly inside their band.
SHORT_WALLS = [(0.4, 0.0, 0.1), (0.4, 0.4, 0.5), (1.2, 0.5, 0.6), (1.2, 0.9, 1.0)]
# Actions 0..7: E, NE, N, NW, W, SW, S, SE; each moves 0.05 along both of its axes.
COMPASS = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]
ACTION_VECTORS = [(f32(STEP * dx), f32(STEP * dy)) for dx, dy in COMPASS]
GOALS = [(2.0, 0.25, RADIUS), (0.0, 0.75, RADIUS)]  # lower, upper floor
TRAPS = [(0.0, 0.25, RADIUS), (2.0, 0.75, RADIUS)]
MAX_STEPS = 200


def in_disc(disc, x: float, y: float) -> bool:
    """The reference's rule: squared distance + 1e-6 below radius squared."""
    dx, dy = x - disc[0], y - disc[1]
    return dx * dx + dy * dy + 1e-6 < disc[2] * disc[2]


def is_upper_floor(y: float) -> bool:
    return y >= MIDDLE


def crosses(start: float, end: float, wall: float) -> bool:
    """From on or before the wall to strictly beyond it, either way."""
    return (start <= wall < end) or (start >= wall > end)


def collides(x: float, y: float, nx: float, ny: float) -> bool:
    if nx < 0.0 or nx > WIDTH or ny < 0.0 or ny > HEIGHT:
        return True
    if crosses(y, ny, MIDDLE):
        return True
    for wx, lo, hi in SHORT_WALLS:
        if crosses(x, nx, wx) and ((lo < y < hi) or (lo < ny < hi)):
            return True
    return False


def wall_distances(x: float, y: float) -> List[float]:
    """Noise-free [left, down, right, up] distances to the nearest wall."""
    left, right = x, WIDTH - x
    for wx, lo, hi in SHORT_WALLS:
        if lo < y < hi:
            if wx < x:
                left = min(left, x - wx)
            if x < wx:
                right = min(right, wx - x)
    # The middle wall spans the open interval between the side walls.
    under_middle_wall = 0.0 < x < WIDTH
    down = y - MIDDLE if under_middle_wall and y > MIDDLE else y
    up = MIDDLE - y if under_middle_wall and y < MIDDLE else HEIGHT - y
    return [f32(left), f32(down), f32(right), f32(up)]


def move(x: float, y: float, action: int, goals=GOALS, traps=TRAPS) -> Tuple[float, float, float,
                                                                               bool, bool]:
    """One environment step: (x', y', reward, reached_goal, blocked)."""
    dx, dy = COMPASS[action]
    nx, ny = x + STEP * dx, y + STEP * dy
    reward = sum(-100.0 for t in traps if not in_disc(t, x, y) and in_disc(t, nx, ny))
    if in_disc(goals[1 if is_upper_floor(y) else 0], nx, ny):
        return f32(nx), f32(ny), reward + 100.0, True, False
    if collides(x, y, nx, ny):
        return x, y, reward, False, True
    return f32(nx), f32(ny), reward, False, False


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
