#!/usr/bin/env bash
# Exit codes of vpr-extractor agree with what the matcher stored, whatever happens to the matcher
# during enrolment (all real executables, separate processes, loopback DDS; issue 8 sections 1, 6).
# Two extractors enrol one folder each into one vpr-matcher with --database while the matcher is
#   pause:    stopped (SIGSTOP) for 3 s, then continued;
#   kill9:    killed (SIGKILL) and restarted on the same database;
#   term:     stopped cleanly (SIGTERM) and restarted on the same database;
#   gone:     killed (SIGKILL) and not restarted until both extractors gave up;
# and, on its own, an extractor of another vocabulary is rejected:
#   rejected: exit 1, the matcher's reason in the summary and in --not-stored.
# The check, for every case: a matcher on the database afterwards stores each frame exactly once
# when its extractor exited 0; when it exited 1, the frames its --not-stored file lists are exactly
# the ones missing (a listed frame may be present only if it is listed unconfirmed: its answer may
# have been lost with the matcher). Nothing is duplicated by the re-sends. The restarts must exit 0.
# Usage: matcher_faults_test.sh BUILD_DIR [CASE...]; exit 77 (CTest: skipped) without the shared data.
set -euo pipefail
bin=$1
shift
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(pause kill9 term gone rejected)
shared=${VPR_SHARED_DIR:-$(dirname "$0")/../../../shared}
gp=$shared/datasets/gardens_point_walking
if [ ! -d "$shared/models/squeezenet1.1_places365" ] || [ ! -d "$gp/day_right" ]; then
  echo "SKIP: needs \$VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR=$shared)"
  exit 77
fi
export VPR_SHARED_DIR=$shared
vpr=$bin/cli/vpr  # the vpr tool lives in cli/ since the CLI11 move
matcher_exe=$bin/matcher/vpr-matcher
extractor_exe=$bin/extractor/vpr-extractor
work=$(mktemp -d)
echo "work dir $work"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -CONT "$p" 2>/dev/null || true; kill -KILL "$p" 2>/dev/null || true; done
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

n=60  # frames per robot
mkdir -p "$work/train" "$work/robot_a" "$work/robot_b"
for i in 000 040 080 120 160; do cp "$gp/day_right/Image$i.jpg" "$work/train/"; done
for i in $(seq 0 $((n - 1))); do
  cp "$gp/day_left/Image$(printf %03d $((i * 3))).jpg" "$work/robot_a/"
  cp "$gp/night_right/Image$(printf %03d $((i * 3 + 1)))".jpg "$work/robot_b/"
done
"$vpr" vocab train --model squeezenet1.1_places365 --blob fire6/concat --regions 100 --words 16 \
  --images "$work/train" --out "$work/v.vocab" > /dev/null 2>&1
"$vpr" vocab train --model squeezenet1.1_places365 --blob fire6/concat --regions 100 --words 8 \
  --images "$work/train" --out "$work/other.vocab" > /dev/null 2>&1

matcher=""
start_matcher() {  # $1 = database, $2 = log
  "$matcher_exe" --vocab "$work/v.vocab" --database "$1" --domain "$domain" --status-period-ms 100 >> "$2" 2>&1 &
  matcher=$!
  pids+=("$matcher")
}
database_size() {
  timeout 30 "$vpr" status --domain "$domain" --timeout-ms 3000 2>/dev/null | sed -n 's/.*database_size \([0-9]*\),.*/\1/p' | head -1
}
extractor() {  # $1 = robot, $2 = vocab, $3 = case dir; extra flags follow
  local robot=$1 vocab=$2 dir=$3
  shift 3
  timeout 120 "$extractor_exe" --vocab "$vocab" --domain "$domain" --workers 1 --images "$work/$robot" --source "$robot" \
    --exit-when-done --stats-interval-ms 0 --max-in-flight 4 --resend-after-ms 500 \
    --not-stored "$dir/$robot.not_stored.csv" "$@" > "$dir/$robot.log" 2>&1
}

# The agreement check: a matcher on the database ($1) now; each extractor's exit code ($2 = robot_a's,
# $3 = robot_b's) against what it stores.
check_agreement() {
  local db=$1 dir=$4
  local -A code=([robot_a]=$2 [robot_b]=$3)
  start_matcher "$db" "$dir/matcher.after.log"
  local found=0
  for robot in robot_a robot_b; do
    local csv=$dir/$robot.not_stored.csv out
    [ -f "$csv" ] || { echo "$robot: no --not-stored file"; cat "$dir/$robot.log"; return 1; }
    out=$(timeout 120 "$vpr" query --vocab "$work/v.vocab" --domain "$domain" --images "$work/$robot" --threads 1 --timeout-ms 20000)
    local frame=0 listed=0
    for f in $(ls "$work/$robot"); do
      local row present=0
      row=$(grep "^$robot,$frame," "$csv" || true)
      grep -q "^$f: best reference [0-9]* (source '$robot' frame $frame," <<< "$out" && present=1
      found=$((found + present))
      [ -n "$row" ] && listed=$((listed + 1))
      if [ $present -eq 1 ] && [ -n "$row" ]; then
        echo "$row" | grep -q ",unconfirmed," ||
          { echo "$robot frame $frame is stored but listed as not stored: $row"; return 1; }
        echo "note: $robot frame $frame stored although unconfirmed (its answer was lost)"
      elif [ $present -eq 0 ] && [ -z "$row" ]; then
        echo "$robot frame $frame ($f) is missing but not listed in $csv"; echo "$out"; cat "$dir/$robot.log"; return 1
      fi
      frame=$((frame + 1))
    done
    if [ "${code[$robot]}" -eq 0 ] && [ $listed -ne 0 ]; then echo "$robot exited 0 but lists $listed frames"; return 1; fi
    if [ "${code[$robot]}" -ne 0 ] && [ $listed -eq 0 ]; then echo "$robot exited ${code[$robot]} but lists nothing"; cat "$dir/$robot.log"; return 1; fi
  done
  local size
  size=$(database_size)
  [ "$size" -eq "$found" ] || { echo "database_size $size but $found distinct frames found: duplicated"; return 1; }
  kill -TERM "$matcher"; wait "$matcher" || true
  echo "agreement: exit codes ${code[robot_a]}/${code[robot_b]}, $found of $((2 * n)) frames stored once each"
}

