#!/usr/bin/python3
"""3D Light-Dark episodes planned by a vts-server from camera frames.

The world (hallway, camera, dark-region noise, rewards) is the C++ simulator run as a separate
process (vts-world), standing in for a robot and its camera; each 32x32 RGB frame is sent to the
server PNG-encoded (or raw with --encoding raw).

  python3 examples/light_dark_episode.py --server 127.0.0.1:50051 --world build/bin/vts-world \
      --model lightdark/v4
"""
import argparse
import sys

from vts_client import PlannerClient, TlsOptions, WorldProcess


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="127.0.0.1:50051", help="host:port[,host:port...]")
    parser.add_argument("--world", default="vts-world", help="path of the vts-world binary")
    parser.add_argument("--model", default="lightdark/v4")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--episodes", type=int, default=1)
    parser.add_argument("--queries", type=int, default=100)
    parser.add_argument("--encoding", choices=["png", "raw"], default="png")
    parser.add_argument("--token", help="bearer token, if the server requires one")
    parser.add_argument("--tls_ca_file", help="PEM roots: connect with TLS")
    parser.add_argument("--require_goal", action="store_true",
                        help="exit 1 unless every episode reaches its goal")
    args = parser.parse_args()

    tls = TlsOptions(ca_file=args.tls_ca_file) if args.tls_ca_file else None
    failures = 0
    with PlannerClient(args.server, tls=tls, token=args.token) as client, \
            WorldProcess(args.world, "lightdark") as world:
        info = client.model_info(args.model)
        print(f"{info.name}: {info.image_height}x{info.image_width}x{info.image_channels} frames, "
              f"{info.num_actions} actions")
        for episode in range(args.episodes):
            seed = args.seed + episode
            reply, total = world.reset(seed), 0.0
            with client.session(args.model, seed=seed, settings={"queries": args.queries}) as s:
                while True:
                    action = s.step(reply.observation(args.encoding))
                    reply = world.step(action)
                    total += reply["reward"]
                    if reply["done"]:
                        break
            x, y, _ = reply["state"]
            end = "reached the goal" if reply["reached_goal"] else "did not reach the goal"
            print(f"episode {episode}: {end} in {reply['step']} steps, reward {total:.0f}, "
                  f"final position ({x:.2f}, {y:.2f})")
            failures += not reply["reached_goal"]
    return 1 if args.require_goal and failures else 0


if __name__ == "__main__":
    sys.exit(main())
