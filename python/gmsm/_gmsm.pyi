"""Type stubs of the native module (re-exported by ``gmsm``)."""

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

class Scene:
    """A validated scene: a mechanism and its analysis settings."""

    @staticmethod
    def from_toml(path_or_text: str) -> "Scene": ...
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

class Result:
    """Time series of a run. Reads like a pandas DataFrame: ``len()`` is the number of rows
    (instants); iteration, ``keys()``, ``in`` and ``[]`` go by column name."""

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
    @property
    def stats(self) -> Dict[str, Any]:
        """Work and accuracy of the run: ``steps``, ``newton_iterations``, ``mean_iterations``,
        ``max_iterations``, ``jacobian_evaluations``, ``rhs_evaluations``, ``wall_time``,
        ``subintervals`` (in force at the end), ``subintervals_raised_from`` (the scene's N when
        it was too few), ``stiffness_exponent`` (lambda of a time step's u-ODE) and ``rk4_step``
        (h in u; keep lambda h <= 0.3 on soft links), ``recoveries`` (failed steps redone) and
        ``refinements`` (of those, with more subintervals); with an error estimate also
        ``error_estimate`` (per column ``space_max``, ``space_end``, ``time_max``, ``time_end``),
        ``error_notes``, ``time_order``, and ``space_estimate_until`` / ``time_estimate_until``
        (set when a companion run failed part-way: the estimate covers t up to there)."""
        ...
    @property
    def snapshots(self) -> List[Tuple[float, Dict[str, Tuple[FloatArray, FloatArray]]]]: ...
    def to_csv(self, path: str) -> None: ...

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

def builtin_scenes() -> List[str]: ...
def builtin_toml(name: str) -> str: ...
def solve_static(scene: Scene) -> Dict[str, float]: ...
def precision(scene: Scene, probe: Optional[str] = None, t_end: Optional[float] = None) -> Dict[str, object]: ...
