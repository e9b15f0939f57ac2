#!/usr/bin/env python3
"""uvdpy imports beside the UVD authors' package `uvd` in one process, in either order on
sys.path: a stub `uvd` in the authors' style (get_uvd_subgoals) stays the `uvd` Python sees, and
the message types are uvdpy.msg.uvd.* (and uvdpy.msg.bot_core.*), so nothing in PYTHON_DIR may
take the names `uvd` or `bot_core`.

Usage: side_by_side_test.py PYTHON_DIR WORK_DIR
"""
import os
import subprocess
import sys

python_dir, work = sys.argv[1:3]
stub = os.path.join(work, "authors")
os.makedirs(os.path.join(stub, "uvd"), exist_ok=True)
with open(os.path.join(stub, "uvd", "__init__.py"), "w") as f:
    f.write('"""A stand-in for the UVD authors\' package (github.com/zcczhang/UVD)."""\n'
            "def get_uvd_subgoals(embeddings, **kwargs):\n"
            "    return [len(embeddings) - 1]\n")

program = r'''
import sys
import numpy as np
import uvd
import uvdpy
from uvdpy.msg.uvd import goal_t, frame_embedding_t
from uvdpy.msg.bot_core import image_t
assert uvd.__file__.startswith(sys.argv[1]), f"`uvd` is {uvd.__file__}, not the authors' stub"
assert uvd.get_uvd_subgoals(np.zeros((5, 3))) == [4]
assert "bot_core" not in sys.modules, "a top-level bot_core was imported"
g = goal_t()
g.stream, g.task_id = "cam0", "pick-1"
assert goal_t.decode(g.encode()).task_id == "pick-1"
e = np.cumsum(np.random.default_rng(0).standard_normal((120, 8)), axis=0).astype(np.float32)
print("uvd:", uvd.__file__, "| uvdpy:", uvdpy.__file__, "| subgoals:",
      uvdpy.decompose(e).subgoals.tolist(), "| authors':", uvd.get_uvd_subgoals(e))
'''
failures = 0
for name, path in [("stub first", [stub, python_dir]), ("uvdpy first", [python_dir, stub])]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(path))
    run = subprocess.run([sys.executable, "-c", program, stub], env=env, capture_output=True,
                         text=True)
    print(f"{name}: exit {run.returncode}: {run.stdout.strip()} {run.stderr.strip()}")
    failures += run.returncode != 0
for top in ("uvd", "bot_core"):
    if os.path.exists(os.path.join(python_dir, top)):
        print(f"FAIL {python_dir}/{top} exists: it would shadow another `{top}`")
        failures += 1
sys.exit(1 if failures else 0)
