"""gmsm: highly elastic planar mechanisms by the generalized multiple shooting method.

The Rust library does the work; this package re-exports its Python bindings:

- :class:`Scene` -- a validated scene (``Scene.from_toml``, ``Scene.builtin``, ``with_values`` by
  dotted path, ``with_params``); it pickles as its TOML;
- :class:`Simulation` -- time stepping (``step``, ``run``, ``state``, ``shape``, ``probes``, ``energy``);
- :class:`Result` -- time series as numpy arrays (``res.t``, ``res["probe.quantity"]``, ``res.energy``);
- :func:`solve_static` -- equilibrium of a static scene, a :class:`StaticResult` (outputs by name as
  for a dict, ``shape(link)`` with section forces, ``reactions``, ``to_json``);
- :func:`modes` -- natural frequencies (Hz) and mode shapes about the static equilibrium, and
  that equilibrium's count of unstable directions;
- :func:`path` -- the equilibrium path of a static scene by arclength continuation (through
  limit points, each point's stability; ``gmsm.plot.path`` draws it);
- :func:`precision` -- a work-precision report (sweeps of dt, d and N against a fine reference);
- :func:`sweep` -- a design study: the scene run for a grid or list of ``with_values`` cases on a
  thread pool or any executor (Dask, Ray), one row of metrics per case in a pandas DataFrame
  (needs pandas: ``pip install "gmsm[sweep]"``);
- :class:`SolverError` -- a run or solve that stopped (from ``Simulation(...)``, ``step``,
  ``run``, ``solve_static`` and ``precision`` alike), with ``.t``, ``.iterations``, ``.residual``,
  what happened in ``.kind`` (and, for an instability, the check run's ``.verdict``:
  ``"integrator"``, ``"mechanism"`` or ``"time_step"``) and what was computed before the failure
  in ``.partial``.

Bad scenes raise ``ValueError`` with the file, table and field named. Plotting lives in
:mod:`gmsm.plot` (needs matplotlib: ``pip install "gmsm[plot]"``).
"""

from ._gmsm import (
    Result,
    Scene,
    Simulation,
    SolverError,
    StaticResult,
    builtin_scenes,
    builtin_toml,
    modes,
    path,
    precision,
    solve_static,
)
from .sweep import sweep

__all__ = [
    "Result",
    "Scene",
    "Simulation",
    "SolverError",
    "StaticResult",
    "builtin_scenes",
    "builtin_toml",
    "modes",
    "path",
    "precision",
    "solve_static",
    "sweep",
]
