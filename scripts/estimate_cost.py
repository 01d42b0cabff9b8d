#!/usr/bin/env python3
"""What the default error estimate costs: wall time of `gmsm run SCENE` against
`gmsm run SCENE --no-estimate`, interleaved so the machine's drift hits both alike.

    python scripts/estimate_cost.py [--repeat 5] [--bin target/release/gmsm] [SCENE ...]

Prints, per scene, the median wall time of each and the median of the per-pair ratios
(the overhead is that ratio minus one). Needs only the Python standard library and a release
build of the CLI (`cargo build --release --bin gmsm`).
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time

DEFAULT_SCENES = [
    ("spin_up", ["--set", "analysis.t_end=15"]),
    ("slider_crank", []),
    ("four_bar", []),
]


def wall(binary, scene, extra, estimate, out):
    args = [binary, "run", scene, "-q", "-o", out, *extra]
    if not estimate:
        args.append("--no-estimate")
    start = time.perf_counter()
    subprocess.run(args, check=True, capture_output=True)
    return time.perf_counter() - start


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*", help="scene files or builtin names (default: spin-up 15 s, slider crank, four-bar)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--bin", default=os.path.join(os.path.dirname(__file__), "..", "target", "release", "gmsm"))
    a = ap.parse_args()
    scenes = [(s, []) for s in a.scenes] or DEFAULT_SCENES
    print(f"{'scene':<16} {'no estimate [s]':>16} {'estimate [s]':>13} {'ratio':>7}")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run.csv")
        for scene, extra in scenes:
            plain, with_estimate, ratios = [], [], []
            for _ in range(a.repeat):
                p = wall(a.bin, scene, extra, False, out)
                e = wall(a.bin, scene, extra, True, out)
                plain.append(p)
                with_estimate.append(e)
                ratios.append(e / p)
            print(
                f"{scene:<16} {statistics.median(plain):>16.3f} {statistics.median(with_estimate):>13.3f}"
                f" {statistics.median(ratios):>7.3f}"
            )


if __name__ == "__main__":
    main()
