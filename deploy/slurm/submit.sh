#!/usr/bin/env bash
# Submits `uvd batch` to Slurm: a job array of SHARDS tasks, then the summary once they all
# ended (afterany: a task with a failed episode exits 3, and the summary indexes it too).
# Prints the two job ids. Extra arguments go to every `uvd batch run`.
# Usage: deploy/slurm/submit.sh MANIFEST OUT SHARDS [uvd batch run options...]
# Environment: UVD_BIN (default: uvd on PATH); anything sbatch reads (SBATCH_PARTITION, ...).
set -euo pipefail
if (($# < 3)); then
  echo "usage: $0 MANIFEST OUT SHARDS [uvd batch run options...]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
manifest=$(realpath "$1")
out=$(realpath -m "$2")
shards=$3
shift 3
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "$0: SHARDS must be a positive integer" >&2; exit 2; }
mkdir -p "$out/slurm"
export UVD_MANIFEST="$manifest" UVD_OUT="$out" UVD_BATCH_ARGS="$*"
array=$(sbatch --parsable --array="0-$((shards - 1))" --chdir="$out/slurm" --export=ALL \
  "$here/uvd-batch.sbatch")
summary=$(sbatch --parsable --dependency="afterany:${array%%;*}" --chdir="$out/slurm" \
  --export=ALL "$here/uvd-summary.sbatch")
echo "array ${array%%;*} summary ${summary%%;*}"
