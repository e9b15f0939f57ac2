#!/usr/bin/env bash
# Configures and builds uvd into build/ (Release). Usage: deploy/build.sh [extra cmake args]
# UVD_WERROR=ON in the environment (as .ci/run sets it) makes warnings errors.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${UVD_WERROR:+-DUVD_WERROR="$UVD_WERROR"} "$@" \
      >/dev/null
cmake --build build -j"$(nproc)"
