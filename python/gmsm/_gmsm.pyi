"""Type stubs of the native module (re-exported by ``gmsm``)."""

import os
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

class SolverError(RuntimeError):
    """A run or a solve that stopped: raised by ``Simulation(...)`` (a start-up that fails),
    ``Simulation.step``, ``Simulation.run``, ``solve_static`` and ``precision`` alike."""

    t: Optional[float]
    """When it failed, s (0 for a start-up; None for a static solve)."""
    iterations: Optional[int]
    """Newton iterations of the failed solve, when Newton gave up."""
    residual: Optional[float]
    """Scaled residual where Newton gave up."""
    partial: "Result"
    """What was computed before: every row of a run, the state reached for ``step``, no rows
    for a start-up or a static solve."""
    kind: str
    """"step_failed", "too_few_subintervals", "instability", "energy_growth", "static_failed"."""
    verdict: Optional[str]
    """For an instability, the check run's verdict: "integrator", "mechanism" or "time_step"."""

__version__: str
"""The package's version (the workspace's, Cargo.toml)."""

class SceneError(ValueError):
    """A scene that is not valid (raised by ``Scene.from_file``, ``from_toml``, ``with_values``,
    ``with_params``): the message names the file, table and key."""

    file: Optional[str]
    """The path, ``<string>`` or ``builtin:NAME``."""
    table: Optional[str]
    """The table, as ``links[1] "rod"``, ``analysis`` or ``materials.steel``."""
    key: Optional[str]
    """The key within it (for an override, its dotted path)."""
    line: Optional[int]
    """1-based line of the key, or of its table where the key is not written."""

