#!/usr/bin/env bash
# The learned policy on the bus and in-process take the same actions. A tiny light_switch
# dataset, a small model (30 steps), uvdd, a recorded two-subtask demo; `uvd-policy-run`
# answers an unpaced 100-step `uvd-sim rollout` (long enough for the relay to switch subgoals);
# then the in-process evaluator (rollout_policy, via policy_parity_check) runs on the same
# model, seed and the task's subgoals from uvdd and must take the same actions (1e-4),
# conditioned on the same subgoals, with the same completion. And `uvd-policy evaluate` on the
# recorded demo's own folder (embedded as training embeds a dataset, after the JPEG round trip
# live frames take) takes those actions too: the subgoal embeddings uvdd stored are the ones
# training and evaluation compute (a demo recorded as lossless PNG gave others, and the main-job
# policy that completed 3 subtasks in process completed none over the bus).
# The bus side is the lean robot-side binary, uvd-policy-run (`uvd-policy run` alone, no
# simulator linked); it sees only SIM_OBS (the sim's privileged state travels on SIM_STATE).
# Run through netns_run.sh (ttl=0, loopback only). Usage: policy_bus_test.sh BIN_DIR CHECK_BIN
set -euo pipefail
bin=$1
check=$2
source "$(dirname "$0")/bus_test_lib.sh" policy_bus_test.sh /tmp/uvd_policy_bus.XXXXXX
url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"

"$bin/uvd-sim" generate --tasks light_switch --seeds 3 --timing regular --out "$dir/data" --quiet
"$bin/uvd-policy" train --data "$dir/data" --out "$dir/model" --steps 30 --batch-size 64 --quiet

"$bin/uvdd" --lcm-url "$url" --data-dir "$dir/uvd-data" >"$dir/uvdd.log" 2>&1 &
pids+=($!)
# Started before the demo, as in deploy/demo.sh: loading libtorch and the model takes about a
# second, and a rollout started at once had its first observation go unanswered (seen once in
# a full ctest run: 99 of 100 actions). `record` publishes no observations for it to answer.
"$bin/uvd-policy-run" --lcm-url "$url" --model "$dir/model" --stream sim0 >"$dir/policy.log" 2>&1 &
policy_pid=$!
pids+=($policy_pid)
# A two-subtask demo, so the relay has several subgoals to switch between.
"$bin/uvd-sim" record --lcm-url "$url" --order microwave,light_switch --seed 0 --rate 0 \
  --timing regular --episode demo-ml --report "$dir/demo-report" --quiet >"$dir/record.log"
"$bin/uvd-sim" rollout --lcm-url "$url" --order microwave,light_switch --seed 7 --rate 0 \
  --max-steps 100 --task demo-ml --episode rollout-ml --report "$dir/report" --quiet |
  tee "$dir/rollout.log"
kill -TERM "$policy_pid"
wait "$policy_pid" || { echo "uvd-policy-run failed:"; cat "$dir/policy.log"; exit 1; }
cat "$dir/policy.log"
grep -q " 0 action timeouts" "$dir/rollout.log" || { echo "the policy process missed actions"; exit 1; }
steps=$(grep -o "^rollout: [0-9]* steps" "$dir/rollout.log" | grep -o "[0-9]*")
grep -q "policy: $steps actions answered, 0 errors" "$dir/policy.log" ||
  { echo "uvd-policy-run did not answer all $steps observations"; exit 1; }

grep -q "subgoal switch" "$dir/rollout.log" ||
  { echo "the relay never switched: the goal index was not exercised"; exit 1; }
"$check" "$url" "$dir/model" demo-ml "$dir/report/rollout.json"
mkdir -p "$dir/demo-data"
cp -r "$dir/demo-report/demo" "$dir/demo-data/episode_00000"
"$bin/uvd-policy" evaluate --model "$dir/model" --data "$dir/demo-data" --rollouts 1 --seed 7 \
  --max-steps 100 --json "$dir/evaluate.json" --quiet >/dev/null
python3 - "$dir/evaluate.json" "$dir/report/rollout.json" <<'PY' || exit 1
import json, sys
evaluated = json.load(open(sys.argv[1]))["runs"][0]["trace"]["actions"]
bus = [step["action"] for step in json.load(open(sys.argv[2]))["trace"]]
assert len(evaluated) == len(bus), (len(evaluated), len(bus))
worst = max(abs(a - b) for x, y in zip(evaluated, bus) for a, b in zip(x, y))
print(f"evaluate on the recorded demo's folder vs the bus: max action difference {worst:.2e}")
assert worst < 1e-4, "the subgoal embeddings uvdd stored are not the ones evaluate computes"
PY
echo "policy_bus_test: ok"
