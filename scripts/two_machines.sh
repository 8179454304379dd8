#!/usr/bin/env bash
# The demo's full exchange across two simulated machines (issue 11, section 5; docs/deployment.md,
# "Two machines on one host"): vpr-matcher in one network namespace, the robot's vpr-extractor in
# another, a veth pair between them, a private /dev/shm each (tests/integration/netns_machines.sh),
# the shipped LAN profile edited for unicast discovery (DS=1: the discovery-server profile with
# fast-discovery-server in the matcher's namespace). Enrols night_right (N frames, default all 200),
# queries day_left, prints the services' AUC-PR and Recall@1 (to compare with scripts/demo.sh on
# loopback), then runs vpr_bench_service with its client on the robot and its matcher across the pair:
# the round trip across the veth pair.
# Needs root (ip netns). Usage: sudo scripts/two_machines.sh   (BUILD_DIR, VOCAB, N, DS, BENCH=0)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
export VPR_SHARED_DIR=${VPR_SHARED_DIR:-$root/../shared}
gp=$VPR_SHARED_DIR/datasets/gardens_point_walking
source "$root/tests/integration/netns_machines.sh"
why=$(netns_available) || { echo "two_machines: $why" >&2; exit 1; }
vpr=$build/cli/vpr
n=${N:-200}
vocab=${VOCAB:-$build/demo/gp_default_d_d.vocab}
[ -s "$vocab" ] || { echo "two_machines: no vocabulary $vocab (run scripts/demo.sh once, or set VOCAB)" >&2; exit 1; }
work=$(mktemp -d)
chmod 755 "$work"
NETNS_WORK=$work
trap netns_cleanup EXIT
netns_up
mkdir -p "$work/night_right" "$work/day_left"
for t in night_right day_left; do
  ls "$gp/$t" | sort | head -n "$n" | while read -r f; do ln -s "$gp/$t/$f" "$work/$t/$f"; done
done

if [ "${DS:-0}" = 1 ]; then
  profile=ds_client
  ds_profile "$MATCHER_IP" "$MATCHER_IP" "$work/matcher.xml"
  ds_profile "$ROBOT_IP" "$MATCHER_IP" "$work/robot.xml"
  start_on_machine "$NETNS_MATCHER" fast-discovery-server -i 0 -l "$MATCHER_IP" -p 11811 \
    -x "ds_server@$work/matcher.xml" > "$work/server.log" 2>&1
  NETNS_PIDS+=($STARTED_PID)
else
  profile=lan
  lan_profile "$MATCHER_IP" "$ROBOT_IP" "$work/matcher.xml"
  lan_profile "$ROBOT_IP" "$MATCHER_IP" "$work/robot.xml"
fi
dds_m=(--domain 7 --dds-profiles "$work/matcher.xml" --dds-profile "$profile")
dds_r=(--domain 7 --dds-profiles "$work/robot.xml" --dds-profile "$profile")
echo "== matcher in $NETNS_MATCHER ($MATCHER_IP), robot in $NETNS_ROBOT ($ROBOT_IP), profile $profile"
start_on_machine "$NETNS_MATCHER" "$build/matcher/vpr-matcher" --vocab "$vocab" "${dds_m[@]}" --id veth-matcher \
  > "$work/matcher.log" 2>&1
matcher=$STARTED_PID
NETNS_PIDS+=($matcher)
bytes0=$(veth_bytes)
echo "== robot: enrolling night_right ($n frames)"
on_machine "$NETNS_ROBOT" "$build/extractor/vpr-extractor" --vocab "$vocab" "${dds_r[@]}" --images "$work/night_right" \
  --source night_right --exit-when-done --stats-interval-ms 0 --wait-matcher-ms 30000
echo "== robot: querying with day_left"
on_machine "$NETNS_ROBOT" "$build/extractor/vpr-extractor" --vocab "$vocab" "${dds_r[@]}" --images "$work/day_left" \
  --source day_left --role query --answers-csv "$work/answers.csv" --exit-when-done --stats-interval-ms 0 \
  --workers 1
echo "== $(($(veth_bytes) - bytes0)) bytes crossed the veth pair"
"$vpr" eval --answers "$work/answers.csv" --tolerance "${TOLERANCE:-2}" --out "$work/services" | grep -E '^(queries|AUC-PR|Recall@1)'
kill -TERM "$matcher"
wait "$matcher" || true

[ "${BENCH:-1}" = 1 ] || exit 0
# vpr_bench_service starts its matcher through --matcher: a wrapper puts it in the matcher's
# namespace with the matcher's profile, the benchmark's client stays on the robot.
cat > "$work/matcher_across.sh" << EOF
#!/usr/bin/env bash
args=()
while [ \$# -gt 0 ]; do
  if [ "\$1" = --dds-profiles ]; then args+=(--dds-profiles "$work/matcher.xml"); shift 2; continue; fi
  args+=("\$1"); shift
done
exec ip netns exec $NETNS_MATCHER unshare --mount --propagation private -- \\
  sh -c 'mount -t tmpfs -o size=512m vpr_private_shm /dev/shm && exec "\$@"' on_machine "$build/matcher/vpr-matcher" "\${args[@]}"
EOF
chmod +x "$work/matcher_across.sh"
read -ra bench_args <<< "${BENCH_ARGS:-}"
echo "== vpr_bench_service: client on the robot, matcher across the veth pair ($profile)"
bytes0=$(veth_bytes)
on_machine "$NETNS_ROBOT" "$build/bench/vpr_bench_service" --matcher "$work/matcher_across.sh" \
  --dds-profiles "$work/robot.xml" --dds-profile "$profile" "${bench_args[@]}"
echo "== $(($(veth_bytes) - bytes0)) bytes crossed the veth pair during the benchmark"
