#!/usr/bin/env bash
# cpack -G DEB from the build folder, into a temporary folder: a -march=native build is refused with
# a message naming VPR_NATIVE_ARCH; packaged anyway (VPR_PACKAGE_NATIVE=1, or a portable build), the
# vpr .deb holds the programs, profiles, specs and units (ExecStart in /usr/bin), depends on the
# Debian packages of Fast DDS and OpenCV it links, and libvpr-dev holds the CMake package and vpr.pc.
build=$1; native=$2
set -euo pipefail
for tool in dpkg-shlibdeps dpkg-deb file; do
  command -v "$tool" > /dev/null || { echo "SKIP: cpack's DEB generator needs $tool (apt-get install dpkg-dev file)"; exit 77; }
done
work=$(mktemp -d /tmp/vpr_package.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$build"
if [ "$native" = ON ]; then
  if env -u VPR_PACKAGE_NATIVE cpack -G DEB -B "$work/refused" > "$work/refused.log" 2>&1; then
    fail "cpack packaged a -march=native build"
  fi
  grep -q "VPR_NATIVE_ARCH" "$work/refused.log" || { cat "$work/refused.log"; fail "refusal does not name VPR_NATIVE_ARCH"; }
  ls "$work/refused"/*.deb > /dev/null 2>&1 && fail "a .deb was written although refused"
  echo "native build refused: $(grep -m1 -o 'this build uses -march=native[^:]*' "$work/refused.log")"
fi
VPR_PACKAGE_NATIVE=1 cpack -G DEB -B "$work/out" > "$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; fail "cpack"; }
deb=$(ls "$work/out"/vpr_*.deb); dev=$(ls "$work/out"/libvpr-dev_*.deb)
dpkg-deb -f "$deb"
contents=$(dpkg-deb -c "$deb" | awk '{print $6}')
for f in ./usr/bin/vpr ./usr/bin/vpr-matcher ./usr/bin/vpr-extractor ./usr/share/vpr/dds/loopback.xml \
         ./usr/share/vpr/models/squeezenet1.1_places365.model ./usr/lib/systemd/system/vpr-matcher.service \
         ./usr/share/doc/vpr/deployment.md; do
  echo "$contents" | grep -qx "$f" || fail "$f not in $deb"
done
depends=$(dpkg-deb -f "$deb" Depends)
for p in libfastrtps2.9 libfastcdr1 libopencv-core406 libopencv-dnn406 libstdc++6; do
  echo "$depends" | tr ',' '\n' | awk '{print $1}' | grep -qxF "$p" || fail "Depends lacks $p: $depends"
done
dpkg-deb --fsys-tarfile "$deb" | tar -xO ./usr/lib/systemd/system/vpr-matcher.service | grep -q '^ExecStart=/usr/bin/vpr-matcher ' ||
  fail "vpr-matcher.service does not start /usr/bin/vpr-matcher"
dev_contents=$(dpkg-deb -c "$dev" | awk '{print $6}')
echo "$dev_contents" | grep -qE '^\./usr/lib.*/cmake/vpr/vprConfig\.cmake$' || fail "vprConfig.cmake not in $dev"
echo "$dev_contents" | grep -qE '^\./usr/lib.*/pkgconfig/vpr\.pc$' || fail "vpr.pc not in $dev"
echo "$dev_contents" | grep -qx './usr/include/vpr/client/matcher_client.h' || fail "matcher_client.h not in $dev"
echo "PASS: $(basename "$deb") $(basename "$dev")"
