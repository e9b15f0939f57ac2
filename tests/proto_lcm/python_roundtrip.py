#!/usr/bin/env python3
"""The Python message types (lcm-gen -p, no `lcm` module needed) against the C++ ones, for
every type in proto_lcm: a sample of each type with every field set (strings non-ASCII, arrays
of 2 or 3, nested types) is encoded by Python, decoded and encoded again by C++
(lcm_roundtrip), and the C++ bytes must equal Python's and decode in Python to the sample.

Usage: python_roundtrip.py PROTO_LCM_DIR PYTHON_DIR PARENT LCM_ROUNDTRIP_BIN WORK_DIR
(PARENT: the package the types are generated under, uvdpy.msg: uvd.goal_t is uvdpy.msg.uvd.goal_t)
"""
import importlib
import itertools
import os
import re
import subprocess
import sys

FIELD = re.compile(r"^\s*([A-Za-z_][\w.]*)\s+(\w+)((?:\s*\[\s*\w+\s*\])*)\s*;")
STRUCT = re.compile(r"^\s*struct\s+(\w+)")
PACKAGE = re.compile(r"^\s*package\s+(\w+)\s*;")
PRIMITIVES = {"int8_t", "int16_t", "int32_t", "int64_t", "float", "double", "string",
              "boolean", "byte"}


def parse(proto_dir):
    """{'pkg.name': [(type, name, [dims])]} from every .lcm file."""
    types = {}
    for root, _, files in os.walk(proto_dir):
        for f in sorted(files):
            if not f.endswith(".lcm"):
                continue
            package, name, fields = None, None, []
            with open(os.path.join(root, f)) as lines:
                for line in lines:
                    line = line.split("//")[0]
                    if m := PACKAGE.match(line):
                        package = m.group(1)
                    elif m := STRUCT.match(line):
                        name = m.group(1)
                    elif (m := FIELD.match(line)) and not line.strip().startswith("const"):
                        dims = re.findall(r"\[\s*(\w+)\s*\]", m.group(3))
                        fields.append((m.group(1), m.group(2), dims))
            types[f"{package}.{name}"] = fields
    return types


counter = itertools.count(1)


def value(kind, package):
    n = next(counter)
    if kind == "int8_t":
        return n % 100 - 50
    if kind == "int16_t":
        return n * 7 - 30000
    if kind == "int32_t":
        return n * 100003 - 2000000000
    if kind == "int64_t":
        return n * 1000000000039 - 4000000000000000000
    if kind in ("float", "double"):
        return n + 0.25  # exact in float32
    if kind == "boolean":
        return n % 2 == 0
    if kind == "byte":
        return n % 256
    if kind == "string":
        return f"s{n}-é✓"
    return sample(kind if "." in kind else f"{package}.{kind}")


def sample(full_name):
    package, name = full_name.split(".")
    cls = getattr(importlib.import_module(f"{PARENT}.{package}.{name}"), name)
    msg = cls()
    fields = TYPES[full_name]
    lengths = {d for _, _, dims in fields for d in dims if not d.isdigit()}
    sizes = {}
    for kind, field, dims in fields:
        if field in lengths:
            sizes[field] = 2 + next(counter) % 2
            setattr(msg, field, sizes[field])
            continue

        def array(level):
            if level == len(dims):
                return value(kind, package)
            d = dims[level]
            items = [array(level + 1) for _ in range(int(d) if d.isdigit() else sizes[d])]
            # byte arrays are bytes in Python, as decode() gives them
            return bytes(items) if kind == "byte" and level == len(dims) - 1 else items

        setattr(msg, field, array(0))
    return msg


def same(a, b, path):
    if isinstance(a, bytes):
        assert isinstance(b, bytes) and a == b, f"{path}: {a!r} != {b!r}"
    elif isinstance(a, (list, tuple)):
        assert isinstance(b, (list, tuple)) and len(a) == len(b), f"{path}: {a!r} != {b!r}"
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif hasattr(a, "__slots__"):
        for s in a.__slots__:
            same(getattr(a, s), getattr(b, s), f"{path}.{s}")
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def main():
    global TYPES, PARENT
    proto_dir, python_dir, PARENT, tool, work = sys.argv[1:6]
    sys.path.insert(0, python_dir)
    TYPES = parse(proto_dir)
    os.makedirs(work, exist_ok=True)
    failures = []
    for full_name in sorted(TYPES):
        msg = sample(full_name)
        py_bytes = msg.encode()
        src, dst = (os.path.join(work, f"{full_name}.{s}") for s in ("py", "cpp"))
        with open(src, "wb") as f:
            f.write(py_bytes)
        run = subprocess.run([tool, full_name, src, dst], capture_output=True, text=True)
        if run.returncode != 0:
            failures.append(f"{full_name}: lcm_roundtrip exited {run.returncode}: {run.stderr}")
            continue
        with open(dst, "rb") as f:
            cpp_bytes = f.read()
        if cpp_bytes != py_bytes:
            failures.append(f"{full_name}: C++ re-encoded {len(cpp_bytes)} bytes, Python "
                            f"encoded {len(py_bytes)}, and they differ")
            continue
        try:
            same(msg, type(msg).decode(cpp_bytes), full_name)
        except AssertionError as e:
            failures.append(f"decoded in Python: {e}")
            continue
        print(f"ok  {full_name}: {len(py_bytes)} bytes, Python -> C++ -> Python")
    for f in failures:
        print("FAIL", f)
    print(f"{len(TYPES) - len(failures)} of {len(TYPES)} types round-trip")
    return 1 if failures or not TYPES else 0


if __name__ == "__main__":
    sys.exit(main())
