#!/usr/bin/python3
"""Episodes in your own vts.world/v1 world, planned by a vts-server, simulated here in Python.

The world (walls, goals, traps, sensor) is fetched from the server with GetWorld, so that this
process simulates exactly the world the model plans in (or read from --world FILE, which needs no
GetWorld). vts_client.World plays the robot: each step it senses, the server plans from the
observation alone, and the world executes the action.

  python3 examples/own_world.py --server 127.0.0.1:50051 --model two_rooms/v1 --episodes 2
  python3 examples/own_world.py --server 127.0.0.1:50051 --model two_rooms/v1 \\
      --world worlds/two_rooms.json
  python3 examples/own_world.py --world worlds/two_rooms.json --random   # no server at all
"""
import argparse
import sys
from typing import Optional

import numpy as np

from vts_client import PlannerClient, TlsOptions, World


def fetch_world(client: PlannerClient, model: str) -> World:
    """The world `model` plans in, from the server (GetWorld; proto/vts/v1/planner.proto)."""
    from vts.v1 import planner_pb2
    if not hasattr(planner_pb2, "GetWorldRequest"):
        raise SystemExit("this vts_client was built from a planner.proto without GetWorld; "
                         "pass --world FILE")
    response = client.call("GetWorld", planner_pb2.GetWorldRequest(model=model))
    return World.from_get_world(response)  # checks the digest


def check_model(client: PlannerClient, model: str, world: World):
    """Refuses a world that cannot be the model's: another action count, observation size or
    (when the server says) another world digest."""
    info = client.model_info(model)
    shape = world.observation_shape
    if info.num_actions != world.num_actions:
        raise SystemExit(f"{model} has {info.num_actions} actions, the world "
                         f"{world.num_actions}")
    served = ((info.image_height, info.image_width, info.image_channels) if len(shape) == 3
              else (info.observation_dim,))
    if served != shape:
        raise SystemExit(f"{model} takes observations of shape {served}, the world makes {shape}")
    digest = getattr(info, "world_digest", "")
    if digest and digest != world.spec.digest():
        raise SystemExit(f"{model} plans in world {digest}, this one is {world.spec.digest()}")
    print(f"{model}: world '{world.name}', {world.num_actions} actions, observations {shape}")


def run_episode(world: World, seed: int, client: Optional[PlannerClient], model: str,
                queries: int, encoding: str):
    """One episode: (result of the last step, total reward, trap entries)."""
    world.reset(seed)
    rng = np.random.default_rng(seed)
    total, traps, result = 0.0, 0, None
    session = (client.session(model, seed=seed, settings={"queries": queries})
               if client is not None else None)
    try:
        while not world.done:
            observation = world.sense()
            if session is not None:
                action = session.step(world.observation(observation, encoding))
            else:
                action = int(rng.integers(world.num_actions))
            result = world.step(action)
            total += result.reward
            traps += result.trap_entries
    finally:
        if session is not None:
            session.close()
    return result, total, traps


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="127.0.0.1:50051", help="host:port[,host:port...]")
    parser.add_argument("--model", default="two_rooms/v1", help="a served world model")
    parser.add_argument("--world", help="the world file; default: fetched from the server")
    parser.add_argument("--random", action="store_true",
                        help="no server: random actions in --world (checks the file and the "
                             "simulator)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--episodes", type=int, default=1)
    parser.add_argument("--queries", type=int, default=100)
    parser.add_argument("--encoding", choices=["png", "raw"], default="png",
                        help="how image observations travel")
    parser.add_argument("--token", help="bearer token, if the server requires one")
    parser.add_argument("--tls_ca_file", help="PEM roots: connect with TLS")
    parser.add_argument("--require_goal", action="store_true",
                        help="exit 1 unless every episode reaches its goal")
    args = parser.parse_args()
    if args.random and not args.world:
        parser.error("--random needs --world FILE")

    client = None
    if not args.random:
        tls = TlsOptions(ca_file=args.tls_ca_file) if args.tls_ca_file else None
        client = PlannerClient(args.server, tls=tls, token=args.token)
    try:
        world = World.load(args.world) if args.world else fetch_world(client, args.model)
        if client is not None:
            check_model(client, args.model, world)
        failures = 0
        for episode in range(args.episodes):
            result, total, traps = run_episode(world, args.seed + episode, client, args.model,
                                               args.queries, args.encoding)
            end = "reached the goal" if result.success else "did not reach the goal"
            x, y = (float(v) for v in result.state)
            print(f"episode {episode}: {end} in {result.steps} steps, reward {total:.2f}, "
                  f"{traps} trap entries, final position ({x:.3f}, {y:.3f})")
            failures += not result.success
    finally:
        if client is not None:
            client.close()
    return 1 if args.require_goal and failures else 0


if __name__ == "__main__":
    sys.exit(main())
