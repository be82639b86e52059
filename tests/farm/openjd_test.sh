#!/usr/bin/env bash
# farm/openjd/render.yaml run locally by the Open Job Description CLI (openjd-cli from
# PyPI, in the venv scripts/install-deps.sh makes): the template validates, its tile step
# and dependent assembly step give an image bit-identical to one local render, tasks
# report OpenJD progress, and a rerun skips every complete tile.
#   bash tests/farm/openjd_test.sh GABORTRACE_BINARY SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
openjd=${OPENJD:-$src/.venv/bin/openjd}
[ -x "$openjd" ] || openjd=$(command -v openjd) || { echo "FAIL: no openjd CLI (run scripts/install-deps.sh)" >&2; exit 1; }
work=$(mktemp -d /tmp/gt-openjd-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$work"  # the CLI's session directories go to the system temp dir; keep the cwd clean

args="--res 64x48 --spp 2"
template="$src/farm/openjd/render.yaml"
"$openjd" check "$template" >/dev/null || fail "the template does not validate"
"$bin" render "$src/scenes/granite.json" $args --quiet -o "$work/whole.exr"
params=(-p "SceneFile=$src/scenes/granite.json" -p "OutputDir=$work/out" -p Tiles=3 -p "RenderArgs=$args"
        -p Threads=1 -p "Gabortrace=$bin" -p Name=granite)
"$openjd" run "$template" --step Assemble --run-dependencies "${params[@]}" >"$work/run1.log" 2>&1 ||
  { cat "$work/run1.log" >&2; fail "openjd run failed"; }
grep -q "openjd_progress: 100.0" "$work/run1.log" || fail "no OpenJD progress reported"
[ "$(grep -c '"event":"written"' "$work/run1.log")" = 3 ] || fail "expected 3 written tiles"
idiff -fail 0 -warn 0 "$work/whole.exr" "$work/out/granite.exr" | grep -q PASS ||
  fail "the assembled image differs from the single render"
[ -f "$work/out/granite.png" ] || fail "no PNG preview"

"$openjd" run "$template" --step Assemble --run-dependencies "${params[@]}" >"$work/run2.log" 2>&1 ||
  { cat "$work/run2.log" >&2; fail "the rerun failed"; }
[ "$(grep -c '"event":"skipped"' "$work/run2.log")" = 3 ] || fail "the rerun did not skip the 3 complete tiles"
echo "PASS: OpenJD tiles + assembly bit-identical, progress reported, rerun skips"
