#!/usr/bin/env bash
# Accuracy sweep on Gardens Point Walking (query day_left, reference night_right, vocabulary from
# day_right): every SqueezeNet-Places365 blob fire5..fire9, (N, V) = (200, 128) and (400, 256), both
# VLAD normalisations, tolerance 2 and 3. Prints a Markdown table (docs/results.md holds the last one).
# Usage: scripts/sweep_gardens_point.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
work=${2:-$(mktemp -d)}
mkdir -p "$work"
export VPR_SHARED_DIR=${VPR_SHARED_DIR:-$root/../shared}
gp=$VPR_SHARED_DIR/datasets/gardens_point_walking
vpr=$build/cli/vpr
model=${MODEL:-squeezenet1.1_places365}
blobs=${BLOBS:-"fire5/concat fire6/concat fire7/concat fire8/concat fire9/concat"}
configs=${CONFIGS:-"200:128 400:256"}
[ -x "$vpr" ] || { echo "build first: $vpr not found" >&2; exit 1; }
[ -d "$gp/day_left" ] || { echo "Gardens Point not found under $gp (set VPR_SHARED_DIR)" >&2; exit 1; }

echo "| model | blob | N | V | norm | tol | AUC-PR | R@1 | R@5 |"
echo "|---|---|---|---|---|---|---|---|---|"
for blob in $blobs; do
  for cfg in $configs; do
    n=${cfg%%:*}; v=${cfg##*:}
    tag=$(echo "$blob" | tr '/' '_')_n${n}_v${v}
    voc=$work/$tag.vocab
    "$vpr" vocab train --model "$model" --blob "$blob" --images "$gp/day_right" --regions "$n" --words "$v" \
      --out "$voc" > "$work/$tag.train.log" 2>&1
    for norm in global intra; do
      for t in day_left night_right; do
        "$vpr" encode --vocab "$voc" --norm "$norm" --images "$gp/$t" --out "$work/$tag.$norm.$t.vdesc" \
          > /dev/null 2>&1
      done
      for tol in 2 3; do
        out=$work/$tag.$norm.tol$tol
        "$vpr" eval --queries "$work/$tag.$norm.day_left.vdesc" --references "$work/$tag.$norm.night_right.vdesc" \
          --tolerance "$tol" --out "$out" --quiet > /dev/null
        auc=$(awk '/^AUC-PR/{print $2}' "$out/summary.txt")
        r1=$(awk '/^Recall@1 /{print $2}' "$out/summary.txt")
        r5=$(awk '/^Recall@5 /{print $2}' "$out/summary.txt")
        echo "| $model | $blob | $n | $v | $norm | $tol | $auc | $r1 | $r5 |"
      done
    done
  done
done
