#!/usr/bin/env python3
"""uvdpy.decompose() against `uvd decompose` on the same arrays, its zero-copy path, its errors.

For several demonstrations (float32 and float64, smooth and noisy), parameters and methods, the
in-process result must equal what the CLI writes for the same .npy file: subgoals and budgets
(--json) and the per-frame labels (--labels). A C-contiguous float32 array must be read in place:
tracemalloc (which counts NumPy's allocations) sees no copy of it, while a Fortran-order one,
which must be copied, shows the copy (so the measurement can see one).

Usage: decompose_test.py PYTHON_DIR UVD_BIN WORK_DIR
"""
import json
import os
import subprocess
import sys
import tracemalloc

import numpy as np

python_dir, uvd_bin, work = sys.argv[1:4]
sys.path.insert(0, python_dir)
import uvdpy  # noqa: E402

os.makedirs(work, exist_ok=True)
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL", what)


def demonstration(rng, frames, dims, dtype, noise):
    """A walk through `dims`-space with a few turns (subgoals to find) and some noise."""
    turns = rng.integers(2, 6)
    steps = np.repeat(rng.standard_normal((turns, dims)), -(-frames // turns), axis=0)[:frames]
    return (steps.cumsum(axis=0) + noise * rng.standard_normal((frames, dims))).astype(dtype)


def cli(path, args):
    labels = path + ".labels.npy"
    run = subprocess.run([uvd_bin, "decompose", "--embeddings", path, "--json", "-", "--labels",
                          labels] + args, capture_output=True, text=True)
    if run.returncode != 0:
        return run.stderr.strip(), None
    return json.loads(run.stdout), np.load(labels)


rng = np.random.default_rng(7)
cases = [
    (dict(), []),
    (dict(min_interval=5, gamma=0.3), ["--min-interval", "5", "--gamma", "0.3"]),
    (dict(window=40, normalize=True), ["--window", "40", "--normalize"]),
    (dict(min_interval=0, gamma=0.01), ["--min-interval", "0", "--gamma", "0.01"]),
    (dict(method="equal:4"), ["--method", "equal:4"]),
    (dict(method="uniform:25"), ["--method", "uniform:25"]),
    (dict(method="random:5:3"), ["--method", "random:5:3"]),
    (dict(method="final"), ["--method", "final"]),
]
compared = 0
for d, (frames, dims, dtype, noise) in enumerate([(300, 32, np.float32, 0.3),
                                                   (180, 7, np.float64, 0.05),
                                                   (450, 64, np.float32, 1.0),
                                                   (1, 4, np.float32, 0.0)]):
    e = demonstration(rng, frames, dims, dtype, noise)
    path = os.path.join(work, f"demo{d}.npy")
    np.save(path, e)
    for kwargs, args in cases:
        want, want_labels = cli(path, args)
        name = f"demo{d} ({frames}x{dims} {np.dtype(dtype).name}) {kwargs}"
        if want_labels is None:  # uvd refused it: so must decompose()
            try:
                uvdpy.decompose(e, **kwargs)
                check(False, f"{name}: uvd refused it ({want}), decompose() did not")
            except ValueError as error:
                print(f"{name}: both refuse it: {error}")
            compared += 1
            continue
        got = uvdpy.decompose(e, **kwargs)
        check(got.subgoals.tolist() == want["subgoals"],
              f"{name}: subgoals {got.subgoals.tolist()} != uvd's {want['subgoals']}")
        check(got.budgets.tolist() == want["budgets"],
              f"{name}: budgets {got.budgets.tolist()} != uvd's {want['budgets']}")
        check(np.array_equal(got.labels, want_labels) and got.labels.dtype == want_labels.dtype,
              f"{name}: labels differ from uvd's --labels")
        compared += 1
    print(f"demo{d}: {frames} x {dims} {np.dtype(dtype).name}: {len(cases)} settings equal uvd's,"
          f" e.g. subgoals {uvdpy.decompose(e).subgoals.tolist()}")

# Any layout gives the same answer: a strided view and a Fortran-order copy.
e = demonstration(rng, 400, 48, np.float32, 0.3)
base = uvdpy.decompose(e).subgoals.tolist()
wide = np.zeros((400, 96), np.float32)
wide[:, ::2] = e
check(uvdpy.decompose(wide[:, ::2]).subgoals.tolist() == base, "a strided view decomposes differently")
check(uvdpy.decompose(np.asfortranarray(e)).subgoals.tolist() == base,
      "a Fortran-order array decomposes differently")


# Zero copy: NumPy allocations during decompose(), as tracemalloc counts them.
def peak_during(array):
    tracemalloc.start()
    tracemalloc.reset_peak()
    before = tracemalloc.get_traced_memory()[0]
    uvdpy.decompose(array, method="final")
    peak = tracemalloc.get_traced_memory()[1] - before
    tracemalloc.stop()
    return peak


big = rng.standard_normal((20000, 256)).astype(np.float32)  # 20 MB
in_place, copied = peak_during(big), peak_during(np.asfortranarray(big))
print(f"allocated during decompose: {in_place} bytes for a C-contiguous float32 array of "
      f"{big.nbytes}, {copied} for its Fortran-order copy")
check(in_place < big.nbytes // 100, f"C-contiguous float32: {in_place} bytes allocated, a copy?")
check(copied >= big.nbytes, f"Fortran order: only {copied} bytes allocated, so the measurement "
      "cannot see a copy")
big64 = big.astype(np.float64)
check(peak_during(big64) < big64.nbytes // 100, "C-contiguous float64 was copied")

# Bad input: ValueError naming the argument.
for kwargs, field in [(dict(embeddings=np.zeros((0, 4), np.float32)), "embeddings"),
                      (dict(embeddings=np.zeros((5,), np.float32)), "embeddings"),
                      (dict(embeddings=np.zeros((5, 4), np.int64)), "embeddings"),
                      (dict(embeddings=np.full((5, 4), np.nan, np.float32)), "embeddings"),
                      (dict(embeddings=e, min_interval=-1), "min_interval"),
                      (dict(embeddings=e, gamma=0.0), "gamma"),
                      (dict(embeddings=e, window=0), "window"),
                      (dict(embeddings=e, method="equal:0"), "method"),
                      (dict(embeddings=e, method="magic"), "method")]:
    try:
        uvdpy.decompose(**kwargs)
        check(False, f"{field}: {kwargs} was accepted")
    except ValueError as error:
        check(str(error).startswith(field + ":"), f"{field}: the error does not name it: {error}")
        print(f"refused: {error}")

print(f"{compared} decompositions compared with uvd decompose, {len(failures)} failures")
sys.exit(1 if failures else 0)
