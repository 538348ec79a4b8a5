#!/usr/bin/env bash
# Builds the suite with sanitizers into build-<kind>/ and runs it (not part of .ci/run: each build
# takes about as long as the normal one, and the tests run 2-10x slower).
#   scripts/sanitize.sh address   ASan + UBSan, every test
#   scripts/sanitize.sh thread    TSan, the parallel search and the service tests (server, client,
#                                 worker pool, sessions)
# The LibTorch trainer is left out (Debian's LibTorch is not instrumented), and so are the
# benchmarks. Our code is instrumented, the Debian libraries it links are not: TSan cannot see
# gRPC's internal synchronization (absl::Mutex on futexes), so scripts/tsan.supp drops every
# report with a gRPC or abseil frame on a stack (what it still checks is said there).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-address}
case "$kind" in
  address) flags=address,undefined; tests='.' ;;
  thread) flags=thread; tests='PftDpw|ThreadTeam|PlanningService|ProtoConvert|PreparePlan|CheckStillWanted|UsablePlanTime|RemoteController|service_' ;;
  *) echo "usage: scripts/sanitize.sh address|thread" >&2; exit 2 ;;
esac
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S . -B "build-$kind" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DVTS_SANITIZE="$flags" -DVTS_WITH_TORCH=OFF -DVTS_BUILD_BENCHMARKS=OFF -DVTS_TEST_TIMEOUT_SCALE=4
cmake --build "build-$kind" -j "$(nproc)"
cd "build-$kind"
export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export TSAN_OPTIONS="suppressions=$PWD/../scripts/tsan.supp halt_on_error=1 second_deadlock_stack=1"
ctest --output-on-failure --timeout 900 -j "$(nproc)" -R "$tests"
