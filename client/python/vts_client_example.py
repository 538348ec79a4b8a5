#!/usr/bin/python3
"""Runs Floor Positioning episodes against a vts-server from Python.

The environment (true state, walls, sensor, rewards) is simulated here, as a robot's world would be;
the server only ever sees observations and returns actions. Uses Debian's python3-grpcio with the
stubs that the build generates into build/python (pass --stubs or set VTS_PYTHON_STUBS).

  /usr/bin/python3 client/python/vts_client_example.py --server 127.0.0.1:50051 --stubs build/python
"""
import argparse
import math
import os
import random
import sys

# Floor Positioning (docs/method.md §2; core/domain/floor_positioning.cc).
WIDTH, HEIGHT, MIDDLE, STEP, NOISE = 2.0, 1.0, 0.5, 0.05, 0.01
SHORT_WALLS = [(0.4, 0.0, 0.1), (0.4, 0.4, 0.5), (1.2, 0.5, 0.6), (1.2, 0.9, 1.0)]
COMPASS = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]
GOALS = [(2.0, 0.25, 0.1), (0.0, 0.75, 0.1)]  # lower floor, upper floor
TRAPS = [(0.0, 0.25, 0.1), (2.0, 0.75, 0.1)]
MAX_STEPS = 200


def in_disc(disc, x, y):
    dx, dy = x - disc[0], y - disc[1]
    return dx * dx + dy * dy + 1e-6 < disc[2] * disc[2]


def collides(x, y, nx, ny):
    if nx < 0 or nx > WIDTH or ny < 0 or ny > HEIGHT:
        return True
    if (y < MIDDLE) != (ny < MIDDLE):
        return True
    for wx, lo, hi in SHORT_WALLS:
        crosses = (x < wx) != (nx < wx)
        in_band = (lo < y < hi) or (lo < ny < hi)
        if crosses and in_band:
            return True
    return False


class FloorEnv:
    def __init__(self, seed):
        self.rng = random.Random(seed)
        self.x = self.rng.uniform(0.8, 1.2)
        self.y = self.rng.uniform(0.1, 0.4) + (0.5 if self.rng.random() < 0.5 else 0.0)
        self.steps = 0

    def goal(self):
        return GOALS[1 if self.y >= MIDDLE else 0]

    def sense(self):
        left, right = self.x, WIDTH - self.x
        for wx, lo, hi in SHORT_WALLS:
            if lo < self.y < hi:
                if wx <= self.x:
                    left = min(left, self.x - wx)
                if wx >= self.x:
                    right = min(right, wx - self.x)
        upper = self.y >= MIDDLE
        down = self.y - MIDDLE if upper else self.y
        up = HEIGHT - self.y if upper else MIDDLE - self.y
        return [d + self.rng.gauss(0.0, NOISE) for d in (left, down, right, up)]

    def step(self, action):
        """Returns (reward, reached_goal, done)."""
        dx, dy = COMPASS[action]
        nx, ny = self.x + STEP * dx, self.y + STEP * dy
        reward = sum(-100.0 for t in TRAPS if not in_disc(t, self.x, self.y) and in_disc(t, nx, ny))
        reached = in_disc(self.goal(), nx, ny)
        if reached:
            reward += 100.0
            self.x, self.y = nx, ny
        elif not collides(self.x, self.y, nx, ny):
            self.x, self.y = nx, ny
        self.steps += 1
        return reward, reached, reached or self.steps >= MAX_STEPS


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="127.0.0.1:50051")
    parser.add_argument("--model", default="floor/oracle")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--episodes", type=int, default=1)
    parser.add_argument("--queries", type=int, default=100)
    parser.add_argument("--stubs", default=os.environ.get("VTS_PYTHON_STUBS", "build/python"))
    parser.add_argument("--require_goal", action="store_true", help="exit 1 unless every episode succeeds")
    args = parser.parse_args()

    sys.path.insert(0, args.stubs)
    import grpc
    from vts.v1 import planner_pb2, planner_pb2_grpc

    channel = grpc.insecure_channel(args.server)
    grpc.channel_ready_future(channel).result(timeout=10)
    stub = planner_pb2_grpc.PlannerServiceStub(channel)
    models = [m.name for m in stub.ListModels(planner_pb2.ListModelsRequest(), timeout=10).models]
    print("models:", ", ".join(models))

    failures = 0
    for episode in range(args.episodes):
        env = FloorEnv(args.seed * 1000 + episode)
        reset = stub.Reset(planner_pb2.ResetRequest(
            model=args.model, seed=args.seed + episode,
            settings=planner_pb2.PlannerSettings(queries=args.queries)), timeout=10)
        session, num_actions = reset.session_id, reset.num_actions
        observation, executed, total, reached, done = env.sense(), None, 0.0, False, False
        while not done:
            request = planner_pb2.ObserveAndPlanRequest(
                session_id=session,
                observation=planner_pb2.Observation(vector=planner_pb2.FloatVector(values=observation)))
            if executed is not None:
                request.executed_action = executed
            response = stub.ObserveAndPlan(request, timeout=10)
            action = response.plan.action
            if not 0 <= action < num_actions:
                print(f"episode {episode}: server returned invalid action {action}")
                return 1
            reward, reached, done = env.step(action)
            total += reward
            executed, observation = action, env.sense()
        belief = stub.GetBelief(planner_pb2.GetBeliefRequest(session_id=session), timeout=10)
        stub.CloseSession(planner_pb2.CloseSessionRequest(session_id=session), timeout=10)
        end = "reached the goal" if reached else "did not reach the goal"
        print(f"episode {episode}: {end} in {env.steps} steps, reward {total:.0f}, "
              f"final position ({env.x:.2f}, {env.y:.2f}), {belief.num_particles} particles")
        failures += 0 if reached else 1
    return 1 if (args.require_goal and failures) else 0


if __name__ == "__main__":
    sys.exit(main())
