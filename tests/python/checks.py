"""What the Python tests share: a check() that collects failures instead of stopping at the first,
the peak memory of the process, and messages whose encoding declares a hostile element count."""
import resource
import struct

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL", what)


def peak_rss_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def declaring(message, count_from_end, count):
    """`message`'s encoding with the int32 `count_from_end` bytes before its end set to count."""
    data = bytearray(message.encode())
    at = len(data) - count_from_end
    data[at:at + 4] = struct.pack(">i", count)
    return bytes(data)
