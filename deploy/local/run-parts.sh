#!/usr/bin/env bash
# The whole flow of a render split into parts, on one machine, as CI runs it: one process
# renders everything, then N processes render one part each (in parallel, one thread each),
# `strahl merge` adds them up, and the merged EXR must equal the single-process one byte for
# byte. Prints the times: 1 process doing it all, the N parts one after another (the cost of
# splitting), the N parts side by side, and the merge.
#
# Usage: deploy/local/run-parts.sh N [strahl render flags…]
#   STRAHL=path/to/strahl (default: target/release/strahl, else target/debug/strahl)
#   WORK=folder (default: a new temporary folder)
set -euo pipefail
n=${1:?usage: run-parts.sh N [render flags…]}
shift
root=$(cd "$(dirname "$0")/../.." && pwd)
strahl=${STRAHL:-}
if [[ -z $strahl ]]; then
    for s in "$root/target/release/strahl" "$root/target/debug/strahl"; do
        [[ -x $s ]] && strahl=$s && break
    done
fi
[[ -x ${strahl:-} ]] || { echo "no strahl binary: build it (cargo build --release -p strahl-cli) or set STRAHL" >&2; exit 2; }
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { print b - a }'; }

t0=$(now)
"$strahl" render --threads 1 "$@" --out "$work/whole.exr" 2>/dev/null
t1=$(now)
for ((k = 0; k < n; k++)); do
    "$strahl" render --threads 1 "$@" --part "$k/$n" --out "$work/seq-$k.part" 2>/dev/null
done
t2=$(now)
pids=()
for ((k = 0; k < n; k++)); do
    "$strahl" render --threads 1 "$@" --part "$k/$n" --out "$work/part-$k.part" 2>/dev/null &
    pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
t3=$(now)
"$strahl" merge "$work"/part-*.part --out "$work/merged.exr" --stats "$work/merge.json" 2>/dev/null
t4=$(now)
cmp "$work/whole.exr" "$work/merged.exr"
bytes=$(du -cb "$work"/part-*.part | tail -1 | cut -f1)
printf 'one process, everything          %8.2f s\n' "$(secs "$t0" "$t1")"
printf '%3d parts, one after another      %8.2f s\n' "$n" "$(secs "$t1" "$t2")"
printf '%3d parts side by side            %8.2f s (on %d cores)\n' "$n" "$(secs "$t2" "$t3")" "$(nproc)"
printf 'merge                             %8.2f s, %d bytes of parts\n' "$(secs "$t3" "$t4")" "$bytes"
echo "the merged EXR equals the single-process render byte for byte ($work/merged.exr)"
