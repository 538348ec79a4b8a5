#!/usr/bin/env python3
"""vts-train --world F --check: a valid world file gets its one-line summary and exit 0; a file
that breaks a rule of the format (or whose goals cannot be reached) is refused with the file, the
JSON path and the rule, exit code 1, and nothing is written, --out or not; the same refusal stops
a training; flags of the built-in domains are refused with --world."""
import argparse
import copy
import json
import os
import re
import subprocess
import sys
import tempfile

TEST_WORLDS = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "testing",
                           "test_worlds.h")


def two_rooms():
    """The issue's two-rooms world, read from the C++ tests' copy (tests/testing/test_worlds.h)."""
    text = open(TEST_WORLDS).read()
    match = re.search(r'TwoRoomsJson\(\) \{\s*return R"\((.*?)\)";', text, re.S)
    return json.loads(match.group(1))


TWO_ROOMS = two_rooms()


def edited(change):
    world = copy.deepcopy(TWO_ROOMS)
    change(world)
    return world


# (name, the world or raw text, what stderr must hold)
BAD = [
    ("wall_upside_down", edited(lambda w: w["walls"].__setitem__(1, [0.95, 0.6, 0.5, 1.0])),
     "walls[1]: "),
    ("unknown_sensor", edited(lambda w: w["sensor"].__setitem__("type", "lidar")),
     "sensor.type: "),
    ("discount_one", edited(lambda w: w.__setitem__("discount", 1)), "discount: "),
    ("doorway_walled_up",  # the goal's room closed off from the only start area
     edited(lambda w: (w["walls"].append([0.95, 0.4, 1.05, 0.6]),
                       w.__setitem__("start", [[1.1, 0.1, 1.9, 0.9]]))),
     "goals: no goal can be reached"),
    ("not_json", "{\"format\": \"vts.world/v1\", ", ""),
]


def run(train_bin, *flags):
    return subprocess.run([train_bin, *flags], capture_output=True, text=True, timeout=120)


def write(folder, name, world):
    path = os.path.join(folder, name + ".json")
    with open(path, "w") as f:
        f.write(world if isinstance(world, str) else json.dumps(world, indent=2))
    return path


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--train_bin", required=True)
    args = parser.parse_args()
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        good = write(tmp, "two_rooms", TWO_ROOMS)
        r = run(args.train_bin, "--world", good, "--check")
        line = "two_rooms: 2x1 m, 2 walls, 1 goal, 1 trap, 8 actions, range sensor 8 beams; OK"
        if r.returncode != 0 or r.stdout.strip() != line:
            failures.append(f"valid file: exit {r.returncode}, stdout {r.stdout!r}, "
                            f"stderr {r.stderr!r}")
        for name, world, expected in BAD:
            path = write(tmp, name, world)
            out = os.path.join(tmp, "out_" + name)
            for flags in (["--check", "--out", out], ["--out", out, "--steps", "10"]):
                r = run(args.train_bin, "--world", path, *flags)
                if r.returncode != 1:
                    failures.append(f"{name} {flags[0]}: exit {r.returncode}, not 1 "
                                    f"({r.stderr!r})")
                if f"vts-train: {path}: " not in r.stderr or expected not in r.stderr:
                    failures.append(f"{name} {flags[0]}: stderr {r.stderr!r} lacks the file and "
                                    f"{expected!r}")
                if r.stdout:
                    failures.append(f"{name} {flags[0]}: printed {r.stdout!r}")
                if os.path.exists(out):
                    failures.append(f"{name} {flags[0]}: wrote {out}")
        r = run(args.train_bin, "--world", good, "--check", "--pool", "8")
        if r.returncode != 2 or "--pool does not apply to --world" not in r.stderr:
            failures.append(f"--pool with --world: exit {r.returncode}, {r.stderr!r}")
        r = run(args.train_bin, "--world", good, "--domain", "floor", "--check")
        if r.returncode != 2 or "--domain does not apply with --world" not in r.stderr:
            failures.append(f"--domain with --world: exit {r.returncode}, {r.stderr!r}")
        r = run(args.train_bin, "--check")
        if r.returncode != 2 or "--check needs --world" not in r.stderr:
            failures.append(f"--check alone: exit {r.returncode}, {r.stderr!r}")
    if failures:
        sys.exit("FAIL:\n  " + "\n  ".join(failures))
    print(f"valid file summarized; {len(BAD)} broken files refused with exit 1, nothing written")


if __name__ == "__main__":
    main()
