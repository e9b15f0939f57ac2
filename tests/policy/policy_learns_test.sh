#!/usr/bin/env bash
# The learned policy learns: trained on 20 scripted demonstrations of one subtask (light switch,
# regular timing), it completes the subtask in most of 20 rollouts from initial states no
# demonstration started from; the same network after a single optimiser step (as good as
# untrained) completes it in almost none. Real MuJoCo, EGL and libtorch; ~8 min on 2 cores.
# Usage: policy_learns_test.sh BIN_DIR
set -euo pipefail
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/uvd-sim" generate --tasks light_switch --seeds 20 --seed 100 --timing regular \
  --max-steps 300 --out "$work/data" --quiet
train() {
  "$bin/uvd-policy" train --data "$work/data" --out "$work/$1" --labels final --steps "$2" \
    --batch-size 256 --seed 7 --quiet
}
# Prints the success rate ("all" row of evaluate's table: rollouts, success, completion).
evaluate() {
  "$bin/uvd-policy" evaluate --model "$work/$1" --data "$work/data" --goals final --rollouts 1 \
    --seed 5000 --max-steps 300 --quiet | tee "$work/$1.log" | awk '$1 == "all" {print $3}'
}
train trained 1500
train untrained 1
trained=$(evaluate trained)
untrained=$(evaluate untrained)
cat "$work/trained.log" "$work/untrained.log"
echo "success over 20 rollouts: trained $trained, untrained $untrained"
awk -v t="$trained" -v u="$untrained" 'BEGIN {
  if (t == "" || u == "") { print "FAIL: no success rate in evaluate'"'"'s output"; exit 1 }
  if (t < 0.6) { print "FAIL: the trained policy succeeded in fewer than 60% of rollouts"; exit 1 }
  if (u > 0.2) { print "FAIL: the untrained policy succeeded in more than 20% of rollouts"; exit 1 }
  print "PASS" }'
