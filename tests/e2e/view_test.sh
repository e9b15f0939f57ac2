#!/usr/bin/env bash
# `uvd view` in a real browser. uvdd, a demo recorded with `uvd stream --demo`, and a live
# stream following it (`uvd stream --live`) on real LCM; two viewers: one fed (uvdd's prefix)
# and one whose feed is cut (a prefix nothing is sent on). While the live stream runs, stalled
# browsers (connections that never send a request) hold every HTTP thread of the fed viewer:
# its bus reading must still see every frame and goal. Then headless Chromium renders each
# viewer's page (one run: DOM dump and screenshot), and view_check must find the frame, the
# subgoal and the curves on the fed one and must fail on the cut one (whose page did load).
# Leaves the screenshots at BUILD/uvd-view.png and BUILD/uvd-view-cut.png.
# Run inside netns_run.sh (ttl=0, loopback only). Usage: view_test.sh BIN_DIR BUILD_DIR
set -euo pipefail
bin=$1 build=$2
source "$(dirname "$0")/bus_test_lib.sh" view_test.sh /tmp/uvd_view.XXXXXX
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
fed=8470 cut=8471 history=50
status=0
fail() { echo "FAIL: $*"; status=1; }
browser=$(command -v chromium-headless-shell || command -v chromium || true)
[[ -n "$browser" ]] || { echo "FAIL: no chromium-headless-shell or chromium (deploy/install_deps.sh)"; exit 1; }

