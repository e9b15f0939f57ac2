#!/usr/bin/env python3
"""uvdpy.Client (the C++ client under Python) refuses uvdd outputs whose declared counts exceed
their bytes before decoding them (issue 23, finding 12): real LCM datagrams on real udpm (ttl=0,
in the network namespace of netns_run.sh) carry status_t, subgoals_t and task_list_t messages of
a few dozen bytes declaring 10^7 and 5*10^8 elements to a Client in this process. Each is
dropped with a log line naming the channel, the message and the field, the process's memory does
not grow, and a good heartbeat and a good task list sent after them still come through
wait_status() and fetch_tasks().

Usage (inside netns_run.sh): python_client_hostile_test.py PYTHON_DIR
"""
import os
import socket
import struct
import sys
import tempfile
import time

sys.path.insert(0, sys.argv[1])
import uvdpy  # noqa: E402
from uvdpy.msg import uvd  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from checks import check, declaring, failures, peak_rss_mib  # noqa: E402

GROUP, PORT = "239.255.76.67", 7667
URL = f"udpm://{GROUP}:{PORT}?ttl=0"
PREFIX = "HOSTILE_"
sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sender.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
sender.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
sequence = 0


def publish(channel, data):
    """One LCM datagram (a short message: magic "LC02", sequence number, channel, payload)."""
    global sequence
    sender.sendto(struct.pack(">II", 0x4C433032, sequence) + channel.encode() + b"\0" + data,
                  (GROUP, PORT))
    sequence += 1


subgoals, task_list = uvd.subgoals_t(), uvd.task_list_t()
subgoals.num_pages = task_list.num_pages = 1
hostile = []
for count in (10_000_000, 500_000_000):
    hostile += [("STATUS", "status_t", "num_streams", count,
                 declaring(uvd.status_t(), 4 + 8 + 8, count)),
                ("SUBGOALS", "subgoals_t", "num_subgoals", count,
                 declaring(subgoals, 4 + 4 + 4 + 8, count)),
                ("TASKS", "task_list_t", "num_tasks", count, declaring(task_list, 4, count))]
for _, _, _, _, data in hostile:
    check(len(data) < 100, f"{len(data)} bytes, not a small message")
good_status = uvd.status_t()
good_status.daemon_id = "host:1"
task = uvd.task_info_t()
task.id = "t1"
task_list.tasks, task_list.num_tasks, task_list.total_tasks = [task], 1, 1

# The bus logs what it drops (spdlog, on the process's stdout): catch this process's stdout
# and stderr in a file while the client runs.
log = tempfile.TemporaryFile(mode="w+")
sys.stdout.flush()
saved = os.dup(1), os.dup(2)
os.dup2(log.fileno(), 1)
os.dup2(log.fileno(), 2)
status = tasks = None
try:
    client = uvdpy.Client(URL, PREFIX)
    peak_before = peak_rss_mib()
    start = time.monotonic()
    for channel, _, _, _, data in hostile:
        publish(PREFIX + channel, data)
    publish(PREFIX + "STATUS", good_status.encode())
    status = client.wait_status(timeout=5)  # handles every message sent so far, in order
    publish(PREFIX + "TASKS", task_list.encode())  # fetch_tasks() forgets lists already held
    tasks = client.fetch_tasks(timeout=5)
except uvdpy.ClientError as error:
    check(False, f"the good messages did not come through: {error}")
finally:
    took = time.monotonic() - start
    peak_after = peak_rss_mib()
    sys.stdout.flush()
    os.dup2(saved[0], 1)
    os.dup2(saved[1], 2)
log.seek(0)
lines = log.read().splitlines()
print("\n".join(lines))
print(f"{len(hostile)} hostile messages, then a good status and task list, in {took:.2f} s; "
      f"peak RSS {peak_before:.1f} MiB before, {peak_after:.1f} MiB after")
check(status and status.daemon_id == "host:1", "wait_status() returned no good status_t")
check(tasks and [t.id for t in tasks.tasks] == ["t1"], "fetch_tasks() returned no good list")
check(peak_after - peak_before < 32, f"peak RSS grew {peak_after - peak_before:.0f} MiB")
check(took < 5, f"took {took:.2f} s")
for channel, type_name, field, count, _ in hostile:
    expected = (f"channel {PREFIX}{channel}: cannot decode a {type_name}: {field}: declares "
                f"{count} element(s)")
    check(sum(expected in line for line in lines) == 1, f"no single log line says: {expected}")
sys.exit(1 if failures else 0)
