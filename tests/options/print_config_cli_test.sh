#!/usr/bin/env bash
# Every program's --print-config is TOML (Python's tomllib reads it) that --config reads back to
# the same configuration: uvdd and each uvd-sim and uvd-policy subcommand (train, evaluate, run,
# table, rl), at their defaults and with strings holding `"` and `\`.
# Usage: print_config_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# toml_value FILE KEY: the value TOML gives KEY in FILE (fails if FILE is not TOML).
toml_value() {
  /usr/bin/python3 -c 'import sys, tomllib; print(tomllib.load(open(sys.argv[1], "rb"))[sys.argv[2]])' "$1" "$2"
}

# round_trip NAME COMMAND... [-- FLAGS...]: COMMAND FLAGS --print-config is TOML, and
# COMMAND --config THAT_FILE --print-config prints the same file again.
round_trip() {
  local name=$1
  shift
  local command=() flags=()
  while [[ $# -gt 0 && $1 != -- ]]; do command+=("$1"); shift; done
  [[ $# -gt 0 ]] && shift
  flags=("$@")
  "${command[@]}" "${flags[@]}" --print-config > "$dir/$name.toml"
  /usr/bin/python3 -c 'import sys, tomllib; tomllib.load(open(sys.argv[1], "rb"))' "$dir/$name.toml" ||
    { echo "$name: --print-config is not TOML:"; cat "$dir/$name.toml"; exit 1; }
  "${command[@]}" --config "$dir/$name.toml" --print-config > "$dir/$name.back.toml"
  diff -u "$dir/$name.toml" "$dir/$name.back.toml" || { echo "$name: read back differs"; exit 1; }
}

round_trip uvdd "$bin/uvdd"
grep -qx 'bot-core = \[\]' "$dir/uvdd.toml"
for sub in render generate quality record rollout expert; do
  round_trip "sim_$sub" "$bin/uvd-sim" "$sub"
done
for sub in train evaluate run table rl; do
  round_trip "policy_$sub" "$bin/uvd-policy" "$sub"
done
# The lean uvd-policy-run is `uvd-policy run`: the same options, the same file.
round_trip policy_run_lean "$bin/uvd-policy-run"
diff -u "$dir/policy_run.toml" "$dir/policy_run_lean.toml" ||
  { echo "uvd-policy-run: its configuration differs from uvd-policy run's"; exit 1; }
# A subcommand's own default (evaluate starts from initial states no demo used).
[[ $(toml_value "$dir/policy_train.toml" seed) == 0 ]] || { echo "train: seed default"; exit 1; }
[[ $(toml_value "$dir/policy_evaluate.toml" seed) == 1000000 ]] ||
  { echo "evaluate: seed default"; exit 1; }
# table's own defaults (the configuration of the README's Table I).
[[ $(toml_value "$dir/policy_table.toml" steps) == 4500 ]] || { echo "table: steps default"; exit 1; }
[[ $(toml_value "$dir/policy_table.toml" delta) == 1 ]] || { echo "table: delta default"; exit 1; }
[[ $(toml_value "$dir/policy_evaluate.toml" delta) == 3 ]] ||
  { echo "evaluate: delta took table's default (uvdd's is 3)"; exit 1; }
[[ $(toml_value "$dir/policy_table.toml" timing) == regular ]] ||
  { echo "table: timing default"; exit 1; }
[[ $(toml_value "$dir/policy_table.toml" input-dim) == 64 ]] ||
  { echo "table: input-dim default"; exit 1; }
[[ $(toml_value "$dir/policy_train.toml" input-dim) == 0 ]] ||
  { echo "train: input-dim took table's default"; exit 1; }
[[ $(toml_value "$dir/policy_table.toml" proprio-ignore) == ee_vx,ee_vy,ee_vz ]] ||
  { echo "table: proprio-ignore default"; exit 1; }
[[ $(toml_value "$dir/policy_table.toml" grasp-weight) == 20 ]] ||
  { echo "table: grasp-weight default"; exit 1; }
[[ -z $(toml_value "$dir/policy_train.toml" proprio-ignore) ]] ||
  { echo "train: proprio-ignore took table's default"; exit 1; }

round_trip uvdd_quotes "$bin/uvdd" -- --prefix 'LAB"1\'
[[ $(toml_value "$dir/uvdd_quotes.toml" prefix) == 'LAB"1\' ]] || { echo "uvdd: prefix changed"; exit 1; }
round_trip sim_quotes "$bin/uvd-sim" record -- --episode 'a"b\c # d'
[[ $(toml_value "$dir/sim_quotes.toml" episode) == 'a"b\c # d' ]] ||
  { echo "uvd-sim record: episode changed"; exit 1; }
round_trip policy_table_quotes "$bin/uvd-policy" table -- --out 'tab"le\ # x'
[[ $(toml_value "$dir/policy_table_quotes.toml" out) == 'tab"le\ # x' ]] ||
  { echo "uvd-policy table: out changed"; exit 1; }
echo "print_config_cli_test: ok"
