#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job through the service, as a user would:
# vts-server on the shipped models, vts-client playing EPISODES (default 100) seeded Floor
# Positioning episodes as remote sessions on the default bundle (floor/v3, or
# MODEL=floor/<version>), pictures of the first one, then SIGTERM (the server drains, exits 0).
# Why floor/v3 is the default: docs/learned-models.md, "floor/v3".
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
MODEL=${MODEL:-floor/v3}
[ "$MODEL" = floor/oracle ] || [ -d "models/$MODEL" ] ||
  { echo "no bundle models/$MODEL; falling back to the oracle"; MODEL=floor/oracle; }
mkdir -p out
rm -f out/quickstart.port
# Port 0: the server picks a free port and writes it to --port_file, so a busy 50051 is no problem.
build/bin/vts-server --listen 127.0.0.1:0 --port_file out/quickstart.port --models models \
  --log_requests=false 2> out/quickstart_server.log &
server=$!
trap 'kill -KILL "$server" 2>/dev/null || true' EXIT
for _ in $(seq 300); do
  [ -s out/quickstart.port ] && break
  kill -0 "$server" 2>/dev/null || { cat out/quickstart_server.log; exit 1; }
  sleep 0.1
done
[ -s out/quickstart.port ] || { echo "vts-server did not start listening in 30 s"; exit 1; }
address=127.0.0.1:$(cat out/quickstart.port)
build/bin/vts-health --server "$address" --wait_s 120
build/bin/vts-client --server "$address" --model "$MODEL" --episodes "${EPISODES:-100}" --seed 1 \
  --json out/quickstart.json --render out/quickstart_render
kill -TERM "$server"
wait "$server"
trap - EXIT
echo "served by vts-server at $address (log out/quickstart_server.log);" \
  "report: out/quickstart.json, pictures: out/quickstart_render/"
