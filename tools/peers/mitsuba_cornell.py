#!/usr/bin/env python3
"""Render tests/scenes/cornell-box with Mitsuba 3 as a peer reference for strahl.

The scene follows tests/scenes/cornell-box/README.md: every OBJ becomes an
'obj' shape with face_normals=True (flat, one-sided, normal from the winding)
and a Lambertian RGB 'diffuse' BSDF; light.obj gets a black BSDF and a
one-sided 'area' emitter of radiance (17, 12, 4). Its winding gives the
normal (0, -1, 0) in Mitsuba too (checked by --check-orientation, which also
checks that the red wall is on the image's left). The camera is a pinhole
at (278, 273, -800) looking at (278, 273, 0), up +y, vertical fov 39.307648
degrees; the film uses a box reconstruction filter, so a pixel is the plain
mean radiance over its square. Mitsuba's look_at puts camera +x at
cross(up, dir) = world +x and its film x grows towards camera -x, so image
right = world -x as the README wants: no flip is applied (the check verifies).

Depth: --depth 2 = direct light (emitted + one bounce), --depth -1 = full GI.
The render time printed is the wall time of mi.render() plus forcing the
image (np.array), for the runs after --warmup untimed runs (default 1), so
LLVM JIT compilation and scene loading are not counted. Threads: drjit's
pool is set to --threads (default 2). The sampler is 'multijitter': Mitsuba
rounds a non-square spp up (8192 -> 8280, 512 -> 528) and such counts cost
about 1.6x more per sample than squares (256, 1024, 4096).

Usage:
  python3 tools/peers/mitsuba_cornell.py --depth 2 --spp 256 --timed 3 \
      --out target/peers/mitsuba_direct_256spp.exr
  python3 tools/peers/mitsuba_cornell.py --check-orientation
  python3 tools/peers/mitsuba_cornell.py --depth 2 --serve

--serve keeps one process (and its compiled kernels) for a benchmark that
interleaves Mitsuba with strahl (`cargo bench --bench distributed`): it reads
lines "SPP SEED OUT.exr" on stdin, renders untimed once the first time it sees
an SPP (the kernels depend on it), then timed, writes OUT.exr and answers
"ok WALL CPU" (seconds) on stdout; an empty line or end of input stops it.
"""
import argparse
import os
import statistics
import sys
import time

import drjit as dr
import mitsuba as mi
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE_DIR = os.path.join(HERE, "..", "..", "tests", "scenes", "cornell-box")
# object -> diffuse reflectance (scene.toml)
WHITE, RED, GREEN = [0.725, 0.71, 0.68], [0.63, 0.065, 0.05], [0.14, 0.45, 0.091]
OBJECTS = {"floor": WHITE, "ceiling": WHITE, "back_wall": WHITE, "left_wall": RED,
           "right_wall": GREEN, "short_block": WHITE, "tall_block": WHITE,
           "light": [0.0, 0.0, 0.0]}
EMISSION = [17.0, 12.0, 4.0]
# --scene caustic (tests/scenes/cornell-box/scene-caustic.toml): the blocks removed and a glass
# sphere (a smooth 'dielectric', ior 1.5 in air) resting on the floor.
CAUSTIC_SPHERE = {"center": [278.0, 100.0, 240.0], "radius": 100.0, "ior": 1.5}


def scene_dict(depth, res, scene="cornell"):
    d = {"type": "scene",
         "integrator": {"type": "path", "max_depth": depth},
         "sensor": {"type": "perspective", "fov": 39.307648, "fov_axis": "y",
                    "to_world": mi.ScalarTransform4f().look_at(
                        origin=[278, 273, -800], target=[278, 273, 0], up=[0, 1, 0]),
                    "sampler": {"type": "multijitter", "sample_count": 4},
                    "film": {"type": "hdrfilm", "width": res, "height": res,
                             "pixel_format": "rgb", "component_format": "float32",
                             "rfilter": {"type": "box"}}}}
    for name, rho in OBJECTS.items():
        if scene == "caustic" and name.endswith("_block"):
            continue
        shape = {"type": "obj", "filename": os.path.join(SCENE_DIR, name + ".obj"),
                 "face_normals": True,
                 "bsdf": {"type": "diffuse",
                          "reflectance": {"type": "rgb", "value": rho}}}
        if name == "light":
            shape["emitter"] = {"type": "area",
                                "radiance": {"type": "rgb", "value": EMISSION}}
        d[name] = shape
    if scene == "caustic":
        c = CAUSTIC_SPHERE
        d["glass"] = {"type": "sphere", "center": c["center"], "radius": c["radius"],
                      "bsdf": {"type": "dielectric", "int_ior": c["ior"], "ext_ior": 1.0}}
    return d


