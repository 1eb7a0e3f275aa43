#!/usr/bin/env bash
# One part of a strahl render: array task K renders part K of PARTS into WORK/part-K.part.
# Submitted by submit.sh (sbatch --array=0-(PARTS-1)); the environment carries
# STRAHL (the binary), SCENE (a file, or empty for the built-in Cornell box), RENDER_ARGS
# (strahl render flags), PARTS and WORK (a folder every node sees).
#SBATCH --job-name=strahl-part
#SBATCH --cpus-per-task=1
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
k=${SLURM_ARRAY_TASK_ID:?run as an array job}
# shellcheck disable=SC2086 # RENDER_ARGS is a list of flags
exec "$STRAHL" render ${SCENE:+"$SCENE"} $RENDER_ARGS --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --part "$k/$PARTS" --out "$WORK/part-$k.part"
