#!/usr/bin/env python3
"""Regenerates docs/work-precision.md with its CSV tables and PNG plots.

    python scripts/work_precision.py        (with the gmsm wheel and matplotlib installed,
                                            e.g. after ./scripts/test-all.sh: .venv/bin/python)

Reports: spin-up Case 1 (tip deflection in the hub frame, 0-8 s: at dt/4 undamped Newmark on the
spinning beam later grows an instability, so the reference stops there) and the aluminium slider
crank (slider position, 0-3 s).
"""

import pathlib
import platform

import gmsm
import gmsm.plot

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "work-precision"

CASES = [
    ("spin_up", "tip.y_local", 8.0),
    ("slider_crank", "slider.x", None),
]


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    parts = [
        "# Work-precision reports",
        "",
        "What accuracy each setting buys and what it costs, on one core of a 2-core machine",
        f"({platform.machine()}, Python {platform.python_version()}). Regenerate with",
        "`python scripts/work_precision.py`; the same sweep from the command line is",
        "`gmsm precision SCENE --probe COLUMN`.",
        "",
        "Each knob is swept with the others at the scene's values (dt = 0.005 s, d = 0.005, N = 20);",
        "errors are the largest over the run against a reference with dt/4 and d/2, whose own error",
        "(estimated against dt/2 by Richardson) is given. Errors shared by a whole sweep are the",
        "other knobs' (time stepping dominates here: the RK4 step and N barely matter).",
        "",
    ]
    for name, column, t_end in CASES:
        report = gmsm.precision(gmsm.Scene.builtin(name), probe=column, t_end=t_end)
        csv_lines = ["knob,value,wall_time,max_error,end_error,mean_iterations,failure"]
        rows = ["| knob | value | wall [s] | max error | end error | Newton its/step |", "|---|---|---|---|---|---|"]
        for p in report:
            csv_lines.append(
                f"{p.knob},{p.value},{p.wall_time},{p.max_error},{p.end_error},{p.mean_iterations},{p.failure or ''}"
            )
            if p.failure:
                rows.append(f"| {p.knob} | {p.value:g} | failed: {p.failure} | | | |")
            else:
                rows.append(
                    f"| {p.knob} | {p.value:g} | {p.wall_time:.3f} | {p.max_error:.2e} | {p.end_error:.2e} | {p.mean_iterations:.2f} |"
                )
        (OUT / f"{name}.csv").write_text("\n".join(csv_lines) + "\n")
        gmsm.plot.work_precision(report, path=str(OUT / f"{name}.png"))
        span = f"0-{t_end:g} s" if t_end else "the whole run"
        parts += [
            f"## {name}: `{column}` over {span}",
            "",
            f"Reference: {report.reference}; its own error about {report.reference_error:.1e}.",
            "",
            *rows,
            "",
            f"![work-precision of {name}](work-precision/{name}.png)",
            "",
        ]
    (ROOT / "docs" / "work-precision.md").write_text("\n".join(parts))
    print("wrote", ROOT / "docs" / "work-precision.md")


if __name__ == "__main__":
    main()
