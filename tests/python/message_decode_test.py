#!/usr/bin/env python3
"""The generated message types of uvdpy (uvdpy.msg.uvd.*, uvdpy.msg.bot_core.image_t) check what
they decode (issue 23, finding 12): a message of a few dozen bytes declaring 10^7 or 5*10^8
elements raises ValueError naming the message and the field, within a second and without
memory, where lcm-gen's decode() raised a bare struct.error or, for a task_t declaring 10^7
rows of dim 0, ran 43 s. Good messages still decode; a wrong type, a truncated message and a
file-like input are refused or read as documented.

Usage: message_decode_test.py PYTHON_DIR
"""
import io
import signal
import struct
import sys
import time

sys.path.insert(0, sys.argv[1])
import uvdpy  # noqa: E402
from uvdpy.msg import bot_core, uvd  # noqa: E402
from checks import check, declaring, failures, peak_rss_mib  # noqa: E402


class TookTooLong(Exception):
    pass


def on_alarm(signum, frame):
    raise TookTooLong()


signal.signal(signal.SIGALRM, on_alarm)


def decode_error(type_, data, limit_s=5):
    """What decode() raises for `data` (None if it decodes) within limit_s seconds, and the time."""
    start = time.monotonic()
    signal.setitimer(signal.ITIMER_REAL, limit_s)
    try:
        type_.decode(data)
        error = None
    except TookTooLong:
        error = TookTooLong(f"decode() still running after {limit_s} s")
    except Exception as e:  # what kind it is, is part of what is checked
        error = e
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    return error, time.monotonic() - start


task = uvd.task_t()
cases = [  # type, the count's field, where it sits (bytes from the end of an empty message)
    (uvd.status_t, "num_streams", 4 + 8 + 8),  # then streams_evicted, errors_suppressed
    (uvd.subgoals_t, "num_subgoals", 4 + 4 + 4 + 8),  # then num_missing, num_dropped, ..._ms
    (uvd.task_list_t, "num_tasks", 4),  # the last field
    (uvd.task_t, "num_frames", 4 + 4 + 4 + 4),  # then dim (0), num_subgoals, num_missing
]
peak_before = peak_rss_mib()
for type_, field, from_end in cases:
    name = "uvd." + type_.__name__
    for count in (10_000_000, 500_000_000):
        data = declaring(type_(), from_end, count)
        error, took = decode_error(type_, data)
        print(f"{name}, {len(data)} bytes declaring {field} = {count}: "
              f"{type(error).__name__}: {error} ({took * 1000:.1f} ms)")
        check(len(data) < 100, f"{name}: {len(data)} bytes, not a small message")
        check(isinstance(error, ValueError), f"{name} {field}={count}: {type(error).__name__}")
        check(f"cannot decode a {name}: {field}: declares {count} element(s)" in str(error),
              f"{name} {field}={count}: the error names neither the message nor the field")
        check(took < 1.0, f"{name} {field}={count}: took {took:.2f} s")
peak_after = peak_rss_mib()
print(f"peak RSS {peak_before:.1f} MiB before the hostile messages, {peak_after:.1f} MiB after")
check(peak_after - peak_before < 32, f"peak RSS grew {peak_after - peak_before:.0f} MiB")

# Every type sent on its own decodes through the check (a builtin, not lcm-gen's Python), the
# types only nested in others are walked by their holder's check.
nested = {"image_data_t", "reward_t", "stream_status_t", "task_info_t"}
for package in (uvd, bot_core):
    for name in dir(package):
        type_ = getattr(package, name)
        if not (isinstance(type_, type) and hasattr(type_, "_get_packed_fingerprint")):
            continue
        generated = type(type_.decode).__name__ == "function"
        if name in nested or name == "image_metadata_t":
            check(generated, f"{name}: nested only, yet its decode() was replaced")
        else:
            check(not generated, f"{package.__name__}.{name}.decode() is lcm-gen's, unchecked")

# Good messages decode as before, from bytes, bytearray, memoryview and a file-like object.
status = uvd.status_t()
status.daemon_id = "host:1"
stream = uvd.stream_status_t()
stream.stream, stream.task_id = "cam0", "pick-1"
status.streams, status.num_streams = [stream], 1
data = status.encode()
for form in (data, bytearray(data), memoryview(data), io.BytesIO(data)):
    decoded = uvd.status_t.decode(form)
    check(decoded.daemon_id == "host:1" and decoded.streams[0].task_id == "pick-1",
          f"a good status_t from {type(form).__name__} decoded wrong")
image = bot_core.image_t()
image.data, image.size = b"\x01\x02\x03", 3
check(bot_core.image_t.decode(image.encode()).data == b"\x01\x02\x03", "bot_core.image_t")

# A goal_t's bytes are no status_t; a message cut short names the field it ends in.
goal = uvd.goal_t()
goal.task_id = "pick-1"
for type_, data, expected in [
        (uvd.status_t, goal.encode(), "cannot decode a uvd.status_t: the fingerprint"),
        (uvd.goal_t, goal.encode()[:-3],
         "cannot decode a uvd.goal_t: latency_us: the message ends 3 byte(s) early"),
        (uvd.goal_t, b"", "cannot decode a uvd.goal_t: the fingerprint")]:
    error, _ = decode_error(type_, data)
    print(f"{type_.__name__} from {len(data)} bytes: {type(error).__name__}: {error}")
    check(isinstance(error, ValueError) and str(error).startswith(expected),
          f"{type_.__name__}: {error!r} does not start with {expected!r}")
error, _ = decode_error(uvd.goal_t, 42)
check(isinstance(error, TypeError), f"decode(42): {error!r}")
sys.exit(1 if failures else 0)
