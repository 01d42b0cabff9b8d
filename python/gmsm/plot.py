"""Plots of gmsm results (matplotlib): time series, deformed shapes, animations.

Every function takes an optional ``path``: when given, the figure is saved there and closed.
"""

from __future__ import annotations

from typing import Iterable, Optional, Sequence, Union


def _plt():
    try:
        import matplotlib

        if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg") and not _has_display():
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError('gmsm.plot needs matplotlib: pip install "gmsm[plot]"') from e
    return plt


def _has_display() -> bool:
    import os

    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _finish(fig, path: Optional[str]):
    if path is not None:
        fig.savefig(path, dpi=120, bbox_inches="tight")
        _plt().close(fig)
    return fig


def time_series(res, columns: Optional[Sequence[str]] = None, path: Optional[str] = None):
    """Probe columns against time, one panel per column (all probe columns by default)."""
    plt = _plt()
    cols = list(columns) if columns is not None else [c for c in res.columns if c != "t" and not c.startswith("energy.")]
    if not cols:
        raise ValueError("no columns to plot")
    fig, axes = plt.subplots(len(cols), 1, sharex=True, figsize=(7, 1.8 * len(cols) + 0.6), squeeze=False)
    for ax, c in zip(axes[:, 0], cols):
        ax.plot(res.t, res[c])
        ax.set_ylabel(c)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    return _finish(fig, path)


