#!/bin/sh
# Generates the Python message types under a parent package:
#   lcm_gen_python.sh LCM_GEN OUT_DIR PARENT FILE.lcm...
# e.g. PARENT uvdpy.msg gives OUT_DIR/uvdpy/msg/{uvd,bot_core}/ (modules uvdpy.msg.uvd.goal_t,
# ...), so the types never take the top-level names `uvd` (the UVD authors' own package) or
# `bot_core` (libbot's). The fingerprints do not depend on the package. Only PARENT's last
# folder is written: lcm-gen's __init__.py of the folders above it would replace the Python
# package's own (clients/python). Old top-level uvd/ and bot_core/ folders of an earlier build
# are removed, so that they cannot shadow another `uvd` on sys.path.
# LCM 1.3.1's generator decodes boolean arrays as map(bool, ...), an iterator in Python 3 that
# can be read once and has no len(): make it a list, as every other array is.
set -eu
lcm_gen=$1
out=$2
parent=$3
shift 3
folder=$(echo "$parent" | tr . /)
rm -rf "$out/uvd" "$out/bot_core" "$out/$folder"
mkdir -p "$out"
stage=$(mktemp -d "$out/.lcm_gen.XXXXXX")
"$lcm_gen" --python --ppath "$stage" --package-prefix "$parent" "$@"
find "$stage" -name '*.py' -exec sed -i 's/ = map(bool, \(.*\))$/ = list(map(bool, \1))/' {} +
mkdir -p "$(dirname "$out/$folder")"
mv "$stage/$folder" "$out/$folder"
rm -rf "$stage"
