#!/usr/bin/env bash
# vpr-extractor's roles and status with the real executables (separate processes, loopback DDS;
# issue 11 sections 3 and 4):
#   refusal: a live camera without --role is refused at start, naming the input and the choices;
#   map:     two robots map while localising into one vpr-matcher (--role map): robot_a maps day_right,
#            then robot_b maps night_right (the same 20 places at night): every frame of both is
#            enrolled (the summary says so, the matcher holds 40), and robot_b's frames, looking for
#            other robots' places, find robot_a's (best match at the same place +-1, for most of them);
#   status:  an extractor left running after its folder prints, through `vpr status`, beside the
#            matcher: its input with received / encoded / published / confirmed counts.
# Usage: extractor_roles_test.sh BUILD_DIR; exit 77 (CTest: skipped) without the shared data.
set -euo pipefail
bin=$1
shared=${VPR_SHARED_DIR:-$(dirname "$0")/../../../shared}
gp=$shared/datasets/gardens_point_walking
if [ ! -d "$shared/models/squeezenet1.1_places365" ] || [ ! -d "$gp/day_right" ]; then
  echo "SKIP: needs \$VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR=$shared)"
  exit 77
fi
export VPR_SHARED_DIR=$shared
vpr=$bin/cli/vpr
extractor_exe=$bin/extractor/vpr-extractor
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  [ -n "${VPR_KEEP_WORK:-}" ] || rm -rf "$work"
}
trap cleanup EXIT

domain=""
for d in $(seq $((120 + $$ % 80)) 232) $(seq 120 232); do
  exec 9>"/tmp/vpr_dds_domain_$d.lock"
  if flock -n 9; then domain=$d; break; fi
done
[ -n "$domain" ] || { echo "no free DDS domain"; exit 1; }

n=20  # places per robot: every 10th frame
mkdir -p "$work/train" "$work/robot_a" "$work/robot_b" "$work/robot_c"
for i in 005 045 085 125 165; do cp "$gp/day_left/Image$i.jpg" "$work/train/"; done
for i in $(seq 0 $((n - 1))); do
  f=$(printf %03d $((i * 10)))
  cp "$gp/day_right/Image$f.jpg" "$work/robot_a/"
  cp "$gp/night_right/Image$f.jpg" "$work/robot_b/"
done
for i in 003 013 023; do cp "$gp/day_left/Image$i.jpg" "$work/robot_c/"; done
"$vpr" vocab train --model squeezenet1.1_places365 --blob fire6/concat --regions 100 --words 16 \
  --images "$work/train" --out "$work/v.vocab" > /dev/null 2>&1

echo "=== refusal"
code=0
"$extractor_exe" --vocab "$work/v.vocab" --domain "$domain" --dds-camera front > "$work/refusal.log" 2>&1 || code=$?
[ $code -eq 2 ] || { echo "a live camera without --role: exit $code, expected 2"; cat "$work/refusal.log"; exit 1; }
grep -q -- "--dds-camera front is a live camera: choose its role with --role after it: reference" "$work/refusal.log" ||
  { echo "refusal message"; cat "$work/refusal.log"; exit 1; }

"$bin/matcher/vpr-matcher" --vocab "$work/v.vocab" --domain "$domain" --id roles --status-period-ms 100 \
  > "$work/matcher.log" 2>&1 &
pids+=($!)

echo "=== map"
# Each robot's map requests look for the other robot's places (--exclude-source: a loop closure across
# robots; its own frames are still enrolled, and found by the other).
for robot in robot_a robot_b; do
  timeout 120 "$extractor_exe" --vocab "$work/v.vocab" --domain "$domain" --images "$work/$robot" --source "$robot" \
    --role map --exclude-source "$robot" --answers-csv "$work/$robot.csv" --exit-when-done --stats-interval-ms 0 \
    > "$work/$robot.log" 2>&1 || { echo "$robot: exit $?"; cat "$work/$robot.log"; exit 1; }
  grep -q "$robot map requests: answered $n (enrolled $n, known places not enrolled 0), rejected 0, unconfirmed 0, failed 0" \
    "$work/$robot.log" || { echo "$robot: summary"; cat "$work/$robot.log"; exit 1; }
  # The answers CSV says the same per frame: column 20 (enrolled) is 1 on each query's first line.
  enrolled=$(awk -F, 'NR > 1 && ($5 == 1 || $5 == "") && $20 == 1' "$work/$robot.csv" | wc -l)
  [ "$enrolled" -eq $n ] || { echo "$robot: $enrolled of $n frames enrolled in its answers CSV"; cat "$work/$robot.csv"; exit 1; }
done
size=$(timeout 30 "$vpr" status --domain "$domain" --timeout-ms 5000 | sed -n 's/.*database_size \([0-9]*\),.*/\1/p' | head -1)
[ "$size" -eq $((2 * n)) ] || { echo "database_size $size, expected $((2 * n))"; exit 1; }
# robot_b's best matches (rank 1): robot_a's frame at the same place (+-1) for most of them.
found=$(awk -F, -v n=$n 'NR > 1 && $5 == 1 && $7 == "robot_a" { d = $8 - $2; if (d >= -1 && d <= 1) c++ } END { print c + 0 }' \
  "$work/robot_b.csv")
echo "robot_b frames whose best match is robot_a's place: $found of $n"
[ "$found" -ge $((n / 2)) ] || { echo "robot_b found robot_a's places $found times of $n"; cat "$work/robot_b.csv"; exit 1; }
# robot_a mapped first, looking only for other robots' places: there were none, so no match at all.
if awk -F, 'NR > 1 && $7 != ""' "$work/robot_a.csv" | grep -q .; then
  echo "robot_a matched something although it mapped first"; cat "$work/robot_a.csv"; exit 1
fi

echo "=== status"
"$extractor_exe" --vocab "$work/v.vocab" --domain "$domain" --images "$work/robot_c" --source robot_c --role reference \
  --stats-interval-ms 0 --status-period-ms 100 > "$work/robot_c.log" 2>&1 &
c=$!
pids+=($c)
for _ in $(seq 1 600); do grep -q "all folder/video input delivered" "$work/robot_c.log" && break; sleep 0.1; done
sleep 0.5  # a status period after the last answer
timeout 30 "$vpr" status --domain "$domain" --timeout-ms 5000 --listen-ms 1500 > "$work/status.txt"
cat "$work/status.txt"
grep -q "^matcher roles shard 0 of 1 participant .*database_size $((2 * n + 3))," "$work/status.txt" ||
  { echo "status: the matcher"; exit 1; }
grep -q "^extractor vpr-extractor-.* participant .*: 1 inputs, uptime_ms " "$work/status.txt" ||
  { echo "status: no extractor"; exit 1; }
grep -q "^  robot_c (reference): received 3, encoded 3, published 3, confirmed 3, dropped 0, lost 0, failed 0, rejected 0," \
  "$work/status.txt" || { echo "status: robot_c's counts"; cat "$work/robot_c.log"; exit 1; }
kill -INT $c
code=0
wait $c || code=$?
[ $code -eq 0 ] || { echo "robot_c: exit $code after SIGINT"; cat "$work/robot_c.log"; exit 1; }
echo "PASS: refusal, map (robot_b found robot_a's places $found of $n), status"
