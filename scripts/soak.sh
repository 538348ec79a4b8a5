#!/usr/bin/env bash
# Soak: runs vts-server for MINUTES under mixed load and samples its memory and open descriptors.
#   scripts/soak.sh MINUTES [BUILD_DIR]
# Each 30 s round: Floor and Light-Dark load (vts-loadgen, closed loop), a client killed mid-episode
# (its sessions expire: --idle_timeout_s 5), and bad requests (an unknown model; more sessions than
# the caps, so some Resets are refused; calls without a token). Two tenants: "steady" (the Floor and
# Light-Dark load, the unknown model; --max_sessions_per_tenant 4) and "bursty" (the crowd of 8
# and the abandoned client; its own cap of 4 in the tokens file), under --max_sessions 6 (so both
# caps refuse Resets). Every 5 s: RSS (kB) and open fds of the server into soak.csv. At the end:
# first/middle/last/max of both, and every status code the clients saw, by load.
set -euo pipefail
minutes=${1:?usage: scripts/soak.sh MINUTES [BUILD_DIR]}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${2:-$root/build}
out=$(mktemp -d /tmp/vts-soak.XXXXXX)
echo "soak: $minutes min, output in $out"
printf 'soak-steady-token-0123 steady\nsoak-bursty-token-0123 bursty 4\n' >"$out/tokens"
echo soak-steady-token-0123 >"$out/steady.token"
echo soak-bursty-token-0123 >"$out/bursty.token"
"$build/bin/vts-server" --listen 127.0.0.1:0 --port_file "$out/port" --models "$root/models" \
  --max_sessions 6 --max_sessions_per_tenant 4 --auth_tokens_file "$out/tokens" \
  --idle_timeout_s 5 --workers 2 --log_requests=false 2>"$out/server.log" &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
for _ in $(seq 300); do [[ -s "$out/port" ]] && break; sleep 0.1; done
address=127.0.0.1:$(cat "$out/port")
"$build/bin/vts-health" --server "$address" --wait_s 60 >/dev/null
echo "seconds,rss_kb,fds" >"$out/soak.csv"
start=$(date +%s)
end=$((start + minutes * 60))
(
  while kill -0 "$server" 2>/dev/null; do
    rss=$(awk '/VmRSS/ {print $2}' "/proc/$server/status")
    fds=$(ls "/proc/$server/fd" | wc -l)
    echo "$(($(date +%s) - start)),$rss,$fds" >>"$out/soak.csv"
    sleep 5
  done
) &
sampler=$!
load() {  # name, then vts-loadgen flags; its exit code is not the soak's verdict
  "$build/bin/vts-loadgen" --server "$address" --warmup_s 0 --json "$out/$1.$round.json" \
    --max_error_rate 1 "${@:2}" >>"$out/loadgen.log" 2>&1 || true
}
round=0
while (($(date +%s) < end)); do
  round=$((round + 1))
  pids=()
  steady=(--token_file "$out/steady.token") bursty=(--token_file "$out/bursty.token")
  load floor "${steady[@]}" --model floor/oracle --concurrency 2 --measure_s 25 & pids+=($!)
  load lightdark "${steady[@]}" --model lightdark/v3 --concurrency 1 --queries 50 --measure_s 25 &
  pids+=($!)
  load crowd "${bursty[@]}" --model floor/oracle --concurrency 8 --measure_s 5 & pids+=($!)
  load unknown "${steady[@]}" --model no/such --domain floor --concurrency 1 --measure_s 5 &
  pids+=($!)
  load anonymous --model floor/oracle --domain floor --concurrency 1 --measure_s 5 & pids+=($!)
  "$build/bin/vts-loadgen" --server "$address" "${bursty[@]}" --model floor/oracle \
    --concurrency 2 --warmup_s 0 --measure_s 60 >/dev/null 2>&1 &
  abandoned=$!
  sleep 3
  kill -9 "$abandoned" 2>/dev/null || true  # its sessions stay open until they expire
  wait "${pids[@]}" "$abandoned" 2>/dev/null || true
done
kill -0 "$server" || { echo "soak: vts-server died"; exit 1; }
kill "$sampler" 2>/dev/null || true
python3 - "$out" <<'PY'
import collections, csv, glob, json, os, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "soak.csv"))))
for key in ["rss_kb", "fds"]:
    values = [int(r[key]) for r in rows]
    print(f"{key}: first {values[0]}, middle {values[len(values) // 2]}, last {values[-1]}, "
          f"max {max(values)} ({len(values)} samples)")
codes = collections.Counter()  # by load (its tenant: see the header), RPC and status code
for path in glob.glob(os.path.join(out, "*.json")):
    load = os.path.basename(path).split(".")[0]
    for rpc, stats in json.load(open(path)).get("rpcs", {}).items():
        for code, n in stats.get("codes", {}).items():
            codes[(load, rpc, code)] += n
for (load, rpc, code), n in sorted(codes.items()):
    print(f"{load} {rpc} {code}: {n}")
PY
