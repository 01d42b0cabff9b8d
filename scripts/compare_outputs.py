#!/usr/bin/env python3
"""Compares what two builds of the `gmsm` CLI print and write, scene by scene.

    python3 scripts/compare_outputs.py --base REV [--rel 1e-12]

Builds `gmsm` at REV (in a git worktree under target/compare/, with its own target directory)
and from the working tree (target/release/gmsm), then runs both on every built-in scene with
the scene's own settings, and on a few edited scenes that reach the paths the shipped ones do
not (a run that stops with an instability and its check run, N raised at the start, a static
scene with a held end and an axial pull). For each case it compares:

- the CSV: same header, same number of rows, every value equal to `rel` relative to the largest
  magnitude in its column (so that a column that is 0 up to rounding compares as such);
- the exit code and the error message;
- the printed summary, with wall times blanked.

Exit code 0 when every case agrees. A structural change (issue 10) must leave all of it
unchanged; the JSON output is not compared (its writer changed on purpose).
"""

import argparse
import os
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
COMPARE = ROOT / "target" / "compare"

# (case name, built-in scene, [(text to replace, replacement)], extra CLI arguments)
EDITED = [
    (
        "four_bar_newmark_instability",
        "four_bar",
        [('integrator = { kind = "generalized_alpha", rho_inf = 0.9 }', 'integrator = { kind = "newmark", a1 = 0.5, a2 = 0.5 }')],
        [],
    ),
    (
        "spin_up_raised_subintervals",
        "spin_up",
        [('integrator = { kind = "newmark", a1 = 0.5, a2 = 0.5 }', 'integrator = { kind = "generalized_alpha", rho_inf = 0.9 }')],
        ["--dt", "1e-4", "--subintervals", "5", "--t-end", "0.02"],
    ),
    (
        "slider_crank_rubber_to_4s",
        "slider_crank_rubber",
        [],
        ["--t-end", "4.0"],
    ),
    (
        "slider_crank_gravity_damping",
        "slider_crank",
        [("[analysis]", "[analysis]\ngravity = [0.0, -9.81]"), ('section = "bar"', 'section = "bar"\ndamping = [0.2, 0.1]')],
        ["--t-end", "1.0"],
    ),
    (
        "cantilever_finer",
        "cantilever",
        [],
        ["--subintervals", "6", "--step", "0.0025"],
    ),
]


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def build_base(rev: str) -> pathlib.Path:
    sha = run(["git", "rev-parse", rev], cwd=ROOT).stdout.strip()
    if not sha:
        sys.exit(f"unknown revision {rev}")
    tree = COMPARE / f"base-{sha[:12]}"
    if not tree.exists():
        COMPARE.mkdir(parents=True, exist_ok=True)
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), sha], cwd=ROOT, check=True)
    env = dict(os.environ, CARGO_TARGET_DIR=str(COMPARE / "target"))
    subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "gmsm"], cwd=tree, env=env, check=True)
    return COMPARE / "target" / "release" / "gmsm"


def build_new() -> pathlib.Path:
    subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "gmsm"], cwd=ROOT, check=True)
    return ROOT / "target" / "release" / "gmsm"


def read_csv(path: pathlib.Path):
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(v) for v in line.split(",")] for line in lines[1:]]
    return header, rows


def compare_csv(a: pathlib.Path, b: pathlib.Path, rel: float):
    """(problems, largest relative difference)."""
    (ha, ra), (hb, rb) = read_csv(a), read_csv(b)
    if ha != hb:
        return [f"headers differ: {ha} vs {hb}"], float("inf")
    if len(ra) != len(rb):
        return [f"{len(ra)} rows vs {len(rb)}"], float("inf")
    problems, worst = [], 0.0
    for k, name in enumerate(ha):
        scale = max([abs(r[k]) for r in ra] + [abs(r[k]) for r in rb] + [1e-300])
        diff = max((abs(x[k] - y[k]) for x, y in zip(ra, rb)), default=0.0) / scale
        worst = max(worst, diff)
        if diff > rel:
            problems.append(f"column {name}: relative difference {diff:.3e}")
    return problems, worst


def summary_text(s: str) -> str:
    s = re.sub(r"[0-9.]+ s wall", "<wall>", s)
    s = re.sub(r"in [0-9.]+ ms", "in <wall>", s)
    return "\n".join(line for line in s.splitlines() if "wrote" not in line)


def cases(base_bin: pathlib.Path, work: pathlib.Path):
    # `gmsm scenes` prints "name  description" per line.
    scenes = [line.split()[0] for line in run([str(base_bin), "scenes"]).stdout.splitlines() if line.strip()]
    for name in scenes:
        yield name, name, []
    for case, scene, edits, args in EDITED:
        text = run([str(base_bin), "show", scene]).stdout
        for old, new in edits:
            if old not in text:
                sys.exit(f"{case}: {old!r} not in scene {scene}")
            text = text.replace(old, new)
        path = work / f"{case}.toml"
        path.write_text(text)
        yield case, str(path), args


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--base", required=True, help="the revision to compare against")
    p.add_argument("--rel", type=float, default=1e-12, help="relative tolerance (default 1e-12)")
    a = p.parse_args()
    base_bin, new_bin = build_base(a.base), build_new()
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        for case, scene, args in cases(base_bin, work):
            out = {}
            for which, binary in (("base", base_bin), ("new", new_bin)):
                # The same relative output name for both, so that messages naming it agree.
                (work / which).mkdir(exist_ok=True)
                csv = work / which / f"{case}.csv"
                r = run([str(binary), "run", scene, *args, "--output", csv.name], cwd=work / which)
                out[which] = (r, csv)
            (rb, cb), (rn, cn) = out["base"], out["new"]
            problems = []
            if rb.returncode != rn.returncode:
                problems.append(f"exit code {rb.returncode} vs {rn.returncode}")
            if rb.stderr != rn.stderr:
                problems.append(f"stderr differs:\n--- base\n{rb.stderr}\n--- new\n{rn.stderr}")
            if summary_text(rb.stdout) != summary_text(rn.stdout):
                problems.append(f"summary differs:\n--- base\n{rb.stdout}\n--- new\n{rn.stdout}")
            worst = float("nan")
            if cb.exists() and cn.exists():
                csv_problems, worst = compare_csv(cb, cn, a.rel)
                problems += csv_problems
            elif cb.exists() != cn.exists():
                problems.append("only one build wrote a CSV")
            rows = len(cb.read_text().splitlines()) - 1 if cb.exists() else 0
            status = "same" if not problems else "DIFFERENT"
            print(f"{case:<32} exit {rb.returncode}  {rows:>5} rows  largest relative difference {worst:.1e}  {status}")
            for pr in problems:
                print(f"    {pr}")
            failed += bool(problems)
    print(f"{failed} case(s) differ" if failed else "every case agrees")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
