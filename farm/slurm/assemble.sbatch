#!/usr/bin/env bash
# Joins the tiles of render_tiles.sbatch into $OUT_DIR/$NAME.exr (+ .png). submit.sh
# runs it after the whole array succeeded (--dependency=afterok).
#SBATCH --job-name=gabortrace-assemble
#SBATCH --ntasks=1
set -euo pipefail
: "${TILES:?set TILES}" "${OUT_DIR:?set OUT_DIR}"
GABORTRACE=${GABORTRACE:-gabortrace}
parts=()
for ((i = 0; i < TILES; ++i)); do parts+=("$OUT_DIR/part_$(printf %04d "$i").exr"); done
exec "$GABORTRACE" assemble "${parts[@]}" -o "$OUT_DIR/${NAME:-image}.exr"
