#!/usr/bin/env bash
# What `uvd-policy train` prints agrees with itself (issue 22): the progress bar's loss is the
# figure of the "final loss" line (the mean of the last 5 % of the steps); the thread count is
# the one in use with the right plural ("1 threads" before); a --batch-size above the number of
# training frames gets a warning. The bar is drawn only on a terminal: the run goes through
# script(1) for a pseudo-terminal. Usage: train_output_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "train_output_cli_test: $*"; exit 1; }
"$bin/uvd-sim" generate --tasks light_switch --seeds 1 --max-steps 300 --width 64 --height 64 \
  --timing regular --out "$dir/data" --quiet

# train_on_tty LOG ARGS...: uvd-policy train ARGS on a pseudo-terminal, everything into LOG.
train_on_tty() {
  local log=$1
  shift
  local command="'$bin/uvd-policy' train --data '$dir/data' $*"
  script -qec "$command" /dev/null >"$log" 2>&1 || { cat "$log"; fail "train $* failed"; }
  tr '\r' '\n' <"$log" | sed 's/\x1b\[K//g'
}

train_on_tty "$dir/a.log" --out "$dir/m1" --steps 60 --batch-size 512 --threads 0 >"$dir/a.txt"
cat "$dir/a.txt"
frames=$(grep -o '^train: 1 demos (1 orders), [0-9]* frames' "$dir/a.txt" | grep -o '[0-9]* frames' |
  grep -o '[0-9]*') || fail "no summary line"
((frames < 512)) || fail "the dataset has $frames frames, not fewer than the batch"
grep -q "uvd-policy train: warning: --batch-size 512 is more than the [0-9]* training frames" \
  "$dir/a.txt" || fail "no warning for a batch larger than the data"
bar=$(grep '^train 60 steps' "$dir/a.txt" | tail -n 1 | grep -o 'loss [0-9.]*' | head -n 1 |
  cut -d' ' -f2) || fail "no final progress bar line"
final=$(grep -o 'final loss [0-9.]*' "$dir/a.txt" | cut -d' ' -f3) || fail "no final loss line"
[[ -n "$bar" && "$bar" == "$final" ]] || fail "the bar ends at loss '$bar', the final line says '$final'"
card=$(python3 -c 'import json, sys; print("%.5f" % json.load(open(sys.argv[1]))["final_loss"])' \
  "$dir/m1/card.json")
[[ "$card" == "$final" ]] || fail "card.json final_loss $card, the final line $final"
threads=$(grep -o '[0-9]* torch threads\? (--threads 0: libtorch'"'"'s default' "$dir/a.txt") ||
  fail "no thread count with --threads 0"
count=${threads%% *}
if ((count == 1)); then [[ $threads == "1 torch thread ("* ]] || fail "plural: $threads"; fi
if ((count != 1)); then [[ $threads == "$count torch threads ("* ]] || fail "plural: $threads"; fi
grep -q '\b1 threads\b' "$dir/a.txt" && fail "'1 threads'"

train_on_tty "$dir/b.log" --out "$dir/m2" --steps 2 --batch-size 8 --threads 1 >"$dir/b.txt"
grep -q ", 1 torch thread$" "$dir/b.txt" || { cat "$dir/b.txt"; fail "--threads 1: not '1 torch thread'"; }
grep -q "warning" "$dir/b.txt" && { cat "$dir/b.txt"; fail "a warning with a batch smaller than the data"; }
train_on_tty "$dir/c.log" --out "$dir/m3" --steps 2 --batch-size 8 --threads 2 >"$dir/c.txt"
grep -q ", 2 torch threads$" "$dir/c.txt" || { cat "$dir/c.txt"; fail "--threads 2: not '2 torch threads'"; }
echo "train_output_cli_test: ok"
