#!/usr/bin/env bash
# deploy/slurm on a real one-node Slurm: munged, slurmctld and slurmd started here on
# localhost with a configuration of their own (in a private network namespace, so their ports
# clash with nothing), torn down after. Submits a 2-shard `uvd batch` array and its summary
# over a small uvd-sim dataset with deploy/slurm/submit.sh, waits, and checks the per-episode
# outputs equal an unsharded run's byte for byte and the summary lists the same episodes.
# Needs root (the daemons), Debian's slurm-wlm and munge. Usage: slurm_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$(realpath "$1")
source=$(realpath "$2")
source "$source/tests/e2e/bus_test_lib.sh" slurm_test.sh /tmp/uvd_slurm.XXXXXX
chmod 755 "$dir"

source "$source/tests/deploy/slurm_lib.sh"

"$bin/uvd-sim" generate --tasks light_switch,microwave --seeds 3 --timing regular \
  --format mp4 --out "$dir/data" --quiet
"$bin/uvd" batch manifest "$dir/data" --out "$dir/manifest.tsv"
"$bin/uvd" batch run --quiet --manifest "$dir/manifest.tsv" --out "$dir/unsharded"

read -r _ array _ summary < <(UVD_BIN="$bin/uvd" "$source/deploy/slurm/submit.sh" \
  "$dir/manifest.tsv" "$dir/sharded" 2)
echo "submitted array $array and summary $summary"
slurm_wait "$array" "$summary" || true
cat "$dir"/sharded/slurm/*.out
[[ -f "$dir/sharded/index.json" ]] ||
  { echo "the summary job wrote no index"; tail -n 20 "$dir"/slurm*.log; exit 1; }
ls "$dir/sharded/shards"
[[ -f "$dir/sharded/shards/shard-0-of-2.json" && -f "$dir/sharded/shards/shard-1-of-2.json" ]] ||
  { echo "not both shards ran"; exit 1; }

episodes=$(ls "$dir/unsharded/episodes" | wc -l)
((episodes == 6)) || { echo "expected 6 episodes, got $episodes"; exit 1; }
diff -r -x record.json "$dir/unsharded/episodes" "$dir/sharded/episodes"
"$bin/uvd" batch summary --out "$dir/unsharded" >/dev/null
# The index without the shard and wall-time columns: equal.
cut -d, -f1-5,8- "$dir/unsharded/index.csv" >"$dir/unsharded.csv"
cut -d, -f1-5,8- "$dir/sharded/index.csv" >"$dir/sharded.csv"
diff "$dir/unsharded.csv" "$dir/sharded.csv"
grep -c ",ok," "$dir/sharded/index.csv" | grep -qx 6 || { echo "not all episodes ok"; exit 1; }
echo "slurm_test: ok ($episodes episodes, 2 array tasks, summary equal to the unsharded run)"
