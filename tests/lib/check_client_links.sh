#!/usr/bin/env bash
# Runs a program linked only against uvd_client (with --no-as-needed, so its DT_NEEDED entries
# are the whole link line) and fails if that line holds OpenCV dnn/videoio or OpenSSL, which the
# client library must not drag into robot stacks. Only direct dependencies count: Debian's
# OpenCV imgcodecs itself reaches libcrypto through GDAL and curl, which is not ours to decide.
# Usage: check_client_links.sh CLIENT_ONLY_BINARY
set -euo pipefail
binary=$1
"$binary"
needed=$(readelf -d "$binary" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
if grep -E 'libopencv_dnn|libopencv_videoio|libcrypto|libssl' <<<"$needed"; then
  echo "check_client_links.sh: $binary links the libraries above; uvd_client must not need them"
  exit 1
fi
echo "ok, direct dependencies:" $needed
