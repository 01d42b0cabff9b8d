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
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    shown = "" if scale == 1.0 else f", displacements x{scale:g}"
    ax.set_title(f"dashed: unstressed{shown}")
    return _finish(fig, path)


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
    for kind, marker in (("limit", "o"), ("bifurcation", "D")):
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
