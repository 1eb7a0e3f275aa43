#!/usr/bin/env bash
# Runs one fuzz target's built binary (build it first: see README.md) in one process at the
# lowest priority, with the corpus fuzz/corpus/TARGET (written) and the seeds fuzz/seeds/TARGET
# (read). The log is fuzz/logs/TARGET/fuzz-0.log; crashes go to fuzz/artifacts/TARGET/.
# Usage: fuzz/run.sh TARGET [more libFuzzer flags, e.g. -runs=1000000 -max_total_time=900]
set -euo pipefail
cd "$(dirname "$0")"
target=$1
shift
case $target in
    toml_scene) dict=toml ;;
    obj_mtl) dict=obj_mtl ;;
    gltf | glb) dict=gltf ;;
    texture_png_jpeg) dict=image ;;
    exr) dict=exr ;;
    *) echo "unknown target $target" >&2; exit 2 ;;
esac
bin=$PWD/target/x86_64-unknown-linux-gnu/release/$target
mkdir -p "corpus/$target" "artifacts/$target" "logs/$target"
cd "logs/$target"
exec nice -n 19 "$bin" -jobs=1 -workers=1 -timeout=10 -rss_limit_mb=2048 \
    -dict="../../dict/$dict.dict" -artifact_prefix="../../artifacts/$target/" \
    -print_final_stats=1 "$@" "../../corpus/$target" "../../seeds/$target"
