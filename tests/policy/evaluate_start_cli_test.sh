#!/usr/bin/env bash
# `uvd-policy evaluate --start demo` (the authors' protocol) starts each rollout from its
# conditioning demonstration's own initial state (the seed in index.json); `--start new` (the
# default) from the seeds after --seed; --start demo with more than one rollout is refused,
# naming --rollouts. The JSON holds each rollout's step-by-step trace.
# Usage: evaluate_start_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/uvd-sim" generate --tasks light_switch --seeds 2 --seed 300 --timing regular \
  --max-steps 200 --width 48 --height 48 --out "$work/data" --quiet
"$bin/uvd-policy" train --data "$work/data" --out "$work/model" --labels final --steps 1 \
  --batch-size 8 --quiet > /dev/null
evaluate() {
  "$bin/uvd-policy" evaluate --model "$work/model" --data "$work/data" --rollouts 1 \
    --max-steps 3 --quiet --json "$work/$1.json" "${@:2}" > "$work/$1.log"
}
seeds() { python3 -c 'import json,sys; print(*[r["seed"] for r in json.load(open(sys.argv[1]))["runs"]])' "$1"; }
evaluate own --start demo
evaluate new --seed 9000
demo_seeds=$(python3 -c 'import json,sys; print(*[e["seed"] for e in json.load(open(sys.argv[1]))])' \
  "$work/data/index.json")
[[ $(seeds "$work/own.json") == "$demo_seeds" ]] ||
  { echo "FAIL: --start demo rolled out from $(seeds "$work/own.json"), not $demo_seeds"; exit 1; }
[[ $(seeds "$work/new.json") == "9000 9001" ]] ||
  { echo "FAIL: --start new rolled out from $(seeds "$work/new.json")"; exit 1; }
grep -q "the demos' own initial states" "$work/own.log" || { echo "FAIL: summary line"; exit 1; }
# Each rollout's trace has one entry per step taken: action, subgoal, end-effector, grasp.
python3 - "$work/new.json" <<'PY' || { echo "FAIL: rollout trace"; exit 1; }
import json, sys
for run in json.load(open(sys.argv[1]))["runs"]:
    trace = run["trace"]
    assert run["steps"] == 3, run["steps"]
    for key, width in (("actions", 4), ("goal_index", None), ("ee_position", 3), ("grasping", None)):
        assert len(trace[key]) == run["steps"], (key, len(trace[key]))
        if width:
            assert all(len(row) == width for row in trace[key]), key
    assert len(run["completion_steps"]) == 1, run["completion_steps"]
PY
if "$bin/uvd-policy" evaluate --model "$work/model" --data "$work/data" --rollouts 2 \
  --start demo --quiet > "$work/refused.log" 2>&1; then
  echo "FAIL: --start demo --rollouts 2 was accepted"; exit 1
fi
grep -q -- "--rollouts" "$work/refused.log" || { cat "$work/refused.log"; echo "FAIL: no field"; exit 1; }
echo PASS
