#!/usr/bin/env bash
# The summary after a `uvd-policy table` job array: UVD_TABLE_OUT/table.json and table.png
# from every cell's file (it fails, naming the file, if a cell is missing).
# submit-table.sh queues it with --dependency=afterok.
#SBATCH --job-name=uvd-table-summary
#SBATCH --output=uvd-table-summary-%j.out
set -euo pipefail
: "${UVD_TABLE_OUT:?}"
# shellcheck disable=SC2086  # UVD_TABLE_ARGS is a list of options
exec "${UVD_POLICY_BIN:-uvd-policy}" table --out "$UVD_TABLE_OUT" --summarize ${UVD_TABLE_ARGS:-}
