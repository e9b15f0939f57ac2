#!/usr/bin/env bash
# check_layers.py catches what it is for. On a copy of the tree the unchanged copy passes, and
# each of these, planted alone, fails the check with the file, the line and the rule: a
# wrong-way include in daemon/core (which includes nothing of the project), daemon/uvdd from
# the client library, clients/cli from the simulator, a test header from a source, a source
# path in the outside consumer, an include that reaches no file. A right-way one still passes.
# Usage: check_layers_test.sh SOURCE_DIR PUBLIC_INCLUDE_DIR
set -euo pipefail
source=$(realpath "$1")
public=$2
check=$source/tests/layers/check_layers.py
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/tree"
for top in daemon clients proto_lcm sim tests; do cp -r "$source/$top" "$dir/tree/$top"; done
rm -rf "$dir/tree/tests/fuzz/corpus" "$dir/tree/tests/fuzz/regressions"
# The public names of the copy: the build's links, pointing into the copy.
cp -r "$public" "$dir/public"
find "$dir/public" -type l | while read -r link; do
  target=$(readlink "$link")
  ln -sfn "$dir/tree/${target#"$source"/}" "$link"
done
run_check() { "$check" "$dir/tree" --public-include "$dir/public" >"$dir/check.log"; }

run_check || { echo "the unchanged copy fails:"; cat "$dir/check.log"; exit 1; }

# plant FILE INCLUDE EXPECTED: with `#include INCLUDE` appended to FILE the check fails with
# exactly one complaint, FILE:LINE: #include INCLUDE... holding EXPECTED.
plant() {
  local file=$1 include=$2 expected=$3 line
  cp "$dir/tree/$file" "$dir/saved"
  echo "#include $include" >>"$dir/tree/$file"
  line=$(wc -l <"$dir/tree/$file")
  if run_check; then echo "planted $include in $file: the check passed"; exit 1; fi
  grep -F "$file:$line: #include $include" "$dir/check.log" | grep -qF "$expected" ||
    { echo "planted $include in $file: no '$file:$line: ... $expected' in:"; cat "$dir/check.log"
      exit 1; }
  [[ $(wc -l <"$dir/check.log") == 2 ]] ||  # that complaint and the summary
    { echo "planted $include in $file: other complaints:"; cat "$dir/check.log"; exit 1; }
  mv "$dir/saved" "$dir/tree/$file"
  echo "caught: $(head -1 "$dir/check.log")"
}
rule='(rule tests/layers/layers.txt:'
plant daemon/core/decompose.cpp '"daemon/uvdd/daemon.h"' "daemon/core may not include daemon/uvdd $rule"
plant daemon/core/decompose.h '"proto_lcm/channels.h"' "daemon/core may not include proto_lcm $rule"
plant clients/lib/uvd_client.cpp '"daemon/uvdd/config.h"' "clients/lib may not include daemon/uvdd $rule"
plant sim/expert.cpp '"clients/cli/commands.h"' "sim may not include clients/cli $rule"
plant daemon/encode/encoder.cpp '"tests/fixtures/test_media.h"' \
  "daemon/encode may not include tests/fixtures $rule"
plant tests/e2e/consumer/robot_plugin.cpp '<clients/lib/uvd_client.h>' 'is not a public name'
plant daemon/bus/bus.cpp '"daemon/bus/no_such_header.h"' 'reaches no file of the tree'

# A right-way include (the client library takes the message types and the bus) passes.
echo '#include "uvd/frame_t.hpp"' >>"$dir/tree/clients/lib/uvd_client.cpp"
echo '#include "daemon/bus/bus.h"' >>"$dir/tree/clients/lib/uvd_client.cpp"
run_check || { echo "a right-way include fails:"; cat "$dir/check.log"; exit 1; }
echo "check_layers_test: ok"
