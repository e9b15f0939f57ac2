#!/usr/bin/env python3
"""One Python process, beside a module named `uvd` (a stub of the UVD authors' package), uses
uvdpy against a live uvdd: decomposes in process, records a demo from embeddings and one from
frames, follows the tasks (confirmed; a refusal raises with uvdd's code and no goal of the old
task comes back), waits for goals and rewards, lists, fetches and reads the stored tasks.

Run by python_live_test.sh, which starts uvdd and sets the environment (UVD_TEST_*).
"""
import math
import os
import subprocess
import sys
import time

import numpy as np

bin_dir, data_dir, work = (os.environ[f"UVD_TEST_{n}"] for n in ("BIN", "DATA_DIR", "WORK"))
url = os.environ["LCM_DEFAULT_URL"]
os.makedirs(os.path.join(work, "authors", "uvd"), exist_ok=True)
with open(os.path.join(work, "authors", "uvd", "__init__.py"), "w") as f:
    f.write("def get_uvd_subgoals(embeddings, **kwargs):\n    return [len(embeddings) - 1]\n")
sys.path.insert(0, os.path.join(work, "authors"))  # before uvdpy's folder (PYTHONPATH)
import uvd  # noqa: E402  the authors' package (the stub)
import uvdpy  # noqa: E402

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL", what)


def expect_refusal(call, code, what):
    try:
        call()
        check(False, f"{what}: no ClientError")
    except uvdpy.ClientError as error:
        check(error.code == code, f"{what}: code {error.code!r}, expected {code!r} ({error})")
        print(f"{what}: ClientError {error.code}: {error}")


check(uvd.get_uvd_subgoals(np.zeros((3, 2))) == [2], "the authors' uvd is not the stub")
client = uvdpy.Client(url)
deadline = time.monotonic() + 20
while True:  # uvdd is starting
    try:
        status = client.wait_status(timeout=1.0)
        break
    except uvdpy.ClientError:
        if time.monotonic() > deadline:
            raise
print(f"uvdd {status.daemon_id}: encoder {status.encoder}, {status.num_tasks} tasks")

# In process, then the same demo through uvdd as embeddings: the same subgoals.
rng = np.random.default_rng(3)
turns = np.repeat(rng.standard_normal((4, 32)), 40, axis=0)
demo = (turns.cumsum(axis=0) + 0.2 * rng.standard_normal((160, 32))).astype(np.float32)
offline = uvdpy.decompose(demo)
fingerprint = "python-test:random-walk-32"
client.begin_demo("cam0", "pick-1")
for t, row in enumerate(demo):
    client.send_embedding("cam0", "pick-1", t, uvdpy.Role.DEMO, fingerprint, row, "walk")
stored = client.finish_demo("cam0", "pick-1", len(demo))
print(f"in process: {offline.subgoals.tolist()}; uvdd stored pick-1: {list(stored.subgoals)}")
check(stored.stored and stored.is_final, "pick-1 was not stored")
check(list(stored.subgoals) == offline.subgoals.tolist(), "uvdd's subgoals differ from decompose()'s")
check(list(stored.budgets) == offline.budgets.tolist(), "uvdd's budgets differ from decompose()'s")
check(stored.encoder == fingerprint, f"stored encoder {stored.encoder}")

# A demo from frames (uvdd's encoder), 64 x 64 RGB: a square moving across, then changing colour.
def frame(t):
    image = np.full((64, 64, 3), 40, np.uint8)
    x = min(t, 24) * 2
    image[20:36, x:x + 16] = (220, 60, 60) if t < 30 else (60, 60, 220)
    return image


client.begin_demo("cam1", "frames-1")
for t in range(48):
    client.send_frame("cam1", "frames-1", t, uvdpy.Role.DEMO, frame(t), uvdpy.Encoding.PNG)
framed = client.finish_demo("cam1", "frames-1", 48)
check(framed.stored and framed.num_frames == 48, f"frames-1: stored {framed.stored}, "
      f"{framed.num_frames} frames")
print(f"frames-1: subgoals {list(framed.subgoals)}")

