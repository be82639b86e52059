#!/usr/bin/env bash
# Installs every Debian 12 (bookworm) package gabortrace needs to build, test and benchmark.
# Idempotent: apt-get skips what is already installed. The same script for users and CI.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libembree-dev
  libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev
  libopenmesh-dev libnanoflann-dev libtinygltf-dev nlohmann-json3-dev
  libtbb-dev libgtest-dev libbenchmark-dev libcli11-dev
  fonts-dejavu-core
  libcpp-httplib-dev  # gabortrace design: the local web server
  # browser tests of the design page (tests/app/design_browser_test.py), run by ctest
  chromium chromium-driver python3-selenium python3-pytest python3-numpy python3-openimageio
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}"
