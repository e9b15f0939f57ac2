#!/usr/bin/env python3
"""The README's Python install commands (the ```sh block of its "## Python" section) work as
written in a fresh shell (issue 22): `env -i` with only HOME and PATH, in a checkout whose
build/ is this build (what deploy/build.sh makes), never installing into a system path.

The block is run three times, as the README offers it:
  root      `cmake --install build` as written, staged with DESTDIR (no system path is touched):
            uvdpy must land where the block's comment says, a folder Debian's /usr/bin/python3
            has on sys.path in a clean environment; PYTHONPATH points at the staged copy only
            to import it;
  prefix    `cmake --install build --prefix P` with the README's own `export PYTHONPATH=...` for
            `--prefix P`;
  in-tree   no install, with the README's `export PYTHONPATH=$PWD/build/python`.
Each run's last command (the README's `/usr/bin/python3 -c ...` line) must print a
Decomposition, and uvdpy must come from where that variant says. `deploy/install_deps.sh` is
not run (root, apt-get): the packages the block says it brings (pybind11, NumPy) must be in its
list and installed. `deploy/build.sh` is not run: this build is the one it makes.

Usage: check_python_install.py SOURCE_DIR BUILD_DIR WORK_DIR. Exit 1 naming what failed.
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys

source, build, work = (pathlib.Path(p).resolve() for p in sys.argv[1:4])
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL", what)
    return condition


readme = (source / "README.md").read_text(encoding="utf-8")
section = readme[readme.index("\n## Python\n"):]
section = section[:section.index("\n## ", 1)]
block = re.search(r"```sh\n(.*?)```", section, re.S).group(1).splitlines()
commands = [line.split("#", 1)[0].strip() for line in block if line.strip()]
comments = {line.split("#", 1)[0].strip(): line.split("#", 1)[1] for line in block if "#" in line}
print("the README's block:\n  " + "\n  ".join(block))
expected = ["deploy/install_deps.sh", "deploy/build.sh", "cmake --install build"]
if not check(commands[:3] == expected and len(commands) == 4,
             f"the block is no longer {expected} and one Python line: update this test"):
    sys.exit(1)
python_line = commands[3]
root_site = re.search(r"(/usr/local/lib/python3\.\d+/dist-packages)",
                      comments["cmake --install build"]).group(1)
prefix_export = re.search(r"with `--prefix P`:\s*`(export PYTHONPATH=P/[^`]*)`", section)
tree_export = re.search(r"Without installing:\s*`(export PYTHONPATH=\$PWD/build/python)`", section)
check(prefix_export and tree_export, "the README no longer says how to set PYTHONPATH for "
      "`--prefix P` and without installing")
if failures:
    sys.exit(1)

# deploy/install_deps.sh brings pybind11 and NumPy (and Python's headers): listed and installed.
deps = (source / "deploy" / "install_deps.sh").read_text(encoding="utf-8")
for package in ("pybind11-dev", "python3-pybind11", "python3-dev", "python3-numpy"):
    listed = re.search(rf"(^|\s){re.escape(package)}(\s|$)", deps, re.M)
    status = subprocess.run(["dpkg-query", "-W", "-f=${Status}", package], capture_output=True,
                            text=True).stdout
    check(listed and "install ok installed" in status,
          f"{package}: {'installed' if listed else 'not in deploy/install_deps.sh'}"
          f"{'' if 'install ok installed' in status else ', not installed'}")

# A checkout whose build/ is this build.
shutil.rmtree(work, ignore_errors=True)
checkout, home = work / "checkout", work / "home"
checkout.mkdir(parents=True)
home.mkdir()
for entry in source.iterdir():
    if entry.name not in ("build", ".git"):
        (checkout / entry.name).symlink_to(entry)
(checkout / "build").symlink_to(build)

# The Python line, then where uvdpy came from.
where = "/usr/bin/python3 -c 'import uvdpy; print(\"uvdpy from\", uvdpy.__file__)'"
staged = work / "destdir"
prefix = work / "prefix"
variants = {
    "root": [f"DESTDIR={staged} cmake --install build >{work}/root_install.log",
             f"export PYTHONPATH={staged}{root_site}", python_line, where],
    "prefix": [f"cmake --install build --prefix {prefix} >{work}/prefix_install.log",
               prefix_export.group(1).replace("P/", f"{prefix}/", 1), python_line, where],
    "in-tree": [tree_export.group(1), python_line, where],
}
imported_from = {"root": f"{staged}{root_site}/uvdpy/", "prefix": f"{prefix}/",
                 "in-tree": f"{checkout}/build/python/uvdpy/"}
clean = {"HOME": str(home), "PATH": "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"}
for name, lines in variants.items():
    script = "\n".join(["set -euo pipefail"] + lines) + "\n"
    run = subprocess.run(["env", "-i"] + [f"{k}={v}" for k, v in clean.items()] +
                         ["bash", "--noprofile", "--norc", "-c", script], cwd=checkout,
                         capture_output=True, text=True, timeout=240)
    print(f"--- {name}:\n" + "\n".join("  $ " + line for line in lines) + "\n" + run.stdout +
          run.stderr)
    check(run.returncode == 0, f"{name}: exited {run.returncode}")
    check(re.search(r"^Decomposition\(subgoals=array\(\[39\]", run.stdout, re.M),
          f"{name}: the Python line printed no Decomposition with subgoals [39]")
    found = re.search(r"^uvdpy from (\S+)$", run.stdout, re.M)
    check(found and found.group(1).startswith(imported_from[name]),
          f"{name}: uvdpy imported from {found and found.group(1)}, not {imported_from[name]}")

# The root install needs no PYTHONPATH: where it puts uvdpy is on a clean Python's sys.path.
path = subprocess.run(["env", "-i", "/usr/bin/python3", "-c", "import sys; print(sys.path)"],
                      capture_output=True, text=True).stdout
check(f"'{root_site}'" in path, f"{root_site} is not on a clean /usr/bin/python3's sys.path: "
      f"{path}")
sys.exit(1 if failures else 0)
