#!/usr/bin/env python3
"""uvdpy.Client without a daemon (LCM memq://, in process): its waits release the GIL (another
Python thread runs meanwhile about as much as during a time.sleep), a timeout raises ClientError with code None, bad arguments raise
ValueError naming them.

Usage: client_test.py PYTHON_DIR
"""
import sys
import threading
import time

import numpy as np

sys.path.insert(0, sys.argv[1])
import uvdpy  # noqa: E402
from checks import check, failures  # noqa: E402

client = uvdpy.Client("memq://")
ticks = 0
stop = threading.Event()


def count():
    global ticks
    while not stop.is_set():
        ticks += 1


thread = threading.Thread(target=count)
thread.start()
time.sleep(0.05)
begin = ticks
time.sleep(1.0)  # releases the GIL: what the other thread counts in 1 s when it may run
free = ticks - begin
start, begin = time.monotonic(), ticks
try:
    client.wait_goal("cam0", "run-1", 0, timeout=1.0)
    check(False, "wait_goal returned with no daemon")
except uvdpy.ClientError as error:
    check(error.code is None and error.error is None, f"a timeout has a code: {error.code}")
    check("timed out" in str(error), f"not a timeout: {error}")
waited, during = time.monotonic() - start, ticks - begin
stop.set()
thread.join()
print(f"wait_goal waited {waited:.2f} s; another thread counted {during} meanwhile "
      f"({free} during a 1 s time.sleep)")
check(0.9 < waited < 3, f"wait_goal waited {waited:.2f} s for a 1 s timeout")
check(during > free / 5, f"another thread counted only {during} during a 1 s wait, {free} during "
      "a 1 s sleep: wait_goal holds the GIL")

for call, field in [(lambda: client.wait_goal("s", "e", 0, timeout=-1), "timeout"),
                    (lambda: client.follow_task("s", "t", resend_every=0), "resend_every"),
                    (lambda: client.send_frame("s", "e", 0, uvdpy.Role.LIVE,
                                               np.zeros((4, 4), np.uint8)), "rgb"),
                    (lambda: client.send_frame("s", "e", 0, uvdpy.Role.LIVE,
                                               np.zeros((4, 4, 3), np.float32)), "rgb"),
                    (lambda: client.send_embedding("s", "e", 0, uvdpy.Role.LIVE, "enc",
                                                   np.zeros((2, 3))), "values"),
                    (lambda: uvdpy.read_task("../etc", "/tmp"), "task_id")]:
    try:
        call()
        check(False, f"{field}: accepted")
    except ValueError as error:
        check(str(error).startswith(field), f"{field}: the error does not name it: {error}")
        print(f"refused: {error}")
sys.exit(1 if failures else 0)
