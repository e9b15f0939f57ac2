#!/usr/bin/env bash
# deploy/import_mobilenet.py rebuilds nsfwjs's MobileNetV2 in PyTorch correctly: its 1280-d
# features equal nsfwjs's own forward pass on TensorFlow.js (relative L2 <= 1e-3) on seeded
# synthetic images and two kitchen renders, and `uvd embed --encoder torchscript:` equals torch
# (<= 1e-4); the model goes to BUILD_DIR/models/mobilenet.pt. Weights mapped wrong on purpose
# (depthwise kernels transposed; torchvision's symmetric padding for the stride-2 convolutions)
# fail the reference check. The npm packages come from deploy/install_deps.sh: missing, the
# test fails (nothing is skipped, nothing is fetched).
# Usage: import_mobilenet_test.sh BIN_DIR SOURCE_DIR BUILD_DIR NPM_PREFIX
set -euo pipefail
bin=$1
src=$2
build=$3
prefix=$4
for package in nsfwjs @tensorflow/tfjs; do
  if [[ ! -f $prefix/node_modules/$package/package.json ]]; then
    echo "FAIL: $prefix/node_modules/$package is missing: deploy/install_deps.sh installs it" \
         "(into \$UVD_NPM_PREFIX, default /opt/uvd-npm; configure with -DUVD_NPM_PREFIX=...)"
    exit 1
  fi
done
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/renders"
for seed in 3 11; do
  "$bin/uvd-sim" render --seed "$seed" --out "$dir/renders/kitchen_$seed.png"
done

out=$build/models/mobilenet.pt
import=(/usr/bin/python3 "$src/deploy/import_mobilenet.py" --uvd "$bin/uvd" --npm-prefix "$prefix"
        --quiet)
"${import[@]}" --images "$dir/renders" --out "$out" | tee "$dir/import.txt"
grep -q "^reference (nsfwjs on tfjs) vs torch: max relative error" "$dir/import.txt"
/usr/bin/python3 - "$out" <<'PY'
import json, sys
from pathlib import Path
out = Path(sys.argv[1])
card = json.loads(out.with_suffix(".card.json").read_text())
sidecar = json.loads(out.with_suffix(".json").read_text())
ref, parity = card["reference"], card["parity_uvd_embed_vs_torch"]
assert card["source"]["versions"]["nsfwjs"] == "4.4.0", card["source"]
assert card["weights_mapped"] == 260, card["weights_mapped"]
assert ref["images"] == 8, ref
assert ref["max_rel_err"] <= 1e-3, ref
assert parity["max_rel_err"] <= 1e-4, parity
assert sidecar["dim"] == 1280 and sidecar["input_size"] == 224, sidecar
print(f"card: reference max rel err {ref['max_rel_err']:.2e} (abs {ref['max_abs_diff']:.2e}), "
      f"uvd parity {parity['max_rel_err']:.2e}")
PY
# The exported model serves: 1280-d rows through uvd's torchscript: encoder.
"$bin/uvd" embed --encoder "torchscript:$out" --frames "$dir/renders" --out "$dir/k.npy"
/usr/bin/python3 -c "import numpy, sys; a = numpy.load(sys.argv[1]); assert a.shape == (2, 1280), \
  a.shape" "$dir/k.npy"

for error in transpose-depthwise symmetric-padding; do
  status=0
  "${import[@]}" --synthetic 2 --deliberate-error "$error" --out "$dir/$error.pt" \
    >"$dir/$error.txt" 2>&1 || status=$?
  if [[ $status != 2 ]] || ! grep -q "are mapped wrong" "$dir/$error.txt"; then
    echo "FAIL: --deliberate-error $error passed the reference check (exit $status)"
    cat "$dir/$error.txt"
    exit 1
  fi
  [[ ! -e $dir/$error.pt ]] || { echo "FAIL: a model that failed the check was left"; exit 1; }
  grep "^reference" "$dir/$error.txt"
done
echo "import_mobilenet_test: ok"
