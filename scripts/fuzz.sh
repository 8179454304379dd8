#!/usr/bin/env bash
# Runs every libFuzzer target (tests/fuzz, docs/fuzzing.md) for a bounded time, one after the other
# (one core: the others stay free), and prints the executions of each. Not part of CI, which runs
# the short smoke tests (ctest -R fuzz) instead.
# Usage: scripts/fuzz.sh [--smoke] [SECONDS] [TARGET ...]   (default: 60 s each, every target)
#   BUILD_DIR (default build/): the main build; its vpr_fuzz target builds BUILD_DIR/fuzz with clang.
#   Each target's corpus grows in BUILD_DIR/fuzz/corpus/TARGET, started from BUILD_DIR/fuzz/seeds/TARGET;
#   a crash, leak or timeout is written to BUILD_DIR/fuzz/findings/TARGET-* and fails the run.
#   --smoke: no build, and a fresh corpus that is thrown away (what the CTest does).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
fuzz=$build/fuzz
smoke=0
if [ "${1:-}" = "--smoke" ]; then smoke=1; shift; fi
seconds=${1:-60}
[ $# -gt 0 ] && shift
if [ $smoke = 0 ]; then cmake --build "$build" --target vpr_fuzz; fi
[ -f "$fuzz/targets.txt" ] || { echo "fuzz.sh: no fuzz build in $fuzz (configure with clang++ installed)" >&2; exit 1; }
targets=("$@")
[ ${#targets[@]} -gt 0 ] || read -r -a targets < "$fuzz/targets.txt"
mkdir -p "$fuzz/findings" "$fuzz/logs"
status=0
for t in "${targets[@]}"; do
  if [ $smoke = 1 ]; then
    corpus=$(mktemp -d)
  else
    corpus=$fuzz/corpus/$t
    mkdir -p "$corpus"
  fi
  log=$fuzz/logs/$t.log
  if "$fuzz/fuzz_$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 \
       -artifact_prefix="$fuzz/findings/$t-" "$corpus" "$fuzz/seeds/$t" > "$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
  printf '%-24s %-7s %10s executions in %s s, corpus %s inputs\n' "$t" "$result" "${execs:-?}" "$seconds" \
    "$(ls "$corpus" | wc -l)"
  [ $result = ok ] || tail -40 "$log"
  [ $smoke = 0 ] || rm -rf "$corpus"
done
exit $status
