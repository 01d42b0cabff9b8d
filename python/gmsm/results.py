"""Typed results of the analyses besides time stepping: :func:`gmsm.modes`, :func:`gmsm.path`
and :func:`gmsm.precision` return these, built from the native module's documents (the same
fields, by the same names, as the CLI's JSON output).

Each holds numpy arrays, has a ``to_frame()`` (a pandas DataFrame; pandas is the ``sweep``
extra) and a ``__repr__`` that summarises it in a few lines.
"""

from dataclasses import dataclass
from typing import Any, Dict, Iterator, List, Optional

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError('to_frame() needs pandas: pip install "gmsm[sweep]"') from e
    return pandas


def _readonly(values) -> FloatArray:
    a = np.asarray(values, dtype=np.float64)
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class ModeShape:
    """One link's part of a mode shape at its arc-length samples ``u`` (0 to 1): the
    displacement ``dx``, ``dy`` (m) and rotation ``dpsi`` (rad), scaled so that the largest
    displacement is 1."""

    link: str
    u: FloatArray
    dx: FloatArray
    dy: FloatArray
    dpsi: FloatArray


@dataclass(frozen=True)
class Mode:
    """A natural mode: ``frequency`` in Hz (negative: an unstable direction, its growth rate
    over 2 pi), ``omega2`` (rad^2/s^2), ``kind`` ("elastic", "rigid" or "unstable") and the
    shape by link name."""

    frequency: float
    omega2: float
    kind: str
    shapes: Dict[str, ModeShape]

    def __repr__(self) -> str:
        return f"Mode({self.frequency:.6g} Hz, {self.kind})"


class ModesResult:
    """The lowest natural modes about a static equilibrium (:func:`gmsm.modes`). Indexing and
    iteration go over the modes, lowest first; ``frequencies`` holds them in Hz."""

    def __init__(self, doc: Dict[str, Any]):
        self.scene: str = doc["scene"]
        self.modes: List[Mode] = [
            Mode(
                frequency=m["frequency"],
                omega2=m["omega2"],
                kind=m["kind"],
                shapes={
                    s["link"]: ModeShape(
                        s["link"], _readonly(s["u"]), _readonly(s["dx"]), _readonly(s["dy"]), _readonly(s["dpsi"])
                    )
                    for s in m["shapes"]
                },
            )
            for m in doc["modes"]
        ]
        self.frequencies: FloatArray = _readonly([m.frequency for m in self.modes])
        """Hz, lowest first."""
        self.unstable: int = doc["unstable"]
        """The equilibrium's count of unstable directions (0: stable)."""
        self.complex: int = doc.get("complex", 0)
        """Eigenvalues that came out complex (a spinning structure's Coriolis force)."""
        self.linearised_about: str = doc.get("linearised_about", "")
        self.notes: List[str] = list(doc.get("notes", []))
        self.wall_time: float = doc["wall_time"]

    def __len__(self) -> int:
        return len(self.modes)

    def __getitem__(self, i: int) -> Mode:
        return self.modes[i]

    def __iter__(self) -> Iterator[Mode]:
        return iter(self.modes)

    def to_frame(self):
        """One row per mode: ``frequency`` (Hz), ``omega2``, ``kind``; index ``mode`` from 1."""
        pd = _pandas()
        return pd.DataFrame(
            {
                "frequency": self.frequencies,
                "omega2": [m.omega2 for m in self.modes],
                "kind": [m.kind for m in self.modes],
            },
            index=pd.RangeIndex(1, len(self.modes) + 1, name="mode"),
        )

    def __repr__(self) -> str:
        lines = [f"ModesResult({self.scene!r}, {len(self)} modes, unstable={self.unstable})"]
        lines += [f"  {k + 1:>2}  {m.frequency:>14.8g} Hz  {m.kind}" for k, m in enumerate(self.modes)]
        lines += [f"  note: {n}" for n in self.notes]
        return "\n".join(lines)