"$bin/make_test_media" "$dir/media" "$dir/scene.avi" >/dev/null
"$bin/uvdd" --lcm-url "$url" --data-dir "$dir/data" --log-level warn >"$dir/uvdd.log" 2>&1 &
pids+=($!)
"$bin/uvd" view --lcm-url "$url" --port $fed --history $history >"$dir/view.log" 2>&1 &
pids+=($!)
"$bin/uvd" view --lcm-url "$url" --prefix CUT_ --port $cut >"$dir/cut.log" 2>&1 &
pids+=($!)
state() { curl -sf --max-time 5 "http://127.0.0.1:$1/state"; }
for port in $fed $cut; do
  for _ in $(seq 50); do state $port >/dev/null && break; sleep 0.2; done
  state $port >/dev/null || { cat "$dir"/*.log; echo "FAIL: the viewer on port $port does not answer"; exit 1; }
done

# A second viewer on a port in use fails to start (it never shares the port with the first).
rc=0
timeout 30 "$bin/uvd" view --lcm-url "$url" --port $fed >"$dir/second.log" 2>&1 || rc=$?
grep -q "port $fed: Address already in use" "$dir/second.log" && [[ $rc == 2 ]] ||
  { cat "$dir/second.log"; fail "a second viewer on port $fed exited $rc"; }

# The page is the binary's own: no external asset, and the browser is told to load none.
curl -sf "http://127.0.0.1:$fed/" >"$dir/page.html"
if grep -E -i '(src|href)=["'"'"']?(https?:)?//|url\((https?:)?//|@import' "$dir/page.html"; then
  fail "the page refers to an external asset"
fi
curl -sf -D - -o /dev/null "http://127.0.0.1:$fed/" | grep -i "^Content-Security-Policy: default-src 'none'" ||
  fail "no Content-Security-Policy"
code=$(curl -s -o /dev/null -w '%{http_code}' -H 'Host: evil.example' "http://127.0.0.1:$fed/state")
[[ "$code" == 403 ]] || fail "a request for another host name got HTTP $code, not 403"

"$bin/uvd" stream --lcm-url "$url" --video "$dir/scene.avi" --stream cam0 --demo viewtask \
  --wait --json "$dir/demo.json" >/dev/null
# An error of uvdd for the page to show: a stream told to follow a task that does not exist.
"$bin/uvd" follow ghost no-such-task --lcm-url "$url" >/dev/null 2>&1 || true
# The live stream (15 s; the browser looks after 5 s). Stalled browsers, twice the viewer's 4 HTTP threads, opened again as
# the viewer drops them (after 2 s), hold the fed viewer's HTTP threads for its first rounds.
"$bin/uvd" stream --lcm-url "$url" --video "$dir/scene.avi" --stream arm --live viewtask \
  --fps 8 --json "$dir/live.jsonl" &
live=$!
pids+=($live)
(
  while :; do
    fds=()
    for _ in 1 2 3 4 5 6 7 8; do
      exec {fd}<>"/dev/tcp/127.0.0.1/$fed" && fds+=("$fd")
    done
    read -r -t 2.5 -u "${fds[0]}" || true  # a builtin: no child keeps the sockets open
    for fd in "${fds[@]}"; do exec {fd}>&-; done
  done
) 2>/dev/null &
stallers=$!
pids+=($stallers)
# At least two rounds of stalls, and the page opened while most of the stream is still to come.
sleep 5
goals_now() { [[ -f "$dir/live.jsonl" ]] && wc -l <"$dir/live.jsonl" || echo 0; }
for _ in $(seq 100); do (($(goals_now) >= 20)) && break; sleep 0.2; done
kill "$stallers"
echo "live stream: $(goals_now) goals when the browser looks"

# shoot PORT PNG DOM: one Chromium run renders the page, dumps its DOM and takes a screenshot.
shoot() {
  "$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars \
    --user-data-dir="$dir/chromium-$1" --window-size=1280,1400 --virtual-time-budget=2000 \
    --screenshot="$2" --dump-dom "http://127.0.0.1:$1/" >"$3" 2>"$dir/chromium-$1.log" ||
    { cat "$dir/chromium-$1.log"; fail "chromium failed on port $1"; }
}
started=$SECONDS
shoot $fed "$build/uvd-view.png" "$dir/dom.html"
echo "screenshot: $build/uvd-view.png (chromium: $((SECONDS - started)) s;" \
  "$(goals_now) goals by then)"

wait "$live" || fail "uvd stream --live failed"
sleep 1
state $fed >"$dir/state.json"
goals=$(wc -l <"$dir/live.jsonl")
read -r frames seen_frames seen_goals curve_points subgoals < <(/usr/bin/python3 -c '
import json, sys
demo, state = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
arm = [s for s in state["streams"] if s["stream"] == "arm"]
task = state["tasks"].get("viewtask", {"subgoal_frames": []})
print(demo["num_frames"] + 120, state["viewer"]["frames"], state["viewer"]["goals"],
      len(arm[0]["curve"]["frame_index"]) if arm else 0, len(task["subgoal_frames"]))
' "$dir/demo.json" "$dir/state.json")
echo "viewer: $seen_frames frames of $frames sent, $seen_goals goals of the $goals uvd stream" \
  "printed, arm's curve $curve_points points (--history $history), task viewtask $subgoals subgoals"
[[ "$seen_frames" == "$frames" ]] || fail "the viewer saw $seen_frames frames, $frames were sent"
[[ "$seen_goals" == "$goals" ]] || fail "the viewer saw $seen_goals goals, uvd stream $goals"
[[ "$curve_points" == "$history" ]] || fail "arm's curve has $curve_points points, not --history $history"
[[ "$subgoals" -ge 2 ]] || fail "the viewer has $subgoals subgoals of the followed task"

"$bin/view_check" "$dir/dom.html" "$build/uvd-view.png" arm 20 2 || fail "view_check on the fed viewer"
# The daemon's status and its errors.
grep -q 'data-daemons="1"' "$dir/dom.html" || fail "the page shows no uvdd status row"
grep -q 'unknown_task \[ghost\]' "$dir/dom.html" || fail "the page does not show uvdd's unknown_task error"

started=$SECONDS
shoot $cut "$build/uvd-view-cut.png" "$dir/cut.html"
echo "cut viewer's screenshot: $build/uvd-view-cut.png (chromium: $((SECONDS - started)) s)"
grep -q 'data-polls="[1-9]' "$dir/cut.html" || fail "the cut viewer's page did not load its state"
grep -q 'data-daemons="0"' "$dir/cut.html" || fail "the cut viewer's page shows a uvdd"
if "$bin/view_check" "$dir/cut.html" "$build/uvd-view-cut.png" arm 20 2; then
  fail "view_check passed on the viewer whose feed is cut: it proves nothing"
fi
[[ $status == 0 ]] && echo "view_test: ok"
exit $status
