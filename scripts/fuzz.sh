#!/usr/bin/env bash
# libFuzzer targets of fuzz/ (docs/service.md, "Fuzzing"), built with clang, ASan and UBSan into
# $FUZZ_BUILD_DIR (default build-fuzz/).
#   scripts/fuzz.sh build                 configure and build the targets (request image session snapshot metrics)
#   scripts/fuzz.sh TARGET SECONDS [ARGS] build, then fuzz TARGET for SECONDS (ARGS go to libFuzzer)
#   scripts/fuzz.sh all SECONDS           each target in turn, SECONDS each
#   scripts/fuzz.sh check TARGET RUNS     what ctest runs: replay the committed corpus, then fuzz
#                                         with -seed=1 up to RUNS executions in all (the replay's
#                                         included); the same inputs on any machine
#   scripts/fuzz.sh seeds                 rewrite the committed seed corpus fuzz/corpus/*/seed-*
# A timed run starts from the committed corpus fuzz/corpus/TARGET/ (read only) plus what earlier
# runs found ($FUZZ_BUILD_DIR/corpus/TARGET/, where new inputs go) and draws its own seed. A check
# reads only the committed corpus and keeps what it finds in a temporary directory, removed after:
# nothing one check finds feeds the next, and its count of executions (not a time) ends it, so
# its result depends on neither the machine's speed nor its history. Either way a crash, an
# invariant broken, a leak or an input slower than 60 s stops the run with a non-zero status and
# leaves the input in $FUZZ_BUILD_DIR/crashes/TARGET/. FUZZ_NO_BUILD=1 skips the build (ctest's
# runs share one).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${FUZZ_BUILD_DIR:-build-fuzz}
targets=(request image session snapshot metrics)
usage() { echo "usage: scripts/fuzz.sh build | seeds | all SECONDS | check TARGET RUNS | TARGET SECONDS [libFuzzer args]  (TARGET: ${targets[*]})" >&2; exit 2; }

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

sanitizer_options() {
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
}

run_target() {
  local target=$1 seconds=$2
  shift 2
  mkdir -p "$build/corpus/$target" "$build/crashes/$target"
  sanitizer_options
  "$build/bin/fuzz_$target" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$build/crashes/$target/" "$@" \
    "$build/corpus/$target" "fuzz/corpus/$target"
}

# libFuzzer writes new inputs to its first corpus directory: a fresh temporary one here, so the
# committed corpus stays as it is and nothing is kept for the next check. -runs counts every
# execution: the replay (the empty input, each committed file, and a second run of an input whose
# mallocs outnumber its frees, for the leak check) always runs to its end, then fuzzing fills the
# count. -reload=0: no re-reading of the output directory on a timer. Without address space
# randomization (setarch -R), where the machine allows it: UBSan's vptr check caches by address,
# and pointer-keyed hashing and ordering follow addresses, so with it the same inputs covered a few
# edges more or less from run to run and fuzzing then took other paths.
check_target() {
  local target=$1 runs=$2
  case "$runs" in '' | *[!0-9]*) usage ;; esac
  check_found=$(mktemp -d "${TMPDIR:-/tmp}/vts-fuzz-$target.XXXXXX")
  trap 'rm -rf "$check_found"' EXIT
  mkdir -p "$build/crashes/$target"
  sanitizer_options
  local fixed=()
  if setarch "$(uname -m)" -R true 2>/dev/null; then
    fixed=(setarch "$(uname -m)" -R)
  else
    echo "fuzz.sh: setarch -R is refused here; this check's coverage may vary by a few edges" >&2
  fi
  "${fixed[@]}" "$build/bin/fuzz_$target" -runs="$runs" -seed=1 -reload=0 -timeout=60 \
    -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix="$build/crashes/$target/" \
    "$check_found" "fuzz/corpus/$target"
}

case "${1:-}" in
  build) build_targets ;;
  seeds)
    build_targets
    rm -f fuzz/corpus/*/seed-*
    "$build/bin/fuzz_seeds" fuzz/corpus ;;
  check)
    [ $# -eq 3 ] || usage
    case " ${targets[*]} " in *" $2 "*) ;; *) usage ;; esac
    build_targets
    check_target "$2" "$3" ;;
  all)
    [ $# -eq 2 ] || usage
    build_targets
    for t in "${targets[@]}"; do run_target "$t" "$2"; done ;;
  request|image|session|snapshot|metrics)
    [ $# -ge 2 ] || usage
    build_targets
    run_target "$@" ;;
  *) usage ;;
esac
