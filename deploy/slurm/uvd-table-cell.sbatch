#!/usr/bin/env bash
# One cell of `uvd-policy table` per task of a Slurm job array (`--cell SLURM_ARRAY_TASK_ID`):
# it records the table's demonstrations (the same in every task: they are seeded), trains its
# method on its partition and runs its rollouts, into UVD_TABLE_OUT/cells/cell-I.json (a shared
# file system). A failed task can be resubmitted alone. Submit with
# deploy/slurm/submit-table.sh, which also queues the summary after it.
#
# Environment: UVD_TABLE_OUT (required); UVD_POLICY_BIN (default: uvd-policy on PATH);
# UVD_TABLE_ARGS (the table's options, the same for every task and the summary).
#SBATCH --job-name=uvd-table
#SBATCH --cpus-per-task=2
#SBATCH --output=uvd-table-%A_%a.out
set -euo pipefail
: "${UVD_TABLE_OUT:?set UVD_TABLE_OUT to the output folder}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array (sbatch --array=0-N)}"
# shellcheck disable=SC2086  # UVD_TABLE_ARGS is a list of options
exec "${UVD_POLICY_BIN:-uvd-policy}" table --quiet --out "$UVD_TABLE_OUT" \
  --cell "$SLURM_ARRAY_TASK_ID" ${UVD_TABLE_ARGS:-}
