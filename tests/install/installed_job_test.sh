#!/usr/bin/env bash
# The main job from installed files only: cmake --install into a temporary prefix, then, with the
# source and build trees hidden (install_testing.sh), learn a vocabulary, run the installed
# vpr-matcher (its DDS profile found in the prefix: no VPR_DDS_PROFILES), enrol a folder through the
# installed vpr-extractor and query it back with the installed vpr: each image finds its own frame.
# Exit 77 (CTest: skipped) without the shared model and Gardens Point.
build=$1; src=$2
source "$src/tests/install/install_testing.sh"
shared=$(realpath -m "${VPR_SHARED_DIR:-$src/../shared}")
gp=$shared/datasets/gardens_point_walking
if [ ! -d "$shared/models/squeezenet1.1_places365" ] || [ ! -d "$gp/day_right" ]; then
  echo "SKIP: needs \$VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR=$shared)"
  exit 77
fi
export VPR_SHARED_DIR=$shared
work=$(mktemp -d /tmp/vpr_install_job.XXXXXX)
trap 'rm -rf "$work"' EXIT
vpr_install "$build" "$work/prefix"
vpr_claim_domain
mkdir -p "$work/train" "$work/robot"
for i in 000 040 080 120 160; do cp "$gp/day_right/Image$i.jpg" "$work/train/"; done
for i in 010 020 030 050 060; do cp "$gp/day_left/Image$i.jpg" "$work/robot/"; done
cp "$src/tests/install/installed_job_stage.sh" "$work/"
vpr_run_hidden "$(realpath "$src")" "$(realpath "$build")" "$work" \
  bash "$work/installed_job_stage.sh" "$work/prefix/bin" "$work" "$domain"
