# shellcheck shell=bash
# Sourced by the shell tests that start processes on the bus:
#   source bus_test_lib.sh NAME MKTEMP_TEMPLATE
# It refuses to run outside tests/e2e/netns_run.sh (ttl=0, loopback only), makes the test's
# folder $dir, and on exit stops every process whose pid was added to $pids (TERM, then waits
# for each) and removes $dir. stop_all stops them earlier.
if [[ "${UVD_IN_NETNS:-}" != 1 ]]; then
  echo "$1: run me through tests/e2e/netns_run.sh" >&2
  exit 2
fi
dir=$(mktemp -d "$2")
pids=()
stop_all() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  pids=()
}
trap 'stop_all; rm -rf "$dir"' EXIT
