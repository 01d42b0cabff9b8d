#!/usr/bin/env python3
"""Compares what two builds of the `gmsm` CLI print and write, scene by scene.

    python3 scripts/compare_outputs.py --base REV [--rel 1e-12]

Builds `gmsm` at REV (in a git worktree under target/compare/, with its own target directory)
and from the working tree (target/release/gmsm), then runs both on every built-in scene with
the scene's own settings, and on a few edited scenes that reach the paths the shipped ones do
not (a run that stops with an instability and its check run, N raised at the start, a static
scene with a held end and an axial pull); each static scene also through `gmsm modes` and
`gmsm path`, and a few runs to a JSON output (with their error estimate). For each case it
compares:

- every CSV written (a static solve's, modes' and path's shapes beside it too): same header,
  same number of rows, every value equal to `rel` relative to the largest magnitude in its
  column (so that a column that is 0 up to rounding compares as such); text cells exactly;
- the JSON: the same keys and strings, every number equal to `rel` relative to the largest
  magnitude of its array (or itself), wall times left out;
- the exit code and the error message;
- the printed summary, with wall times blanked.

Exit code 0 when every case agrees. A structural change must leave all of it unchanged.
"""

import argparse
import json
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
    # Comment lines (`# gmsm: finished at ...`, how a run ended; base builds before them wrote none)
    # are not compared.
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    header = lines[0].split(",")
    return header, [line.split(",") for line in lines[1:]]


def number(cell: str):
    try:
        return float(cell)
    except ValueError:
        return None


def compare_csv(a: pathlib.Path, b: pathlib.Path, rel: float, added: set):
    """(problems, largest relative difference). Columns the new build adds (every base column
    still there, in its order) go into `added` and are not compared."""
    (ha, ra), (hb, rb) = read_csv(a), read_csv(b)
    extra = [h for h in hb if h not in ha]
    if [h for h in hb if h in ha] != ha:
        return [f"{a.name}: headers differ: {ha} vs {hb}"], float("inf")
    added.update(extra)
    if len(ra) != len(rb):
        return [f"{a.name}: {len(ra)} rows vs {len(rb)}"], float("inf")
    problems, worst = [], 0.0
    for k, name in enumerate(ha):
        j = hb.index(name)
        ca, cb = [r[k] if k < len(r) else "" for r in ra], [r[j] if j < len(r) else "" for r in rb]
        na, nb = [number(x) for x in ca], [number(x) for x in cb]
        if any((x is None) != (y is None) for x, y in zip(na, nb)) or any(
            x is None and p != q for x, p, q in zip(na, ca, cb)
        ):
            problems.append(f"{a.name}: column {name}: text cells differ")
            continue
        pairs = [(x, y) for x, y in zip(na, nb) if x is not None]
        scale = max([abs(x) for x, _ in pairs] + [abs(y) for _, y in pairs] + [1e-300])
        diff = max((abs(x - y) for x, y in pairs), default=0.0) / scale
        worst = max(worst, diff)
        if diff > rel:
            problems.append(f"{a.name}: column {name}: relative difference {diff:.3e}")
    return problems, worst


def strip_columns(text: str, columns: set) -> str:
    """`text` without the lines that start with one of `columns` (after indentation)."""
    return "\n".join(l for l in text.splitlines() if not (l.split() and l.split()[0] in columns))


def compare_json(a, b, rel: float, where: str = "", added: set = frozenset()):
    """(problems, largest relative difference) of two parsed JSON documents; the keys in `added`
    (columns the new build adds) are not compared."""
    if isinstance(a, dict) and isinstance(b, dict):
        # `ended` (how a run ended) is new in the JSON of later builds.
        a, b = ({k: v for k, v in d.items() if k != "ended" and k not in added} for d in (a, b))
        if set(a) != set(b):
            return [f"{where}: keys differ: {sorted(set(a) ^ set(b))}"], float("inf")
        problems, worst = [], 0.0
        for k in a:
            if "wall_time" in k:
                continue
            p, w = compare_json(a[k], b[k], rel, f"{where}.{k}", added)
            problems, worst = problems + p, max(worst, w)
        return problems, worst
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} entries vs {len(b)}"], float("inf")
        nums = [x for x in a + b if isinstance(x, (int, float)) and not isinstance(x, bool)]
        if len(nums) == len(a) + len(b):
            scale = max([abs(x) for x in nums] + [1e-300])
            diff = max((abs(x - y) for x, y in zip(a, b)), default=0.0) / scale
            return ([f"{where}: relative difference {diff:.3e}"] if diff > rel else []), diff
        problems, worst = [], 0.0
        for i, (x, y) in enumerate(zip(a, b)):
            p, w = compare_json(x, y, rel, f"{where}[{i}]", added)
            problems, worst = problems + p, max(worst, w)
        return problems, worst
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        diff = abs(a - b) / max(abs(a), abs(b), 1e-300)
        return ([f"{where}: {a} vs {b}"] if diff > rel else []), diff
    return ([] if a == b else [f"{where}: {a!r} vs {b!r}"]), 0.0


