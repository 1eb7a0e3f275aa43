#!/usr/bin/env bash
# Runs the job array on the one-node cluster of start-local.sh and checks the merged image
# against a single-process render of the same settings, byte for byte.
# Usage: deploy/slurm/test-local.sh PARTS WORK -- [strahl render flags…]   (STRAHL: the binary)
set -euo pipefail
parts=${1:?}
work=${2:?}
shift 2
[[ ${1:-} == -- ]] && shift
here=$(cd "$(dirname "$0")" && pwd)
export STRAHL=${STRAHL:-$(command -v strahl)}
rm -rf "$work"
start=$(date +%s.%N)
read -r _ array _ merge < <("$here/submit.sh" "$parts" "$work" -- "$@")
echo "submitted: array $array, merge $merge"
while squeue -h -j "$array,$merge" 2>/dev/null | grep -q .; do sleep 1; done
end=$(date +%s.%N)
state=$(sacct -n -X -j "$merge" -o State 2>/dev/null | tr -d ' ' || true)
[[ -f $work/image.exr ]] || { echo "no merged image (merge job state: ${state:-unknown}); logs in $work" >&2; exit 1; }
# The single-process render: the same flags without --split (which only parts take).
single=()
while [[ $# -gt 0 ]]; do
    if [[ $1 == --split ]]; then shift 2; continue; fi
    single+=("$1")
    shift
done
"$STRAHL" render "${single[@]}" --out "$work/single.exr" 2>/dev/null
cmp "$work/image.exr" "$work/single.exr"
echo "the merged image equals the single-process render byte for byte"
awk -v a="$start" -v b="$end" 'BEGIN { printf "array and merge took %.1f s from submission\n", b - a }'
