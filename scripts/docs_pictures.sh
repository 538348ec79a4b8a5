#!/usr/bin/env bash
# Re-draws the four pictures under docs/images/ (a step and the summary of one episode per domain)
# with a built tree: seed 1, episode 0, the shipped Light-Dark bundle. Deterministic: the search
# stops on its query count, not on a clock.
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
build/bin/vts-eval --domain floor --episodes 1 --seed 1 --render "$out/floor" >/dev/null
build/bin/vts-eval --domain lightdark --model_dir models/lightdark/v3 --episodes 1 --seed 1 \
  --render "$out/lightdark" >/dev/null
cp "$out/floor/episode_0_step_005.png" docs/images/floor_step.png
cp "$out/floor/episode_0.png" docs/images/floor_episode.png
cp "$out/lightdark/episode_0_step_016.png" docs/images/lightdark_step.png
cp "$out/lightdark/episode_0.png" docs/images/lightdark_episode.png
ls -l docs/images
