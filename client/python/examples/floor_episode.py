#!/usr/bin/python3
"""Floor Positioning episodes planned by a vts-server, with the world simulated here in Python.

The true state, walls, sensor and rewards live in this process, as a robot's world would; the
server only ever sees the four wall distances and returns actions.

  python3 examples/floor_episode.py --server 127.0.0.1:50051 --model floor/oracle --episodes 2
"""
import argparse
import sys

from vts_client import FloorWorld, PlannerClient, TlsOptions, floor_observation


def run_episode(client, model, seed, queries):
    world = FloorWorld(seed)
    total = 0.0
    with client.session(model, seed=seed, settings={"queries": queries}) as session:
        done = False
        while not done:
            action = session.step(floor_observation(*world.sense()))
            reward, done = world.step(action)
            total += reward
        particles = session.belief().num_particles
    return world, total, particles


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="127.0.0.1:50051", help="host:port[,host:port...]")
    parser.add_argument("--model", default="floor/oracle")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--episodes", type=int, default=1)
    parser.add_argument("--queries", type=int, default=100)
    parser.add_argument("--token", help="bearer token, if the server requires one")
    parser.add_argument("--tls_ca_file", help="PEM roots: connect with TLS")
    parser.add_argument("--require_goal", action="store_true",
                        help="exit 1 unless every episode reaches its goal")
    args = parser.parse_args()

    tls = TlsOptions(ca_file=args.tls_ca_file) if args.tls_ca_file else None
    failures = 0
    with PlannerClient(args.server, tls=tls, token=args.token) as client:
        print("models:", ", ".join(m.name for m in client.list_models()))
        for episode in range(args.episodes):
            world, total, particles = run_episode(client, args.model, args.seed + episode,
                                                  args.queries)
            end = "reached the goal" if world.reached_goal else "did not reach the goal"
            print(f"episode {episode}: {end} in {world.steps} steps, reward {total:.0f}, final "
                  f"position ({world.x:.2f}, {world.y:.2f}), {particles} particles")
            failures += not world.reached_goal
    return 1 if args.require_goal and failures else 0


if __name__ == "__main__":
    sys.exit(main())
