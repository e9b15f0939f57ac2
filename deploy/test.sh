#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite. This is the README's test command.
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install_deps.sh
deploy/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
