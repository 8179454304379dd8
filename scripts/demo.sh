#!/usr/bin/env bash
# The main job: vpr-matcher and vpr-extractor as separate processes on loopback DDS. Enrols Gardens
# Point night_right as references, streams day_left as queries, prints each query's best match and
# score, then AUC-PR and Recall@1 and the decision table of issue 12 (single image re-ranked + margin,
# sequence L=10 + margin) from the services' answers — and checks they equal the offline `vpr eval`
# of the same settings.
# Installs dependencies and builds the three programs first (scripts/setup.sh), in the same build
# folder as scripts/test.sh and with the same settings (tests on), so either may run first.
# Environment: VPR_SHARED_DIR (default ../shared), BUILD_DIR (default build), TOLERANCE (2),
#              BLOB / REGIONS / WORDS / NORM (default: the shipped defaults), VPR_DEMO_DOMAIN.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
"$root/scripts/setup.sh" "$build" vpr vpr-matcher vpr-extractor

export VPR_SHARED_DIR=${VPR_SHARED_DIR:-$root/../shared}
gp=$VPR_SHARED_DIR/datasets/gardens_point_walking
[ -d "$gp/day_left" ] || { echo "demo: Gardens Point not found in $gp (set VPR_SHARED_DIR)" >&2; exit 1; }
vpr=$build/cli/vpr
matcher=$build/matcher/vpr-matcher
extractor=$build/extractor/vpr-extractor
model=squeezenet1.1_places365
tol=${TOLERANCE:-2}
norm=${NORM:-global}
domain=${VPR_DEMO_DOMAIN:-$((100 + $$ % 100))}
work=$build/demo
mkdir -p "$work"

# 1. Vocabulary from day_right (never queried), cached per setting.
train_args=(--model "$model")
[ -n "${BLOB:-}" ] && train_args+=(--blob "$BLOB")
[ -n "${REGIONS:-}" ] && train_args+=(--regions "$REGIONS")
[ -n "${WORDS:-}" ] && train_args+=(--words "$WORDS")
vocab=$work/gp_$(echo "${BLOB:-default}_${REGIONS:-d}_${WORDS:-d}" | tr '/' '_').vocab
if [ ! -s "$vocab" ]; then
  echo "== learning the vocabulary from day_right"
  "$vpr" vocab train "${train_args[@]}" --images "$gp/day_right" --out "$vocab"
fi
"$vpr" vocab info "$vocab" | tr '\n' ' '; echo

# 2. The matcher, in the background; stopped (SIGTERM, clean shutdown) whatever happens.
fastdds shm clean > /dev/null 2>&1 || true
echo "== starting vpr-matcher on DDS domain $domain (loopback profile)"
"$matcher" --vocab "$vocab" --domain "$domain" --id demo-matcher > "$work/matcher.log" 2>&1 &
matcher_pid=$!
cleanup() {
  if kill -0 "$matcher_pid" 2>/dev/null; then
    kill -TERM "$matcher_pid"
    wait "$matcher_pid" || true
  fi
}
trap cleanup EXIT

# 3. Enrol night_right, then 4. stream day_left as queries (separate extractor processes).
echo "== vpr-extractor: enrolling night_right"
"$extractor" --vocab "$vocab" --norm "$norm" --domain "$domain" --images "$gp/night_right" --source night_right \
  --role reference --exit-when-done --stats-interval-ms 0
echo "== vpr-extractor: querying with day_left"
# Any number of workers: each input's queries leave in frame order, which the matcher's sequence of
# day_left needs (a frame arriving after a later one restarts the sequence; docs/dds.md, Decisions).
"$extractor" --vocab "$vocab" --norm "$norm" --domain "$domain" --images "$gp/day_left" --source day_left \
  --role query --answers-csv "$work/answers.csv" --exit-when-done --stats-interval-ms 0

# 5. Each query's best match and the accuracy of the services' answers.
echo "== answers of the services"
"$vpr" eval --answers "$work/answers.csv" --tolerance "$tol" --out "$work/services" | tee "$work/services.txt"
cleanup
echo "== vpr-matcher stopped"; tail -n 3 "$work/matcher.log"

# 6. The offline evaluation of the same settings must give the same numbers.
echo "== offline vpr eval, same vocabulary and settings"
"$vpr" eval --vocab "$vocab" --norm "$norm" --queries "$gp/day_left" --references "$gp/night_right" \
  --tolerance "$tol" --sequence 10 --out "$work/offline" --quiet | tee "$work/offline.txt"
services=$(grep -E '^(AUC-PR|Recall@1) ' "$work/services.txt")
offline=$(grep -E '^(AUC-PR|Recall@1) ' "$work/offline.txt")
if [ "$services" = "$offline" ]; then
  echo "== services and offline evaluation agree: $(echo $services)"
else
  echo "== MISMATCH: services [$services] vs offline [$offline]" >&2
  exit 1
fi

# 7. The decisions of issue 12 (section 4) from the services' answers, and the same check: every
# decision variable's AUC-PR, R@1, R@100P, max F1 and threshold at precision 0.99 (R@5 and R@10 of
# the sequences are not compared: an answer carries the best sequence only).
decision_rows() { awk '$1 ~ /^(cosine|reranked|margin|sequence|sequence-margin)$/ && NF == 9 {print $1, $2, $3, $6, $7, $8}' "$1"; }
echo "== issue 12, section 4, from the services' answers (day_left -> night_right, tolerance $tol)"
decision_rows "$work/services.txt" | awk '
  BEGIN { printf "%-36s %7s %6s %7s\n", "decision", "AUC-PR", "R@1", "R@100P" }
  $1 == "margin" { printf "%-36s %7s %6s %7s\n", "single image, re-ranked, margin", $2, $3, $4 }
  $1 == "sequence-margin" { printf "%-36s %7s %6s %7s\n", "sequence L=10, margin", $2, $3, $4 }'
services_decisions=$(decision_rows "$work/services.txt")
offline_decisions=$(decision_rows "$work/offline.txt")
if [ -n "$services_decisions" ] && [ "$services_decisions" = "$offline_decisions" ]; then
  echo "== services and offline decisions agree ($(echo "$services_decisions" | awk '{print $1}' | tr '\n' ' '))"
else
  echo "== MISMATCH of the decisions: services" >&2
  echo "$services_decisions" >&2
  echo "   offline" >&2
  echo "$offline_decisions" >&2
  exit 1
fi
