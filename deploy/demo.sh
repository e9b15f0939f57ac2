#!/usr/bin/env bash
# The main job on built-in defaults: install the Debian packages, build, then run the whole
# system inside a private network namespace: uvdd starts, the MuJoCo kitchen records a
# four-subtask demo over the LCM bus, the daemon announces its subgoals, a rollout (policy in a
# separate process) follows that task while the sim prints rewards and subgoal switches, and a
# report folder appears (curves, subgoals vs ground truth, reward trace).
# Usage: deploy/demo.sh [--short] [output dir, default out/demo]
#   --short: two subtasks, no real-time pacing (what CI runs as the sim_demo_short test).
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
