#!/usr/bin/env bash
# The whole test suite on a fresh machine: installs what is missing, builds, runs ctest.
# This is the README's test command and what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
# The fuzz targets' clang tree, which ctest's fuzz_* tests run: built here with both cores before
# the tests start, not by ctest's fuzz_build fixture beside them (that one is then a no-op). On a
# loaded 2-core machine the fixture, sharing the cores with the tests, ran past its 30 min timeout.
if command -v clang++ >/dev/null; then FUZZ_BUILD_DIR="$PWD/build/fuzz-build" scripts/fuzz.sh build; fi
cd build
ctest --output-on-failure --timeout 900 -j "$(nproc)"
