#!/usr/bin/env python3
"""Average, summarise and compare Cornell-box EXRs (RGB radiance, 256x256).

  exr_compare.py mean OUT A.exr B.exr        OUT = (A + B) / 2, and the
        estimated RMSE of OUT itself: rms(A - B) / 2 (A, B independent, equal spp)
  exr_compare.py stats REF.exr               per-channel means, all pixels and masked
  exr_compare.py rmse TEST.exr REF.exr       RMSE of TEST against REF

RMSE = sqrt(mean over pixels and the 3 channels of (TEST - REF)^2), reported
for three pixel sets: all pixels; 'light>0' = every pixel whose square the
light's image touches at all (exact: the light rectangle is projected with the
README's camera and clipped against each pixel square; coverage > 0 excluded);
'red<10' = pixels whose REF red channel is < 10 (the rough mask).
"""
import math
import sys

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")

CAM, FOV = np.array([278.0, 273.0, -800.0]), 39.307648
LIGHT = [(343.0, 548.8, 227.0), (343.0, 548.8, 332.0), (213.0, 548.8, 332.0),
         (213.0, 548.8, 227.0)]


def load(path):
    return np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]


def light_coverage(w, h):
    """Fraction of each pixel's square covered by the light (README camera)."""
    t = math.tan(math.radians(FOV) / 2)
    quad = []
    for p in LIGHT:
        d = np.array(p) - CAM  # direction (0,0,1), right (-1,0,0), up (0,1,0)
        sx, sy = -d[0] / d[2], d[1] / d[2]
        quad.append(((sx / (t * w / h) + 1) * w / 2, (1 - sy / t) * h / 2))

    def clip(poly, inside, cut):
        out = []
        for k in range(len(poly)):
            a, b = poly[k - 1], poly[k]
            if inside(b):
                if not inside(a):
                    out.append(cut(a, b))
                out.append(b)
            elif inside(a):
                out.append(cut(a, b))
        return out

    def cut_x(x):
        return lambda a, b: (x, a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]))

    def cut_y(y):
        return lambda a, b: (a[0] + (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]), y)

    cov = np.zeros((h, w))
    xs, ys = [q[0] for q in quad], [q[1] for q in quad]
    for j in range(max(0, int(min(ys))), min(h, int(max(ys)) + 1)):
        for i in range(max(0, int(min(xs))), min(w, int(max(xs)) + 1)):
            poly = quad
            for inside, cut in ((lambda p: p[0] >= i, cut_x(i)), (lambda p: p[0] <= i + 1, cut_x(i + 1)),
                                (lambda p: p[1] >= j, cut_y(j)), (lambda p: p[1] <= j + 1, cut_y(j + 1))):
                poly = clip(poly, inside, cut)
                if not poly:
                    break
            if poly:
                cov[j, i] = 0.5 * abs(sum(poly[k - 1][0] * poly[k][1] - poly[k][0] * poly[k - 1][1]
                                          for k in range(len(poly))))
    return cov


def masks(ref):
    cov = light_coverage(ref.shape[1], ref.shape[0])
    return {"all": np.ones(ref.shape[:2], bool), "light>0": cov == 0, "red<10": ref[..., 0] < 10}


def rmse(a, b, keep):
    return math.sqrt(np.mean((a - b)[keep] ** 2))


def main(argv):
    if argv[:1] == ["mean"] and len(argv) == 4:
        a, b = load(argv[2]), load(argv[3])
        mi.Bitmap(((a + b) / 2).astype(np.float32)).write(argv[1])
        for name, keep in masks((a + b) / 2).items():
            print(f"estimated RMSE of the mean itself [{name}]: {rmse(a, b, keep) / 2:.4e}")
    elif argv[:1] == ["stats"] and len(argv) == 2:
        ref = load(argv[1])
        cov = light_coverage(ref.shape[1], ref.shape[0])
        print(f"light coverage: {np.count_nonzero(cov)} pixels touched, {np.count_nonzero(cov == 1)} "
              f"fully covered, total {cov.sum():.3f} px; red>=10: {np.count_nonzero(ref[..., 0] >= 10)}")
        for name, keep in masks(ref).items():
            m = ref[keep].mean(0)
            print(f"per-channel mean [{name}, {keep.sum()} px]: {m[0]:.6f} {m[1]:.6f} {m[2]:.6f}")
    elif argv[:1] == ["rmse"] and len(argv) == 3:
        test, ref = load(argv[1]), load(argv[2])
        for name, keep in masks(ref).items():
            print(f"RMSE [{name}, {keep.sum()} px]: {rmse(test, ref, keep):.4e}")
    else:
        print(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
