#!/usr/bin/env bash
# PPO with the UVD reward learns: one scripted demonstration of one subtask (light switch,
# regular timing, 64 x 64 frames) is the task; `uvd-policy rl` trains on the UVD reward of its
# subgoals for a few thousand environment steps, and the greedy evaluation of the trained network
# (mean action, fixed initial states) earns a clearly higher mean return than the same
# evaluation of the untrained network before training (same seeds). Real MuJoCo, EGL, the pixel
# encoder and libtorch; a few minutes on 2 cores.
# Usage: rl_learns_test.sh BIN_DIR [EXTRA RL FLAGS...] (appended: `--lr 1e-12` disables learning,
# and the test fails)
set -euo pipefail
bin=$1
shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/uvd-sim" generate --tasks light_switch --seeds 1 --seed 100 --timing regular \
  --width 64 --height 64 --max-steps 300 --out "$work/demo" --quiet
"$bin/uvd-policy" rl --task-demo "$work/demo/episode_00000" --out "$work/run" --reward uvd \
  --env-steps 4096 --envs 8 --max-steps 64 --rollout-steps 128 --epochs 4 --seed 1 \
  --eval-episodes 8 --quiet "$@" | tee "$work/rl.log"
for file in card.json curves.png checkpoint/agent.pt checkpoint/progress.json; do
  [[ -s "$work/run/$file" ]] || { echo "FAIL: $file was not written"; exit 1; }
done
python3 - "$work/run/card.json" <<'PY'
import json, sys
card = json.load(open(sys.argv[1]))
before, after = card["evaluation_before"]["return"], card["evaluation_after"]["return"]
print(f"greedy mean return over {card['evaluation_after']['episodes']} episodes: "
      f"untrained {before:.3f}, trained {after:.3f} "
      f"({card['env_steps']} env steps, {card['env_steps_per_second']:.1f} steps/s)")
margin = 0.3
if not after > before + margin:
    print(f"FAIL: the trained network's return is not {margin} above the untrained one's")
    sys.exit(1)
print("PASS")
PY
