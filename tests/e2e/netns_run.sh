#!/usr/bin/env bash
# Runs a command inside a private network namespace: only `lo`, up, with a multicast route,
# so LCM traffic (ttl=0) can never leave the host. Usage: netns_run.sh CMD [ARGS...]
set -euo pipefail
if [[ "${UVD_IN_NETNS:-}" != 1 ]]; then
  exec unshare -n -- env UVD_IN_NETNS=1 "$0" "$@"
fi
ip link set lo up
ip route add 224.0.0.0/4 dev lo 2>/dev/null || true
exec "$@"
