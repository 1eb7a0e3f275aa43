#!/usr/bin/env python3
"""Wall time of two `strahl` builds side by side: `cli_before_after.py BEFORE AFTER [ROUNDS]`.

Each round renders the built-in Cornell box at 256 x 256 with every case below, by BEFORE and
then AFTER, one thread each, pinned to CPU 1 (`taskset -c 1`, so a second process can have
CPU 0); the table has the medians of the library's own `wall_seconds` (`--stats`) and their
ratio. Build BEFORE from an older commit in its own worktree and target directory, e.g.
`git worktree add /tmp/old COMMIT && (cd /tmp/old && CARGO_TARGET_DIR=/tmp/old-target cargo
build --release -p strahl-cli)`."""
import json, os, statistics, subprocess, sys, tempfile

CASES = [("distributed", ["--pipeline", "distributed"]),
         ("distributed, 4 light samples", ["--pipeline", "distributed", "--light-samples", "4"]),
         ("radiosity-trace", ["--pipeline", "radiosity-trace", "--spp", "4"]),
         ("path", ["--pipeline", "path", "--spp", "4"]),
         ("whitted", ["--pipeline", "whitted", "--spp", "16"]),
         ("phong", ["--pipeline", "phong", "--spp", "16"]),
         ("gouraud", ["--pipeline", "gouraud", "--spp", "16"])]

def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    bins = {"before": sys.argv[1], "after": sys.argv[2]}
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 9
    tmp = tempfile.mkdtemp()
    out, stats = os.path.join(tmp, "render.exr"), os.path.join(tmp, "stats.json")
    seconds = {}
    for _ in range(rounds):
        for case, flags in CASES:
            for name, binary in bins.items():
                subprocess.run(["taskset", "-c", "1", binary, "render", "--threads", "1",
                                "--width", "256", "--height", "256", *flags, "--out", out,
                                "--stats", stats], check=True, capture_output=True)
                with open(stats) as f:
                    seconds.setdefault((case, name), []).append(json.load(f)["wall_seconds"])
    print("| pipeline | before (s) | after (s) | ratio |\n| --- | ---: | ---: | ---: |")
    for case, _ in CASES:
        b = statistics.median(seconds[(case, "before")])
        a = statistics.median(seconds[(case, "after")])
        print(f"| {case} | {b:.4f} | {a:.4f} | {a / b:.3f} |")

if __name__ == "__main__":
    main()
