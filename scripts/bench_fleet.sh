#!/usr/bin/env bash
# The fleet measurements of docs/scaling.md, on one machine:
#   1. store overhead per ObserveAndPlan: the same vts-client episodes (concurrency 1, same seed, so
#      the same decisions) against one replica with in-memory sessions and one on Redis, for
#      Floor (floor/v1) and Light-Dark (lightdark/v3); overhead = round trip minus server plan time
#      at p50 and p99, Redis minus memory;
#   2. Redis commands per decision (INFO commandstats over the Floor run) and bytes per session
#      (MEMORY USAGE and STRLEN of every key while sessions are live, both domains);
#   3. vts-loadgen (floor/v1, closed loop) at 16 and 64 sessions: one replica in-memory, one on
#      Redis, two on Redis (client-side round robin over both).
# Redis runs as the compose file ships it: append-only file, fsync always. Needs a build
# (scripts/build.sh), redis-server and redis-cli; run it on an otherwise quiet machine.
#   scripts/bench_fleet.sh [OUT_DIR]     (default out/bench_fleet; about two minutes)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/bench_fleet}
mkdir -p "$out"
out=$(cd "$out" && pwd)
bin=build/bin
redis_port=50290
episodes=${EPISODES:-10}
measure_s=${MEASURE_S:-5}

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

rcli() { redis-cli -p "$redis_port" "$@"; }

rm -rf "$out/redis" && mkdir -p "$out/redis"
redis-server --port "$redis_port" --bind 127.0.0.1 --dir "$out/redis" --save '' \
    --appendonly yes --appendfsync always --daemonize no >"$out/redis.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 100); do [ "$(rcli ping 2>/dev/null)" = PONG ] && break; sleep 0.1; done

server_pids=()
start_server() {  # port, extra flags...
  local p=$1; shift
  rm -f "$out/port_$p"
  "$bin/vts-server" --listen "127.0.0.1:$p" --models models --log_requests=false --workers 2 \
      --port_file "$out/port_$p" "$@" 2>"$out/server_$p.log" &
  pids+=($!)
  server_pids+=($!)
  for _ in $(seq 1 300); do [ -s "$out/port_$p" ] && break; sleep 0.1; done
  "$bin/vts-health" --server "127.0.0.1:$p" --wait_s 60 >/dev/null
}
stop_servers() {
  for p in "${server_pids[@]}"; do kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  server_pids=()
}
redis_store=(--session_store "redis://127.0.0.1:$redis_port")

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "   load average: $(cut -d' ' -f1-3 /proc/loadavg)"

commands_total() {  # sum of calls over INFO commandstats, without the INFO/CONFIG calls themselves
  rcli info commandstats | tr -d '\r' |
    awk -F'[:=,]' '/^cmdstat_/ && $1 !~ /cmdstat_(info|config.*|memory|scan|hstrlen|type|dbsize)$/ {s += $3} END {print s + 0}'
}

echo "== 1+2. store overhead, Redis commands per decision, bytes per session"
for spec in "floor floor/v1" "lightdark lightdark/v3"; do
  read -r domain model <<<"$spec"
  for store in memory redis; do
    flags=()
    [ "$store" = redis ] && flags=("${redis_store[@]}")
    start_server 50291 "${flags[@]}"
    rcli config resetstat >/dev/null
    before=$(commands_total)
    "$bin/vts-client" --server 127.0.0.1:50291 --domain "$domain" --model "$model" \
        --episodes "$episodes" --seed 1 --json "$out/overhead_${domain}_$store.json" \
        >"$out/overhead_${domain}_$store.txt"
    if [ "$store" = redis ]; then
      after=$(commands_total)
      rcli info commandstats | tr -d '\r' | grep '^cmdstat_' >"$out/commandstats_$domain.txt"
      /usr/bin/python3 - "$out/overhead_${domain}_$store.json" "$before" "$after" <<'EOF'