# Follow pick-1, confirmed; a live run of its own embeddings: goals and rewards of pick-1.
following = client.follow_task("arm", "pick-1")
check(following.task_id == "pick-1" and following.num_goals == len(offline.subgoals),
      f"following {following.task_id} with {following.num_goals} goals")
rewards, goals = [], []
for t, row in enumerate(demo):
    client.send_embedding("arm", "run-1", t, uvdpy.Role.LIVE, fingerprint, row)
    goal = client.wait_goal("arm", "run-1", t)
    check(goal.task_id == "pick-1", f"frame {t}: a goal of {goal.task_id}")
    check(math.isfinite(goal.reward.total), f"frame {t}: reward {goal.reward.total}")
    rewards.append(goal.reward.total)
    goals.append(goal.goal_index)
print(f"run-1: {len(rewards)} goals, goal index {goals[0]} -> {goals[-1]}, return "
      f"{sum(rewards):.3f}, done {goal.done}")
check(goals == sorted(goals) and goals[-1] == len(offline.subgoals) - 1,
      f"the relay did not reach the last subgoal: {goals}")

# A refused SET_TASK raises with uvdd's code, and no goal of pick-1 comes back for that stream.
expect_refusal(lambda: client.follow_task("arm", "nope"), "unknown_task", "follow_task('nope')")
client.send_embedding("arm", "run-2", 0, uvdpy.Role.LIVE, fingerprint, demo[0])
try:
    goal = client.wait_goal("arm", "run-2", 0, timeout=2.0)
    check(False, f"after the refusal, a goal of {goal.task_id} came back")
except uvdpy.ClientError as error:  # uvdd: the stream follows no task after a refused SET_TASK
    check(error.code == "no_task", f"after the refusal: {error.code}: {error}")
    print(f"after the refusal: ClientError {error.code}: {error}")

# Frames live, following the frames task.
client.follow_task("cam2", "frames-1", goal_mode=uvdpy.GoalMode.DISTANCE,
                   reward_mode=uvdpy.RewardMode.UVD)
client.send_frame("cam2", "run-3", 0, uvdpy.Role.LIVE, frame(0))
goal = client.wait_goal("cam2", "run-3", 0)
check(goal.task_id == "frames-1", f"cam2 got a goal of {goal.task_id}")

# The task library: list, fetch, read from disk (as `uvd tasks export` writes it).
tasks = {t.id: t for t in client.fetch_tasks().tasks}
check({"pick-1", "frames-1"} <= set(tasks), f"fetch_tasks: {sorted(tasks)}")
check(list(tasks["pick-1"].subgoals) == offline.subgoals.tolist(), "the listed subgoals differ")
fetched = client.fetch_task_subgoals("pick-1")
check(list(fetched.subgoals) == offline.subgoals.tolist() and fetched.stored, "fetched subgoals differ")
check(np.array_equal(np.array(fetched.embeddings, np.float32), demo[offline.subgoals]),
      "fetched subgoal embeddings differ from the demo's rows")
expect_refusal(lambda: client.fetch_task_subgoals("nope"), "unknown_task",
               "fetch_task_subgoals('nope')")
task = uvdpy.read_task("pick-1", data_dir)
out = os.path.join(work, "export")
subprocess.run([os.path.join(bin_dir, "uvd"), "tasks", "export", "pick-1", "--out", out,
                "--data-dir", data_dir], check=True, capture_output=True)
for name in ("embeddings", "labels", "frame_indices"):
    exported = np.load(os.path.join(out, name + ".npy"))
    check(np.array_equal(getattr(task, name), exported) and
          getattr(task, name).dtype == exported.dtype, f"read_task {name} != uvd tasks export's")
check(np.array_equal(task.embeddings, demo), "the stored embeddings are not the demo's")
check(np.array_equal(task.labels, offline.labels), "stored labels differ from decompose()'s")
check(task.thumbnails == [None] * len(offline.subgoals), "an embeddings demo has thumbnails")
images = uvdpy.read_task("frames-1", data_dir).thumbnails
check(len(images) == len(framed.subgoals) and all(i.ndim == 3 and i.shape[2] == 3 for i in images),
      "frames-1 thumbnails are not RGB arrays")

print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
