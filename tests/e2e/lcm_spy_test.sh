#!/usr/bin/env bash
# lcm-spy with the project's jar, headless under xvfb-run, while uvdd serves real traffic:
# lcm-spy must find the project's types, and every channel must decode through lcm-spy's type
# database. Leaves a screenshot at BUILD/lcm-spy.png. Run inside netns_run.sh.
# Usage: lcm_spy_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
[[ "${UVD_IN_NETNS:-}" == 1 ]] || { echo "run inside tests/e2e/netns_run.sh"; exit 1; }
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
work=$(mktemp -d)
pids=()
groups=()  # process groups: xvfb-run leaves its Xvfb behind when only the script is killed
cleanup() {
  for g in "${groups[@]}"; do kill -- "-$g" 2>/dev/null || true; done
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
jar=$build/share/java/uvd_lcm_types.jar

"$build/bin/make_test_media" "$work/images" "$work/scene.avi" >/dev/null
"$build/bin/uvdd" --lcm-url "$url" --prefix SPY_ --data-dir "$work/data" --log-level warn \
  >"$work/uvdd.log" 2>&1 &
pids+=($!)

mkdir -p "$work/fb"
UVD_LCM_JAR=$jar setsid xvfb-run -a -s "-screen 0 1280x900x24 -fbdir $work/fb" \
  "$src/deploy/lcm-spy.sh" "--lcm-url=$url" >"$work/spy.log" 2>&1 &
groups+=($!)

javac -nowarn -cp "$jar:/usr/share/java/lcm.jar" -d "$work" "$src/tests/e2e/SpyDecodeCheck.java"
java -cp "$work:$jar:/usr/share/java/lcm.jar" SpyDecodeCheck "$url" 14 >"$work/decoded.txt" &
check=$!
sleep 2
uvd() { "$build/bin/uvd" "$@" --lcm-url "$url" --prefix SPY_; }
uvd stream --video "$work/scene.avi" --stream cam0 --demo spytask --fps 30 --wait --json "$work/s.json"
uvd stream --video "$work/scene.avi" --stream arm --live spytask --fps 30 >"$work/live.jsonl"
wait "$check"
sleep 1
cat "$work/decoded.txt"

status=0
expect() {
  if ! grep -q -- "$1" "$work/decoded.txt"; then echo "FAIL: no line matching '$1'"; status=1; fi
}
expect '^SPY_FRAME uvd.frame_t$'
expect '^SPY_CONTROL uvd.control_t$'
expect '^SPY_EMBEDDING uvd.embedding_t$'
expect '^SPY_SUBGOALS uvd.subgoals_t episode=spytask$'
expect '^SPY_GOAL uvd.goal_t task_id=spytask'
expect '^SPY_STATUS uvd.status_t dim='
expect '^SPY_TASKS uvd.task_list_t$'
if grep -q -E 'UNKNOWN|ERROR' "$work/decoded.txt"; then echo "FAIL: undecodable traffic"; status=1; fi
# lcm-spy itself started and found the project's types (15 in proto_lcm).
types=$(sed -n 's/^Found \([0-9]*\) LCM types$/\1/p' "$work/spy.log")
echo "lcm-spy: found ${types:-no} LCM types"
if [[ -z "$types" || "$types" -lt 15 ]]; then echo "FAIL: lcm-spy did not find the types"; cat "$work/spy.log"; status=1; fi
if [[ -f "$work/fb/Xvfb_screen0" ]]; then
  "$build/bin/xwd_to_png" "$work/fb/Xvfb_screen0" "$build/lcm-spy.png" && echo "screenshot: $build/lcm-spy.png"
fi
exit $status
