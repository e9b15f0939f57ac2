#!/bin/sh
# Generates the Python message types: lcm_gen_python.sh LCM_GEN OUT_DIR FILE.lcm...
# LCM 1.3.1's generator decodes boolean arrays as map(bool, ...), an iterator in Python 3 that
# can be read once and has no len(): make it a list, as every other array is.
set -eu
lcm_gen=$1
out=$2
shift 2
rm -rf "$out/uvd" "$out/bot_core"
"$lcm_gen" --python --ppath "$out" "$@"
find "$out" -name '*.py' -exec sed -i 's/ = map(bool, \(.*\))$/ = list(map(bool, \1))/' {} +
