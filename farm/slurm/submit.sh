#!/usr/bin/env bash
# Submits a gabortrace render to Slurm: tiles of one image as a job array plus an
# assembly job that runs once every tile succeeded, or the frames of an animation as a
# job array. Settings come from the environment:
#   SCENE=scene.json     the scene (must be readable from the compute nodes)
#   OUT_DIR=out          where parts and the result go (shared between nodes)
#   MODE=tiles|frames    default tiles
#   TILES=8              tiles (MODE=tiles)
#   FRAMES=0-47          frame range (MODE=frames)
#   NAME=image           the assembled image is $OUT_DIR/$NAME.exr
#   PARTITION=           Slurm partition (default: the cluster's)
#   CPUS_PER_TASK=2      threads per tile/frame
#   GABORTRACE=gabortrace  the binary, as the nodes see it
#   RENDER_ARGS="--spp 64"  more render flags (the same for every task)
#   WAIT=1               block until the last job ends; exit with its status
# Prints the job ids. Example: SCENE=scenes/granite.json TILES=4 OUT_DIR=/shared/g farm/slurm/submit.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
: "${SCENE:?set SCENE to the scene file}" "${OUT_DIR:?set OUT_DIR to a directory on shared storage}"
MODE=${MODE:-tiles}
CPUS_PER_TASK=${CPUS_PER_TASK:-2}
mkdir -p "$OUT_DIR"
common=(--parsable --cpus-per-task="$CPUS_PER_TASK" --output="$OUT_DIR/%x-%A_%a.log" --export=ALL)
[ -n "${PARTITION:-}" ] && common+=(--partition="$PARTITION")
wait_flag=()
[ "${WAIT:-0}" = 1 ] && wait_flag=(--wait)
export SCENE OUT_DIR GABORTRACE="${GABORTRACE:-gabortrace}" RENDER_ARGS="${RENDER_ARGS:-}" NAME="${NAME:-image}"

case "$MODE" in
  tiles)
    : "${TILES:?set TILES to the number of tiles}"
    export TILES
    array=$(sbatch "${common[@]}" --array="0-$((TILES - 1))" "$here/render_tiles.sbatch")
    echo "tiles: job $array (array 0-$((TILES - 1)))"
    assemble=$(sbatch "${common[@]/--output=*/--output=$OUT_DIR/%x-%j.log}" --cpus-per-task=1 \
      --dependency="afterok:$array" --kill-on-invalid-dep=yes "${wait_flag[@]}" "$here/assemble.sbatch")
    echo "assemble: job $assemble -> $OUT_DIR/$NAME.exr"
    ;;
  frames)
    : "${FRAMES:?set FRAMES to a range such as 0-47}"
    frames=$(sbatch "${common[@]}" --array="$FRAMES" "${wait_flag[@]}" "$here/render_frames.sbatch")
    echo "frames: job $frames (array $FRAMES) -> $OUT_DIR/frame_####.exr"
    ;;
  *) echo "submit.sh: MODE must be tiles or frames, got '$MODE'" >&2; exit 2 ;;
esac
