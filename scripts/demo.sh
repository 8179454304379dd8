#!/usr/bin/env bash
# The main job: vpr-matcher and vpr-extractor as separate processes on loopback DDS. Enrols Gardens
# Point night_right as references, streams day_left as queries, prints each query's best match and
# score, then AUC-PR and Recall@1 and the decision table of issue 12 (single image re-ranked + margin,
# sequence L=10 + margin) from the services' answers — and checks they equal the offline `vpr eval`
# of the same settings.
# Installs dependencies and builds the three programs first (scripts/setup.sh), in the same build
# folder as scripts/test.sh and with the same settings (tests on), so either may run first.
# SECURE=1 runs the same demo under DDS-Security (docs/security.md): credentials for this run are made
# with deploy/security/make_credentials.sh into a temporary folder (removed at exit) for the matcher, a
# mapper (the extractor that enrols), a localiser (the one that queries), an admin and an observer (the
# `vpr` commands of its security checks), every participant gets --security, and after the queries it
# checks that a participant without credentials and the localiser cannot change the map.
# Environment: VPR_SHARED_DIR (default ../shared), BUILD_DIR (default build), TOLERANCE (2),
#              BLOB / REGIONS / WORDS / NORM (default: the shipped defaults), VPR_DEMO_DOMAIN, SECURE.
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
secure=${SECURE:-0}
[ "$secure" = 0 ] || [ "$secure" = 1 ] || { echo "demo: SECURE='$secure' is not 0 or 1" >&2; exit 2; }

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

# 2. SECURE=1: one credentials folder per participant (its certificate, key and permissions), made for
# this run and this domain only; the folder holds the CA keys too, so it is removed at exit.
matcher_security=() mapper_security=() localiser_security=() credentials=""
if [ "$secure" = 1 ]; then
  credentials=$(mktemp -d "${TMPDIR:-/tmp}/vpr_demo_security.XXXXXX")
  "$root/deploy/security/make_credentials.sh" --domains "$domain" "$credentials" demo-matcher:matcher \
    night-extractor:mapper day-extractor:localiser demo-admin:admin demo-observer:observer > "$work/credentials.log"
  echo "== DDS-Security: $(tail -n 1 "$work/credentials.log")"
  participants=$credentials/participants
  matcher_security=(--security "$participants/demo-matcher")
  mapper_security=(--security "$participants/night-extractor")
  localiser_security=(--security "$participants/day-extractor")
fi

# 3. The matcher, in the background; stopped (SIGTERM, clean shutdown) whatever happens.
fastdds shm clean > /dev/null 2>&1 || true
echo "== starting vpr-matcher on DDS domain $domain (loopback profile${credentials:+, secured})"
"$matcher" --vocab "$vocab" --domain "$domain" --id demo-matcher "${matcher_security[@]}" > "$work/matcher.log" 2>&1 &
matcher_pid=$!
cleanup() {
  if kill -0 "$matcher_pid" 2>/dev/null; then
    kill -TERM "$matcher_pid"
    wait "$matcher_pid" || true
  fi
}
on_exit() {
  cleanup
  [ -z "$credentials" ] || rm -rf "$credentials"
}
trap on_exit EXIT

# 4. Enrol night_right, then 5. stream day_left as queries (separate extractor processes).
echo "== vpr-extractor: enrolling night_right"
"$extractor" --vocab "$vocab" --norm "$norm" --domain "$domain" --images "$gp/night_right" --source night_right \
  --role reference --exit-when-done --stats-interval-ms 0 "${mapper_security[@]}"
echo "== vpr-extractor: querying with day_left"
# Any number of workers: each input's queries leave in frame order, which the matcher's sequence of
# day_left needs (a frame arriving after a later one restarts the sequence; docs/dds.md, Decisions).
"$extractor" --vocab "$vocab" --norm "$norm" --domain "$domain" --images "$gp/day_left" --source day_left \
  --role query --answers-csv "$work/answers.csv" --exit-when-done --stats-interval-ms 0 "${localiser_security[@]}"

# SECURE=1: nobody without the rights changes the map (the observer's status before and after).
if [ "$secure" = 1 ]; then
  echo "== DDS-Security checks"
  map_size() {
    "$vpr" status --domain "$domain" --security "$participants/demo-observer" --listen-ms 200 > "$work/status.txt"
    sed -n 's/^matcher demo-matcher .*database_size \([0-9]*\),.*/\1/p' "$work/status.txt"
  }
  before=$(map_size)
  [ -n "$before" ] || { echo "== the observer heard no matcher status:" >&2; cat "$work/status.txt" >&2; exit 1; }
  echo "observer: matcher demo-matcher holds $before references"
  if "$vpr" remove --source night_right --domain "$domain" --security none --timeout-ms 3000 \
      > "$work/outsider.txt" 2>&1; then
    echo "== MISMATCH: a participant without credentials removed references:" >&2; cat "$work/outsider.txt" >&2; exit 1
  fi
  echo "no credentials: vpr remove --source night_right: $(tail -n 1 "$work/outsider.txt" | cut -c1-110)"
  if "$vpr" remove --source night_right --domain "$domain" "${localiser_security[@]}" --timeout-ms 3000 \
      > "$work/localiser.txt" 2>&1; then
    echo "== MISMATCH: the localiser removed references:" >&2; cat "$work/localiser.txt" >&2; exit 1
  fi
  echo "localiser: vpr remove --source night_right: $(tail -n 1 "$work/localiser.txt" | cut -c1-110)"
  "$vpr" remove --source not_enrolled --domain "$domain" --security "$participants/demo-admin" --timeout-ms 10000 |
    sed 's/^/admin: vpr remove --source not_enrolled: /'
  after=$(map_size)
  if [ "$after" != "$before" ]; then
    echo "== MISMATCH: the map changed from $before to $after references" >&2; exit 1
  fi
  echo "== the map is unchanged ($after references); $(grep -o 'refused_participants [0-9]*' "$work/status.txt")"
fi

# 6. Each query's best match and the accuracy of the services' answers.
echo "== answers of the services"
"$vpr" eval --answers "$work/answers.csv" --tolerance "$tol" --out "$work/services" | tee "$work/services.txt"
cleanup
echo "== vpr-matcher stopped"; tail -n 3 "$work/matcher.log"

# 7. The offline evaluation of the same settings must give the same numbers.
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

# 8. The decisions of issue 12 (section 4) from the services' answers, and the same check: every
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
