#!/usr/bin/env bash
# The whole system on built-in defaults, inside a private network namespace (run it through
# tests/e2e/netns_run.sh): a small GCBC+UVD policy is trained on scripted demonstrations of the
# task order, uvdd starts, the sim records a four-subtask demo over the bus, the daemon announces
# subgoals, and a rollout from a new initial state follows that task with actions from the
# learned policy (`uvd-policy run`, a separate process that sees only the camera, the
# proprioception and uvdd's goal) while the sim prints rewards and subgoal switches; a report
# folder appears.
# Usage: deploy/demo_system.sh BIN_DIR OUT_DIR [--short]
#   --short: two subtasks, a policy trained for a few steps only (it exercises the path, it is
#   not expected to succeed) and no real-time pacing (the CI version).
set -euo pipefail
bin=$1
out=$2
short=${3:-}
if [[ "${UVD_IN_NETNS:-}" != 1 ]]; then
  echo "demo_system.sh: run me through tests/e2e/netns_run.sh (private network namespace)" >&2
  exit 2
fi
order=microwave,kettle,bottom_burner,light_switch
rate=15
# The policy's recipe, chosen by the ablation in docs/results.md ("What makes the policy move"),
# measured on validation demonstrations and initial states, never on this rollout's seed 7:
demos=32         # training demonstrations of the order (the recorded demo's timing)
timing=regular   # the demonstrator's: regular (validation: 0.59 completion) beat human (0.38)
dart_noise=0.005 # DART: the demonstrator acts under 5 mm of noise per axis, records clean actions
train_steps=6000 # lr 1e-3; cheap steps thanks to --input-dim
drop_idle=0.001  # pauses and hesitations (44% of human-timed steps) are not trained on
input_dim=64     # a fixed PCA of the 3072-d pixel embedding: 1.3 M parameters, not 7.5 M
proprio_ignore=ee_vx,ee_vy,ee_vz  # positions only, as the paper's proprioception
grasp_weight=20  # the one frame per grasp where the demonstrator closes, drawn 20x as often
delta=1          # uvdd's relay moves on within 1 step of a subgoal's budget (validation: 0.74
                 # completion against 0.65 with uvdd's default 3)
max_steps=600  # rollout step limit
if [[ "$short" == --short ]]; then
  order=microwave,light_switch
  rate=0
  demos=2
  train_steps=5
  max_steps=60
fi
# Only ever clear a folder that an earlier demo run made.
if [[ -d "$out" && -n "$(ls -A "$out")" && ! -f "$out/logs/uvdd.log" ]]; then
  echo "demo_system.sh: $out exists and is not an earlier demo's output; choose another folder" >&2
  exit 2
fi
rm -rf "$out"
mkdir -p "$out/report" "$out/logs"
url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
start=$(date +%s%N)

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

echo "== 1/3 train: a GCBC+UVD policy on $demos scripted demonstrations of $order =="
train_start=$(date +%s%N)
"$bin/uvd-sim" generate --tasks "$order" --one-order --seeds "$demos" --seed 1000 \
  --timing "$timing" --dart-noise "$dart_noise" --out "$out/train-data" --quiet |
  tee "$out/logs/generate.log"
"$bin/uvd-policy" train --data "$out/train-data" --out "$out/policy" --labels uvd \
  --steps "$train_steps" --batch-size 256 --lr 1e-3 --drop-idle "$drop_idle" \
  --input-dim "$input_dim" --proprio-ignore "$proprio_ignore" --grasp-weight "$grasp_weight" \
  --quiet | tee "$out/logs/train.log"
train_ms=$((($(date +%s%N) - train_start) / 1000000))

"$bin/uvdd" --lcm-url "$url" --data-dir "$out/uvd-data" --log-level info --delta "$delta" \
  >"$out/logs/uvdd.log" 2>&1 &
pids+=($!)
"$bin/uvd-policy" run --lcm-url "$url" --model "$out/policy" --stream sim0 --quiet \
  >"$out/logs/policy.log" 2>&1 &
pids+=($!)

echo "== 2/3 record: the scripted expert demonstrates $order (seed 0) =="
"$bin/uvd-sim" record --lcm-url "$url" --order "$order" --seed 0 --rate "$rate" \
  --timing "$timing" --episode demo-kitchen --report "$out/report" | tee "$out/logs/record.log"

echo "== 3/3 rollout: a new initial state (seed 7) follows task demo-kitchen; actions come"
echo "        from the learned policy's process (uvd-policy run) over LCM =="
"$bin/uvd-sim" rollout --lcm-url "$url" --order "$order" --seed 7 --rate "$rate" \
  --max-steps "$max_steps" --task demo-kitchen --episode rollout-kitchen --report "$out/report" \
  --quiet | tee "$out/logs/rollout.log"

cleanup
trap - EXIT
pids=()
elapsed_ms=$((($(date +%s%N) - start) / 1000000))
echo
echo "== summary =="
grep -h "uvdd announced\|ground-truth completions" "$out/logs/record.log" | sed 's/^record: /  /'
tail -n 1 "$out/logs/rollout.log" | sed 's/^rollout: /  rollout: /'
printf '  policy: GCBC+UVD, trained on %d demonstrations (DART %s m, idle steps left out, %d-d PCA input, no velocity input, grasp frames x%d) for %d steps; data and training took %d.%01d s\n' \
  "$demos" "$dart_noise" "$input_dim" "$grasp_weight" "$train_steps" $((train_ms / 1000)) $((train_ms % 1000 / 100))
echo "  policy process: $(tail -n 1 "$out/logs/policy.log" | sed 's/^policy: //')"
printf '  wall time of the system run: %d.%01d s\n' $((elapsed_ms / 1000)) $((elapsed_ms % 1000 / 100))
echo "policy: $out/policy/ (card.json, loss_curve.png)"
echo "report: $out/report/ (curves.png, subgoals.png, subgoals_vs_ground_truth.png, reward_trace.png, report.json, rollout.json, demo/)"
