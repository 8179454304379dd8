#!/usr/bin/env bash
# The pipeline secured end to end (issue 10, section 4), real executables over loopback DDS, with
# credentials from deploy/security/make_credentials.sh (its shipped governance): a vpr-matcher with a
# matcher certificate; a vpr-extractor with a mapper's enrols 6 images; a participant without
# credentials, a mapper certificate of another CA and the localiser trying to enrol are all refused and
# store nothing; the localiser's queries (vpr query, and vpr-extractor --answers-csv) find each image's
# own reference; an observer's `vpr status` sees the 6 references and the refused participants, and
# `vpr status` without credentials hears no matcher.
# Exit 77 (CTest: skipped) without openssl, the shared model or Gardens Point.
set -euo pipefail
bin=$1      # build folder
script=$2   # deploy/security/make_credentials.sh
shared=${VPR_SHARED_DIR:-$(dirname "$0")/../../../shared}
gp=$shared/datasets/gardens_point_walking
if ! command -v openssl > /dev/null; then echo "SKIP: openssl not found (Debian: openssl)"; exit 77; fi
if [ ! -d "$shared/models/squeezenet1.1_places365" ] || [ ! -d "$gp/day_right" ]; then
  echo "SKIP: needs \$VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR=$shared)"
  exit 77
fi
export VPR_SHARED_DIR=$shared
unset VPR_DDS_SECURITY  # every participant below says what it runs with
vpr=$bin/cli/vpr
extractor=$bin/extractor/vpr-extractor
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "--- $f"; cat "$f"; done; exit 1; }

# A DDS domain of our own: the same lock files as the C++ tests.
domain=""
for d in $(seq $((120 + $$ % 80)) 232) $(seq 120 232); do
  exec 9>"/tmp/vpr_dds_domain_$d.lock"
  if flock -n 9; then domain=$d; break; fi
done
[ -n "$domain" ] || { echo "no free DDS domain"; exit 1; }

bash "$script" --domains "$domain" "$work/ca" m1:matcher robot1:mapper tablet:localiser obs1:observer > "$work/ca.log"
bash "$script" --domains "$domain" "$work/rogue" robot1:mapper > "$work/rogue_ca.log"  # another CA, same name
creds=$work/ca/participants

mkdir -p "$work/train" "$work/robot"
for i in 000 040 080 120 160; do cp "$gp/day_right/Image$i.jpg" "$work/train/"; done
for i in 010 020 030 050 060 070; do cp "$gp/day_left/Image$i.jpg" "$work/robot/"; done
"$vpr" vocab train --model squeezenet1.1_places365 --blob fire6/concat --regions 100 --words 16 \
  --images "$work/train" --out "$work/v.vocab" > /dev/null 2>&1

"$bin/matcher/vpr-matcher" --vocab "$work/v.vocab" --domain "$domain" --id secured --status-period-ms 100 \
  --security "$creds/m1" > "$work/matcher.log" 2>&1 &
pids+=($!)

enrol() {  # enrol LOG SOURCE SECURITY...: an extractor enrolling the 6 images; its exit code
  local log=$1 source=$2
  shift 2
  "$extractor" --vocab "$work/v.vocab" --domain "$domain" --workers 1 --images "$work/robot" --source "$source" \
    --role reference --exit-when-done --stats-interval-ms 0 --wait-matcher-ms 4000 --finish-timeout-ms 4000 "$@" \
    > "$work/$log.log" 2>&1
}
enrol mapper robot --security "$creds/robot1" || fail "the mapper's extractor failed"
grep -q "robot (folder, reference): received 6, encoded 6, published 6" "$work/mapper.log" || fail "mapper: not 6 published"
# Without credentials, and with a certificate of another CA: no matcher is heard, nothing is sent.
! enrol outsider outsider --security none || fail "an extractor without credentials enrolled"
! enrol rogue rogue --security "$work/rogue/participants/robot1" || fail "an extractor of another CA enrolled"
# The localiser's permissions grant no enrolment writer: it refuses to start, naming the topic.
! enrol localiser tablet --security "$creds/tablet" || fail "the localiser's extractor enrolled"
grep -q "rt/vpr/enrolments" "$work/localiser.log" || fail "the localiser's refusal does not name the enrolments topic"

# The localiser queries: each image finds its own frame (identical images) of the mapper's source.
out=$("$vpr" query --vocab "$work/v.vocab" --domain "$domain" --images "$work/robot" --workers 1 \
  --security "$creds/tablet")
echo "$out"
frame=0
for f in $(ls "$work/robot"); do
  grep -q "^$f: best reference [0-9]* (source 'robot' frame $frame," <<< "$out" ||
    fail "query $f: expected source robot frame $frame"
  frame=$((frame + 1))
done
[ "$frame" -eq 6 ] || fail "expected 6 query images"
# The same through vpr-extractor's query role and its answers reader (a second secured participant).
"$extractor" --vocab "$work/v.vocab" --domain "$domain" --workers 1 --images "$work/robot" --source tablet \
  --role query --answers-csv "$work/answers.csv" --exit-when-done --stats-interval-ms 0 \
  --security "$creds/tablet" > "$work/query.log" 2>&1 || fail "the localiser's query extractor failed"
# Rank 1 of each of the 6 queries: the mapper's reference of the same frame (source,frame,...,rank,
# reference_id,reference_source,reference_frame: common/io/answers_csv.h).
own=$(awk -F, 'NR > 1 && $5 == 1 && $7 == "robot" && $8 == $2' "$work/answers.csv" | wc -l)
[ "$own" -eq 6 ] || fail "expected 6 queries in answers.csv whose best match is their own frame, got $own"

# The observer: 6 references (the mapper's only), and the refused participants counted.
status=""
for attempt in $(seq 1 50); do
  status=$("$vpr" status --domain "$domain" --security "$creds/obs1" --listen-ms 200 || true)
  grep -q "database_size 6," <<< "$status" && grep -Eq "refused_participants [1-9]" <<< "$status" && break
  sleep 0.2
done
echo "$status"
grep -q "database_size 6," <<< "$status" || fail "the observer does not see exactly 6 references"
grep -Eq "refused_participants [1-9]" <<< "$status" || fail "the matcher counted no refused participant"
# Without credentials nothing answers.
if "$vpr" status --domain "$domain" --security none --timeout-ms 2000 > "$work/unsecured_status.log" 2>&1; then
  fail "vpr status without credentials heard the secured matcher"
fi
grep -q "matcher secured" "$work/unsecured_status.log" && fail "vpr status without credentials printed the matcher"
echo "PASS: secured pipeline: 6 enrolled by the mapper, outsider, rogue CA and localiser refused, queries answered"
