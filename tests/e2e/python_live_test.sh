#!/usr/bin/env bash
# A Python program on the bus, by Debian's Python: uvdd started here, then CMD with
#   PYTHONPATH=PYTHON_DIR (the package uvdpy), LCM_DEFAULT_URL (the bus uvdd is on, which
#   uvdpy.Client() takes by default), UVD_TEST_BIN=BIN_DIR, UVD_TEST_DATA_DIR (uvdd's data
#   directory) and UVD_TEST_WORK (an empty folder).
# uvdd's log is printed if CMD fails.
# Run through netns_run.sh (ttl=0, loopback only). Usage: python_live_test.sh BIN_DIR PYTHON_DIR CMD...
set -euo pipefail
bin=$(realpath "$1")
python_dir=$(realpath "$2")
shift 2
source "$(dirname "$0")/bus_test_lib.sh" python_live_test.sh /tmp/uvd_python.XXXXXX
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
export PYTHONPATH=$python_dir UVD_TEST_BIN=$bin UVD_TEST_DATA_DIR=$dir/data UVD_TEST_WORK=$dir/work
mkdir -p "$UVD_TEST_WORK"
"$bin/uvdd" --lcm-url "$LCM_DEFAULT_URL" --data-dir "$UVD_TEST_DATA_DIR" >"$dir/uvdd.log" 2>&1 &
pids+=($!)
for _ in $(seq 200); do  # serving: subscribed, so nothing CMD sends first is lost
  grep -q "uvdd: serving on" "$dir/uvdd.log" && break
  sleep 0.1
done
if ! "$@"; then
  echo "--- uvdd's log"
  cat "$dir/uvdd.log"
  exit 1
fi
