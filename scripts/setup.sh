#!/usr/bin/env bash
# Installs the Debian bookworm packages vpr needs (only when one is missing) and builds it.
# Usage: scripts/setup.sh [BUILD_DIR [TARGET...]]   (default: build/, every target; BUILD_TYPE,
#        CMAKE_ARGS from the environment). The build folder is configured with the tests on (the
#        project's default), so that any later scripts/test.sh finds them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
targets=("${@:2}")

packages=(
  build-essential cmake ninja-build pkg-config git
  libopencv-dev libeigen3-dev zlib1g-dev libjpeg-dev libtiff-dev
  libfastrtps-dev fastddsgen fastdds-tools
  libsuitesparse-dev libgraphblas-dev
  libgtest-dev cyclonedds-dev cyclonedds-tools
  libcli11-dev
  libssl-dev libtinyxml2-dev openssl
  prometheus-cpp-dev dpkg-dev file
  clang-14 libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

werror=OFF; [ "${CI:-}" = "true" ] && werror=ON
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" -DVPR_WERROR=$werror ${CMAKE_ARGS:-}
if [ ${#targets[@]} -gt 0 ]; then
  cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build" -j "$(nproc)"
fi
