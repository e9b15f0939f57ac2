#!/usr/bin/env bash
# The main job on built-in defaults: set up, build, then decompose a sample demonstration.
# Usage: deploy/demo.sh [output dir, default out/demo]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/demo}
deploy/install_deps.sh
deploy/build.sh
mkdir -p "$out"
build/bin/uvd synth --out "$out/embeddings.npy" --meta "$out/truth.json"
build/bin/uvd decompose --embeddings "$out/embeddings.npy" --json "$out/subgoals.json" \
  --labels "$out/labels.npy"
echo "ground-truth subtask ends: $(tr -d ' \n' < "$out/truth.json" | grep -o '"completions":\[[0-9,]*\]')"
echo "UVD subgoals:              $(tr -d ' \n' < "$out/subgoals.json" | grep -o '"subgoals":\[[0-9,]*\]')"
echo "results in $out/"
