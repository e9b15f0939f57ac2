#!/usr/bin/env bash
# `uvd-policy run` and the lean `uvd-policy-run` refuse a model trained with another encoder,
# naming the field and both fingerprints, before they answer anything; the same model with its
# own card starts (and stops on SIGTERM with its summary). In-process LCM (memq://) only.
# Usage: run_refuses_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$bin/uvd-sim" generate --tasks light_switch --seeds 1 --width 64 --height 64 --timing regular \
  --out "$dir/data" --quiet
"$bin/uvd-policy" train --data "$dir/data" --out "$dir/model" --steps 2 --batch-size 8 --quiet

cp -r "$dir/model" "$dir/other"
pixel=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["encoder_fingerprint"])' "$dir/model/card.json")
# The same weights, with a card saying they were trained on another encoder's embeddings.
/usr/bin/python3 - "$dir/other/card.json" <<'PY'
import json, sys
card = json.load(open(sys.argv[1]))
card["encoder"] = "onnx:/models/other.onnx"
card["encoder_fingerprint"] = "0123456789abcdef"
json.dump(card, open(sys.argv[1], "w"))
PY

for run in "$bin/uvd-policy run" "$bin/uvd-policy-run"; do
  read -ra run <<<"$run"  # split once: the build's bin path holds no spaces
  echo "--- ${run[*]##*/}"
  # Control: the model as trained starts and stops cleanly on SIGTERM.
  rc=0
  timeout -s TERM 8 "${run[@]}" --model "$dir/model" --lcm-url memq:// \
    >"$dir/ok.log" 2>&1 || rc=$?
  [[ $rc == 0 || $rc == 124 ]] || { echo "run of a good model failed ($rc):"; cat "$dir/ok.log"; exit 1; }
  grep -q "0 actions answered, 0 errors" "$dir/ok.log" || { cat "$dir/ok.log"; exit 1; }

  rc=0
  timeout -s TERM 8 "${run[@]}" --model "$dir/other" --lcm-url memq:// \
    >"$dir/bad.log" 2>&1 || rc=$?
  cat "$dir/bad.log"
  [[ $rc == 2 ]] || { echo "expected exit 2 (refused), got $rc"; exit 1; }
  for word in "--model" "0123456789abcdef" "$pixel" "onnx:/models/other.onnx"; do
    grep -qF -- "$word" "$dir/bad.log" || { echo "the refusal does not name '$word'"; exit 1; }
  done
done
echo "run_refuses_cli_test: ok"
