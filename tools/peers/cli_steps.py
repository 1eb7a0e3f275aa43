#!/usr/bin/env python3
"""Time and error of several strahl command-line binaries (e.g. builds of successive states of
the code), interleaved with Mitsuba 3 on the Cornell box's direct light at one spp.

Each round renders every binary (`render --pipeline distributed --spp SPP`, 256x256, the
round as seed, plus its extra flags) and then Mitsuba (through `mitsuba_cornell.py --serve`,
warmed up). Seconds are the CLI's own "render N s" (median over rounds); MSE is against
target/peers/mitsuba_direct_ref.exr over the pixels the light does not touch, with the
reference's own noise (from its halves _a and _b) subtracted, averaged over rounds. Prints a
Markdown table with R = MSE*t / Mitsuba's.

usage (from the repo root):
  python3 tools/peers/cli_steps.py SPP ROUNDS NAME@BINARY[:EXTRA FLAGS] ...
  python3 tools/peers/cli_steps.py 256 3 "old@/tmp/strahl_old" "new@target/release/strahl:--light-samples 1"
"""
import re
import statistics
import subprocess
import sys

import numpy as np
sys.path.insert(0, "tools/peers")
import mitsuba as mi
mi.set_variant("scalar_rgb")
import exr_compare as ec

spp, rounds = int(sys.argv[1]), int(sys.argv[2])
steps = []
for a in sys.argv[3:]:
    name, rest = a.split("@", 1)
    binary, _, extra = rest.partition(":")
    steps.append((name, binary, extra.split()))
ref = ec.load("target/peers/mitsuba_direct_ref.exr")
ra, rb = ec.load("target/peers/mitsuba_direct_ref_a.exr"), ec.load("target/peers/mitsuba_direct_ref_b.exr")
cov = ec.light_coverage(256, 256)
keep = cov <= 0
noise = ((ra - rb) ** 2)[keep].mean() / 4
def mse(img):
    return ((img - ref) ** 2)[keep].mean() - noise
srv = subprocess.Popen(["python3", "tools/peers/mitsuba_cornell.py", "--depth", "2", "--serve"],
                       stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
print(srv.stdout.readline().strip())
res = {n: ([], []) for n, _, _ in steps + [("Mitsuba 3", None, None)]}
for r in range(rounds):
    for name, b, extra in steps:
        out = subprocess.run([b, "render", "--pipeline", "distributed", "--spp", str(spp), "--width", "256",
                              "--height", "256", "--seed", str(r), "--out", "/tmp/step.exr"] + extra,
                             capture_output=True, text=True)
        out = out.stdout + out.stderr
        t = float(re.search(r"render ([0-9.]+) s", out).group(1))
        res[name][0].append(t); res[name][1].append(mse(ec.load("/tmp/step.exr")))
    srv.stdin.write(f"{spp} {r} /tmp/step_m.exr\n"); srv.stdin.flush()
    w = float(srv.stdout.readline().split()[1])
    res["Mitsuba 3"][0].append(w); res["Mitsuba 3"][1].append(mse(ec.load("/tmp/step_m.exr")))
srv.stdin.write("\n"); srv.stdin.flush(); srv.wait()
mt = {n: statistics.median(t) * np.mean(m) for n, (t, m) in res.items()}
print(f"| step | seconds | RMSE | MSE × s | R |  ({spp} spp, {rounds} rounds, noise {noise**.5:.2e} subtracted)")
print("| --- | ---: | ---: | ---: | ---: |")
for n, (t, m) in res.items():
    print(f"| {n} | {statistics.median(t):.3f} | {np.mean(m)**.5:.4e} | {mt[n]:.3e} | {mt[n]/mt['Mitsuba 3']:.2f} |")
