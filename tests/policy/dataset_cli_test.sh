#!/usr/bin/env bash
# A lab's own dataset, written by hand with NumPy (np.save) and PNG frames, no index.json:
# `uvd-policy dataset check` finds it clean (exit 0, summary), `train` trains on it (no ground
# truth: every demo kept, `--labels oracle` refused), and `evaluate` refuses an order that is
# not of kitchen subtasks. A broken copy: `check` names each problem on a line (exit 3) and
# `train` refuses with the same lines (exit 2). Usage: dataset_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
py=/usr/bin/python3  # Debian's, with python3-numpy
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$py" - "$dir/ds" <<'PY'
import json, os, struct, sys, zlib
import numpy as np

def write_png(path, rgb):  # rgb: H x W x 3 uint8
    h, w, _ = rgb.shape
    raw = b"".join(b"\0" + rgb[y].tobytes() for y in range(h))
    chunk = lambda tag, data: (struct.pack(">I", len(data)) + tag + data +
                               struct.pack(">I", zlib.crc32(tag + data) & 0xffffffff))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))

root = sys.argv[1]
rng = np.random.default_rng(7)
for e, (steps, order) in enumerate([(16, ["microwave"]), (12, ["pick cup", "place cup"])]):
    ep = os.path.join(root, f"demo_{e}")
    os.makedirs(os.path.join(ep, "frames"))
    for t in range(steps):
        img = np.zeros((48, 64, 3), np.uint8)
        img[:, :, 0] = 20 * t % 256
        img[8:16, 4 * t % 60:4 * t % 60 + 4, :] = 255
        write_png(os.path.join(ep, "frames", f"{t:06d}.png"), img)
    np.save(os.path.join(ep, "actions.npy"), rng.normal(0, 0.01, (steps, 4)))  # float64
    np.save(os.path.join(ep, "proprio.npy"), rng.normal(0, 1, (steps, 9)).astype(np.float32))
    json.dump({"task_order": order, "seed": e, "fps": 15}, open(os.path.join(ep, "meta.json"), "w"))
PY

# Clean: exit 0 and the summary.
"$bin/uvd-policy" dataset check "$dir/ds" | tee "$dir/check.log"
grep -qF "dataset check: $dir/ds: 2 episodes, 28 frames, A = 4 action entries, P = 9 proprio entries; frames: 2 frames/" \
  "$dir/check.log" || fail "summary"
grep -qF "0 problems" "$dir/check.log" || fail "clean dataset has problems"

# Train on it: every demo kept (no ground truth), the card says what it trained on.
"$bin/uvd-policy" train --data "$dir/ds" --out "$dir/model" --steps 3 --batch-size 8 --quiet |
  tee "$dir/train.log"
grep -q "^train: 2 of 2 demos have no completion steps" "$dir/train.log" || fail "no-ground-truth line"
grep -q "^train: 2 demos (2 orders), 28 frames" "$dir/train.log" || fail "did not train on both demos"
"$py" - "$dir/model/card.json" <<'PY'
import json, sys
card = json.load(open(sys.argv[1]))
assert card["demos"] == 2 and card["samples"] == 28, card
assert card["action_dim"] == 4 and card["proprio_dim"] == 9, card
assert sorted(card["training_orders"]) == ["microwave", "pick cup,place cup"], card["training_orders"]
PY

# Labels that need ground truth: refused, naming the option and why.
rc=0
"$bin/uvd-policy" train --data "$dir/ds" --out "$dir/model_oracle" --labels oracle --steps 2 \
  --batch-size 8 --quiet >"$dir/oracle.log" 2>&1 || rc=$?
cat "$dir/oracle.log"
[[ $rc == 2 ]] || fail "oracle labels: expected exit 2, got $rc"
grep -qF -- "--labels oracle: needs the ground-truth completion steps of every demo" "$dir/oracle.log" ||
  fail "oracle refusal does not say why"
[[ ! -e "$dir/model_oracle" ]] || fail "a model was written with oracle labels"

# evaluate rolls out in the kitchen: an order of other subtasks is refused before any rollout.
rc=0
"$bin/uvd-policy" evaluate --model "$dir/model" --data "$dir/ds" --rollouts 1 --max-steps 5 \
  --quiet >"$dir/evaluate.log" 2>&1 || rc=$?
cat "$dir/evaluate.log"
[[ $rc == 2 ]] || fail "evaluate: expected exit 2, got $rc"
grep -qF "demo_1: meta.json task_order 'pick cup,place cup': unknown subtask 'pick cup'" \
  "$dir/evaluate.log" || fail "evaluate refusal does not name the order"

# A broken copy: each problem on its own line, exit 3; train refuses with the same lines.
cp -r "$dir/ds" "$dir/bad"
"$py" - "$dir/bad" <<'PY'
import os, sys
import numpy as np
root = sys.argv[1]
np.save(os.path.join(root, "demo_0", "actions.npy"), np.zeros((16, 4), np.int64))
np.save(os.path.join(root, "demo_1", "proprio.npy"), np.zeros((11, 9), np.float32))
a = np.zeros((12, 4)); a[3, 1] = np.nan
np.save(os.path.join(root, "demo_1", "actions.npy"), a)
PY
rm "$dir/bad/demo_0/frames/000015.png"
rc=0
"$bin/uvd-policy" dataset check "$dir/bad" >"$dir/bad.log" 2>&1 || rc=$?
cat "$dir/bad.log"
[[ $rc == 3 ]] || fail "check of a broken dataset: expected exit 3, got $rc"
expect=(
  "demo_0/actions.npy: dtype '<i8' is not supported; expected float32 ('<f4') or float64 ('<f8')"
  "demo_0/frames/: 15 frames, but proprio.npy has 16 rows"
  "demo_1/actions.npy: 1 value(s) NaN or infinite (as float32), the first at row 3, column 1"
  "demo_1/proprio.npy: 11 rows, but actions.npy has 12"
)
for line in "${expect[@]}"; do
  grep -qxF "$line" "$dir/bad.log" || fail "check does not name: $line"
done
grep -qF "; 4 problems" "$dir/bad.log" || fail "check summary does not count 4 problems"
rc=0
"$bin/uvd-policy" train --data "$dir/bad" --out "$dir/model_bad" --steps 2 --batch-size 8 \
  --quiet >"$dir/train_bad.log" 2>&1 || rc=$?
cat "$dir/train_bad.log"
[[ $rc == 2 ]] || fail "train on a broken dataset: expected exit 2, got $rc"
grep -qF -- "--data: $dir/bad: 4 problems:" "$dir/train_bad.log" || fail "train does not count the problems"
for line in "${expect[@]}"; do
  grep -qF "  $line" "$dir/train_bad.log" || fail "train does not name: $line"
done
# A folder that is not there is bad usage (exit 2), not a dataset problem.
rc=0
"$bin/uvd-policy" dataset check "$dir/nope" >/dev/null 2>&1 || rc=$?
[[ $rc == 2 ]] || fail "check of a missing folder: expected exit 2, got $rc"
echo "dataset_cli_test: ok"
