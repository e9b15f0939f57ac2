#!/usr/bin/env bash
# `uvd-policy train --subgoal-encoder E` labels with UVD's subgoals in E's embeddings while the
# policy sees --encoder's; the model card records E, and `evaluate` follows E's subgoals unless
# told otherwise (--subgoal-encoder pixel gives other subgoals on the same demonstrations).
# Usage: subgoal_encoder_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$bin/uvd-sim" generate --tasks microwave,light_switch --one-order --seeds 2 --seed 300 \
  --timing regular --max-steps 200 --width 64 --height 64 --out "$work/data" --quiet
"$bin/uvd-policy" train --data "$work/data" --out "$work/model" --labels uvd --steps 1 \
  --batch-size 8 --subgoal-encoder kitchen --quiet > "$work/train.log"
grep -q "UVD decomposes the embeddings of encoder torchscript:.*kitchen.pt; the policy sees pixel's" \
  "$work/train.log" || { cat "$work/train.log"; fail "no line naming both encoders"; }
card() { python3 -c 'import json,sys; c=json.load(open(sys.argv[1])); print(c["encoder"], c["subgoal_encoder"])' "$1"; }
[[ $(card "$work/model/card.json") == "pixel kitchen" ]] || fail "card: $(card "$work/model/card.json")"
evaluate() {
  "$bin/uvd-policy" evaluate --model "$work/model" --data "$work/data" --rollouts 1 \
    --max-steps 2 --quiet --json "$work/$1.json" "${@:2}" > /dev/null
  python3 -c 'import json,sys; print([r["subgoals"] for r in json.load(open(sys.argv[1]))["runs"]])' \
    "$work/$1.json"
}
from_card=$(evaluate card)
kitchen=$(evaluate kitchen --subgoal-encoder kitchen)
pixel=$(evaluate pixel --subgoal-encoder pixel)
[[ "$from_card" == "$kitchen" ]] || fail "evaluate followed $from_card, not the card's kitchen $kitchen"
[[ "$kitchen" != "$pixel" ]] || fail "kitchen and pixel subgoals are the same ($pixel): no test"
echo "subgoals: kitchen $kitchen, pixel $pixel"
echo PASS
