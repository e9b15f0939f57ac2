#!/usr/bin/env bash
# The robot-side policy process must not need the simulator: fails if the direct dependencies
# (readelf -d NEEDED) of BINARY name MuJoCo, EGL or (desktop or ES) GL, and checks that the
# binary starts (--help). Only direct dependencies count, as in check_client_links.sh.
# Usage: check_run_links.sh BINARY
set -euo pipefail
binary=$1
"$binary" --help >/dev/null
needed=$(readelf -d "$binary" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
if [[ -z "$needed" ]]; then
  echo "check_run_links.sh: readelf found no NEEDED entries in $binary"
  exit 1
fi
if grep -Ei '^lib(mujoco|EGL|GL|GLX|OpenGL|GLES)' <<<"$needed"; then
  echo "check_run_links.sh: $binary links the libraries above; the policy process must not"
  exit 1
fi
echo "ok, direct dependencies:" $needed
