# Sourced by the install tests: a temporary prefix installed from the build folder, a DDS domain of
# the test's own, and running a stage with the source and build trees out of reach.
set -euo pipefail

# vpr_install BUILD PREFIX: cmake --install into PREFIX (its log beside it).
vpr_install() {
  cmake --install "$1" --prefix "$2" > "$2.install.log" 2>&1 || { cat "$2.install.log"; exit 1; }
}

# vpr_claim_domain: sets $domain to a DDS domain no other test holds (the lock files of
# tests/common/testing/dds_domain.h), held through fd 9 until this shell exits.
vpr_claim_domain() {
  domain=""
  for d in $(seq $((120 + $$ % 80)) 232) $(seq 120 232); do
    exec 9>"/tmp/vpr_dds_domain_$d.lock"
    if flock -n 9; then domain=$d; return 0; fi
  done
  echo "no free DDS domain"; exit 1
}

# vpr_run_hidden SRC BUILD WORK COMMAND...: runs COMMAND (a script copied under WORK, outside both
# trees) with SRC and BUILD covered by empty folders in a private mount namespace (unshare -rm), so
# any file the installed programs took from them is missing, and with an environment holding
# nothing but PATH, HOME=WORK and VPR_SHARED_DIR. Where user namespaces are not allowed it runs
# COMMAND in the plain environment and says so (the path checks of the caller still hold).
vpr_run_hidden() {
  local src=$1 build=$2 work=$3; shift 3
  local envs=(PATH=/usr/bin:/bin HOME="$work")
  [ -n "${VPR_SHARED_DIR:-}" ] && envs+=(VPR_SHARED_DIR="$VPR_SHARED_DIR")
  mkdir -p "$work/empty"
  if unshare -rm true 2>/dev/null; then
    local mounts="mount --bind '$work/empty' '$src'"
    case "$build/" in "$src"/*) ;; *) mounts+=" && mount --bind '$work/empty' '$build'" ;; esac
    echo "running with $src and $build hidden (unshare -rm)"
    (cd "$work" && unshare -rm env -i "${envs[@]}" bash -c "$mounts && exec \"\$@\"" stage "$@")
  else
    echo "NOTE: unshare -rm not allowed here: $src stays reachable (only the path checks prove it unused)"
    (cd "$work" && env -i "${envs[@]}" "$@")
  fi
}
