#!/usr/bin/env bash
# Downloads the paper's AlexNet-Places365 (Caffe) for users with internet access and verifies it.
# Not run on the build machines (no internet). Usage:
#   scripts/download_alexnet_places365.sh [DEST_DIR]     (default: $VPR_SHARED_DIR/models/alexnet_places365)
# The SHA-256 sums below are recorded from the first confirmed download; while one is empty the
# script prints the sum it computed and asks you to confirm it against the publisher before use.
set -euo pipefail
dest=${1:-${VPR_SHARED_DIR:-$(dirname "$0")/../../shared}/models/alexnet_places365}
mkdir -p "$dest"

model_url=http://places2.csail.mit.edu/models_places365/alexnet_places365.caffemodel
proto_url=https://raw.githubusercontent.com/CSAILVision/places365/master/deploy_alexnet_places365.prototxt
model_sha256=""   # record after the first confirmed download
proto_sha256=""   # record after the first confirmed download

fetch() {  # url file expected_sha256
  local url=$1 file=$2 want=$3
  if [ ! -s "$dest/$file" ]; then
    echo "downloading $url"
    curl -fL --retry 3 -o "$dest/$file.part" "$url"
    mv "$dest/$file.part" "$dest/$file"
  fi
  local got
  got=$(sha256sum "$dest/$file" | cut -d' ' -f1)
  if [ -z "$want" ]; then
    echo "NOTE: no recorded SHA-256 for $file yet; computed $got"
    echo "      confirm it, then record it in $0"
  elif [ "$got" != "$want" ]; then
    echo "ERROR: $file has SHA-256 $got, expected $want; deleting it" >&2
    rm -f "$dest/$file"
    exit 1
  else
    echo "$file: SHA-256 ok"
  fi
}

fetch "$proto_url" deploy_alexnet_places365.prototxt "$proto_sha256"
fetch "$model_url" alexnet_places365.caffemodel "$model_sha256"
echo "AlexNet-Places365 is in $dest; use it with: vpr vocab train --model alexnet_places365 ..."
