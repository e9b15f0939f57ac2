#!/usr/bin/env bash
# Builds uvd with AddressSanitizer and UBSan into build-asan/ and runs the unit and daemon tests
# (ctest labels, see tests/CMakeLists.txt) under them: any report fails the test that made it.
# CI runs this after deploy/test.sh. Usage: deploy/sanitizer_test.sh [extra ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
# No -Werror here: GCC's sanitizer instrumentation makes some warnings fire falsely.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DUVD_SANITIZE=address,undefined \
      -DUVD_WERROR=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=halt_on_error=1:print_stacktrace=1:detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
ctest --test-dir build-asan --output-on-failure -j2 -L 'unit|daemon' -LE python "$@"
