#!/usr/bin/env bash
# Regenerates the render regression references in tests/render/references/.
#
# Run this DELIBERATELY, and only after checking that a change of the rendered images is
# intended (look at the PNG previews it writes beside the EXRs, and say why in the commit
# message). The regression test (tests/render/regression_test.cpp) never writes
# references itself: a missing or different image is a test failure.
#
# Usage: scripts/regenerate-references.sh [path/to/gabortrace]
# Renders the built-in default scene and every scenes/*.json at 64x48, 16 spp, seed 0
# with the same flags the test uses (keep REGRESSION_FLAGS in sync with the test).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/build/src/app/gabortrace}"
if [[ ! -x "$bin" ]]; then
  echo "error: gabortrace binary not found at '$bin' (build it, or pass its path)" >&2
  exit 1
fi
refs="$root/tests/render/references"
mkdir -p "$refs"
REGRESSION_FLAGS=(--res 64x48 --spp 16 --seed 0 --quiet)

"$bin" render "${REGRESSION_FLAGS[@]}" -o "$refs/default.exr"
echo "wrote $refs/default.exr"
shopt -s nullglob
for scene in "$root"/scenes/*.json; do
  name="$(basename "$scene" .json)"
  "$bin" render "$scene" "${REGRESSION_FLAGS[@]}" -o "$refs/$name.exr"
  echo "wrote $refs/$name.exr"
done
