#!/usr/bin/env bash
# The decision tables of docs/results.md (issue 12, section 4): every decision variable of `vpr eval`
# (cosine, re-ranked, margin, sequence, sequence margin) on three Gardens Point pairings, tolerance 2
# and 3, over three k-means seeds, at the shipped default (fire7/concat, N=400, V=256, global).
#   pairing                       vocabulary from
#   day_left    -> night_right    day_right   (the paper's; defaults were chosen here)
#   day_right   -> night_right    day_left
#   night_right -> day_left       day_right
# Each traverse is encoded once per vocabulary (cached in WORK_DIR); the evaluations read the
# descriptor files. Prints Markdown tables: per seed, then the mean over seeds.
# Usage: scripts/decision_tables.sh [BUILD_DIR] [WORK_DIR]   (default build/, build/decisions)
# Environment: VPR_SHARED_DIR (default ../shared), SEEDS (default "20190101 1 2"), EVAL_ARGS (extra
# `vpr eval` flags, e.g. "--rerank-weight 2"), TOLERANCES (default "2 3").
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
work=${2:-$build/decisions}
mkdir -p "$work"
export VPR_SHARED_DIR=${VPR_SHARED_DIR:-$root/../shared}
gp=$VPR_SHARED_DIR/datasets/gardens_point_walking
vpr=$build/cli/vpr
seeds=${SEEDS:-"20190101 1 2"}
tolerances=${TOLERANCES:-"2 3"}
[ -x "$vpr" ] || { echo "build first: $vpr not found" >&2; exit 1; }
[ -d "$gp/day_left" ] || { echo "Gardens Point not found under $gp (set VPR_SHARED_DIR)" >&2; exit 1; }

# query reference vocabulary-traverse
pairings=("day_left night_right day_right" "day_right night_right day_left" "night_right day_left day_right")

# 1. Vocabularies and descriptor files (skipped when present).
for seed in $seeds; do
  for p in "${pairings[@]}"; do
    read -r q r v <<< "$p"
    voc=$work/$v.$seed.vocab
    if [ ! -s "$voc" ]; then
      "$vpr" vocab train --model squeezenet1.1_places365 --images "$gp/$v" --seed "$seed" --out "$voc" \
        > "$work/$v.$seed.train.log" 2>&1
    fi
    for t in "$q" "$r"; do
      out=$work/$v.$seed.$t.vdesc
      [ -s "$out" ] || "$vpr" encode --vocab "$voc" --images "$gp/$t" --out "$out" > "$work/$v.$seed.$t.log" 2>&1
    done
  done
done

# 2. Evaluations; decisions.csv rows: decision,auc,r1,r5,r10,r100p,maxf1,precision,threshold,recall,
#    open_unknown,open_declared_known,...
for tol in $tolerances; do
  for p in "${pairings[@]}"; do
    read -r q r v <<< "$p"
    echo
    echo "### $q -> $r (vocabulary from $v), tolerance $tol"
    echo
    echo "| decision | seed | AUC-PR | R@1 | R@5 | R@100P | max F1 | threshold (P>=0.99) | open set: unknown declared known |"
    echo "|---|---|---|---|---|---|---|---|---|"
    rows=$work/rows.$q.$r.$tol.csv
    : > "$rows"
    for seed in $seeds; do
      out=$work/eval.$q.$r.$v.$seed.tol$tol
      # shellcheck disable=SC2086
      "$vpr" eval --queries "$work/$v.$seed.$q.vdesc" --references "$work/$v.$seed.$r.vdesc" --tolerance "$tol" \
        --sequence 10 --open-set --out "$out" --quiet ${EVAL_ARGS:-} > /dev/null
      tail -n +2 "$out/decisions.csv" | sed "s/^/$seed,/" >> "$rows"
    done
    # seed,decision,auc,r1,r5,r10,r100p,maxf1,precision,threshold,recall,unknown,declared,...
    awk -F, '{
        printf "| %s | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.4f | %d / %d |\n", $2, $1, $3, $4, $5, $7, $8, $10, $13, $12
        n[$2]++; auc[$2] += $3; r1[$2] += $4; r5[$2] += $5; r100[$2] += $7; f1[$2] += $8; dk[$2] += $13; un[$2] += $12
        if (!($2 in seen)) { seen[$2] = 1; order[++k] = $2 }
      } END {
        for (i = 1; i <= k; i++) { d = order[i]
          printf "| **%s** | mean | **%.3f** | **%.3f** | %.3f | **%.3f** | %.3f | | %d / %d |\n", d, auc[d] / n[d], r1[d] / n[d], r5[d] / n[d], r100[d] / n[d], f1[d] / n[d], dk[d], un[d] }
      }' "$rows"
  done
done
