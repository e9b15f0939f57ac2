#!/usr/bin/env bash
# deploy/slurm/submit-table.sh on a real one-node Slurm (tests/deploy/slurm_lib.sh): a tiny
# `uvd-policy table` (2 orders, 2 methods x 2 partitions = 4 cells) as a job array and its
# summary; every cell (training orders, final loss, counts, each rollout's seed, steps and
# subtasks) and every row of the table equal a local run's. Needs root, slurm-wlm and munge.
# Usage: slurm_table_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$(realpath "$1")
source=$(realpath "$2")
source "$source/tests/e2e/bus_test_lib.sh" slurm_table_test.sh /tmp/uvd_slurm_table.XXXXXX
chmod 755 "$dir"
source "$source/tests/deploy/slurm_lib.sh"

args=(--tasks light_switch,microwave --held-out 1 --partitions 2 --methods final,uvd
  --demos-per-order 2 --rollouts 2 --new-start-rollouts 1 --steps 30 --batch-size 16
  --max-steps 60 --width 48 --height 48 --threads 1)
"$bin/uvd-policy" table --out "$dir/local" --quiet "${args[@]}" >"$dir/local.log"

read -r _ array _ summary _ cells < <(UVD_POLICY_BIN="$bin/uvd-policy" \
  "$source/deploy/slurm/submit-table.sh" "$dir/array" "${args[@]}")
echo "submitted array $array ($cells cells) and summary $summary"
((cells == 4)) || { echo "expected 4 cells, the script counted $cells"; exit 1; }
slurm_wait "$array" "$summary" || true
cat "$dir"/array/slurm/*.out
[[ -f "$dir/array/table.json" ]] ||
  { echo "the summary job wrote no table"; tail -n 20 "$dir"/slurm*.log; exit 1; }
[[ -f "$dir/array/table.png" ]] || { echo "the summary job drew no table.png"; exit 1; }
/usr/bin/python3 - "$dir/local/table.json" "$dir/array/table.json" <<'PY'
import json, sys
local, array = (json.load(open(p)) for p in sys.argv[1:3])
def cell(c):  # everything but the wall time of its training
    return {k: v for k, v in c.items() if k != "train_seconds"}
assert len(local["cells"]) == len(array["cells"]) == 4, (len(local["cells"]), len(array["cells"]))
for a, b in zip(local["cells"], array["cells"]):
    assert cell(a) == cell(b), f"cell {a['method']} p{a['partition']} differs:\n{cell(a)}\n{cell(b)}"
    assert len(a["rollouts"]) == 6, len(a["rollouts"])  # 2 orders x (2 from demos + 1 new)
assert local["rows"] == array["rows"], (local["rows"], array["rows"])
assert local["demos"] == array["demos"] == 6, (local["demos"], array["demos"])
print("slurm_table_test: ok (4 cells from 4 array tasks and the summary equal the local run)")
PY
# A summary with a cell missing fails and names its file.
rm "$dir/array/cells/cell-1.json"
if "$bin/uvd-policy" table --out "$dir/array" --summarize "${args[@]}" >"$dir/missing.log" 2>&1; then
  echo "the summary of 3 of 4 cells succeeded"; exit 1
fi
grep -q "cell-1.json" "$dir/missing.log" || { cat "$dir/missing.log"; echo "no file named"; exit 1; }
