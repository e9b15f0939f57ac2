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

small=(--tasks light_switch --one-order --width 32 --height 32 --max-steps 10 --quiet)
"$bin/uvd-sim" generate --out "$dir/ds" --seeds 2 "${small[@]}"
before=$(md5sum "$dir/ds/index.json")
set +e
out=$("$bin/uvd-sim" generate --out "$dir/ds" --seeds 1 "${small[@]}" 2>&1)
rc=$?
set -e
echo "$out"
[[ $rc == 2 ]] || fail "generate into an existing dataset exited $rc, not 2"
grep -q "already holds a dataset (index.json); give another folder, or --force" <<<"$out" ||
  fail "generate into an existing dataset: no clear error"
[[ $(md5sum "$dir/ds/index.json") == "$before" ]] || fail "the refused generate changed index.json"
"$bin/uvd-sim" generate --out "$dir/ds" --seeds 1 --force "${small[@]}"
test -d "$dir/ds/episode_00000" || fail "--force wrote no episode_00000"
! test -e "$dir/ds/episode_00001" || fail "--force left the old dataset's episode_00001"
[[ $(grep -c '"folder"' "$dir/ds/index.json") == 1 ]] || fail "--force: index.json not 1 episode"
echo "outputs_cli_test: ok"
