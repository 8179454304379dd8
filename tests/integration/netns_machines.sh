# Two machines simulated on one host (sourced by two_machines_test.sh and scripts/two_machines.sh):
# network namespaces "matcher" and "robot" joined by a veth pair, and every command run on a
# "machine" gets a private /dev/shm (unshare --mount + tmpfs), so Fast DDS cannot take the
# shared-memory path between them: all DDS traffic crosses the veth pair, over UDP. The LAN and
# discovery-server profiles are edited as docs/deployment.md says.
#
# netns_available       -> 0 when namespaces can be made here (root, ip netns, unshare), else prints why
# netns_up              -> creates them; sets NETNS_MATCHER NETNS_ROBOT MATCHER_IP ROBOT_IP VETH_ROBOT
# netns_down            -> removes them (and with them the veth pair)
# netns_cleanup         -> the EXIT trap: SIGTERM to NETNS_PIDS, wait for them, netns_down, rm NETNS_WORK
# on_machine NS CMD...  -> runs CMD in namespace NS with a private /dev/shm
# start_on_machine NS CMD... -> the same in the background; STARTED_PID is CMD's own pid (to signal)
# lan_profile SELF PEER OUT            -> deploy/dds/lan.xml for unicast discovery of PEER
# ds_profile SELF SERVER OUT           -> deploy/dds/discovery_server.xml for the server at SERVER:11811
# veth_bytes            -> bytes sent + received on the robot's end of the pair so far

netns_repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)

netns_available() {
  if [ "$(id -u)" != 0 ]; then echo "not root: cannot create network namespaces"; return 1; fi
  command -v ip > /dev/null || { echo "no ip (iproute2)"; return 1; }
  command -v unshare > /dev/null || { echo "no unshare (util-linux)"; return 1; }
  local probe=vprprobe$$
  ip netns add "$probe" 2> /dev/null || { echo "ip netns add failed (no CAP_SYS_ADMIN, or a container without it)"; return 1; }
  if ! ip netns exec "$probe" unshare --mount --propagation private -- sh -c 'mount -t tmpfs none /dev/shm' 2> /dev/null; then
    ip netns del "$probe"
    echo "cannot mount a private /dev/shm in a new mount namespace"
    return 1
  fi
  ip netns del "$probe"
  return 0
}

netns_up() {
  local id=$(($$ % 200 + 20))
  NETNS_MATCHER=vprm$$
  NETNS_ROBOT=vprr$$
  MATCHER_IP=10.231.$id.1
  ROBOT_IP=10.231.$id.2
  VETH_ROBOT=vr$$
  local veth_matcher=vm$$
  ip netns add "$NETNS_MATCHER"
  ip netns add "$NETNS_ROBOT"
  ip link add "$veth_matcher" type veth peer name "$VETH_ROBOT"
  ip link set "$veth_matcher" netns "$NETNS_MATCHER"
  ip link set "$VETH_ROBOT" netns "$NETNS_ROBOT"
  ip -n "$NETNS_MATCHER" addr add "$MATCHER_IP/24" dev "$veth_matcher"
  ip -n "$NETNS_ROBOT" addr add "$ROBOT_IP/24" dev "$VETH_ROBOT"
  for ns in "$NETNS_MATCHER" "$NETNS_ROBOT"; do ip -n "$ns" link set lo up; done
  ip -n "$NETNS_MATCHER" link set "$veth_matcher" up
  ip -n "$NETNS_ROBOT" link set "$VETH_ROBOT" up
}

netns_down() {
  [ -n "${NETNS_MATCHER:-}" ] && ip netns del "$NETNS_MATCHER" 2> /dev/null
  [ -n "${NETNS_ROBOT:-}" ] && ip netns del "$NETNS_ROBOT" 2> /dev/null
  return 0
}

NETNS_PIDS=()
netns_cleanup() {
  for p in "${NETNS_PIDS[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  for p in "${NETNS_PIDS[@]}"; do wait "$p" 2> /dev/null || true; done
  netns_down
  if [ -n "${NETNS_WORK:-}" ]; then rm -rf "$NETNS_WORK"; fi
}

on_machine() {
  local ns=$1
  shift
  ip netns exec "$ns" unshare --mount --propagation private -- \
    sh -c 'mount -t tmpfs -o size=512m vpr_private_shm /dev/shm && exec "$@"' on_machine "$@"
}

# ip netns exec, unshare (no --fork) and sh all exec: the background subshell becomes CMD itself.
start_on_machine() {
  local ns=$1
  shift
  (exec ip netns exec "$ns" unshare --mount --propagation private -- \
    sh -c 'mount -t tmpfs -o size=512m vpr_private_shm /dev/shm && exec "$@"' on_machine "$@") &
  STARTED_PID=$!
}

# The shipped LAN profile, unicast only (docs/deployment.md, section 3): the peer's address replaces
# the placeholder, the multicast peer goes, this machine's address becomes the metatraffic locator.
lan_profile() {
  local self=$1 peer=$2 out=$3
  python3 - "$netns_repo/deploy/dds/lan.xml" "$self" "$peer" "$out" << 'EOF'
import re, sys
src, self_ip, peer, out = sys.argv[1:]
x = open(src).read()
x = x.replace("<address>198.51.100.10</address>", "<address>%s</address>" % peer)
x = re.sub(r"\s*<!-- the subnet's multicast discovery group[^>]*-->\s*<locator><udpv4><address>239\.255\.0\.1</address></udpv4></locator>", "", x)
block = re.search(r"<!-- Unicast-only discovery: uncomment[^<]*(<metatrafficUnicastLocatorList>.*?</metatrafficUnicastLocatorList>)\s*-->", x, re.S)
assert block, "lan.xml: the commented metatrafficUnicastLocatorList was not found"
x = x.replace(block.group(0), block.group(1).replace("192.168.1.20", self_ip))
assert "239.255.0.1</address></udpv4></locator>" not in x.split("<participant")[1], "multicast peer left"
open(out, "w").write(x)
EOF
}

# The shipped discovery-server profile for a network (its header, and docs/deployment.md): the server
# address in ds_client and ds_server, this machine's address in the whitelist and as its locator.
ds_profile() {
  local self=$1 server=$2 out=$3
  sed -e "s#<address>127.0.0.1</address><port>11811</port>#<address>$server</address><port>11811</port>#g" \
      -e "s#<address>127.0.0.1</address>#<address>$self</address>#g" \
      "$netns_repo/deploy/dds/discovery_server.xml" > "$out"
}

veth_bytes() {
  local rx tx
  rx=$(ip netns exec "$NETNS_ROBOT" cat "/sys/class/net/$VETH_ROBOT/statistics/rx_bytes")
  tx=$(ip netns exec "$NETNS_ROBOT" cat "/sys/class/net/$VETH_ROBOT/statistics/tx_bytes")
  echo $((rx + tx))
}
