#!/usr/bin/env bash
# installed_job_test.sh's stage run with the trees hidden: BIN (the prefix's bin/) WORK DOMAIN.
set -euo pipefail
bin=$1; work=$2; domain=$3
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
"$bin/vpr" vocab train --model squeezenet1.1_places365 --blob fire6/concat --regions 100 --words 16 \
  --images "$work/train" --out "$work/v.vocab" > "$work/train.log" 2>&1 || { cat "$work/train.log"; exit 1; }
"$bin/vpr-matcher" --vocab "$work/v.vocab" --domain "$domain" --id installed --status-period-ms 100 \
  > "$work/matcher.log" 2>&1 &
matcher=$!
pids+=($matcher)
"$bin/vpr-extractor" --vocab "$work/v.vocab" --domain "$domain" --workers 1 --images "$work/robot" \
  --source robot --role reference --exit-when-done --stats-interval-ms 0 > "$work/extractor.log" 2>&1 ||
  { echo "extractor failed:"; cat "$work/extractor.log" "$work/matcher.log"; exit 1; }
grep -q "robot (folder, reference): received 5, encoded 5, published 5" "$work/extractor.log" ||
  { cat "$work/extractor.log"; exit 1; }
out=$("$bin/vpr" query --vocab "$work/v.vocab" --domain "$domain" --images "$work/robot" --threads 1)
echo "$out"
frame=0
for f in $(ls "$work/robot"); do
  echo "$out" | grep -q "^$f: best reference [0-9]* (source 'robot' frame $frame," ||
    { echo "FAIL: query $f: expected source robot frame $frame"; exit 1; }
  frame=$((frame + 1))
done
[ "$frame" -eq 5 ]
kill -TERM "$matcher"
wait "$matcher" || { echo "FAIL: matcher exit $?"; cat "$work/matcher.log"; exit 1; }
pids=()
echo "PASS: the installed programs enrolled and found all 5 frames"