import json, sys
decisions = json.load(open(sys.argv[1]))["service"]["decisions"]
calls = int(sys.argv[3]) - int(sys.argv[2])
print(f"   redis commands (scripts and the commands they run, health PINGs): {calls} over "
      f"{decisions} decisions = {calls / decisions:.2f} per decision")
EOF
      sed 's/^/     /' "$out/commandstats_$domain.txt"
      # Live sessions to weigh, mid-episode: vts-loadgen closes its sessions when it ends.
      rcli flushall >/dev/null
      "$bin/vts-loadgen" --server 127.0.0.1:50291 --model "$model" --concurrency 4 --warmup_s 0 \
          --measure_s 3 >/dev/null 2>&1 &
      load_pid=$!
      for _ in $(seq 1 100); do [ "$(rcli dbsize)" -ge 5 ] && break; sleep 0.1; done
      sleep 1  # a few steps into the episodes: the particles have spread
      echo "   keys of 4 live $domain sessions (type, MEMORY USAGE bytes, snapshot bytes):"
      for key in $(rcli --scan --pattern '*'); do
        type=$(rcli type "$key")
        size=""
        [ "$type" = hash ] && size=$(rcli hstrlen "$key" s)
        echo "     $key $type $(rcli memory usage "$key" samples 0) $size"
      done
      wait "$load_pid" || true
      rcli flushall >/dev/null
    fi
    stop_servers
  done
  /usr/bin/python3 - "$out/overhead_${domain}_memory.json" "$out/overhead_${domain}_redis.json" \
      "$domain" <<'EOF'
import json, sys
memory, redis = (json.load(open(p)) for p in sys.argv[1:3])
def row(r):
    s = r["service"]
    return (s["round_trip_ms_p50"], s["round_trip_ms_p99"], r["plan_ms_p50"], r["plan_ms_p99"])
m, r = row(memory), row(redis)
print(f"   {sys.argv[3]}: {redis['service']['decisions']} decisions each")
for name, v in [("memory", m), ("redis", r)]:
    print(f"     {name:6}: round trip p50 {v[0]:.3f} p99 {v[1]:.3f} ms, plan p50 {v[2]:.3f} "
          f"p99 {v[3]:.3f} ms, overhead p50 {v[0] - v[2]:.3f} p99 {v[1] - v[3]:.3f} ms")
print(f"     store overhead (redis - memory): p50 {(r[0] - r[2]) - (m[0] - m[2]):+.3f} ms, "
      f"p99 {(r[1] - r[3]) - (m[1] - m[3]):+.3f} ms")
EOF
done

echo "== 3. vts-loadgen floor/v1, closed loop, ${measure_s} s per point"
load() {  # label, sessions, server target
  "$bin/vts-loadgen" --server "$3" --model floor/v1 --concurrency "$2" --warmup_s 1 \
      --measure_s "$measure_s" --json "$out/load_$1_c$2.json" >"$out/load_$1_c$2.txt"
  /usr/bin/python3 - "$out/load_$1_c$2.json" "$1" "$2" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))["rpcs"]["ObserveAndPlan"]
print(f"   {sys.argv[2]:10} {sys.argv[3]:>3} sessions: {r['throughput_per_s']:7.1f} decisions/s, "
      f"p50 {r['p50_ms']:.1f} p90 {r['p90_ms']:.1f} p99 {r['p99_ms']:.1f} ms, "
      f"errors {r['errors']} {r['codes']}")
EOF
}
for c in 16 64; do
  start_server 50291
  load memory_x1 "$c" 127.0.0.1:50291
  stop_servers
  rcli flushall >/dev/null
  start_server 50291 "${redis_store[@]}"
  load redis_x1 "$c" 127.0.0.1:50291
  start_server 50292 "${redis_store[@]}"
  load redis_x2 "$c" 127.0.0.1:50291,127.0.0.1:50292
  stop_servers
  rcli flushall >/dev/null
done
echo "   load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
