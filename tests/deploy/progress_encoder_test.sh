#!/usr/bin/env bash
# deploy/train_progress_encoder.py learns what it is for: after a short VIP training on
# single-subtask sim clips, the distance to a held-out clip's last frame falls along the clip
# markedly more often than with the untrained network (--min-gain), and uvd's TorchScript
# encoder reproduces torch's embeddings. The same check fails for the untrained network
# (--steps 0). The shipped kitchen encoder loads by its name.
# Usage: progress_encoder_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
train=("$src/deploy/train_progress_encoder.py" --clips "$dir/clips" --uvd "$bin/uvd"
       --cache "$dir/inputs" --held-out 0.25 --seed 2 --lr 3e-4 --quiet)
"$bin/uvd-sim" generate --clips --seeds 96 --seed 7900000 --timing regular --width 96 --height 96 \
  --out "$dir/clips" --quiet
/usr/bin/python3 "${train[@]}" --steps 800 --min-gain 0.03 --out "$dir/trained.pt" | tee "$dir/trained.txt"
grep -q "parity uvd embed vs torch" "$dir/trained.txt"
for f in trained.json trained.card.json trained.loss.png; do
  test -s "$dir/$f" || { echo "missing $f"; exit 1; }
done
status=0
/usr/bin/python3 "${train[@]}" --steps 0 --min-gain 0.03 --out "$dir/untrained.pt" \
  >"$dir/untrained.txt" 2>&1 || status=$?
[[ $status == 2 ]] || { echo "the untrained network passed the check (exit $status)"; cat "$dir/untrained.txt"; exit 1; }
grep -q "does not beat the untrained" "$dir/untrained.txt"
# The shipped encoder: `kitchen` resolves to sim/assets/models/kitchen.pt in a build tree.
"$bin/uvd" embed --encoder kitchen --frames "$dir/clips/episode_00000/frames" --out "$dir/k.npy"
test -s "$dir/k.npy"
echo "progress_encoder_test: ok"
