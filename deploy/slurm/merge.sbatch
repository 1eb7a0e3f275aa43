#!/usr/bin/env bash
# The merge of a strahl render's parts, after every array task succeeded
# (sbatch --dependency=afterok:ARRAY_JOB): WORK/part-*.part into WORK/image.exr.
#SBATCH --job-name=strahl-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=%x-%j.log
set -euo pipefail
exec "$STRAHL" merge "$WORK"/part-*.part --out "$WORK/${IMAGE:-image.exr}" \
    --stats "$WORK/merge.json"
