#!/usr/bin/env bash
# cmake --install into a temporary prefix: every program, profile, model spec, unit, doc and the
# package files are in their GNUInstallDirs places; no installed file names the source or build
# tree; from the prefix, with both trees hidden, `vpr models` lists the installed specs (one added
# to the prefix only, so it cannot have come from elsewhere).
build=$1; src=$2
source "$src/tests/install/install_testing.sh"
work=$(mktemp -d /tmp/vpr_install_layout.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
vpr_install "$build" "$prefix"

fail() { echo "FAIL: $*"; exit 1; }
for f in bin/vpr bin/vpr-matcher bin/vpr-extractor share/vpr/dds/loopback.xml share/vpr/dds/lan.xml \
         share/vpr/security/make_credentials.sh lib/systemd/system/vpr-matcher.service \
         lib/systemd/system/vpr-extractor.service share/doc/vpr/README.md share/doc/vpr/deployment.md \
         include/vpr/client/matcher_client.h include/vpr/dds/participant.h include/vpr/util/check.h; do
  [ -e "$prefix/$f" ] || fail "$prefix/$f not installed"
done
[ -x "$prefix/bin/vpr-matcher" ] || fail "vpr-matcher not executable"
ls "$prefix"/lib*/cmake/vpr/vprConfig.cmake "$prefix"/lib*/pkgconfig/vpr.pc > /dev/null || fail "package files missing"
# Every shipped profile and spec, counted in the source tree (a route independent of the install).
for pair in "dds:xml" "models:model"; do
  dir=${pair%%:*}; ext=${pair##*:}
  want=$(ls "$src/deploy/$dir"/*."$ext" | wc -l)
  got=$(ls "$prefix/share/vpr/$dir"/*."$ext" | wc -l)
  [ "$want" -eq "$got" ] && [ "$want" -gt 0 ] || fail "share/vpr/$dir: $got files, deploy/$dir has $want"
done
grep -q "^ExecStart=$prefix/bin/vpr-matcher " "$prefix/lib/systemd/system/vpr-matcher.service" ||
  fail "vpr-matcher.service does not start $prefix/bin/vpr-matcher"
grep -q "^ExecStart=$prefix/bin/vpr-extractor " "$prefix/lib/systemd/system/vpr-extractor.service" ||
  fail "vpr-extractor.service does not start $prefix/bin/vpr-extractor"

# The installed units are valid systemd units (where systemd-analyze exists).
if command -v systemd-analyze > /dev/null; then
  systemd-analyze verify "$prefix"/lib/systemd/system/vpr-*.service || fail "systemd-analyze verify refused the units"
fi

# No installed file (binaries included) names the source or the build tree.
for tree in "$(realpath "$src")" "$(realpath "$build")"; do
  hits=$(grep -rlF "$tree" "$prefix" || true)
  [ -z "$hits" ] || fail "installed files name $tree: $hits"
done
echo "no installed file names the source or build tree"

# A spec that exists only in the prefix.
sed 's/^name = .*/name = installed_only_probe/' "$src/deploy/models/squeezenet1.1_places365.model" \
  > "$prefix/share/vpr/models/installed_only_probe.model"
cat > "$work/stage.sh" <<STAGE
set -euo pipefail
[ -z "\$(ls -A '$src' 2>/dev/null)" ] && echo "source tree unreachable: $src is empty" || echo "source tree reachable"
models=\$('$prefix/bin/vpr' models)
echo "\$models" | grep -E '^[a-z]' | awk '{print \$1}'
n=\$(echo "\$models" | grep -cE '^[a-z]')
[ "\$n" -eq $(( $(ls "$src/deploy/models"/*.model | wc -l) + 1 )) ] || { echo "FAIL: \$n specs listed"; exit 1; }
echo "\$models" | grep -q '^installed_only_probe ' || { echo "FAIL: the prefix's own spec is not listed"; exit 1; }
STAGE
vpr_run_hidden "$(realpath "$src")" "$(realpath "$build")" "$work" bash "$work/stage.sh"
echo "PASS"
