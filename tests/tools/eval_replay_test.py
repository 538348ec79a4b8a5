#!/usr/bin/env python3
"""vts-eval --first_episode K --episodes 1 replays episode K of a longer run exactly (same seeds,
same actions), which is how one renders a single bad episode out of a 500-episode evaluation."""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def evaluate(eval_bin, out, *flags):
    subprocess.run([eval_bin, "--domain", "floor", "--model_dir", "oracle", "--seed", "4",
                    "--json", out, *flags], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, timeout=120)
    return json.load(open(out))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--eval_bin", required=True)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        whole = evaluate(args.eval_bin, os.path.join(tmp, "whole.json"), "--episodes", "3")
        one = evaluate(args.eval_bin, os.path.join(tmp, "one.json"), "--episodes", "1",
                       "--first_episode", "2")
        bad = subprocess.run([args.eval_bin, "--first_episode", "-1", "--episodes", "1"],
                             capture_output=True, text=True, timeout=60)
    expected, replayed = whole["per_episode"][2], one["per_episode"][0]
    if replayed["episode"] != 2:
        sys.exit(f"FAIL: the replay is episode {replayed['episode']}, not 2")
    if replayed["actions"] != expected["actions"] or replayed["reward"] != expected["reward"]:
        sys.exit("FAIL: episode 2 replayed differently:\n"
                 f"  {expected['actions']}\n  {replayed['actions']}")
    if one["config"]["first_episode"] != 2:
        sys.exit("FAIL: the JSON config lacks first_episode")
    if bad.returncode == 0 or "--first_episode must be at least 0" not in bad.stderr:
        sys.exit(f"FAIL: a negative --first_episode was not refused: {bad.stderr!r}")
    print(f"episode 2 replayed: {len(replayed['actions'])} identical actions")


if __name__ == "__main__":
    main()
