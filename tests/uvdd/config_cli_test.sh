#!/usr/bin/env bash
# uvdd's configuration errors all exit 2 with a message naming the option: an unknown --encoder
# kind or a model that does not load exited 1 (issue 22), and a --config key written with
# underscores (min_interval) now gets the flag's spelling suggested. Runs on memq:// only.
# Usage: config_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "config_cli_test: $*"; exit 1; }

# expect_config_error WHAT MESSAGE UVDD_ARGS...: uvdd exits 2 and prints MESSAGE on stderr.
expect_config_error() {
  local what=$1 message=$2
  shift 2
  local rc=0
  timeout 10 "$bin/uvdd" --lcm-url memq:// --data-dir "$dir/data" "$@" 2>"$dir/err" || rc=$?
  cat "$dir/err"
  [[ $rc == 2 ]] || fail "$what: exit $rc, not 2"
  grep -qF -- "$message" "$dir/err" || fail "$what: stderr lacks: $message"
}

expect_config_error "an option out of bounds" "--min-interval" --min-interval -1
expect_config_error "a memory budget below 64 MiB" \
  "uvdd: error: max-memory: 1000000 bytes is less than 67108864 (64 MiB)" --max-memory 1000000
expect_config_error "an unknown encoder" \
  "uvdd: error: encoder 'vip': unknown kind; expected 'pixel', 'kitchen', 'onnx:PATH'" \
  --encoder vip
expect_config_error "a missing model" "deploy/export_encoder.py" --encoder "onnx:$dir/none.onnx"
printf 'encoder = "pixel"\nmin_interval = 5\n' >"$dir/uvdd.toml"
expect_config_error "an underscore key" \
  "uvdd.toml:2: unknown option 'min_interval' (did you mean 'min-interval'?" \
  --config "$dir/uvdd.toml"
echo "config_cli_test: ok"
