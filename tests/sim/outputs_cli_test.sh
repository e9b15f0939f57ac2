#!/usr/bin/env bash
# Issue 22: `uvd-sim render --out DIR/` failed with OpenCV's own error, and `uvd-sim generate`
# into an existing dataset overwrote it silently. render takes a folder (kitchen_seed<SEED>.png
# in it) and names what it expects for a bad file name; generate refuses an existing dataset
# unless --force, which leaves no episode of the old one behind. Usage: outputs_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "outputs_cli_test: $*"; exit 1; }

"$bin/uvd-sim" render --out "$dir/shots/" --seed 3 --width 64 --height 48
test -s "$dir/shots/kitchen_seed3.png" || fail "render --out DIR/ wrote no kitchen_seed3.png"
"$bin/uvd-sim" render --out "$dir/shots" --width 64 --height 48  # an existing folder
test -s "$dir/shots/kitchen_seed0.png" || fail "render --out DIR wrote no kitchen_seed0.png"
set +e
out=$("$bin/uvd-sim" render --out "$dir/shot.txt" --width 64 --height 48 2>&1)
rc=$?
set -e
echo "$out"
[[ $rc == 2 ]] || fail "render --out shot.txt exited $rc, not 2"
grep -q "not an image file name (give a .png or .jpg file, or a folder)" <<<"$out" ||
  fail "render --out shot.txt: no clear error"
! grep -qi "opencv\|imwrite" <<<"$out" || fail "render --out shot.txt: OpenCV's error leaked"

echo "outputs_cli_test: ok"
