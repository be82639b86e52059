#!/usr/bin/env bash
# One array task = one frame of an animation: `gabortrace render --frames F`, F being
# the array index (so --array=FIRST-LAST picks the frames). No assembly needed.
#   sbatch --array=0-47 --export=ALL,SCENE=anim.json,OUT_DIR=frames render_frames.sbatch
#SBATCH --job-name=gabortrace-frames
#SBATCH --ntasks=1
set -euo pipefail
: "${SCENE:?set SCENE to the scene file}" "${OUT_DIR:?set OUT_DIR}"
: "${SLURM_ARRAY_TASK_ID:?submit as an array job: sbatch --array=FIRST-LAST}"
GABORTRACE=${GABORTRACE:-gabortrace}
# shellcheck disable=SC2086
exec "$GABORTRACE" render "$SCENE" ${RENDER_ARGS:-} --frames "$SLURM_ARRAY_TASK_ID" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --skip-existing --progress json -o "$OUT_DIR/frame_####.exr"
