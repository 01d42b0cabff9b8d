#!/usr/bin/env python3
"""Convergence study of the very flexible pendulum (Berzeri and Shabana 2000; the shipped
`very_flexible_pendulum`): the tip path and the energy balance over 0-2 s in dt, step d and N.

    cargo build --release --bin gmsm
    python3 scripts/very_flexible_study.py [--jobs 2] [--quick]

Each case runs the CLI (`target/release/gmsm run very_flexible_pendulum --dt --subintervals
--step --no-estimate`) into a temporary folder; the reference is the finest run (dt = 1.25e-4,
N = 400, d = 3e-4: about 5 minutes on one core of a 2-core machine; `--quick` stops every run
at 1 s). For each case it prints lambda h (the RK4 step against the step's stiffness, from the
run statistics), the largest distance of the tip from the reference's up to 0.5, 1, 1.5 and
2 s, the largest |change of total energy| over the run against m g L / 2, and the wall time.
The table in docs/benchmarks.md ("Very flexible pendulum") was printed by this script.
"""

import argparse
import concurrent.futures
import json
import math
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
GMSM = ROOT / "target" / "release" / "gmsm"
SCENE = "very_flexible_pendulum"
# m g L / 2 of the rod: rho A L g L / 2.
MGL2 = 5540.0 * 0.0018 * 1.2 * 9.81 * 0.6

# (label, dt, N, d): the reference first; then dt, d and N each varied about the scene's own.
CASES = [
    ("reference", 1.25e-4, 400, 3e-4),
    ("dt 2e-3", 2e-3, 200, 5e-4),
    ("dt 1e-3", 1e-3, 200, 5e-4),
    ("dt 5e-4", 5e-4, 300, 5e-4),
    ("dt 2.5e-4 (scene)", 2.5e-4, 400, 5e-4),
    ("dt 1e-3, d 2e-3", 1e-3, 200, 2e-3),
    ("dt 1e-3, d 1e-3", 1e-3, 200, 1e-3),
    ("dt 1e-3, N 400", 1e-3, 400, 5e-4),
    ("dt 1e-3, d 5e-3 (default)", 1e-3, 0, 5e-3),
]
WINDOWS = [0.5, 1.0, 1.5, 2.0]


def run_case(case, folder, t_end):
    label, dt, n, d = case
    out = folder / f"{label.split(' (')[0].replace(' ', '_').replace(',', '')}.json"
    args = [str(GMSM), "run", SCENE, "--dt", str(dt), "--subintervals", str(n), "--step", str(d)]
    args += ["--t-end", str(t_end), "--no-estimate", "-q", "-o", str(out)]
    done = subprocess.run(args, capture_output=True, text=True)
    data = json.loads(out.read_text())
    note = done.stderr.strip().splitlines()[0] if done.returncode else ""
    return case, data, note


def tip_path(data):
    d = data["data"]
    return {round(t, 7): (x, y) for t, x, y in zip(d["t"], d["tip.x"], d["tip.y"])}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="every run to 1 s only")
    a = parser.parse_args()
    if not GMSM.exists():
        sys.exit(f"{GMSM} is missing: cargo build --release --bin gmsm")
    t_end = 1.0 if a.quick else 2.0
    with tempfile.TemporaryDirectory() as tmp, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda c: run_case(c, pathlib.Path(tmp), t_end), CASES))
    ref = tip_path(results[0][1])
    windows = [w for w in WINDOWS if w <= t_end]
    print(f"{'case':28} {'N':>4} {'lambda h':>8} " + " ".join(f"{'tip to ' + str(w) + ' s':>12}" for w in windows)
          + f" {'|dE|/(mgL/2)':>13} {'wall s':>7}  stop")
    for (label, _dt, _n, _d), data, note in results:
        s, d = data["stats"], data["data"]
        path = tip_path(data)
        errors = []
        for w in windows:
            common = [t for t in path if t <= w + 1e-9 and t in ref]
            covered = common and max(common) >= w - 1e-9
            err = max(math.dist(path[t], ref[t]) for t in common) if covered else float("nan")
            errors.append(f"{err:12.1e}" if covered else f"{'-':>12}")
        e0 = d["energy.total"][0]
        de = max(abs(v - e0) for v in d["energy.total"]) / MGL2
        lam_h = s["stiffness_exponent"] * s["rk4_step"]
        stop = f"stopped at {d['t'][-1]:.3f} s: {note[:60]}" if note else ""
        print(f"{label:28} {s['subintervals']:4d} {lam_h:8.2f} " + " ".join(errors) + f" {de:13.1e} {s['wall_time']:7.1f}  {stop}")


if __name__ == "__main__":
    main()
