#!/usr/bin/env bash
# The replay recipe of the README: a whole session on the bus (a demo recorded from a video, a
# live stream of frames and one of embeddings following it) is logged with lcm-logger; its
# input channels alone, replayed with lcm-logplayer into a fresh uvdd on another URL,
# reproduce its final subgoals and every goal and reward (replay_check). Replaying the whole
# log instead, outputs included, gives every goal twice on the replay's bus: the check must
# catch that, or it proves nothing.
# Run through netns_run.sh (ttl=0, loopback only). Usage: replay_test.sh BIN_DIR
set -euo pipefail
bin=$1
source "$(dirname "$0")/bus_test_lib.sh" replay_test.sh /tmp/uvd_replay.XXXXXX
url() { echo "udpm://239.255.76.67:$1?ttl=0&recv_buf_size=4194304"; }
session_url=$(url 7667)
inputs='^UVD_(FRAME|FRAME_EMBEDDING|CONTROL)$'

# start_logged NAME URL: a fresh uvdd and an lcm-logger of everything on URL.
start_logged() {
  "$bin/uvdd" --lcm-url "$2" --data-dir "$dir/$1-data" >"$dir/$1-uvdd.log" 2>&1 &
  pids+=($!)
  lcm-logger --lcm-url "$2" --quiet --force "$dir/$1.lcm" &
  pids+=($!)
  sleep 1  # both subscribed before anything is sent
}
# stop_logged: lets the last outputs arrive, then stops the daemon and the logger.
stop_logged() {
  sleep 1.5
  stop_all
}

"$bin/make_test_media" "$dir/media" "$dir/scene.mp4" >/dev/null
"$bin/uvd" embed --video "$dir/scene.mp4" --out "$dir/scene.npy" --quiet

start_logged session "$session_url"
"$bin/uvd" stream --lcm-url "$session_url" --video "$dir/scene.mp4" --stream cam0 \
  --demo task-1 --wait --json "$dir/subgoals.json" >/dev/null
"$bin/uvd" stream --lcm-url "$session_url" --video "$dir/scene.mp4" --stream arm \
  --live task-1 --episode run-1 --json "$dir/goals_frames.jsonl"
"$bin/uvd" stream --lcm-url "$session_url" --embeddings "$dir/scene.npy" --stream arm2 \
  --live task-1 --episode run-2 --json "$dir/goals_embeddings.jsonl"
stop_logged
echo "session: $(wc -l <"$dir/goals_frames.jsonl") goals from frames," \
  "$(wc -l <"$dir/goals_embeddings.jsonl") from embeddings"

start_logged replay "$(url 7668)"
lcm-logplayer --lcm-url "$(url 7668)" --regexp "$inputs" "$dir/session.lcm"
stop_logged
"$bin/replay_check" "$dir/session.lcm" "$dir/replay.lcm"

start_logged whole "$(url 7669)"
lcm-logplayer --lcm-url "$(url 7669)" "$dir/session.lcm"
stop_logged
if "$bin/replay_check" "$dir/session.lcm" "$dir/whole.lcm" >"$dir/whole_check.log"; then
  echo "replaying the whole log passed the check: the check cannot tell old outputs from new"
  cat "$dir/whole_check.log"
  exit 1
fi
grep "published twice" "$dir/whole_check.log"
echo "replay_test: ok"
