#!/usr/bin/env python3
"""Plot `cargo bench --bench photon`'s CSVs: error against time on the caustic scene (whole
image and caustic region, each renderer a line through its spp), and photon mapping's error
against passes with the N^(-2/3) rate, into docs/bench/photon_caustic.png.

  python3 tools/bench/plot_photon.py [target/bench] [docs/bench/photon_caustic.png]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(argv):
    src = argv[0] if argv else "target/bench"
    out = argv[1] if len(argv) > 1 else "docs/bench/photon_caustic.png"
    caustic = rows(os.path.join(src, "photon_caustic.csv"))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for ax, key, title in [(axes[0], "mse_whole", "whole image"),
                           (axes[1], "mse_caustic", "caustic region")]:
        for name in dict.fromkeys(r["renderer"] for r in caustic):
            pts = [(float(r["seconds"]), float(r[key]), r["spp"]) for r in caustic
                   if r["renderer"] == name]
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=name)
            for t, e, spp in pts:
                ax.annotate(spp, (t, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xlabel("seconds")
        ax.set_ylabel("MSE")
        ax.set_title(f"caustic scene: {title}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    rate = os.path.join(src, "photon_rate.csv")
    if os.path.exists(rate):
        r = rows(rate)
        n = [float(x["passes"]) for x in r]
        ax = axes[2]
        for key, label in [("mse_whole", "whole image"), ("mse_caustic", "caustic region")]:
            e = [float(x[key]) for x in r]
            ax.loglog(n, e, "o-", label=label)
            ax.loglog(n, [e[-1] * (k / n[-1]) ** (-2 / 3) for k in n], ":", color="grey")
        ax.set_xlabel("passes N")
        ax.set_ylabel("MSE")
        ax.set_title("photon mapping: error against passes (dotted: N^(-2/3))")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
