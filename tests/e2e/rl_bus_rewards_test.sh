#!/usr/bin/env bash
# PPO's rewards over the bus equal the in-process ones, frame by frame. One two-subtask demo
# (microwave, light switch; 64 x 64, regular timing) is the task; `uvd-policy rl` runs a short
# training (4 environments, 2 episodes of 16 steps each, one PPO update) twice with the same
# seed: with the in-process rewards, and with --reward-source bus, where it records the demo in
# a running uvdd and every environment streams its frames live, following that task, and trains
# on uvdd's reward_t. Both write every training observation's reward (--reward-trace); they
# must list the same observations (environment, episode, frame) with the same goals and
# rewards (1e-9: both sides run the same double arithmetic on the same embeddings of the same
# JPEG bytes, so only rounding may differ; a wrong frame, subgoal or reward constant differs by
# far more), and the trained networks must evaluate the same. It prints steps/s both ways.
# Extra arguments go to uvdd (`--alpha 4` makes it reward otherwise: the test fails).
# Run through netns_run.sh (ttl=0, loopback only). Usage: rl_bus_rewards_test.sh BIN_DIR [UVDD FLAGS]
set -euo pipefail
bin=$1
shift
source "$(dirname "$0")/bus_test_lib.sh" rl_bus_rewards_test.sh /tmp/uvd_rl_bus.XXXXXX
url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"

"$bin/uvd-sim" generate --tasks microwave,light_switch --seeds 1 --seed 100 --timing regular \
  --width 64 --height 64 --max-steps 300 --out "$dir/demo" --quiet
"$bin/uvdd" --lcm-url "$url" --data-dir "$dir/uvd-data" "$@" >"$dir/uvdd.log" 2>&1 &
pids+=($!)

rl=("$bin/uvd-policy" rl --task-demo "$dir/demo/episode_00000" --reward uvd --envs 4
  --max-steps 16 --rollout-steps 32 --env-steps 128 --epochs 2 --seed 3 --eval-episodes 2
  --quiet)
"${rl[@]}" --out "$dir/process" --reward-trace "$dir/process.csv" >"$dir/process.log"
"${rl[@]}" --out "$dir/bus" --reward-trace "$dir/bus.csv" --reward-source bus \
  --lcm-url "$url" >"$dir/bus.log" || { cat "$dir/bus.log" "$dir/uvdd.log"; exit 1; }
cat "$dir/bus.log"

python3 - "$dir" <<'PY'
import csv, json, sys
d = sys.argv[1]
def trace(name):
    with open(f"{d}/{name}.csv") as f:
        return {(r["env"], r["episode"], int(r["frame"])): r for r in csv.DictReader(f)}
process, bus = trace("process"), trace("bus")
if process.keys() != bus.keys():
    print(f"FAIL: the traces list other observations ({len(process)} in process, {len(bus)} "
          f"over the bus; only in one: {sorted(process.keys() ^ bus.keys())[:5]})")
    sys.exit(1)
worst, where = 0.0, None
for key, p in process.items():
    b = bus[key]
    if (p["goal"], p["next_goal"]) != (b["goal"], b["next_goal"]):
        print(f"FAIL: observation {key}: goal {p['goal']}->{p['next_goal']} in process, "
              f"{b['goal']}->{b['next_goal']} over the bus")
        sys.exit(1)
    diff = abs(float(p["reward"]) - float(b["reward"]))
    if diff > worst:
        worst, where = diff, key
rewards = [float(p["reward"]) for p in process.values()]
episodes = {(k[0], k[1]) for k in process}
print(f"{len(process)} observations of {len(episodes)} episodes: rewards in "
      f"[{min(rewards):.3f}, {max(rewards):.3f}], largest bus - process difference "
      f"{worst:.3g}" + (f" (env {where[0]}, {where[1]}, frame {where[2]})" if where else ""))
if len(episodes) < 8 or max(abs(r) for r in rewards) == 0:
    print("FAIL: the rollout did not exercise episode changes and non-zero rewards")
    sys.exit(1)
if worst > 1e-9:
    print("FAIL: uvdd's rewards differ from the in-process ones")
    sys.exit(1)
cards = {name: json.load(open(f"{d}/{name}/card.json")) for name in ("process", "bus")}
after = {name: c["evaluation_after"]["return"] for name, c in cards.items()}
if after["process"] != after["bus"]:
    print(f"FAIL: trained on the same rewards, the networks evaluate differently: {after}")
    sys.exit(1)
speed = {name: c["env_steps_per_second"] for name, c in cards.items()}
print(f"env steps/s: in process {speed['process']:.1f}, over the bus {speed['bus']:.1f} "
      f"(greedy return after training {after['bus']:.4f} both ways)")
PY
echo "rl_bus_rewards_test: ok"
