#!/usr/bin/env python3
"""Render tests/scenes/furnace with Mitsuba 3 and measure it against the exact answer.

The furnace is a closed unit cube whose walls (cube.obj, normals facing in) all reflect
rho = 0.5 and emit L_e = 1, so every pixel is exactly 1.5 with one bounce (path tracer
max_depth 2) and 2 with all bounces (max_depth -1; Mitsuba's Russian roulette from depth 5
keeps it unbiased). Each wall is an 'obj' shape with face_normals=True, a 'diffuse' BSDF
and an 'area' emitter (one-sided about the normal, as strahl's). The camera sits at
(0.5, 0.5, 0.02) looking at (0.5, 0.5, 1) with a 90 degree field of view, 64 x 64, box filter;
the sampler is 'independent', as in the issue's figures. Printed: worst and RMS per-pixel
relative error and the image mean's relative error, as strahl's tests/furnace.rs prints them,
and each render's wall time (mi.render plus forcing the image, after one untimed warm-up).

Usage:
  python3 tools/peers/mitsuba_furnace.py --depth 2 --spp 64
  python3 tools/peers/mitsuba_furnace.py --depth -1 --spp 64
"""
import argparse
import os
import sys
import time

import drjit as dr
import mitsuba as mi
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CUBE = os.path.join(HERE, "..", "..", "tests", "scenes", "furnace", "cube.obj")


def scene_dict(depth, res, sampler):
    return {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": depth},
        "sensor": {"type": "perspective", "fov": 90.0, "fov_axis": "y",
                   "to_world": mi.ScalarTransform4f().look_at(
                       origin=[0.5, 0.5, 0.02], target=[0.5, 0.5, 1.0], up=[0, 1, 0]),
                   "sampler": {"type": sampler, "sample_count": 4},
                   "film": {"type": "hdrfilm", "width": res, "height": res,
                            "pixel_format": "rgb", "component_format": "float32",
                            "rfilter": {"type": "box"}}},
        "cube": {"type": "obj", "filename": CUBE, "face_normals": True,
                 "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": 0.5}},
                 "emitter": {"type": "area", "radiance": {"type": "rgb", "value": 1.0}}},
    }


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--variant", default="llvm_ad_rgb")
    p.add_argument("--depth", type=int, default=2, help="2 = one bounce, -1 = all")
    p.add_argument("--spp", type=int, default=64)
    p.add_argument("--res", type=int, default=64)
    p.add_argument("--seeds", type=int, default=4, help="independent renders measured")
    p.add_argument("--sampler", default="independent")
    a = p.parse_args()
    mi.set_variant(a.variant)
    dr.set_thread_count(2)
    mi.set_log_level(mi.LogLevel.Warn)
    truth = 1.5 if a.depth == 2 else 2.0
    scene = mi.load_dict(scene_dict(a.depth, a.res, a.sampler))
    print(f"mitsuba {mi.__version__}, {a.variant}, furnace {a.res}x{a.res}, depth {a.depth}, "
          f"{a.spp} spp, sampler {a.sampler}, truth {truth}")
    np.array(mi.render(scene, spp=a.spp, seed=1000))  # warm-up: the kernels compile
    for seed in range(a.seeds):
        start = time.perf_counter()
        img = np.array(mi.render(scene, spp=a.spp, seed=seed), dtype=np.float64)[..., :3]
        wall = time.perf_counter() - start
        rel = img / truth - 1.0
        print(f"seed {seed}: worst pixel {100 * np.abs(rel).max():.2f} %, "
              f"RMS {100 * np.sqrt((rel ** 2).mean()):.3f} %, mean {100 * rel.mean():+.4f} %, "
              f"{wall:.3f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
