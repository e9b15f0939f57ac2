#!/usr/bin/env bash
# `uvd-policy train` drops demonstrations that did not complete their task order (a failed
# demonstration teaches failure), says how many, and refuses a dataset with none that did,
# naming --data. Usage: train_drops_failed_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
gen() {  # gen OUT SEED MAX_STEPS
  "$bin/uvd-sim" generate --tasks light_switch --seeds 1 --seed "$2" --max-steps "$3" \
    --width 64 --height 64 --timing regular --out "$1" --quiet
}
gen "$dir/good" 1 300
gen "$dir/failed" 2 10  # far too few steps to reach the switch
python3 - "$dir/failed/index.json" <<'PY'
import json, sys
assert not json.load(open(sys.argv[1]))[0]["success"], "the short demo was expected to fail"
PY

# One complete and one failed demonstration: trains on the complete one only.
mkdir "$dir/mixed"
cp -r "$dir/good/episode_00000" "$dir/mixed/complete"
cp -r "$dir/failed/episode_00000" "$dir/mixed/failed"
python3 - "$dir" <<'PY'
import json, sys
d = sys.argv[1]
good = json.load(open(d + "/good/index.json"))[0]
bad = json.load(open(d + "/failed/index.json"))[0]
good["folder"], bad["folder"] = "complete", "failed"
json.dump([good, bad], open(d + "/mixed/index.json", "w"))
PY
"$bin/uvd-policy" train --data "$dir/mixed" --out "$dir/model" --steps 2 --batch-size 8 \
  --quiet | tee "$dir/mixed.log"
grep -q "dropped 1 of 2 demos that did not complete their task order" "$dir/mixed.log" ||
  { echo "the failed demo was not reported as dropped"; exit 1; }
grep -q "^train: 1 demos" "$dir/mixed.log" || { echo "trained on more than the complete demo"; exit 1; }

# Only failed demonstrations: refused, naming the field and the reason.
rc=0
"$bin/uvd-policy" train --data "$dir/failed" --out "$dir/model2" --steps 2 --batch-size 8 \
  --quiet >"$dir/failed.log" 2>&1 || rc=$?
cat "$dir/failed.log"
[[ $rc == 2 ]] || { echo "expected exit 2 (refused), got $rc"; exit 1; }
grep -qF -- "--data: none of the 1 demonstrations completed its task order" "$dir/failed.log" ||
  { echo "the refusal does not say why"; exit 1; }
[[ ! -e "$dir/model2" ]] || { echo "a model was written from failed demos"; exit 1; }
echo "train_drops_failed_cli_test: ok"
