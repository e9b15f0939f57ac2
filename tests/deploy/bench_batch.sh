#!/usr/bin/env bash
# Throughput of `uvd batch run` and its scaling from 1 to 2 shards on this machine: a uvd-sim
# dataset, one shard over all of it with every core's thread, then two shards at once with half
# the threads each (as two Slurm array tasks would share one node), each into a fresh --out;
# prints each shard's episodes/s and frames/s and the ratio of the two-shard rate (all
# episodes / wall time until both finished) to one.
# Usage: bench_batch.sh BIN_DIR [SEEDS] [uvd batch run options, e.g. --encoder onnx:M.onnx]
set -euo pipefail
bin=$(realpath "$1")
seeds=${2:-6}
shift $(($# >= 2 ? 2 : 1))
dir=$(mktemp -d /tmp/uvd_bench_batch.XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$bin/uvd-sim" generate --tasks light_switch,microwave --seeds "$seeds" --timing regular \
  --format mp4 --out "$dir/data" --quiet
"$bin/uvd" batch manifest "$dir/data" --out "$dir/manifest.tsv" 2>/dev/null
episodes=$(grep -vc '^#' "$dir/manifest.tsv")
now() { date +%s.%N; }

start=$(now)
cores=$(nproc)
half=$((cores > 1 ? cores / 2 : 1))
"$bin/uvd" batch run --quiet --manifest "$dir/manifest.tsv" --out "$dir/one" --threads "$cores" "$@"
one=$(awk -v a="$(now)" -v b="$start" 'BEGIN { print a - b }')

start=$(now)
"$bin/uvd" batch run --quiet --manifest "$dir/manifest.tsv" --out "$dir/two" --shard 0/2 \
  --threads "$half" "$@" &
"$bin/uvd" batch run --quiet --manifest "$dir/manifest.tsv" --out "$dir/two" --shard 1/2 \
  --threads "$half" "$@" &
wait
two=$(awk -v a="$(now)" -v b="$start" 'BEGIN { print a - b }')
awk -v n="$episodes" -v one="$one" -v two="$two" 'BEGIN {
  printf "%d episodes: 1 shard %.1f s (%.2f episodes/s), 2 shards at once %.1f s (%.2f episodes/s): %.2fx\n",
         n, one, n / one, two, n / two, one / two }'
for f in "$dir"/one/shards/*.json "$dir"/two/shards/*.json; do
  grep -h -E '"(shard|count|processed|frames|wall_s|episodes_per_s|frames_per_s)"' "$f" | tr -d '\n '
  echo
done
