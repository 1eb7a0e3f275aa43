#!/usr/bin/env python3
"""Checks the workspace's dependency arrows against the DAG in ARCHITECTURE.md.

A crate may depend (normally or at build time) on the strahl crates its allowed arrows reach,
directly or through other allowed arrows, and on the external crates listed for it. Development
dependencies (tests, benches) are not checked. Exit status 1 names every forbidden arrow.
"""
import json
import subprocess
import sys

# The arrows of ARCHITECTURE.md.
ARROWS = {
    "strahl-geometry": [],
    "strahl-sampling": [],
    "strahl-bvh": ["strahl-geometry"],
    "strahl-scene": ["strahl-geometry", "strahl-sampling"],
    "strahl-io": ["strahl-scene"],
    "strahl-raster": ["strahl-geometry", "strahl-scene"],
    "strahl-trace": ["strahl-geometry", "strahl-sampling", "strahl-scene"],
    "strahl-radiosity": ["strahl-geometry", "strahl-sampling", "strahl-scene", "strahl-raster"],
    "strahl": "*",
    "strahl-cli": "*",
}
# External crates each package may use (beyond these, say why in the commit and add it here).
COMMON = {"glam", "thiserror", "rayon"}
EXTERNAL = {
    "strahl-geometry": {"glam"},
    "strahl-sampling": {"glam"},
    "strahl-bvh": COMMON | {"obvhs"},
    "strahl-scene": COMMON | {"serde"},
    "strahl-io": COMMON | {"gltf", "tobj", "image", "exr", "serde", "toml"},
    "strahl-raster": COMMON,
    "strahl-trace": COMMON,
    "strahl-radiosity": COMMON | {"nalgebra-sparse"},
    "strahl": COMMON | {"embree", "cgmath"},  # the optional benchmark peer and its vectors
    "strahl-cli": COMMON | {"clap", "indicatif", "serde", "serde_json", "toml", "image"},
}


def reachable(name):
    seen, todo = set(), list(ARROWS[name])
    while todo:
        n = todo.pop()
        if n not in seen:
            seen.add(n)
            todo.extend(ARROWS[n])
    return seen


def main():
    meta = json.loads(subprocess.check_output(
        ["cargo", "metadata", "--format-version", "1", "--no-deps", "--locked"]))
    errors = []
    names = {p["name"] for p in meta["packages"]}
    for name in sorted(names - ARROWS.keys()):
        errors.append(f"{name}: a workspace package missing from the DAG in .ci/check-dag.py")
    for p in meta["packages"]:
        name = p["name"]
        if name not in ARROWS:
            continue
        allowed = names if ARROWS[name] == "*" else reachable(name)
        for d in p["dependencies"]:
            if d["kind"] == "dev":
                continue
            dep = d["name"]
            if dep.startswith("strahl"):
                if dep not in allowed:
                    errors.append(f"{name} -> {dep}: not an arrow of the DAG")
            elif dep not in EXTERNAL[name]:
                errors.append(f"{name} -> {dep} (external): not allowed for this crate")
    for e in errors:
        print("forbidden dependency:", e)
    if errors:
        sys.exit(1)
    print(f"dependency graph: {len(ARROWS)} packages, every arrow allowed")


if __name__ == "__main__":
    main()
