#!/usr/bin/env bash
# One array task = one tile of one image: `gabortrace render --tile I/N`, I being the
# array index. Submitted by submit.sh (read it for the variables); on its own:
#   sbatch --array=0-3 --export=ALL,SCENE=s.json,TILES=4,OUT_DIR=parts render_tiles.sbatch
# A re-queued task skips a part that is already complete (--skip-existing).
#SBATCH --job-name=gabortrace-tiles
#SBATCH --ntasks=1
set -euo pipefail
: "${SCENE:?set SCENE to the scene file}" "${TILES:?set TILES to the number of tiles}" "${OUT_DIR:?set OUT_DIR}"
: "${SLURM_ARRAY_TASK_ID:?submit as an array job: sbatch --array=0-$((TILES - 1))}"
GABORTRACE=${GABORTRACE:-gabortrace}
i=$SLURM_ARRAY_TASK_ID
# shellcheck disable=SC2086  # RENDER_ARGS is a list of flags
exec "$GABORTRACE" render "$SCENE" ${RENDER_ARGS:-} --tile "$i/$TILES" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --skip-existing --progress json -o "$OUT_DIR/part_$(printf %04d "$i").exr"