class PathResult:
    """An equilibrium path (:func:`gmsm.path`): the load factor ``lam`` and every output along
    it, ``res["tip.dy"]`` by column as for a run's :class:`gmsm.Result`; ``kinds`` says what
    each point is ("start", "regular", "limit", "bifurcation", "contact", "end": a
    "contact" point is where a stop or contact closes or opens) and ``unstable`` its count of
    unstable directions."""

    def __init__(self, doc: Dict[str, Any]):
        self.scene: str = doc["scene"]
        self.columns: List[str] = list(doc["columns"])
        data = np.asarray(doc["rows"], dtype=np.float64).reshape(len(doc["rows"]), len(self.columns))
        self._data = _readonly(data.T.copy())
        self.kinds: List[str] = list(doc["kinds"])
        self.unstable: List[Optional[int]] = list(doc["unstable"])
        """Each point's count of unstable directions (None: not counted, past the dense bound)."""
        self.stop: str = doc["stop"]
        """Why the path ended."""
        self.newton_iterations: int = doc["newton_iterations"]
        self.wall_time: float = doc["wall_time"]

    @property
    def lam(self) -> FloatArray:
        """The load factor at each point."""
        return self["lambda"]

    @property
    def events(self) -> List[Dict[str, Any]]:
        """The limit, bifurcation and contact points (where a stop or contact closes or opens):
        ``{"index", "kind", "lambda"}`` each."""
        return [
            {"index": i, "kind": k, "lambda": float(self.lam[i])}
            for i, k in enumerate(self.kinds)
            if k in ("limit", "bifurcation", "contact")
        ]

    def keys(self) -> List[str]:
        return list(self.columns)

    def __contains__(self, name: str) -> bool:
        return name in self.columns

    def __getitem__(self, name: str) -> FloatArray:
        try:
            return self._data[self.columns.index(name)]
        except ValueError:
            raise KeyError(f"no column {name!r}; columns: {self.columns}") from None

    def __len__(self) -> int:
        """The number of points."""
        return len(self.kinds)

    def to_frame(self):
        """One row per point: every column, ``kind`` and ``unstable``."""
        pd = _pandas()
        frame = pd.DataFrame({c: self._data[k] for k, c in enumerate(self.columns)})
        frame["kind"] = self.kinds
        frame["unstable"] = pd.array(self.unstable, dtype="Int64")
        return frame

    def __repr__(self) -> str:
        lam = self.lam
        span = f"lambda {lam.min():.6g} to {lam.max():.6g}" if len(lam) else "no points"
        lines = [f"PathResult({self.scene!r}, {len(self)} points, {span}; stop: {self.stop})"]
        lines += [f"  {e['kind']} at lambda = {e['lambda']:.8g} (point {e['index']})" for e in self.events]
        return "\n".join(lines)


@dataclass(frozen=True)
class PrecisionPoint:
    """One run of a work-precision sweep: the knob swept (``dt``, ``step`` or
    ``subintervals``) at ``value``, its ``wall_time`` (s), the largest and the final error of
    the column against the reference, Newton's mean iterations, and why it failed (None)."""

    knob: str
    value: float
    wall_time: float
    max_error: Optional[float]
    end_error: Optional[float]
    mean_iterations: Optional[float]
    failure: Optional[str]


class PrecisionResult:
    """A work-precision report (:func:`gmsm.precision`): sweeps of dt, d and N against a fine
    reference run, for one column. ``str()`` is the table the CLI prints."""

    def __init__(self, doc: Dict[str, Any]):
        self.column: str = doc["column"]
        self.reference: str = doc["reference"]
        """The reference run's settings."""
        self.reference_error: float = doc["reference_error"]
        """The reference's own error estimate."""
        self.points: List[PrecisionPoint] = [
            PrecisionPoint(**{f: p.get(f) for f in PrecisionPoint.__dataclass_fields__}) for p in doc["points"]
        ]
        self.table: str = doc["table"]

    def __len__(self) -> int:
        return len(self.points)

    def __iter__(self) -> Iterator[PrecisionPoint]:
        return iter(self.points)

    def __getitem__(self, i: int) -> PrecisionPoint:
        return self.points[i]

    def to_frame(self):
        """One row per run: knob, value, wall_time, max_error, end_error, mean_iterations,
        failure."""
        pd = _pandas()
        return pd.DataFrame([p.__dict__ for p in self.points])

    def __str__(self) -> str:
        return self.table

    def __repr__(self) -> str:
        return f"PrecisionResult({self.column!r}, {len(self)} runs)\n{self.table}"
