#!/usr/bin/env bash
# Runs the render on the cluster kubectl points at: the volume, the Indexed Job, a wait for
# it to complete, then the merge Job. The image `strahl:0.1.0` must be where the nodes pull
# from (deploy/docker/Dockerfile builds it).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
kubectl apply -f "$here/volume.yaml"
kubectl apply -f "$here/render-job.yaml"
kubectl wait --for=condition=complete job/strahl-render --timeout=24h
kubectl apply -f "$here/merge-job.yaml"
kubectl wait --for=condition=complete job/strahl-merge --timeout=1h
echo "done: image.exr and merge.json are on the volume strahl-work"