def render(scene, spp, seed):
    """Render and force evaluation; returns an (H, W, 3) float32 array."""
    return np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float32)[..., :3]


def check_orientation():
    scene = mi.load_dict(scene_dict(2, 64))
    img = render(scene, 64, 0)
    left, right = img[:, :16, 0].mean(), img[:, -16:, 0].mean()
    print(f"64x64 mean red: left 16 columns {left:.4f}, right 16 columns {right:.4f}")
    light = [s for s in scene.shapes() if s.id() == "light"][0]
    ny = np.array(light.sample_position(0.0, mi.Point2f(0.3, 0.6)).n.y).ravel()[0]
    print(f"light normal y in Mitsuba: {ny:+.6f}")
    ok = left > right and ny < -0.999
    print("orientation OK (red wall on the left, light faces down)" if ok else "MIRRORED/WRONG")
    return 0 if ok else 1


def serve(scene):
    """Render requests "SPP SEED OUT" from stdin, each answered "ok WALL CPU"."""
    warm = set()
    print(f"ready mitsuba {mi.__version__} drjit {dr.__version__} "
          f"threads {dr.thread_count()}", flush=True)
    for line in sys.stdin:
        if not line.strip():
            break
        spp, seed, out = line.split(maxsplit=2)
        spp, seed, out = int(spp), int(seed), out.strip()
        if spp not in warm:
            render(scene, spp, seed + 1_000_000)
            warm.add(spp)
        t0, c0 = time.perf_counter(), time.process_time()
        img = render(scene, spp, seed)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        mi.Bitmap(img).write(out)
        print(f"ok {wall:.6f} {cpu:.6f}", flush=True)
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--variant", default="llvm_ad_rgb")
    p.add_argument("--scene", default="cornell", choices=["cornell", "caustic"],
                   help="caustic: no blocks, a glass sphere on the floor")
    p.add_argument("--depth", type=int, default=2, help="2 = direct, -1 = full GI")
    p.add_argument("--spp", type=int, default=256)
    p.add_argument("--res", type=int, default=256)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--warmup", type=int, default=1, help="untimed renders first")
    p.add_argument("--timed", type=int, default=1,
                   help="timed renders (seeds seed..seed+timed-1); the last one is written")
    p.add_argument("--out", help="EXR to write")
    p.add_argument("--check-orientation", action="store_true")
    p.add_argument("--serve", action="store_true",
                   help="answer render requests on stdin (see the module docs)")
    a = p.parse_args()

    mi.set_variant(a.variant)
    dr.set_thread_count(a.threads)
    mi.set_log_level(mi.LogLevel.Warn)
    if a.check_orientation:
        return check_orientation()

    scene = mi.load_dict(scene_dict(a.depth, a.res, a.scene))
    if a.serve:
        return serve(scene)
    for i in range(a.warmup):
        render(scene, a.spp, a.seed + 1000 + i)
    times, img = [], None
    for i in range(a.timed):
        t0, c0 = time.perf_counter(), time.process_time()
        img = render(scene, a.spp, a.seed + i)
        times.append((time.perf_counter() - t0, time.process_time() - c0))
    walls = [t for t, _ in times]
    print(f"variant {a.variant}, mitsuba {mi.__version__}, drjit {dr.__version__}, "
          f"threads {dr.thread_count()}, depth {a.depth}, {a.res}x{a.res}, spp {a.spp} "
          f"seeds {a.seed}..{a.seed + a.timed - 1}")
    print("render wall times [s]:", " ".join(f"{t:.3f}" for t in walls),
          f"| median {statistics.median(walls):.3f}",
          "| cpu [s]:", " ".join(f"{c:.2f}" for _, c in times))
    print("per-channel mean:", " ".join(f"{m:.6f}" for m in img.reshape(-1, 3).mean(0)))
    if a.out:
        os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
        mi.Bitmap(img).write(a.out)
        print("wrote", a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
