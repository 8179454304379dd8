#!/usr/bin/env bash
# The test command: installs dependencies, builds, runs every test (CTest). Tests that need the
# shared data/models skip with a message when $VPR_SHARED_DIR (default ../shared) is absent.
# The tests are switched on whatever the build folder's cache says (an older demo configured them
# off), and a run that finds no test fails (--no-tests=error) instead of passing on nothing.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
CMAKE_ARGS="${CMAKE_ARGS:-} -DVPR_BUILD_TESTS=ON" "$root/scripts/setup.sh" "$build"
# Shared-memory segments left by a crashed earlier run would confuse Fast DDS.
fastdds shm clean > /dev/null 2>&1 || true
ctest --test-dir "$build" --output-on-failure --no-tests=error -j "$(nproc)" --timeout 300 "$@"
