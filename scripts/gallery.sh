#!/usr/bin/env bash
# Renders the README's gallery into docs/images/: the built-in default scene, three
# example scenes and the design page. Each image's caption in README.md is the command
# below that made it. Small on purpose (a few hundred KB in all): 256x192 renders, a
# screenshot scaled to 640 pixels wide.
#
# Usage: scripts/gallery.sh [path/to/gabortrace]   (needs chromium for the screenshot)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/build/src/app/gabortrace}"
out="$root/docs/images"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
cd "$root"

render() {  # name, then the arguments of `gabortrace render` after the scene
  local name="$1"; shift
  "$bin" render "$@" -o "$tmp/$name.exr" --quiet
  cp "$tmp/$name.png" "$out/$name.png"
  echo "wrote docs/images/$name.png"
}
render default --res 256x192
render marble scenes/marble.json --res 256x192
render granite scenes/granite.json --res 256x192
render wood scenes/wood.json --res 256x192
render phasor scenes/phasor.json --res 256x192

# The design page with a two-layer noise (docs/images/design_spec.json).
/usr/bin/python3 scripts/design_screenshot.py "$bin" docs/images/design_spec.json "$tmp/design_full.png"
oiiotool "$tmp/design_full.png" --resize 640x515 -o "$out/design.png"
echo "wrote docs/images/design.png"
du -ch "$out"/*.png | tail -1
