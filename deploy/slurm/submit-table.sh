#!/usr/bin/env bash
# Submits `uvd-policy table` to Slurm: a job array with one task per (method, partition) cell
# (`--cell I`, each into OUT/cells/cell-I.json), then the summary (`--summarize`: OUT/table.json
# and table.png) once they all succeeded. Prints the two job ids. Extra arguments go to every
# `uvd-policy table` (give them all the same, so the cells belong to one table).
# Usage: deploy/slurm/submit-table.sh OUT [uvd-policy table options...]
# Environment: UVD_POLICY_BIN (default: uvd-policy on PATH); anything sbatch reads.
set -euo pipefail
if (($# < 1)); then
  echo "usage: $0 OUT [uvd-policy table options...]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
out=$(realpath -m "$1")
shift
bin=${UVD_POLICY_BIN:-uvd-policy}
cells=$("$bin" table --out "$out" --list-cells "$@" | wc -l)
((cells > 0)) || { echo "$0: the table has no cells" >&2; exit 2; }
mkdir -p "$out/slurm"
export UVD_POLICY_BIN="$bin" UVD_TABLE_OUT="$out" UVD_TABLE_ARGS="$*"
array=$(sbatch --parsable --array="0-$((cells - 1))" --chdir="$out/slurm" --export=ALL \
  "$here/uvd-table-cell.sbatch")
summary=$(sbatch --parsable --dependency="afterok:${array%%;*}" --chdir="$out/slurm" \
  --export=ALL "$here/uvd-table-summary.sbatch")
echo "array ${array%%;*} summary ${summary%%;*} cells $cells"
