#!/usr/bin/env bash
# Installs every Debian 12 (bookworm) package gabortrace needs to build, test and benchmark.
# Idempotent: apt-get skips what is already installed. The same script for users and CI.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libembree-dev
  libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev libpng-dev
  libdeflate-dev  # the EXR writer's ZIP chunks (src/imageio/exr_file.cpp)
  libssl-dev  # SHA-1 of a scene's files (src/imageio/content_hash.cpp)
  libopenmesh-dev libnanoflann-dev libtinygltf-dev nlohmann-json3-dev
  libdraco-dev  # glTF KHR_draco_mesh_compression
  libtbb-dev libgtest-dev libbenchmark-dev libcli11-dev
  fonts-dejavu-core
  slurm-wlm munge
  python3-venv
  libcpp-httplib-dev  # gabortrace design: the local web server
  pybind11-dev python3-dev  # the Python module (src/python), for Debian's python3 with numpy
  # browser tests of the design page (tests/app/design_browser_test.py), run by ctest
  chromium chromium-driver python3-selenium python3-pytest python3-numpy python3-openimageio
)

# --fuzz: also the compiler and runtime scripts/fuzz.sh needs (not used by the build or CI).
if [ "${1:-}" = --fuzz ]; then packages+=(clang-16 libfuzzer-16-dev); fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  # No daemons started by the packages (slurm, munge): scripts/slurm-local.sh runs its own.
  "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}"
fi

# Python tools from PyPI, pinned, in a venv inside the checkout (.venv, git-ignored):
# the Open Job Description CLI that runs farm/openjd/ templates locally (tests/farm/), and
# NVIDIA's FLIP metric (flip-evaluator, with the numpy it loads images into) for
# `gabortrace study filtering` (src/app/flip_score.py).
repo=$(cd "$(dirname "$0")/.." && pwd)
openjd_version=0.8.0
if ! "$repo/.venv/bin/openjd" --version 2>/dev/null | grep -q "$openjd_version"; then
  echo "install-deps: installing openjd-cli $openjd_version into $repo/.venv"
  python3 -m venv "$repo/.venv"
  "$repo/.venv/bin/python" -m pip install -q --disable-pip-version-check "openjd-cli==$openjd_version"
fi
flip_version=1.6
numpy_version=2.2.6
if ! "$repo/.venv/bin/python" -c "
import sys, numpy, flip_evaluator
from importlib.metadata import version
sys.exit(version('flip-evaluator') != '$flip_version' or numpy.__version__ != '$numpy_version')" 2>/dev/null; then
  echo "install-deps: installing flip-evaluator $flip_version, numpy $numpy_version into $repo/.venv"
  [ -x "$repo/.venv/bin/python" ] || python3 -m venv "$repo/.venv"
  "$repo/.venv/bin/python" -m pip install -q --disable-pip-version-check \
    "flip-evaluator==$flip_version" "numpy==$numpy_version"
fi
