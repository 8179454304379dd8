#!/usr/bin/env bash
# Builds the benchmarks in Release and runs them, printing their tables.
#   scripts/bench.sh                 run every benchmark with its defaults
#   scripts/bench.sh NAME [ARGS...]  run one benchmark, passing ARGS (e.g. --frames 50)
# Environment: BUILD_DIR, the CMake build folder (default build/, reused when it exists; a relative
# path is taken from the repository root); CMAKE_ARGS, extra configure arguments (e.g.
# "-DVPR_BUILD_TESTS=OFF"); VPR_SHARED_DIR, the shared data (default ../shared): a benchmark that
# finds them absent prints "skipped" and exits 0.
set -euo pipefail

# One line per benchmark: the executable, as built under $BUILD_DIR/bench/.
BENCHMARKS=(
  vpr_bench_pipeline
  vpr_bench_decision
  vpr_bench_db
  vpr_bench_service
  vpr_bench_security
  vpr_bench_extractor
)

# FAISS is a benchmark-only dependency (the db benchmark's comparison column).
if ! dpkg-query -W -f='${Status}' libfaiss-dev 2>/dev/null | grep -q "install ok installed"; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
  { $sudo apt-get update -q && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q libfaiss-dev; } ||
    echo "bench.sh: libfaiss-dev not installed; vpr_bench_db runs without its FAISS column" >&2
fi

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
cd "$ROOT"

selected=("${BENCHMARKS[@]}")
args=()
if [[ $# -gt 0 ]]; then
  [[ " ${BENCHMARKS[*]} " == *" $1 "* ]] || { echo "bench.sh: unknown benchmark '$1' (known: ${BENCHMARKS[*]})" >&2; exit 2; }
  selected=("$1")
  args=("${@:2}")
fi

if [[ -f "$BUILD_DIR/CMakeCache.txt" ]]; then
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DVPR_BUILD_BENCH=ON ${CMAKE_ARGS:-} >/dev/null
else
  generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  cmake -S "$ROOT" -B "$BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DVPR_BUILD_BENCH=ON ${CMAKE_ARGS:-} \
    >/dev/null
fi
# A benchmark whose optional dependencies are missing is not configured (bench/CMakeLists.txt says why).
configured() {
  if [[ -f "$BUILD_DIR/build.ninja" ]]; then
    grep -q "^build $1: phony" "$BUILD_DIR/build.ninja"
  else
    make -C "$BUILD_DIR" help 2>/dev/null | grep -qw "$1"
  fi
}
runnable=()
for bench in "${selected[@]}"; do
  if configured "$bench"; then runnable+=("$bench"); else echo "bench.sh: $bench not configured (missing dependency?), skipped" >&2; fi
done
[[ ${#runnable[@]} -gt 0 ]] || exit 0
cmake --build "$BUILD_DIR" --target "${runnable[@]}" -- -j"$(nproc)"

status=0
for bench in "${runnable[@]}"; do
  echo
  echo "=== $bench"
  "$BUILD_DIR/bench/$bench" "${args[@]}" || { echo "bench.sh: $bench failed (exit $?)" >&2; status=1; }
done
exit $status
