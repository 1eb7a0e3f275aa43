#!/usr/bin/env python3
"""Checks the Kubernetes manifests of deploy/k8s/ without a cluster: each parses as YAML, has
the fields its kind requires, and the fields the flow depends on agree: the render Job is an
Indexed Job whose `completions` equals the N of `--part $JOB_COMPLETION_INDEX/N`, each pod
writes its part where the merge Job reads (the same claim, mounted at the same path), and the
claim exists. Exit status 1 names every problem. Needs PyYAML (python3-yaml)."""
import re
import sys
from pathlib import Path

import yaml

here = Path(__file__).resolve().parent
problems = []


def need(cond, what):
    if not cond:
        problems.append(what)


def load(name):
    with open(here / name, encoding="utf-8") as f:
        docs = [d for d in yaml.safe_load_all(f) if d is not None]
    need(len(docs) == 1, f"{name}: {len(docs)} documents, expected 1")
    doc = docs[0]
    for key in ("apiVersion", "kind", "metadata", "spec"):
        need(key in doc, f"{name}: no {key}")
    need("name" in doc.get("metadata", {}), f"{name}: no metadata.name")
    return doc


def job_pod(name, job):
    need(job.get("apiVersion") == "batch/v1" and job.get("kind") == "Job", f"{name}: not a batch/v1 Job")
    pod = job["spec"]["template"]["spec"]
    need(pod.get("restartPolicy") in ("Never", "OnFailure"), f"{name}: restartPolicy must be Never or OnFailure")
    containers = pod.get("containers", [])
    need(len(containers) == 1, f"{name}: expected one container")
    c = containers[0]
    for key in ("name", "image"):
        need(key in c, f"{name}: the container has no {key}")
    mounts = {m["name"]: m["mountPath"] for m in c.get("volumeMounts", [])}
    claims = {v["name"]: v.get("persistentVolumeClaim", {}).get("claimName") for v in pod.get("volumes", [])}
    need(set(mounts) <= set(claims), f"{name}: a mount without a volume")
    return c, {claims[v]: p for v, p in mounts.items() if v in claims}


claim = load("volume.yaml")
need(claim["kind"] == "PersistentVolumeClaim", "volume.yaml: not a PersistentVolumeClaim")
need("storage" in claim["spec"].get("resources", {}).get("requests", {}), "volume.yaml: no storage request")
claim_name = claim["metadata"]["name"]

render = load("render-job.yaml")
spec = render["spec"]
need(spec.get("completionMode") == "Indexed", "render-job.yaml: completionMode must be Indexed")
completions = spec.get("completions")
need(isinstance(completions, int) and completions >= 1, "render-job.yaml: completions must be a positive integer")
need(1 <= spec.get("parallelism", 1) <= (completions or 1), "render-job.yaml: parallelism outside 1..completions")
c, render_mounts = job_pod("render-job.yaml", render)
command = " ".join(c.get("command", []) + c.get("args", []))
m = re.search(r'--part\s+"?\$\(?\{?JOB_COMPLETION_INDEX\}?\)?/(\d+)"?', command)
need(m is not None, "render-job.yaml: no --part $JOB_COMPLETION_INDEX/N in the command")
if m:
    need(int(m.group(1)) == completions, f"render-job.yaml: --part .../{m.group(1)} but completions {completions}")
out = re.search(r"--out\s+\"?([^\s\"]+)\"?", command)
need(out is not None and "JOB_COMPLETION_INDEX" in out.group(1), "render-job.yaml: --out must name the part by its index")
need(claim_name in render_mounts, f"render-job.yaml: does not mount the claim {claim_name}")

merge = load("merge-job.yaml")
c, merge_mounts = job_pod("merge-job.yaml", merge)
command = " ".join(c.get("command", []) + c.get("args", []))
need("strahl merge" in command, "merge-job.yaml: does not run strahl merge")
need(claim_name in merge_mounts, f"merge-job.yaml: does not mount the claim {claim_name}")
if claim_name in merge_mounts and claim_name in render_mounts and out:
    need(render_mounts[claim_name] == merge_mounts[claim_name], "the two Jobs mount the claim at different paths")
    folder = out.group(1).rsplit("/", 1)[0]
    need(f"{folder}/part-*.part" in command, f"merge-job.yaml: does not read {folder}/part-*.part")

for p in problems:
    print(f"deploy/k8s: {p}", file=sys.stderr)
sys.exit(1 if problems else 0)
