#!/usr/bin/env bash
# The service measurements of docs/service.md: remote-vs-local equality and service overhead on the
# shipped Floor Positioning bundle, then vts-loadgen at concurrency 1, 4, 16, 64 and against a small
# session cap. Needs a build (scripts/build.sh); run it on an otherwise quiet machine.
#   scripts/bench_service.sh [OUT_DIR]     (default out/bench_service; about a minute)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/bench_service}
mkdir -p "$out"
bin=build/bin
model=floor/v1
port=50191
cap_port=50192  # the session-cap and queue-cap servers follow

server_pids=()
cleanup() { for p in "${server_pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

start_server() {  # port, extra flags...
  local p=$1; shift
  rm -f "$out/port_$p"
  "$bin/vts-server" --listen "127.0.0.1:$p" --models models --log_requests=false \
      --port_file "$out/port_$p" "$@" 2>"$out/server_$p.log" &
  server_pids+=($!)
  for _ in $(seq 1 300); do [ -s "$out/port_$p" ] && break; sleep 0.1; done
  "$bin/vts-health" --server "127.0.0.1:$p" --wait_s 60 >/dev/null
}

start_server "$port" --workers 2

echo "== remote vs in-process, $model, 20 episodes, seed 1"
"$bin/vts-client" --server "127.0.0.1:$port" --model "$model" --episodes 20 --seed 1 \
    --json "$out/client.json" | tee "$out/client.txt"
"$bin/vts-eval" --model_dir "models/$model" --episodes 20 --seed 1 --json "$out/eval.json" \
    >"$out/eval.txt"
/usr/bin/python3 - "$out/client.json" "$out/eval.json" <<'EOF'
import json, sys
remote, local = (json.load(open(p)) for p in sys.argv[1:3])
def key(e): return (e["success"], e["steps"], round(e["reward"], 6), tuple(e["actions"]))
pairs = list(zip(remote["per_episode"], local["per_episode"]))
same = sum(key(a) == key(b) for a, b in pairs)
print(f"identical episodes: {same}/{len(pairs)}")
EOF

for c in 1 4 16 64; do
  echo "== vts-loadgen concurrency $c"
  "$bin/vts-loadgen" --server "127.0.0.1:$port" --model "$model" --concurrency "$c" \
      --warmup_s 1 --measure_s 5 --json "$out/load_c$c.json" | tee "$out/load_c$c.txt"
done

echo "== session cap 8, 16 sessions"
start_server "$cap_port" --workers 2 --max_sessions 8
"$bin/vts-loadgen" --server "127.0.0.1:$cap_port" --model "$model" --concurrency 16 \
    --max_error_rate 1 --warmup_s 1 --measure_s 5 --json "$out/load_cap.json" | tee "$out/load_cap.txt"

echo "== worker queue capped at 8, 64 sessions"
queue_port=50193
start_server "$queue_port" --workers 2 --queue_capacity 8
"$bin/vts-loadgen" --server "127.0.0.1:$queue_port" --model "$model" --concurrency 64 \
    --max_error_rate 1 --warmup_s 1 --measure_s 5 --json "$out/load_queue.json" | tee "$out/load_queue.txt"
