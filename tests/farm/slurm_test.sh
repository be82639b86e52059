#!/usr/bin/env bash
# farm/slurm/ on a real single-node Slurm (scripts/slurm-local.sh): a 3-tile job array
# plus its dependent assembly job give an image bit-identical (every channel) to one
# local render; resubmitting skips every complete tile; the frames array renders frames.
#   bash tests/farm/slurm_test.sh GABORTRACE_BINARY SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
work=$(mktemp -d /tmp/gt-slurm-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/out/*.log; do [ -f "$f" ] && { echo "== $f" >&2; cat "$f" >&2; }; done; exit 1; }

args="--res 64x48 --spp 2"
"$bin" render "$src/scenes/granite.json" $args --quiet -o "$work/whole.exr"

cat >"$work/jobs.sh" <<JOBS
set -euo pipefail
export SCENE="$src/scenes/granite.json" OUT_DIR="$work/out" GABORTRACE="$bin" RENDER_ARGS="$args"
export TILES=3 CPUS_PER_TASK=1 NAME=granite WAIT=1
bash "$src/farm/slurm/submit.sh" | tee "$work/submit1.txt"
# A re-queued array: every part is complete, so every task skips it.
bash "$src/farm/slurm/submit.sh" | tee "$work/submit2.txt"
MODE=frames FRAMES=0-1 OUT_DIR="$work/frames" SCENE="$src/scenes/deform_twist.json" RENDER_ARGS="--res 32x24 --spp 1" \
  bash "$src/farm/slurm/submit.sh"
JOBS
bash "$src/scripts/slurm-local.sh" "$work/cluster" bash "$work/jobs.sh" || fail "the Slurm jobs failed"

[ -f "$work/out/granite.exr" ] && [ -f "$work/out/granite.png" ] || fail "no assembled image"
for i in 0 1 2; do [ -f "$work/out/part_000$i.exr" ] || fail "tile $i missing"; done
first=$(awk '/^tiles: job/ {print $3}' "$work/submit1.txt")
second=$(awk '/^tiles: job/ {print $3}' "$work/submit2.txt")
for i in 0 1 2; do
  log1="$work/out/gabortrace-tiles-${first}_$i.log" log2="$work/out/gabortrace-tiles-${second}_$i.log"
  grep -q '"event":"written"' "$log1" || fail "tile $i did not report a written part"
  grep -q '"event":"progress"' "$log1" || fail "no JSON progress in $log1"
  grep -q '"event":"skipped"' "$log2" || fail "the resubmitted tile $i did not skip its part: $log2"
done
# Bit-identical: no difference at all in any channel (idiff's thresholds set to 0).
idiff -fail 0 -warn 0 "$work/whole.exr" "$work/out/granite.exr" | grep -q PASS || {
  idiff -fail 0 -warn 0 "$work/whole.exr" "$work/out/granite.exr" >&2 || true
  fail "the assembled image differs from the single render"
}
for f in 0000 0001; do [ -f "$work/frames/frame_$f.exr" ] || fail "frame $f missing"; done
echo "PASS: Slurm tiles assemble bit-identically, resubmission skips, frames render"
