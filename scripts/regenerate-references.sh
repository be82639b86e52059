#!/usr/bin/env bash
# Regenerates the statistical render references in tests/render/references/:
# for the built-in default scene and every scenes/*.json, the per-pixel mean and
# variance of 24 renders (160x120, 8 spp, seeds 1..24) as <name>.mean.exr and
# <name>.variance.exr, plus <name>.png, the mean as the preview shows it.
#
# Run this DELIBERATELY, and only after checking that a change of the rendered images is
# intended: look at the PNGs, and say why in the commit message. The regression test
# (tests/render/regression_test.cpp, which does the rendering here too, so that flags
# and channels cannot drift apart) never writes references on its own: a missing or
# different image is a test failure.
#
# Usage: scripts/regenerate-references.sh [SCENE_NAME] [BUILD_DIR]
#   SCENE_NAME: one case only ("default", "snake", ...); all when empty or "all".
# Takes ~15 minutes for all on 2 cores.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
only="${1:-all}"
build="$(cd "${2:-$root/build}" && pwd)"  # absolute: the test runs from inside it
tests="$build/tests/render/gt_render_tests"
if [[ ! -x "$tests" || ! -x "$build/src/app/gabortrace" ]]; then
  echo "error: $tests or $build/src/app/gabortrace not found (build first: scripts/build.sh)" >&2
  exit 1
fi
[[ "$only" == all ]] && only=""
cd "$build/tests/render"
GABORTRACE_REGENERATE_REFERENCES=1 GABORTRACE_REGRESSION_ONLY="$only" \
  GABORTRACE_BIN="$build/src/app/gabortrace" GABORTRACE_SOURCE_DIR="$root" \
  "$tests" --gtest_filter='Regression.*'
