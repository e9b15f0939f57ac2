#!/usr/bin/env bash
# From a real `uvd batch run` output plus the user's actions to a training dataset:
# `uvd-policy dataset import` copies the batch's embeddings (with their encoder identity) and the
# actions into episode folders, the result checks clean, and `train --encoder pixel` trains on the
# stored embeddings (the batch's fingerprint is the model's). Embeddings of another encoder are
# refused, naming both fingerprints; an import with problems lists them all and writes nothing.
# Usage: dataset_import_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
py=/usr/bin/python3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Videos of a lab (here: two sim episodes) and their embeddings from `uvd batch run`.
"$bin/uvd-sim" generate --tasks light_switch --seeds 2 --max-steps 300 --width 64 --height 64 \
  --timing regular --format mp4 --out "$dir/sim" --quiet
"$bin/uvd" batch manifest "$dir/sim" --out "$dir/manifest.tsv"
"$bin/uvd" batch run --manifest "$dir/manifest.tsv" --out "$dir/batch" --encoder pixel --quiet
# The lab's own actions, one folder per batch episode id (here the sim's, without its meta.json).
for ep in "$dir"/sim/episode_*; do
  id=$(basename "$ep")
  mkdir -p "$dir/actions/$id"
  cp "$ep/actions.npy" "$ep/proprio.npy" "$dir/actions/$id/"
  echo '{"task_order": ["light_switch"], "seed": 3}' >"$dir/actions/$id/meta.json"
done
# A batch episode with no actions: left out, and said so.
mkdir -p "$dir/batch/episodes/extra"
cp "$dir/batch/episodes/episode_00000/record.json" "$dir/batch/episodes/extra/"

"$bin/uvd-policy" dataset import --batch "$dir/batch" --actions "$dir/actions" --out "$dir/ds" |
  tee "$dir/import.log"
frames=$("$py" -c "import json,sys; print(sum(r['frames'] for r in
  (json.load(open(f'$dir/batch/episodes/episode_0000{i}/record.json')) for i in (0, 1))))")
fingerprint=$("$py" -c "import json; print(json.load(open('$dir/batch/episodes/episode_00000/record.json'))['config']['encoder_fingerprint'])")
grep -qF "dataset import: wrote $dir/ds: 2 episodes, $frames frames, embeddings of pixel (fingerprint $fingerprint" \
  "$dir/import.log" || fail "import summary"
grep -qF "1 batch episode without an --actions folder left out: extra" "$dir/import.log" ||
  fail "the unused batch episode is not named"
for i in 0 1; do
  cmp "$dir/batch/episodes/episode_0000$i/embeddings.npy" "$dir/ds/episode_0000$i/embeddings.npy" ||
    fail "embeddings not copied"
  [[ ! -e "$dir/ds/episode_0000$i/frames" && ! -e "$dir/ds/episode_0000$i/video.mp4" ]] ||
    fail "frames copied"
done
"$bin/uvd-policy" dataset check "$dir/ds" | tee "$dir/check.log"
grep -qF "2 with embeddings.npy of pixel (fingerprint $fingerprint" "$dir/check.log" || fail "check summary"

# Train on the stored embeddings: the model's encoder is the batch's.
"$bin/uvd-policy" train --data "$dir/ds" --out "$dir/model" --encoder pixel --steps 3 \
  --batch-size 8 --quiet | tee "$dir/train.log"
grep -qF "train: 2 of 2 demos use their stored embeddings.npy (encoder pixel, fingerprint $fingerprint)" \
  "$dir/train.log" || fail "train did not use the stored embeddings"
"$py" - "$dir/model/card.json" "$fingerprint" "$frames" <<'PY'
import json, sys
card = json.load(open(sys.argv[1]))
assert card["encoder_fingerprint"] == sys.argv[2], card
assert card["samples"] == int(sys.argv[3]), card
PY

# Embeddings of another encoder, and no frames to embed instead: refused, both fingerprints named.
cp -r "$dir/ds" "$dir/other"
"$py" - "$dir/other/episode_00001/embeddings.encoder.json" <<'PY'
import json, sys
meta = json.load(open(sys.argv[1]))
meta["encoder"]["fingerprint"] = "00000000deadbeef"
json.dump(meta, open(sys.argv[1], "w"))
PY
rc=0
"$bin/uvd-policy" train --data "$dir/other" --out "$dir/model_other" --encoder pixel --steps 2 \
  --batch-size 8 --quiet >"$dir/other.log" 2>&1 || rc=$?
cat "$dir/other.log"
[[ $rc == 2 ]] || fail "embeddings of another encoder: expected exit 2, got $rc"
grep -qF "episode_00001/embeddings.encoder.json: embeddings.npy is of encoder 'pixel' (fingerprint 00000000deadbeef), but --encoder 'pixel' has fingerprint $fingerprint" \
  "$dir/other.log" || fail "the refusal does not name both fingerprints"
[[ ! -e "$dir/model_other" ]] || fail "a model was written"

# An import with problems: each named, nothing written.
mkdir "$dir/actions/ghost"
cp "$dir/actions/episode_00000/"*.npy "$dir/actions/ghost/"
"$py" -c "import numpy as np; np.save('$dir/actions/episode_00001/actions.npy', np.zeros((5, 4), np.float32))"
rc=0
"$bin/uvd-policy" dataset import --batch "$dir/batch" --actions "$dir/actions" --out "$dir/ds2" \
  >"$dir/import2.log" 2>&1 || rc=$?
cat "$dir/import2.log"
[[ $rc == 2 ]] || fail "import with problems: expected exit 2, got $rc"
grep -qF "import: 3 problems, nothing written:" "$dir/import2.log" || fail "problem count"
grep -qF "  ghost: no such episode in --batch $dir/batch/episodes" "$dir/import2.log" || fail "ghost"
grep -qE "  episode_00001/(embeddings.npy|proprio.npy): [0-9]+ rows, but actions.npy has 5" \
  "$dir/import2.log" || fail "row mismatch not named"
[[ ! -e "$dir/ds2" ]] || fail "import with problems wrote $dir/ds2"
ls -A "$dir" | grep -q partial && fail "a partial folder was left behind"
echo "dataset_import_cli_test: ok"
