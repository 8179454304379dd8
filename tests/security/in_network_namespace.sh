#!/usr/bin/env bash
# Runs a command in a network namespace of its own (unshare -rn: a user namespace that maps the user to
# root, so the command may capture packets, and a network namespace with only a loopback interface,
# brought up here): the wire test sees only its own traffic and needs no privilege.
# Exit 77 (CTest: skipped) where the system permits no unprivileged user namespaces or lacks ip(8).
set -euo pipefail
command -v ip > /dev/null || { echo "SKIP: ip (Debian: iproute2) not found"; exit 77; }
unshare -rn true 2> /dev/null || { echo "SKIP: unshare -rn not permitted (unprivileged user namespaces off)"; exit 77; }
exec unshare -rn bash -c 'ip link set lo up && exec "$@"' in_network_namespace "$@"
