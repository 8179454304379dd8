#!/usr/bin/env bash
# Two vpr-extractor processes enrol at once into one vpr-matcher (all separate processes, loopback
# DDS). Checks: both exit 0, the database holds every frame of both, each reference keeps its
# source, and querying with either folder finds that folder's own frames (exact same images).
# Exit 77 (CTest: skipped) without the shared model and Gardens Point.
set -euo pipefail
bin=$1   # build folder
shared=${VPR_SHARED_DIR:-$(dirname "$0")/../../../shared}
gp=$shared/datasets/gardens_point_walking
if [ ! -d "$shared/models/squeezenet1.1_places365" ] || [ ! -d "$gp/day_right" ]; then
  echo "SKIP: needs \$VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR=$shared)"
  exit 77
fi
export VPR_SHARED_DIR=$shared
vpr=$bin/cli/vpr
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

# A DDS domain of our own: the same lock files as the C++ integration tests.
domain=""
for d in $(seq $((120 + $$ % 80)) 232) $(seq 120 232); do
  exec 9>"/tmp/vpr_dds_domain_$d.lock"
  if flock -n 9; then domain=$d; break; fi
done
[ -n "$domain" ] || { echo "no free DDS domain"; exit 1; }

mkdir -p "$work/train" "$work/robot_a" "$work/robot_b"
for i in 000 040 080 120 160; do cp "$gp/day_right/Image$i.jpg" "$work/train/"; done
for i in 010 020 030 050 060 070; do cp "$gp/day_left/Image$i.jpg" "$work/robot_a/"; done
for i in 100 110 130 140 150 170 190; do cp "$gp/night_right/Image$i.jpg" "$work/robot_b/"; done
"$vpr" vocab train --model squeezenet1.1_places365 --blob fire6/concat --regions 100 --words 16 \
  --images "$work/train" --out "$work/v.vocab" > /dev/null 2>&1

"$bin/matcher/vpr-matcher" --vocab "$work/v.vocab" --domain "$domain" --id two-extractors --status-period-ms 100 \
  > "$work/matcher.log" 2>&1 &
pids+=($!)
"$bin/extractor/vpr-extractor" --vocab "$work/v.vocab" --domain "$domain" --workers 1 --images "$work/robot_a" \
  --source robot_a --role reference --exit-when-done --stats-interval-ms 0 > "$work/a.log" 2>&1 &
a=$!
"$bin/extractor/vpr-extractor" --vocab "$work/v.vocab" --domain "$domain" --workers 1 --images "$work/robot_b" \
  --source robot_b --role reference --exit-when-done --stats-interval-ms 0 > "$work/b.log" 2>&1 &
b=$!
pids+=($a $b)
fail=0
wait $a || { echo "extractor robot_a failed:"; cat "$work/a.log"; fail=1; }
wait $b || { echo "extractor robot_b failed:"; cat "$work/b.log"; fail=1; }
[ $fail -eq 0 ] || exit 1
grep -q "robot_a (folder, reference): received 6, encoded 6, published 6" "$work/a.log" || { cat "$work/a.log"; exit 1; }
grep -q "robot_b (folder, reference): received 7, encoded 7, published 7" "$work/b.log" || { cat "$work/b.log"; exit 1; }

# The status is periodic (every 100 ms here): the first one a new `vpr status` hears may predate the
# last enrolments, so ask again until it is current (the extractors' exit already proves every frame
# was acknowledged by the matcher).
for attempt in $(seq 1 50); do
  status=$("$vpr" status --domain "$domain")
  echo "$status" | grep -q "database_size 13," && break
  sleep 0.1
done
echo "$status"
echo "$status" | grep -q "database_size 13," || { echo "expected 13 references"; cat "$work/matcher.log"; exit 1; }

# Each folder's images, queried, find their own frame of their own source (identical images).
for robot in robot_a robot_b; do
  out=$("$vpr" query --vocab "$work/v.vocab" --domain "$domain" --images "$work/$robot" --workers 1)
  echo "$out"
  n=$(ls "$work/$robot" | wc -l)
  frame=0
  for f in $(ls "$work/$robot"); do
    grep -q "^$f: best reference [0-9]* (source '$robot' frame $frame," <<< "$out" ||
      { echo "query $f: expected source $robot frame $frame"; exit 1; }
    frame=$((frame + 1))
  done
  [ "$frame" -eq "$n" ]
done
echo "PASS: two extractors enrolled 6 + 7 references concurrently; every query found its own frame"
