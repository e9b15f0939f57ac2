#!/usr/bin/env bash
# The main job on built-in defaults: install the Debian packages, build, then, inside a private
# network namespace: train a small GCBC+UVD policy on scripted demonstrations, start uvdd, record
# a four-subtask demo over the LCM bus, let the daemon announce its subgoals, and run a rollout
# whose actions come from the learned policy's own process (`uvd-policy run`) while the sim
# prints rewards and subgoal switches; a report folder appears (curves, subgoals vs ground
# truth, reward trace) and the summary says what the learned policy completed.
# Usage: deploy/demo.sh [--short] [output dir, default out/demo]
#   --short: two subtasks, a 5-step policy (exercises the path only), no real-time pacing (what
#   CI runs as the sim_demo_short test).
set -euo pipefail
cd "$(dirname "$0")/.."
short=""
if [[ "${1:-}" == --short ]]; then
  short=--short
  shift
fi
out=${1:-out/demo}
start=$(date +%s)
deploy/install_deps.sh
deploy/build.sh
echo "demo: set-up and build took $(($(date +%s) - start)) s; starting the system"
tests/e2e/netns_run.sh deploy/demo_system.sh build/bin "$out" $short
echo "demo: total wall time $(($(date +%s) - start)) s"