def summary_text(s: str) -> str:
    s = re.sub(r"[0-9.]+ s wall", "<wall>", s)
    s = re.sub(r"[0-9.]+ s with the run, the companions' steps [0-9.]+ s", "<wall>", s)
    s = re.sub(r"in [0-9.]+ ms", "in <wall>", s)
    return "\n".join(line for line in s.splitlines() if "wrote" not in line)


# Runs written as JSON too (with the error estimate that only the JSON carries).
JSON_RUNS = [("slider_crank", ["--t-end", "0.5"]), ("spin_up", ["--t-end", "2"]), ("four_bar", ["--t-end", "0.3"])]


def cases(base_bin: pathlib.Path, work: pathlib.Path):
    """(case name, gmsm arguments before --output, output file name)."""
    # `gmsm scenes` prints "name  description" per line.
    scenes = [line.split()[0] for line in run([str(base_bin), "scenes"]).stdout.splitlines() if line.strip()]
    for name in scenes:
        yield name, ["run", name], f"{name}.csv"
        if 'kind = "static"' in run([str(base_bin), "show", name]).stdout:
            yield f"{name}_modes", ["modes", name, "--count", "4"], f"{name}.modes.csv"
            yield f"{name}_path", ["path", name], f"{name}.path.csv"
    for name, args in JSON_RUNS:
        yield f"{name}_json", ["run", name, *args], f"{name}.json"
    for case, scene, edits, args in EDITED:
        text = run([str(base_bin), "show", scene]).stdout
        for old, new in edits:
            if old not in text:
                sys.exit(f"{case}: {old!r} not in scene {scene}")
            text = text.replace(old, new)
        path = work / f"{case}.toml"
        path.write_text(text)
        yield case, ["run", str(path), *args], f"{case}.csv"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--base", required=True, help="the revision to compare against")
    p.add_argument("--rel", type=float, default=1e-12, help="relative tolerance (default 1e-12)")
    a = p.parse_args()
    base_bin, new_bin = build_base(a.base), build_new()
    a_rel = a.rel
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        for case, args, output in cases(base_bin, work):
            out = {}
            for which, binary in (("base", base_bin), ("new", new_bin)):
                # The same relative output name for both, so that messages naming it agree.
                folder = work / which / case
                folder.mkdir(parents=True, exist_ok=True)
                r = run([str(binary), *args, "--output", output], cwd=folder)
                out[which] = (r, folder)
            (rb, fb), (rn, fn) = out["base"], out["new"]
            problems = []
            if rb.returncode != rn.returncode:
                problems.append(f"exit code {rb.returncode} vs {rn.returncode}")
            # Later builds name the checkpoint a stopped run leaves (and write it).
            clause = r"; (`--resume \S+` goes on from there|the state there is in \S+)"
            rb.stderr, rn.stderr = (re.sub(clause, "", r.stderr) for r in (rb, rn))
            if rb.stderr != rn.stderr:
                problems.append(f"stderr differs:\n--- base\n{rb.stderr}\n--- new\n{rn.stderr}")
            if summary_text(rb.stdout) != summary_text(rn.stdout):
                problems.append(f"summary differs:\n--- base\n{rb.stdout}\n--- new\n{rn.stdout}")
            written_b = sorted(p.name for p in fb.iterdir() if not p.name.endswith(".checkpoint"))
            written_n = sorted(p.name for p in fn.iterdir() if not p.name.endswith(".checkpoint"))
            if written_b != written_n:
                problems.append(f"files written differ: {written_b} vs {written_n}")
            worst, rows, added = 0.0, 0, set()
            for name in sorted(set(written_b) & set(written_n), key=lambda n: n.endswith(".json")):
                base_file, new_file = fb / name, fn / name
                if name.endswith(".json"):
                    jb, jn = json.loads(base_file.read_text()), json.loads(new_file.read_text())
                    # A run's document lists its columns: those the new build adds are not compared.
                    if isinstance(jb, dict) and isinstance(jn, dict) and isinstance(jb.get("columns"), list):
                        added.update(c for c in jn.get("columns", []) if c not in jb["columns"])
                        jn["columns"] = [c for c in jn["columns"] if c not in added]
                    p, w = compare_json(jb, jn, a_rel, added=added)
                else:
                    p, w = compare_csv(base_file, new_file, a_rel, added)
                    rows = max(rows, len(base_file.read_text().splitlines()) - 1)
                problems += p
                worst = max(worst, w)
            # The summary's lines of an added column (`  NAME  min ...`, `  NAME  space ...`) are new.
            if added:
                problems = [
                    p
                    for p in problems
                    if not p.startswith("summary differs")
                    or summary_text(strip_columns(rb.stdout, added)) != summary_text(strip_columns(rn.stdout, added))
                ]
            status = "same" if not problems else "DIFFERENT"
            print(f"{case:<32} exit {rb.returncode}  {rows:>5} rows  largest relative difference {worst:.1e}  {status}")
            for pr in problems:
                print(f"    {pr}")
            if added:
                print(f"    columns added: {', '.join(sorted(added))}")
            failed += bool(problems)
    print(f"{failed} case(s) differ" if failed else "every case agrees")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
