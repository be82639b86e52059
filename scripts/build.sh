#!/usr/bin/env bash
# Configures and builds gabortrace (Release) into ./build. Used by the README and CI.
#   bash scripts/build.sh              everything, into build/
#   bash scripts/build.sh --sanitize   the input-facing test suites (config, geometry,
#                                      scene, imageio) with -fsanitize=address,undefined
#                                      into build-sanitize/; run them with
#                                      ctest --test-dir build-sanitize (leaks checked)
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ "${1:-}" = --sanitize ]; then
  # -O1 -g1: line tables are enough for readable reports and compile much faster than
  # RelWithDebInfo's -O2 -g (whose flags would also override these); build type None
  # adds nothing of its own.
  cmake -S . -B build-sanitize "${generator[@]}" -DCMAKE_BUILD_TYPE=None \
    -DCMAKE_CXX_FLAGS="-O1 -g1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DGABORTRACE_BUILD_BENCHMARKS=OFF \
    -DGABORTRACE_SANITIZE_SUBSET=ON
  cmake --build build-sanitize --parallel "$(nproc)" \
    --target gt_config_tests gt_geometry_tests gt_scene_tests gt_imageio_tests
  exit 0
fi
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$(nproc)"