def energies(res, path: Optional[str] = None):
    """Kinetic, strain, potential, input work and total energy against time."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, v in res.energy.items():
        ax.plot(res.t, v, label=k, linewidth=2.0 if k == "total" else 1.0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy [J]")
    ax.legend()
    ax.grid(True, alpha=0.3)
    return _finish(fig, path)


def _frames(source) -> list:
    snaps = getattr(source, "snapshots", None)
    if not snaps:
        raise ValueError("no snapshots: run with sim.run(..., snapshot_every=K)")
    return list(snaps)


def snapshots(res, every: int = 1, path: Optional[str] = None):
    """Deformed shapes recorded by ``sim.run(snapshot_every=K)``, overlaid (later = darker)."""
    plt = _plt()
    frames = _frames(res)[:: max(1, every)]
    fig, ax = plt.subplots(figsize=(6, 6))
    for i, (t, links) in enumerate(frames):
        shade = min(1.0, 0.2 + 0.8 * (i + 1) / len(frames))
        for x, y in links.values():
            ax.plot(x, y, color=(0.1, 0.3, 0.8, shade), linewidth=1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{len(frames)} shapes, t = {frames[0][0]:.3g} to {frames[-1][0]:.3g} s")
    return _finish(fig, path)


def static_shape(res, color_by: Optional[str] = "stress", scale: float = 1.0, path: Optional[str] = None):
    """A static equilibrium (:func:`gmsm.solve_static`): every link deformed, over its unstressed
    shape (dashed grey), coloured by ``color_by`` (``"stress"``, ``"moment"``, ``"axial"``,
    ``"shear"``, or None for one colour; a link without that quantity is drawn plain).
    ``scale`` magnifies the displacements (1: as computed), for small deflections."""
    plt = _plt()
    import numpy as np
    from matplotlib.collections import LineCollection

    fig, ax = plt.subplots(figsize=(7, 5))
    shapes = {name: res.shape(name) for name in res.links}
    values = [s[color_by] for s in shapes.values() if color_by and color_by in s]
    norm = None
    if values:
        lo = min(float(np.min(v)) for v in values)
        hi = max(float(np.max(v)) for v in values)
        norm = plt.Normalize(lo, hi if hi > lo else lo + 1.0)
    for name, s in shapes.items():
        x0, y0 = s["x0"], s["y0"]
        x, y = x0 + scale * (s["x"] - x0), y0 + scale * (s["y"] - y0)
        ax.plot(x0, y0, "--", color="0.6", linewidth=1.0)
        if norm is not None and color_by in s:
            points = np.column_stack([x, y]).reshape(-1, 1, 2)
            segments = np.concatenate([points[:-1], points[1:]], axis=1)
            lines = LineCollection(segments, cmap="viridis", norm=norm, linewidth=2.5)
            lines.set_array(0.5 * (s[color_by][:-1] + s[color_by][1:]))
            ax.add_collection(lines)
        else:
            ax.plot(x, y, color="C0", linewidth=2.0)
        ax.annotate(name, (x[len(x) // 2], y[len(y) // 2]), fontsize=8, color="0.3")
    if norm is not None:
        unit = {"stress": "Pa", "moment": "N m", "axial": "N", "shear": "N"}.get(color_by, "")
        fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap="viridis"), ax=ax, label=f"{color_by} [{unit}]")
    ax.autoscale()
    _obstacles(ax, res)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    shown = "" if scale == 1.0 else f", displacements x{scale:g}"
    ax.set_title(f"dashed: unstressed{shown}")
    return _finish(fig, path)


def _obstacles(ax, res):
    """Draws a static result's obstacles (grey: a hatched line across the view, a circle) and,
    at each end touching one, the obstacle's force on it (an arrow, the largest a tenth of the
    view), widening the view to show them."""
    import numpy as np
    from matplotlib.patches import Circle

    obstacles = getattr(res, "obstacles", [])
    if not obstacles:
        return
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    span = max(x1 - x0, y1 - y0, 1e-12)
    centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    by_name = {o["name"]: o for o in obstacles}

    def normal_at(o, point):
        if o["kind"] == "circle":
            return (point - np.asarray(o["center"])) / o["radius"]
        return np.asarray(o["normal"])

    contacts = [c for c in getattr(res, "contacts", {}).values() if c["touching"]]
    largest = max((abs(c["force"]) for c in contacts), default=0.0)
    arrows = []
    for c in contacts:
        o, point = by_name[c["obstacle"]], np.asarray(c["point"])
        length = 0.1 * span * abs(c["force"]) / largest if largest > 0 else 0.0
        arrows.append((point, point - length * normal_at(o, point), c["force"]))
    # What the view must hold: the circles, a band beyond each line, the arrows' tails.
    shown = [tail for _, tail, _ in arrows]
    for o in obstacles:
        if o["kind"] == "circle":
            (cx, cy), r = o["center"], o["radius"]
            shown += [np.array([cx - r, cy - r]), np.array([cx + r, cy + r])]
        else:
            p, n = np.asarray(o["point"]), np.asarray(o["normal"])
            foot = centre - np.dot(centre - p, n) * n
            shown.append(foot - 0.06 * span * n)
    for q in shown:
        x0, x1, y0, y1 = min(x0, q[0]), max(x1, q[0]), min(y0, q[1]), max(y1, q[1])
    span = max(x1 - x0, y1 - y0, 1e-12)
    for o in obstacles:
        if o["kind"] == "circle":
            ax.add_patch(Circle(o["center"], o["radius"], facecolor="0.85", edgecolor="0.4"))
            continue
        p, n = np.asarray(o["point"]), np.asarray(o["normal"])
        t = np.array([-n[1], n[0]])
        foot = centre - np.dot(centre - p, n) * n
        ends = np.array([foot - 2 * span * t, foot + 2 * span * t])
        ax.plot(ends[:, 0], ends[:, 1], color="0.4", linewidth=1.5)
        for s in np.linspace(-2 * span, 2 * span, 80):
            a = foot + s * t
            b = a - 0.03 * span * (n + t)
            ax.plot([a[0], b[0]], [a[1], b[1]], color="0.6", linewidth=0.8)
    for point, tail, force in arrows:
        ax.annotate("", xy=point, xytext=tail, arrowprops=dict(arrowstyle="->", color="C3"))
        ax.annotate(f"{force:.3g} N", tail, fontsize=8, color="C3")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)


def animate(res_or_sim, path: str, fps: int = 25, t_end: Optional[float] = None, every: int = 1):
    """Animation of the deformed mechanism saved to ``path`` (``.gif`` via Pillow, ``.mp4`` via ffmpeg).

    Accepts a :class:`gmsm.Result` recorded with ``snapshot_every`` or a :class:`gmsm.Simulation`,
    which is then run to ``t_end`` recording every ``every``-th step.
    """
    plt = _plt()
    from matplotlib import animation

    if hasattr(res_or_sim, "run") and not hasattr(res_or_sim, "snapshots"):
        res_or_sim = res_or_sim.run(t_end, progress=False, snapshot_every=max(1, every))
    frames = _frames(res_or_sim)
    xs = [v for _, links in frames for x, _ in links.values() for v in x]
    ys = [v for _, links in frames for _, y in links.values() for v in y]
    pad = 0.05 * max(max(xs) - min(xs), max(ys) - min(ys), 1e-9)
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_aspect("equal")
    names = list(frames[0][1].keys())
    lines = {n: ax.plot([], [], linewidth=2)[0] for n in names}
    title = ax.set_title("")

    def draw(k):
        t, links = frames[k]
        for n, (x, y) in links.items():
            lines[n].set_data(x, y)
        title.set_text(f"t = {t:.3f} s")
        return list(lines.values()) + [title]

    anim = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    writer: Union[animation.PillowWriter, animation.FFMpegWriter]
    writer = animation.FFMpegWriter(fps=fps) if path.endswith(".mp4") else animation.PillowWriter(fps=fps)
    anim.save(path, writer=writer)
    plt.close(fig)
    return path


def work_precision(report, path: Optional[str] = None):
    """Log error against log wall time, one curve per swept knob (from :func:`gmsm.precision`)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for knob in ("dt", "step", "subintervals"):
        pts = [p for p in report.points if p.knob == knob and p.failure is None and p.max_error > 0]
        if not pts:
            continue
        ax.loglog([p.wall_time for p in pts], [p.max_error for p in pts], "o-", label=knob)
        for p in pts:
            ax.annotate(f"{p.value:g}", (p.wall_time, p.max_error), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.axhline(report.reference_error, color="grey", linestyle=":", label="reference error")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel(f"max error of {report.column}")
    ax.set_title("work-precision")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    return _finish(fig, path)


__all__: Iterable[str] = ["time_series", "energies", "snapshots", "animate", "static_shape", "path", "work_precision"]


def path(res, x: str, y: str = "lambda", path: Optional[str] = None):
    """An equilibrium path (:func:`gmsm.path`): ``y`` (default the load factor) against ``x``
    (an output such as ``"tip.dy"``), stable parts solid, unstable parts dashed, parts whose
    stability was not counted dotted, limit points as circles and bifurcations as diamonds."""
    plt = _plt()
    for name in (x, y):
        if name not in res:
            raise KeyError(f"{name!r} is not a column of the path; columns: {', '.join(res.columns)}")
    xs, ys = list(res[x]), list(res[y])
    # Stable (0) solid, unstable (> 0) dashed, not counted (None) dotted grey.
    state = ["unknown" if u is None else ("unstable" if u > 0 else "stable") for u in res.unstable]
    styles = {
        "stable": ("-", "C0", "stable"),
        "unstable": ("--", "C3", "unstable"),
        "unknown": (":", "grey", "stability not counted"),
    }
    fig, ax = plt.subplots(figsize=(7, 5))
    start = 0
    for k in range(1, len(xs) + 1):
        if k == len(xs) or state[k] != state[start]:
            stop = min(k + 1, len(xs))
            style, color, label = styles[state[start]]
            ax.plot(xs[start:stop], ys[start:stop], style, color=color, label=label)
            start = k
    for kind, marker in (("limit", "o"), ("bifurcation", "D"), ("contact", "s")):
        pts = [(a, b) for a, b, kd in zip(xs, ys, res.kinds) if kd == kind]
        if pts:
            ax.plot(*zip(*pts), marker, color="k", fillstyle="none", label=kind)
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys())
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(f"{res.scene}: equilibrium path")
    ax.grid(True, alpha=0.3)
    return _finish(fig, path)
