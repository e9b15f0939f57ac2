#!/usr/bin/env bash
# The whole system on built-in defaults, inside a private network namespace (run it through
# tests/e2e/netns_run.sh): uvdd starts, the sim records a four-subtask demo over the bus, the
# daemon announces subgoals, a rollout follows that task (actions from the scripted expert,
# `uvd-sim expert`, a separate process)
# while the sim prints rewards and subgoal switches, and a report folder appears.
# Usage: deploy/demo_system.sh BIN_DIR OUT_DIR [--short]
#   --short: two subtasks and no real-time pacing (the CI version).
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
if [[ "$short" == --short ]]; then
  order=microwave,light_switch
  rate=0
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

"$bin/uvdd" --lcm-url "$url" --data-dir "$out/uvd-data" --log-level info \
  >"$out/logs/uvdd.log" 2>&1 &
pids+=($!)
"$bin/uvd-sim" expert --lcm-url "$url" --quiet >"$out/logs/expert.log" 2>&1 &
pids+=($!)

echo "== 1/2 record: the scripted expert demonstrates $order (seed 0) =="
"$bin/uvd-sim" record --lcm-url "$url" --order "$order" --seed 0 --rate "$rate" \
  --episode demo-kitchen --report "$out/report" | tee "$out/logs/record.log"

echo "== 2/2 rollout: a new initial state (seed 7) follows task demo-kitchen; actions come"
echo "        from the scripted expert's process (uvd-sim expert) over LCM =="
"$bin/uvd-sim" rollout --lcm-url "$url" --order "$order" --seed 7 --rate "$rate" \
  --task demo-kitchen --episode rollout-kitchen --report "$out/report" --quiet \
  | tee "$out/logs/rollout.log"

cleanup
trap - EXIT
pids=()
elapsed_ms=$((($(date +%s%N) - start) / 1000000))
echo
echo "== summary =="
grep -h "uvdd announced\|ground-truth completions" "$out/logs/record.log" | sed 's/^record: /  /'
tail -n 1 "$out/logs/rollout.log" | sed 's/^rollout: /  rollout: /'
echo "  expert: $(tail -n 1 "$out/logs/expert.log" | sed 's/^expert: //')"
printf '  wall time of the system run: %d.%01d s\n' $((elapsed_ms / 1000)) $((elapsed_ms % 1000 / 100))
echo "report: $out/report/ (curves.png, subgoals.png, subgoals_vs_ground_truth.png, reward_trace.png, report.json, rollout.json, demo/)"
