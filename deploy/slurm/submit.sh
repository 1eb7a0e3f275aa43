#!/usr/bin/env bash
# Submits a strahl render as a Slurm job array of PARTS parts and a merge job that runs after
# all of them succeeded. Prints the two job ids.
#
# Usage: deploy/slurm/submit.sh PARTS WORK [SCENE] -- [strahl render flags…]
#   STRAHL: the strahl binary on the nodes (default: `strahl` on PATH)
#   e.g.   deploy/slurm/submit.sh 16 /shared/box -- --pipeline distributed --spp 4096
set -euo pipefail
parts=${1:?usage: submit.sh PARTS WORK [SCENE] -- [flags…]}
work=${2:?usage: submit.sh PARTS WORK [SCENE] -- [flags…]}
shift 2
scene=""
if [[ $# -gt 0 && $1 != -- ]]; then scene=$1; shift; fi
[[ ${1:-} == -- ]] && shift
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
export STRAHL=${STRAHL:-$(command -v strahl)} SCENE=$scene RENDER_ARGS="$*" PARTS=$parts WORK=$work
array=$(sbatch --parsable --chdir="$work" --array=0-$((parts - 1)) --export=ALL \
    "$here/render-part.sbatch")
merge=$(sbatch --parsable --chdir="$work" --dependency="afterok:$array" --export=ALL \
    "$here/merge.sbatch")
echo "array $array merge $merge"
