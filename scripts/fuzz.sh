#!/usr/bin/env bash
# libFuzzer targets of fuzz/ (docs/service.md, "Fuzzing"), built with clang, ASan and UBSan into
# $FUZZ_BUILD_DIR (default build-fuzz/).
#   scripts/fuzz.sh build                 configure and build the targets (request image session snapshot)
#   scripts/fuzz.sh TARGET SECONDS [ARGS] build, then fuzz TARGET for SECONDS (ARGS go to libFuzzer)
#   scripts/fuzz.sh all SECONDS           each target in turn, SECONDS each
#   scripts/fuzz.sh seeds                 rewrite the committed seed corpus fuzz/corpus/*/seed-*
# A run starts from the committed corpus fuzz/corpus/TARGET/ (read only) plus what earlier runs
# found ($FUZZ_BUILD_DIR/corpus/TARGET/, where new inputs go); a crash, an invariant broken, a leak
# or an input slower than 60 s stops it with a non-zero status and leaves the input in
# $FUZZ_BUILD_DIR/crashes/TARGET/. FUZZ_NO_BUILD=1 skips the build (ctest's runs share one).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${FUZZ_BUILD_DIR:-build-fuzz}
targets=(request image session snapshot)
usage() { echo "usage: scripts/fuzz.sh build | seeds | all SECONDS | TARGET SECONDS [libFuzzer args]  (TARGET: ${targets[*]})" >&2; exit 2; }

build_targets() {
  [ "${FUZZ_NO_BUILD:-0}" = 1 ] && return
  local generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  CC=clang CXX=clang++ cmake -S . -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DVTS_FUZZ=ON -DVTS_SANITIZE=fuzzer-no-link,address,undefined -DVTS_WITH_TORCH=OFF \
    -DVTS_BUILD_TESTS=OFF -DVTS_BUILD_BENCHMARKS=OFF \
    -DCMAKE_CXX_FLAGS="-fsanitize-coverage-ignorelist=$PWD/fuzz/coverage_ignore.txt" >/dev/null
  cmake --build "$build" --target fuzz_all -j "${FUZZ_JOBS:-$(nproc)}"
}

run_target() {
  local target=$1 seconds=$2
  shift 2
  mkdir -p "$build/corpus/$target" "$build/crashes/$target"
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  "$build/bin/fuzz_$target" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$build/crashes/$target/" "$@" \
    "$build/corpus/$target" "fuzz/corpus/$target"
}

case "${1:-}" in
  build) build_targets ;;
  seeds)
    build_targets
    rm -f fuzz/corpus/*/seed-*
    "$build/bin/fuzz_seeds" fuzz/corpus ;;
  all)
    [ $# -eq 2 ] || usage
    build_targets
    for t in "${targets[@]}"; do run_target "$t" "$2"; done ;;
  request|image|session|snapshot)
    [ $# -ge 2 ] || usage
    build_targets
    run_target "$@" ;;
  *) usage ;;
esac