run_fault() {  # $1 = case
  local c=$1 dir=$work/$1 db=$work/$1/refs.vdb
  mkdir -p "$dir"
  start_matcher "$db" "$dir/matcher.log"
  local timeout=30000
  [ "$c" = gone ] && timeout=4000
  extractor robot_a "$work/v.vocab" "$dir" --finish-timeout-ms $timeout & local a=$!
  extractor robot_b "$work/v.vocab" "$dir" --finish-timeout-ms $timeout & local b=$!
  pids+=($a $b)
  # The fault comes during enrolment, on any machine speed: each extractor is stopped (SIGSTOP) as
  # soon as it has found the matcher, both go on together, and once the journal has grown by a few
  # records (about 25 kB each) both are stopped again, before either can finish; the fault is set
  # up and they go on (SIGCONT) while the matcher is paused or away.
  local journal=$db.journal robots="--not-stored $dir/robot_[ab].not_stored.csv"
  local -A stopped=()
  for _ in $(seq 1 1500); do
    for r in robot_a robot_b; do
      if [ -z "${stopped[$r]:-}" ] && grep -q "matcher found" "$dir/$r.log"; then
        pkill -STOP -f -- "--not-stored $dir/$r.not_stored.csv" || true
        stopped[$r]=1
      fi
    done
    [ ${#stopped[@]} -eq 2 ] && break
    sleep 0.02
  done
  local base
  base=$(stat -c %s "$journal" 2>/dev/null || echo 0)
  pkill -CONT -f -- "$robots" || true
  for _ in $(seq 1 1500); do
    [ "$(stat -c %s "$journal" 2>/dev/null || echo 0)" -ge $((base + 100000)) ] && break
    sleep 0.02
  done
  pkill -STOP -f -- "$robots" || true
  if grep -q "requests sent" "$dir/robot_a.log" || grep -q "requests sent" "$dir/robot_b.log"; then
    pkill -CONT -f -- "$robots" || true
    echo "$c: an extractor had finished before the fault (journal $(stat -c %s "$journal" 2>/dev/null) bytes)"; return 1
  fi
  case $c in
    pause) kill -STOP "$matcher"; pkill -CONT -f -- "$robots"; sleep 3; kill -CONT "$matcher" ;;
    kill9) kill -KILL "$matcher"; wait "$matcher" || true; pkill -CONT -f -- "$robots"; sleep 1
           start_matcher "$db" "$dir/matcher.log" ;;
    term) kill -TERM "$matcher"; wait "$matcher" || true; pkill -CONT -f -- "$robots"; sleep 1
          start_matcher "$db" "$dir/matcher.log" ;;
    gone) kill -KILL "$matcher"; wait "$matcher" || true; pkill -CONT -f -- "$robots" ;;
  esac
  local ca=0 cb=0
  wait $a || ca=$?
  wait $b || cb=$?
  echo "$c: re-sent $(sed -n 's/.*requests sent [0-9]* (re-sent \([0-9]*\)).*/\1/p' "$dir/robot_a.log") (robot_a)," \
    "$(sed -n 's/.*requests sent [0-9]* (re-sent \([0-9]*\)).*/\1/p' "$dir/robot_b.log") (robot_b)"
  if [ "$c" != gone ]; then
    [ $ca -eq 0 ] && [ $cb -eq 0 ] || { echo "$c: extractors exited $ca/$cb"; cat "$dir"/robot_*.log; return 1; }
    kill -TERM "$matcher"; wait "$matcher" || true
  fi
  grep -A20 "requests sent" "$dir/robot_a.log"
  check_agreement "$db" $ca $cb "$dir"
}

run_rejected() {
  local dir=$work/rejected
  mkdir -p "$dir"
  start_matcher "$dir/refs.vdb" "$dir/matcher.log"
  local code=0
  extractor robot_a "$work/other.vocab" "$dir" --finish-timeout-ms 10000 || code=$?
  kill -TERM "$matcher"; wait "$matcher" || true
  cat "$dir/robot_a.log" | grep -A10 "requests sent"
  [ $code -eq 1 ] || { echo "rejected: exit $code, expected 1"; cat "$dir/robot_a.log"; return 1; }
  grep -q "robot_a enrolments: stored 0 (duplicates already stored 0), rejected $n, unconfirmed 0, failed 0" \
    "$dir/robot_a.log" || { echo "rejected: summary counts"; cat "$dir/robot_a.log"; return 1; }
  grep -q "^  rejected $n: .*vocabulary" "$dir/robot_a.log" || { echo "rejected: no grouped reason"; return 1; }
  [ "$(grep -c ',rejected,1,.*vocabulary' "$dir/robot_a.not_stored.csv")" -eq $n ] ||
    { echo "rejected: --not-stored"; cat "$dir/robot_a.not_stored.csv"; return 1; }
}

for c in "${cases[@]}"; do
  echo "=== $c"
  if [ "$c" = rejected ]; then run_rejected; else run_fault "$c"; fi
done
echo "PASS: ${cases[*]}"
