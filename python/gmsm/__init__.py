"""gmsm: highly elastic planar mechanisms by the generalized multiple shooting method.

The Rust library does the work; this package re-exports its Python bindings:

- :class:`Scene` -- a validated scene (``Scene.from_file``, ``Scene.from_toml`` for text,
  ``Scene.builtin``, ``with_values`` by dotted path, ``with_params``); it pickles as its TOML;
- :class:`Simulation` -- time stepping (``step``, ``run``, ``state``, ``shape``, ``probes``, ``energy``);
- :class:`Result` -- time series as numpy arrays (``res.t``, ``res["probe.quantity"]``, ``res.energy``,
  ``res.to_frame()``, ``res.error_estimate``);
- :func:`solve_static` -- equilibrium of a static scene, a :class:`StaticResult` (outputs by name as
  for a dict, ``shape(link)`` with section forces, ``reactions``, ``to_json``);
- :func:`modes` -- natural frequencies (Hz) and mode shapes about the static equilibrium, and
  that equilibrium's count of unstable directions: a :class:`ModesResult`;
- :func:`path` -- the equilibrium path of a static scene by arclength continuation (through
  limit points, each point's stability; ``gmsm.plot.path`` draws it): a :class:`PathResult`;
- :func:`precision` -- a work-precision report (sweeps of dt, d and N against a fine
  reference): a :class:`PrecisionResult`;
- :func:`sweep` -- a design study: the scene run for a grid or list of ``with_values`` cases on a
  thread pool or any executor (Dask, Ray), one row of metrics per case in a pandas DataFrame
  (needs pandas: ``pip install "gmsm[sweep]"``);
- :class:`SolverError` -- a run or solve that stopped (from ``Simulation(...)``, ``step``,
  ``run``, ``solve_static`` and ``precision`` alike), with ``.t``, ``.iterations``, ``.residual``,
  what happened in ``.kind`` (and, for an instability, the check run's ``.verdict``:
  ``"integrator"``, ``"mechanism"`` or ``"time_step"``) and what was computed before the failure
  in ``.partial``.

Bad scenes raise :class:`SceneError` (a ``ValueError``) with the file, table, key and line named
(``.file``, ``.table``, ``.key``, ``.line``); a scene file that cannot be opened raises the
matching ``OSError`` (``FileNotFoundError``, ``IsADirectoryError``). Plotting lives in
:mod:`gmsm.plot` (needs matplotlib: ``pip install "gmsm[plot]"``).
"""

from typing import Optional

from . import _gmsm
from ._gmsm import (
    Result,
    Scene,
    SceneError,
    Simulation,
    SolverError,
    StaticResult,
    __version__,
    builtin_scenes,
    builtin_toml,
    solve_static,
)
from .results import Mode, ModeShape, ModesResult, PathResult, PrecisionPoint, PrecisionResult
from .sweep import sweep


def modes(scene: Scene, count: int = 6) -> ModesResult:
    """The ``count`` lowest natural modes about the scene's static equilibrium (loads, holds and
    gravity applied). Fewer than asked (a search that stopped) warns with a RuntimeWarning and
    returns those found; a failed equilibrium raises :class:`SolverError`."""
    return ModesResult(_gmsm.modes(scene, count))


def path(scene: Scene, to: Optional[float] = None, max_points: Optional[int] = None) -> PathResult:
    """The equilibrium path of a static scene (its ``[path]`` table, or the load factor from 0
    to ``to``), through limit points, with each point's stability."""
    return PathResult(_gmsm.path(scene, to, max_points))


def precision(scene: Scene, probe: Optional[str] = None, t_end: Optional[float] = None) -> PrecisionResult:
    """A work-precision report of a dynamic scene for one column (default: the first probe
    column): sweeps of dt, d and N against a fine reference run."""
    return PrecisionResult(_gmsm.precision(scene, probe, t_end))


__all__ = [
    "Mode",
    "ModeShape",
    "ModesResult",
    "PathResult",
    "PrecisionPoint",
    "PrecisionResult",
    "Result",
    "Scene",
    "SceneError",
    "Simulation",
    "SolverError",
    "StaticResult",
    "__version__",
    "builtin_scenes",
    "builtin_toml",
    "modes",
    "path",
    "precision",
    "solve_static",
    "sweep",
]
