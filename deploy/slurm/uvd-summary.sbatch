#!/usr/bin/env bash
# The summary after a `uvd batch` job array: index.json and index.csv in UVD_OUT, the episodes
# of UVD_MANIFEST not yet processed listed. submit.sh queues it with --dependency=afterok.
#SBATCH --job-name=uvd-summary
#SBATCH --output=uvd-summary-%j.out
set -euo pipefail
: "${UVD_MANIFEST:?}" "${UVD_OUT:?}"
exec "${UVD_BIN:-uvd}" batch summary --out "$UVD_OUT" --manifest "$UVD_MANIFEST"
