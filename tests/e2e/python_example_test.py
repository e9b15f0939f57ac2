#!/usr/bin/env python3
"""The README's PyTorch example (the second ```python block of its "## Python" section) run as
written against a live uvdd, on the CPU here (the same code takes the GPU when torch sees one):
it must exit 0, uvdd's subgoals of its demo must equal decompose()'s in process (and be more than
the final frame), every episode's return must be finite and the same (the simulated camera is
deterministic), and the critic's loss must fall.

Run by python_live_test.sh (uvdd started, LCM_DEFAULT_URL set). Usage: python_example_test.py README
"""
import math
import os
import re
import subprocess
import sys

readme = open(sys.argv[1]).read()
section = readme[readme.index("\n## Python\n"):]
section = section[:section.index("\n## ", 1)]
blocks = re.findall(r"```python\n(.*?)```", section, re.S)
example = os.path.join(os.environ["UVD_TEST_WORK"], "readme_example.py")
with open(example, "w") as f:
    f.write(blocks[1])
run = subprocess.run([sys.executable, example], capture_output=True, text=True, timeout=300)
print(run.stdout + run.stderr)
if run.returncode != 0:
    sys.exit(f"the README's example exited {run.returncode}")
failures = []
m = re.search(r"^subgoals \[(.*)\] in process \[(.*)\]$", run.stdout, re.M)
if not m or m.group(1) != m.group(2) or "," not in m.group(1):
    failures.append(f"uvdd's subgoals and decompose()'s: {m and m.groups()}")
episodes = re.findall(r"^episode \d+: return (\S+), critic loss (\S+)$", run.stdout, re.M)
returns = [float(r) for r, _ in episodes]
losses = [float(l) for _, l in episodes]
if len(episodes) != 3 or not all(math.isfinite(r) for r in returns) or len(set(returns)) != 1:
    failures.append(f"returns {returns}")
elif not losses[-1] < losses[0]:
    failures.append(f"the critic's loss did not fall: {losses}")
for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
