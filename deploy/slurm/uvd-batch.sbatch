#!/usr/bin/env bash
# One shard of `uvd batch run` per task of a Slurm job array: shard I/N from
# SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT, every shard writing into the same --out (a
# shared file system). A preempted or failed task can be resubmitted: finished episodes are
# skipped. Submit it with deploy/slurm/submit.sh, which also queues the summary after it.
#
# Environment: UVD_MANIFEST, UVD_OUT (required); UVD_BIN (default: uvd on PATH);
# UVD_BATCH_ARGS (more `uvd batch run` options, e.g. "--encoder onnx:/models/vip.onnx").
#SBATCH --job-name=uvd-batch
#SBATCH --cpus-per-task=2
#SBATCH --output=uvd-batch-%A_%a.out
set -euo pipefail
: "${UVD_MANIFEST:?set UVD_MANIFEST to the manifest}" "${UVD_OUT:?set UVD_OUT to the output folder}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array (sbatch --array=0-N)}"
# shellcheck disable=SC2086  # UVD_BATCH_ARGS is a list of options
exec "${UVD_BIN:-uvd}" batch run --quiet --manifest "$UVD_MANIFEST" --out "$UVD_OUT" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" ${UVD_BATCH_ARGS:-}
