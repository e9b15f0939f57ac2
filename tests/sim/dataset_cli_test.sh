#!/usr/bin/env bash
# uvd-sim generate writes episodes that `uvd decompose --frames` / `--video` read back; the
# quality command prints its table. Usage: dataset_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$bin/uvd-sim" generate --out "$dir/png" --tasks light_switch,microwave --seeds 1 --quiet \
  --width 128 --height 128
"$bin/uvd-sim" generate --out "$dir/mp4" --tasks light_switch,microwave --seeds 1 --quiet \
  --width 128 --height 128 --format mp4
test -f "$dir/png/index.json"
for fmt in png mp4; do
  ep="$dir/$fmt/episode_00001"
  grep -q '"task_order"' "$ep/meta.json"
  test -s "$ep/actions.npy" && test -s "$ep/proprio.npy"
done
frames=$(ls "$dir/png/episode_00001/frames" | wc -l)
steps=$(grep -o '"num_steps": [0-9]*' "$dir/png/episode_00001/meta.json" | grep -o '[0-9]*$')
[[ "$frames" == "$steps" ]] || { echo "frames $frames != num_steps $steps"; exit 1; }
"$bin/uvd" decompose --frames "$dir/png/episode_00001/frames" --json "$dir/a.json"
"$bin/uvd" decompose --video "$dir/mp4/episode_00001/video.mp4" --json "$dir/b.json"
grep -q '"subgoals"' "$dir/a.json"
grep -q '"subgoals"' "$dir/b.json"
grep -q "\"num_frames\": $steps" "$dir/a.json" || { echo "decompose saw a different length"; cat "$dir/a.json"; exit 1; }
# --one-order: every episode does the order as given (no permutations).
"$bin/uvd-sim" generate --out "$dir/one" --tasks light_switch,microwave --one-order --seeds 2 \
  --quiet --width 64 --height 64
orders=$(grep -o '"task_order": "[a-z_,]*"' "$dir/one/index.json" | sort -u)
[[ "$orders" == '"task_order": "light_switch,microwave"' ]] ||
  { echo "--one-order wrote other orders: $orders"; exit 1; }
[[ $(grep -c '"folder"' "$dir/one/index.json") == 2 ]] || { echo "--one-order: not 2 episodes"; exit 1; }
# --clips: one subtask per episode, in turn, each succeeded.
"$bin/uvd-sim" generate --out "$dir/clips" --tasks light_switch,microwave --clips --seeds 4 \
  --quiet --width 64 --height 64
orders=$(grep -o '"task_order": "[a-z_,]*"' "$dir/clips/index.json" | tr '\n' ' ')
[[ "$orders" == '"task_order": "light_switch" "task_order": "microwave" "task_order": "light_switch" "task_order": "microwave" ' ]] ||
  { echo "--clips: not one subtask per episode in turn: $orders"; exit 1; }
[[ $(grep -c '"success": true' "$dir/clips/index.json") == 4 ]] || { echo "--clips: a clip failed"; exit 1; }
"$bin/uvd-sim" quality --episodes 2 --tasks light_switch,microwave --width 128 --height 128 \
  --quiet --json "$dir/q.json" | tee "$dir/q.txt"
grep -q "equally spaced" "$dir/q.txt"
grep -q '"recall"' "$dir/q.json"
echo "dataset_cli_test: ok"
