"""Force-deflection curves and natural frequencies from Python: the figures of
docs/paths-and-modes.md.

    pip install "./python[plot]"
    python examples/python/paths_and_modes.py docs/figures

1. A cantilever's tip-load path from 0 to P L^2/EI = 10 (gmsm.path), against Bisshopp-Drucker's
   end value.
2. A pinned column on a roller under an axial force P: its first frequency squared against P
   (gmsm.modes), a straight line to zero at the buckling load pi^2 EI/L^2, and the count of
   unstable directions of the straight column beyond it.
3. The shipped bistable beam's force-deflection curve (its own [path]): through snap-through
   at the load maximum, the minimum, and the second stable state where the force is zero again,
   stable and unstable parts (the count of unstable directions) drawn differently.
4. A perfect pinned column on a roller: its path through the bifurcation at the buckling load
   onto the buckled branch ([path] switch_branch), against the elliptic-integral elastica.
"""

import math
import sys

import gmsm
from gmsm import plot

E, RHO, B, T, L = 200e9, 7850.0, 0.02, 0.002, 0.5
EI = E * B * T**3 / 12

BEAM = """
[scene]
name = "{name}"
[analysis]
kind = "static"
subintervals = 4
step = 0.0025
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = {{ b = 0.02, t = 0.002 }}
[[links]]
name = "beam"
length = 0.5
material = "steel"
section = "strip"
start = [0.0, 0.0]
[[joints]]
name = "left"
kind = "ground"
ends = ["beam.start"]
rotation = "{root}"
[[joints]]
name = "right"
ends = ["beam.end"]
{end}
[[probes]]
name = "tip"
at = "beam.end"
quantities = ["dx", "dy"]
"""


def cantilever_path(out):
    p = 10 * EI / L**2
    scene = gmsm.Scene.from_toml(
        BEAM.format(name="cantilever_path", root="clamped", end=f'kind = "free"\nforce = [0.0, {-p}]')
        + "[path]\nto = 1.0\nmax_step = 0.5\n"
    )
    res = gmsm.path(scene)
    dy = res["tip.dy"][-1]
    print(f"cantilever: {len(res)} points, tip dy / L at P L^2/EI = 10: {-dy / L:.6f} (Bisshopp-Drucker 0.8106)")
    plot.path(res, x="tip.dy", path=f"{out}/cantilever_path.png")


def column_frequencies(out):
    p_cr = math.pi**2 * EI / L**2
    ratios = [0.0, 0.2, 0.4, 0.6, 0.8, 0.95, 1.05, 1.2]
    first, unstable = [], []
    for r in ratios:
        end = f'kind = "slider"\naxis = [1.0, 0.0]\nforce = {-r * p_cr}'
        res = gmsm.modes(gmsm.Scene.from_toml(BEAM.format(name="column", root="free", end=end)), 1)
        first.append(res[0].omega2)
        unstable.append(res.unstable)
    for r, w, u in zip(ratios, first, unstable):
        print(f"column: P/Pcr = {r:4.2f}  omega1^2 = {w:+.6e} 1/s^2  unstable directions {u}")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(ratios, [w / first[0] for w in first], "o-", label="gmsm modes")
    ax.plot([0, 1.2], [1, -0.2], "k--", lw=0.8, label="1 - P/Pcr")
    ax.axhline(0, color="grey", lw=0.5)
    ax.set_xlabel("P / Pcr")
    ax.set_ylabel("omega1^2 / omega1^2(0)")
    ax.set_title("pinned column: first frequency squared under axial load")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.savefig(f"{out}/column_frequency.png", dpi=110)


def bistable_curve(out):
    res = gmsm.path(gmsm.Scene.builtin("bistable_beam"))
    f, dy = res.lam, res["apex.dy"]
    limits = [(f[e["index"]], dy[e["index"]]) for e in res.events if e["kind"] == "limit"]
    for force, d in limits:
        print(f"bistable beam: limit point F = {force:+.4f} N at apex dy = {d * 1e3:+.4f} mm")
    second = next(
        dy[k] + (dy[k + 1] - dy[k]) * f[k] / (f[k] - f[k + 1])
        for k in range(len(res) - 1)
        if dy[k] < limits[-1][1] and f[k] <= 0 < f[k + 1]
    )
    print(f"bistable beam: {len(res)} points, second stable state at apex dy = {second * 1e3:.4f} mm")
    plot.path(res, x="apex.dy", path=f"{out}/bistable_path.png")


def elliptic_k(k):
    """The complete elliptic integral of the first kind K(k), by the arithmetic-geometric mean."""
    a, b = 1.0, math.sqrt(1.0 - k * k)
    while abs(a - b) > 1e-15 * a:
        a, b = 0.5 * (a + b), math.sqrt(a * b)
    return math.pi / (2.0 * a)


def column_post_buckling(out):
    p_cr = math.pi**2 * EI / L**2
    end = f'kind = "slider"\naxis = [1.0, 0.0]\nforce = {-p_cr}'
    text = BEAM.format(name="pinned_column", root="free", end=end) + (
        '[[probes]]\nname = "mid"\nat = { link = "beam", u = 0.5 }\nquantities = ["dy"]\n'
        "[path]\nto = 2.5\nmax_step = 0.5\nswitch_branch = true\n"
    )
    res = gmsm.path(gmsm.Scene.from_toml(text))
    bif = next(e["lambda"] for e in res.events if e["kind"] == "bifurcation")
    print(f"column: bifurcation at P/Pcr = {bif:.10f}; {len(res)} points to P/Pcr = 2.5")
    fig = plot.path(res, x="mid.dy")
    # The elastica: P/Pcr = (2 K(k) / pi)^2, mid-span deflection w/L = k / K(k) (k = sin(alpha/2)).
    sign = math.copysign(1.0, res["mid.dy"][-1])
    ks = [0.001 * i for i in range(1, 999)]
    ratios = [(2.0 * elliptic_k(k) / math.pi) ** 2 for k in ks]
    keep = [(sign * L * k / elliptic_k(k), r) for k, r in zip(ks, ratios) if r <= 2.5]
    ax = fig.axes[0]
    ax.plot(*zip(*keep), "k:", lw=1.5, label="elastica (elliptic integrals)")
    ax.legend()
    ax.set_ylabel("P / Pcr")
    ax.set_xlabel("mid-span deflection, m")
    fig.savefig(f"{out}/column_post_buckling.png", dpi=120, bbox_inches="tight")


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    cantilever_path(out)
    column_frequencies(out)
    bistable_curve(out)
    column_post_buckling(out)