class Scene:
    """A validated scene: a mechanism and its analysis settings."""

    @staticmethod
    def from_file(path: Union[str, "os.PathLike[str]"]) -> "Scene":
        """A scene file. One that cannot be opened raises the matching OSError
        (FileNotFoundError, IsADirectoryError, PermissionError); one that is not a valid scene
        raises SceneError."""
        ...
    @staticmethod
    def from_toml(text: str) -> "Scene":
        """A scene from TOML text (a file: ``from_file``)."""
        ...
    @staticmethod
    def builtin(name: str) -> "Scene": ...
    def with_params(
        self,
        *,
        t_end: Optional[float] = None,
        dt: Optional[float] = None,
        subintervals: Optional[Union[int, str]] = None,
        step: Optional[float] = None,
    ) -> "Scene": ...
    def with_input(
        self, name: str, t: Sequence[float], value: Sequence[float], *, smooth: bool = True
    ) -> "Scene":
        """A copy with input `name` given as samples: a natural cubic spline through them
        (`smooth=True`: continuous speed and acceleration, continued along its end tangents),
        or piecewise linear and held constant outside (`smooth=False`)."""
        ...
    def with_values(self, values: Dict[str, Any]) -> "Scene":
        """A copy with scene values replaced by dotted path (``{"links.rod.length": 0.45,
        "materials.aluminium.E": 3e6, "joints.J3.mass": 0.1, "analysis.dt": 0.0025}``; array
        tables by their entries' ``name``), validated like a file: a path that names nothing or
        a value of the wrong type is a ValueError saying where. It composes with ``with_params``
        and ``with_input`` in any order: they are written into the TOML too."""
        ...
    @property
    def toml(self) -> Optional[str]:
        """The scene's TOML, with every ``with_values``, ``with_params`` and ``with_input``
        applied (a sampled input as a ``spline`` or ``table`` input). A Scene pickles as it, and
        ``gmsm.sweep`` runs it."""
        ...
    @property
    def inputs(self) -> List[str]:
        """The names of the scene's inputs, for `with_input`."""
        ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def dynamic(self) -> bool: ...
    @property
    def t_end(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def subintervals(self) -> Union[int, str]:
        """N, or "auto" (a run's N is in its ``stats["subintervals"]``)."""
        ...
    @property
    def step(self) -> float: ...
    @property
    def links(self) -> List[str]: ...
    @property
    def warnings(self) -> List[str]:
        """Values that look like unit mistakes, each naming the table and field."""
        ...
    @property
    def probe_columns(self) -> List[str]: ...

class StaticResult:
    """A static equilibrium. Reads like a dict of its labelled outputs: probe columns,
    ``JOINT.Fx`` / ``.Fy`` / ``.M`` reactions of ground joints and sliders, ``energy.strain``."""

    def keys(self) -> List[str]: ...
    def items(self) -> List[Tuple[str, float]]: ...
    def summary(self) -> Dict[str, float]:
        """The outputs and ``newton.iterations``: a design study's row, as ``gmsm sweep``'s."""
        ...
    def __iter__(self) -> Iterator[str]: ...
    def __getitem__(self, key: str, /) -> float: ...
    def __contains__(self, key: str, /) -> bool: ...
    def __len__(self) -> int: ...
    def shape(self, link: str) -> Dict[str, FloatArray]: ...
    @property
    def links(self) -> List[str]: ...
    @property
    def reactions(self) -> Dict[str, Dict[str, float]]: ...
    @property
    def stops(self) -> Dict[str, Dict[str, Union[float, str]]]: ...
    @property
    def contacts(self) -> Dict[str, Dict[str, Any]]: ...
    @property
    def obstacles(self) -> List[Dict[str, Any]]: ...
    @property
    def strain_energy(self) -> float: ...
    @property
    def newton_iterations(self) -> int: ...
    @property
    def load_steps(self) -> int: ...
    @property
    def unstable(self) -> Optional[int]: ...
    @property
    def wall_time(self) -> float: ...
    def to_json(self) -> str: ...

class Result:
    """Time series of a run. Reads like a pandas DataFrame: ``len()`` is the number of rows
    (instants); iteration, ``keys()``, ``in`` and ``[]`` go by column name. A column is a
    read-only view of one array made on first access, not a copy per access."""

    @property
    def t(self) -> FloatArray: ...
    @property
    def columns(self) -> List[str]: ...
    def keys(self) -> List[str]: ...
    def __iter__(self) -> Iterator[str]: ...
    def __getitem__(self, key: str, /) -> FloatArray: ...
    def __contains__(self, key: str, /) -> bool: ...
    def __len__(self) -> int: ...
    @property
    def energy(self) -> Dict[str, FloatArray]:
        """kinetic, strain, potential, input_work, total; in a damped scene also damping (the
        energy dissipated since t = 0: total + damping is the balance)."""
        ...
    def summary(self) -> Dict[str, float]:
        """The run in a few numbers, a design study's row: per probe column ``COLUMN.min``,
        ``.max``, ``.final``, ``.rms``; ``energy.drift``; ``newton.mean_iterations``,
        ``newton.max_iterations``, ``steps``; with an error estimate ``COLUMN.error``."""
        ...
    @property
    def stats(self) -> Dict[str, Any]:
        """Work and accuracy of the run: ``steps``, ``newton_iterations``, ``mean_iterations``,
        ``max_iterations``, ``jacobian_evaluations``, ``rhs_evaluations``, ``wall_time``,
        ``subintervals`` (in force at the end), ``subintervals_raised_from`` (the scene's N when
        it was too few), ``stiffness_exponent`` (lambda of a time step's u-ODE) and ``rk4_step``
        (h in u; keep lambda h <= 0.3 on soft links), ``recoveries`` (failed steps redone) and
        ``refinements`` (of those, with more subintervals), ``shifted_steps`` (steps marched in
        the deviation from the predicted shape, ``analysis.march = "shifted"``, the default); with an error estimate also
        ``error_estimate``, the object a run's JSON output carries by that name: ``columns``
        (per column ``space_max``, ``space_end``, ``time_max``, ``time_end``, and for
        extrapolated values their own ``extrapolated_max``, ``extrapolated_end``), ``notes``,
        ``time_order``, ``space_from``, ``space_until`` / ``time_until`` (set when a companion
        run failed part-way: the estimate covers t up to there), ``extrapolated`` (the values
        Richardson-extrapolated with the companions, ``analysis.extrapolate``),
        ``extrapolation`` (out of which errors: ``"time_and_space"``, ``"space"``, or
        ``"off"``), ``wall_time`` (the run with its estimate, until the companions are done)
        and ``companions_wall_time`` (their own stepping time)."""
        ...
    @property
    def error_estimate(self) -> Optional[Dict[str, Any]]:
        """The error estimate by the names of a run's JSON output (``columns`` with per column
        ``space_max``, ``space_end``, ``time_max``, ``time_end``; ``time_order``,
        ``space_from``, ...: the same object as ``stats["error_estimate"]``); None without one."""
        ...
    @property
    def snapshots(self) -> List[Tuple[float, Dict[str, Tuple[FloatArray, FloatArray]]]]: ...
    def to_csv(self, path: str) -> None: ...
    def to_frame(self) -> Any:
        """A pandas DataFrame: index ``t``, a column per probe, energy and reaction column
        (needs pandas: ``pip install "gmsm[sweep]"``)."""
        ...

class Simulation:
    """Time stepping of a dynamic scene."""

    def __init__(self, scene: Scene) -> None: ...
    @property
    def t(self) -> float: ...
    def step(self) -> float: ...
    def state(self, link: str) -> Dict[str, FloatArray]: ...
    def shape(self, link: str, n: int = 50) -> Dict[str, FloatArray]: ...
    def probes(self) -> Dict[str, float]: ...
    def energy(self) -> Dict[str, float]: ...
    def run(
        self,
        t_end: Optional[float] = None,
        progress: bool = True,
        snapshot_every: Optional[int] = None,
        snapshot_points: int = 40,
        estimate_error: bool = True,
    ) -> Result: ...
    def checkpoint(self) -> bytes: ...
    @staticmethod
    def resume(scene: Scene, checkpoint: bytes) -> "Simulation": ...

def builtin_scenes() -> List[str]: ...
def builtin_toml(name: str) -> str: ...
def solve_static(scene: Scene) -> StaticResult: ...
# The documents gmsm.modes, gmsm.path and gmsm.precision wrap in their typed results
# (gmsm/results.py): the CLI's JSON output as dicts.
def modes(scene: Scene, count: int = 6) -> Dict[str, Any]: ...
def path(scene: Scene, to: Optional[float] = None, max_points: Optional[int] = None) -> Dict[str, Any]: ...
def precision(scene: Scene, probe: Optional[str] = None, t_end: Optional[float] = None) -> Dict[str, Any]: ...
