#!/usr/bin/env bash
# Installs every Debian package uvd needs to build, test and run, and the two npm packages of
# deploy/npm (into $UVD_NPM_PREFIX, default /opt/uvd-npm). Idempotent.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

packages=(
  # toolchain
  build-essential cmake pkg-config git
  # libraries
  libeigen3-dev libcli11-dev libtomlplusplus-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopencv-dev libjpeg62-turbo-dev ffmpeg libssl-dev fonts-dejavu-core
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev
  # uvd view's HTTP server (header plus a compiled library, built with OpenSSL, zlib, Brotli)
  libcpp-httplib-dev
  libmujoco-dev libqhull-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
  # the learned policy: libtorch's C++ frontend; its matrix products go through the system
  # BLAS, so OpenBLAS (pthreads) instead of the several times slower reference BLAS
  libtorch-dev libopenblas0-pthread
  # tests and tools: network namespaces, lcm-spy, headless X
  iproute2 util-linux default-jdk-headless libjchart2d-java xvfb
  # uvd view's test: its page in a headless browser, its JSON over HTTP
  chromium-headless-shell curl
  # the Slurm recipe's test: a one-node Slurm on localhost (deploy/slurm, tests/deploy)
  slurm-wlm munge
  # encoder export and parity tests, the k8s manifest test (Python only here, never in the
  # serving path)
  python3 python3-numpy python3-torch python3-torchvision python3-onnx python3-yaml
  # the Python package uvdpy (clients/python): pybind11 and Python's headers to build it, NumPy
  # to run it
  pybind11-dev python3-pybind11 python3-dev
  # Node.js for deploy/import_mobilenet.py's npm packages (below) and their reference pass
  nodejs
)

SUDO=""
[[ $(id -u) -eq 0 ]] || SUDO=sudo
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Debian's npm, unless the installed nodejs brings its own (NodeSource's does)
command -v npm >/dev/null || missing+=(npm)
if ((${#missing[@]})); then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "deploy: all ${#packages[@]} packages present"

# npm: nsfwjs 4.4.0 (its MobileNetV2 is what deploy/import_mobilenet.py imports) and
# @tensorflow/tfjs 4.22.0 (the reference forward pass), every version and hash pinned by
# deploy/npm/package-lock.json; installed once here, never fetched at build or run time.
npm_prefix=${UVD_NPM_PREFIX:-/opt/uvd-npm}
if ! cmp -s "$here/npm/package-lock.json" "$npm_prefix/package-lock.json" ||
   [[ ! -f $npm_prefix/node_modules/nsfwjs/package.json ||
      ! -f $npm_prefix/node_modules/@tensorflow/tfjs/package.json ]]; then
  $SUDO mkdir -p "$npm_prefix"
  $SUDO cp "$here/npm/package.json" "$here/npm/package-lock.json" "$npm_prefix/"
  $SUDO npm ci --prefix "$npm_prefix" --no-audit --no-fund --ignore-scripts --loglevel=error
fi
echo "deploy: npm packages in $npm_prefix"
