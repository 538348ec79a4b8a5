#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job: learned VTS on Floor Positioning with
# the shipped default model bundle, 100 seeded episodes, with pictures of the first episode.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
MODEL=${MODEL:-$(ls -d models/floor/*/ 2>/dev/null | sort | tail -n 1)}
MODEL=${MODEL%/}
[ -n "$MODEL" ] || { echo "no bundle under models/floor/; falling back to the oracle"; MODEL=oracle; }
mkdir -p out
build/bin/vts-eval --domain floor --model "$MODEL" --planner vts --episodes "${EPISODES:-100}" \
  --seed 1 --json out/quickstart.json --render out/quickstart_render
echo "report: out/quickstart.json, pictures: out/quickstart_render/"
