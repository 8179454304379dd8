#!/usr/bin/env bash
# Two machines simulated (issue 11, section 5): vpr-matcher in one network namespace, a robot
# (vpr-extractor and `vpr` commands) in another, joined by a veth pair; every process has a private
# /dev/shm, so nothing can take Fast DDS's shared-memory path. Run twice:
#   lan: the shipped deploy/dds/lan.xml edited for unicast discovery (docs/deployment.md, section 3);
#   ds:  deploy/dds/discovery_server.xml, fast-discovery-server in the matcher's namespace.
# Each run: the robot enrols 12 night_right frames (extractor exit 0: every frame confirmed stored),
# `vpr status` across the pair reports database_size 12, `vpr query` of the same 12 images finds each
# its own frame, and the veth pair carried at least the descriptors' bytes.
# Exit 77 (CTest: skipped) where namespaces cannot be made (not root, no ip netns) or without the
# shared model and Gardens Point. The full 200/200 measurement is scripts/two_machines.sh.
set -euo pipefail
bin=$1   # build folder
here=$(cd "$(dirname "$0")" && pwd)
shared=${VPR_SHARED_DIR:-$here/../../../shared}
gp=$shared/datasets/gardens_point_walking
if [ ! -d "$shared/models/squeezenet1.1_places365" ] || [ ! -d "$gp/night_right" ]; then
  echo "SKIP: needs \$VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR=$shared)"
  exit 77
fi
source "$here/netns_machines.sh"
if ! why=$(netns_available); then
  echo "SKIP: two network namespaces cannot be created here: $why"
  exit 77
fi
command -v python3 > /dev/null || { echo "SKIP: python3 (edits the LAN profile) not found"; exit 77; }
export VPR_SHARED_DIR=$shared
vpr=$bin/cli/vpr
work=$(mktemp -d)
chmod 755 "$work"
NETNS_WORK=$work
trap netns_cleanup EXIT
netns_up
domain=17  # the namespaces are a network of their own: no other test can be on it

mkdir -p "$work/train" "$work/robot"
for i in 000 040 080 120 160; do cp "$gp/day_right/Image$i.jpg" "$work/train/"; done
for i in 005 020 035 050 065 080 095 110 125 140 155 170; do cp "$gp/night_right/Image$i.jpg" "$work/robot/"; done
"$vpr" vocab train --model squeezenet1.1_places365 --blob fire6/concat --regions 100 --words 16 \
  --images "$work/train" --out "$work/v.vocab" > /dev/null 2>&1

# run NAME PROFILES PROFILE: one whole exchange across the pair with these DDS settings.
run() {
  local name=$1 matcher_xml=$2 robot_xml=$3 profile=$4
  local dds_m=(--domain "$domain" --dds-profiles "$matcher_xml" --dds-profile "$profile")
  local dds_r=(--domain "$domain" --dds-profiles "$robot_xml" --dds-profile "$profile")
  local before
  before=$(veth_bytes)
  start_on_machine "$NETNS_MATCHER" "$bin/matcher/vpr-matcher" --vocab "$work/v.vocab" "${dds_m[@]}" \
    --id "veth-$name" --status-period-ms 200 > "$work/$name.matcher.log" 2>&1
  local matcher=$STARTED_PID
  NETNS_PIDS+=($matcher)
  if ! on_machine "$NETNS_ROBOT" "$bin/extractor/vpr-extractor" --vocab "$work/v.vocab" "${dds_r[@]}" --workers 1 \
    --images "$work/robot" --source night --exit-when-done --wait-matcher-ms 30000 --stats-interval-ms 0 \
    > "$work/$name.extractor.log" 2>&1; then
    echo "$name: the extractor did not get every frame stored:"
    cat "$work/$name.extractor.log" "$work/$name.matcher.log"
    return 1
  fi
  grep -q "night (folder, reference): received 12, encoded 12, published 12" "$work/$name.extractor.log" ||
    { cat "$work/$name.extractor.log"; return 1; }
  local status=""
  for attempt in $(seq 1 30); do
    status=$(on_machine "$NETNS_ROBOT" "$vpr" status "${dds_r[@]}" --timeout-ms 10000 2>&1 || true)
    grep -q "database_size 12," <<< "$status" && break
    sleep 0.2
  done
  echo "$status"
  grep -q "matcher veth-$name .*database_size 12," <<< "$status" ||
    { echo "$name: expected 12 references"; cat "$work/$name.matcher.log"; return 1; }
  local out
  out=$(on_machine "$NETNS_ROBOT" "$vpr" query --vocab "$work/v.vocab" "${dds_r[@]}" --images "$work/robot" \
    --workers 1 --timeout-ms 20000)
  echo "$out"
  local frame=0
  for f in $(ls "$work/robot"); do
    grep -q "^$f: best reference [0-9]* (source 'night' frame $frame," <<< "$out" ||
      { echo "$name: query $f: expected source night frame $frame"; return 1; }
    frame=$((frame + 1))
  done
  # 12 enrolments and 12 queries of a V=16 x K descriptor each, at least, went over the pair.
  local moved=$(($(veth_bytes) - before))
  echo "$name: $moved bytes crossed the veth pair"
  [ "$moved" -gt 100000 ] || { echo "$name: too little traffic on the veth pair: $moved bytes"; return 1; }
  kill -TERM "$matcher"
  wait "$matcher" || { echo "$name: the matcher did not stop cleanly"; cat "$work/$name.matcher.log"; return 1; }
  echo "== $name: 12 enrolled, 12 answered across the veth pair"
}

lan_profile "$MATCHER_IP" "$ROBOT_IP" "$work/lan_matcher.xml"
lan_profile "$ROBOT_IP" "$MATCHER_IP" "$work/lan_robot.xml"
run lan "$work/lan_matcher.xml" "$work/lan_robot.xml" lan

server=$(command -v fast-discovery-server || true)
if [ -z "$server" ]; then
  echo "discovery-server variant skipped: fast-discovery-server not found (Debian fastdds-tools)"
  exit 0
fi
ds_profile "$MATCHER_IP" "$MATCHER_IP" "$work/ds_matcher.xml"
ds_profile "$ROBOT_IP" "$MATCHER_IP" "$work/ds_robot.xml"
start_on_machine "$NETNS_MATCHER" "$server" -i 0 -l "$MATCHER_IP" -p 11811 -x "ds_server@$work/ds_matcher.xml" \
  > "$work/ds.server.log" 2>&1
NETNS_PIDS+=($STARTED_PID)
run ds "$work/ds_matcher.xml" "$work/ds_robot.xml" ds_client
