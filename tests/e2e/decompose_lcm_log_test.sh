#!/usr/bin/env bash
# `uvd decompose --lcm-log`: a live session is logged with lcm-logger (three demos on three
# streams: uvd.frame_t from a video, uvd.frame_embedding_t from its embeddings, and
# bot_core.image_t played into uvdd with lcm-logplayer); decomposing each stream from the log
# gives the subgoals uvdd published for it (its final subgoals_t, read back from the same log).
# Run through netns_run.sh (ttl=0, loopback only). Usage: decompose_lcm_log_test.sh BIN_DIR
set -euo pipefail
bin=$1
source "$(dirname "$0")/bus_test_lib.sh" decompose_lcm_log_test.sh /tmp/uvd_lcm_log.XXXXXX
url="udpm://239.255.76.67:7671?ttl=0&recv_buf_size=4194304"

"$bin/make_test_media" "$dir/media" "$dir/scene.mp4" >/dev/null
"$bin/uvd" embed --video "$dir/scene.mp4" --out "$dir/scene.npy" --quiet
"$bin/lcm_log_tool" bot-core "$dir/camera.lcm" "$dir/scene.mp4" cam2 CAMERA_FRONT task-3

"$bin/uvdd" --lcm-url "$url" --data-dir "$dir/data" --bot-core CAMERA_FRONT=cam2 \
  >"$dir/uvdd.log" 2>&1 &
pids+=($!)
lcm-logger --lcm-url "$url" --quiet --force "$dir/session.lcm" &
pids+=($!)
sleep 1  # both subscribed before anything is sent
"$bin/uvd" stream --lcm-url "$url" --video "$dir/scene.mp4" --stream cam0 --demo task-1 \
  --wait --json "$dir/cam0.json" >/dev/null
"$bin/uvd" stream --lcm-url "$url" --embeddings "$dir/scene.npy" --stream cam1 --demo task-2 \
  --wait --json "$dir/cam1.json" >/dev/null
lcm-logplayer --lcm-url "$url" "$dir/camera.lcm"
sleep 2  # uvdd decomposes the bot_core demo and publishes its list
stop_all

failures=0
for stream in cam0 cam1 cam2; do
  extra=()
  [[ $stream == cam2 ]] && extra=(--bot-core CAMERA_FRONT)
  "$bin/lcm_log_tool" final-subgoals "$dir/session.lcm" "$stream" >"$dir/$stream.live.json"
  "$bin/uvd" decompose --lcm-log "$dir/session.lcm" --stream "$stream" "${extra[@]}" --quiet \
    --json "$dir/$stream.log.json"
  if ! python3 - "$stream" "$dir/$stream.live.json" "$dir/$stream.log.json" <<'PY'; then
import json, sys
stream, live, log = sys.argv[1], json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
print(f"{stream}: uvdd live {live['subgoals']} (frames {live['subgoal_frames']}); "
      f"--lcm-log {log['subgoals']} (frames {log['subgoal_frames']}, {log['num_frames']} frames, "
      f"episode {log['lcm_log']['episode']})")
ok = (live["subgoals"] == log["subgoals"] and live["subgoal_frames"] == log["subgoal_frames"]
      and live["episode"] == log["lcm_log"]["episode"] and len(live["subgoals"]) >= 2)
sys.exit(0 if ok else 1)
PY
    echo "$stream: the log's decomposition differs from uvdd's"
    failures=$((failures + 1))
  fi
done
# The stream's error: a stream the log does not have is named with the ones it has.
if "$bin/uvd" decompose --lcm-log "$dir/session.lcm" --stream nope 2>"$dir/err.txt"; then
  echo "a stream the log does not have was accepted"
  failures=$((failures + 1))
fi
grep -q "no frame of stream 'nope'.*'cam0'" "$dir/err.txt" || { cat "$dir/err.txt"; failures=$((failures + 1)); }
[[ $failures == 0 ]] && echo "decompose_lcm_log_test: ok"
exit "$failures"
