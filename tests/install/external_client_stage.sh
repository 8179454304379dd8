#!/usr/bin/env bash
# external_client_test.sh's stage run with the trees hidden: PREFIX WORK DOMAIN [cmake generator args].
set -euo pipefail
prefix=$1; work=$2; domain=$3; shift 3
matcher=""
cleanup() { [ -z "$matcher" ] || { kill -TERM "$matcher" 2>/dev/null || true; wait "$matcher" 2>/dev/null || true; }; }
trap cleanup EXIT
cmake -S "$work/project" -B "$work/project-build" "$@" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/project-build" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
echo "built with find_package(vpr): $work/project-build/vpr_external_client"
pc_dir=$(dirname "$(ls "$prefix"/lib*/pkgconfig/vpr.pc)")
flags=$(PKG_CONFIG_PATH=$pc_dir pkg-config --cflags --libs vpr)
# -O0: this build only proves the flags are complete.
c++ -O0 -o "$work/pc_client" "$work/project/main.cc" $flags > "$work/pc.log" 2>&1 || { echo "pkg-config build: $flags"; cat "$work/pc.log"; exit 1; }
echo "built with pkg-config: $work/pc_client"
"$work/pc_client" vocab "$work/v.vocab"
"$prefix/bin/vpr-matcher" --vocab "$work/v.vocab" --domain "$domain" --id external > "$work/matcher.log" 2>&1 &
matcher=$!
# A program outside the prefix names the profile (or finds the configured prefix's, not this one).
VPR_DDS_PROFILES=$prefix/share/vpr/dds/loopback.xml "$work/project-build/vpr_external_client" run "$work/v.vocab" "$domain" || { cat "$work/matcher.log"; exit 1; }
kill -TERM "$matcher"
wait "$matcher" || { echo "FAIL: matcher exit $?"; cat "$work/matcher.log"; exit 1; }
matcher=""
echo "PASS"
