"""Design studies: a scene run for many cases of its values (``Scene.with_values`` paths), one
row of summary metrics per case, on a thread pool or any ``concurrent.futures.Executor`` (a
Dask ``distributed`` client's ``get_executor()``, Ray's); pandas comes with ``gmsm[sweep]``.

Each case runs from the scene's TOML text (a Scene pickles as it), so a worker process on
another machine rebuilds the same scene; rows are kept in case order, so the table is the same
whatever the executor and the order the cases finish in (but for ``wall_time``).
"""

from __future__ import annotations

import itertools
import os
import time
import traceback
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence

__all__ = ["sweep", "cases_of", "run_case", "run_cases"]

#: Most cases a sweep runs (as ``gmsm sweep``): a larger grid is refused before it is built.
MAX_CASES = 1_000_000


def cases_of(grid: Optional[Mapping[str, Sequence[Any]]] = None, cases: Optional[Iterable[Mapping[str, Any]]] = None) -> List[Dict[str, Any]]:
    """The cases of a sweep: the cartesian product of ``grid`` (path -> values, the last path
    varying fastest) or the given ``cases``, one dict of ``with_values`` overrides each."""
    if (grid is None) == (cases is None):
        raise ValueError("give either grid={path: values} or cases=[{path: value}, ...]")
    if cases is not None:
        out = [dict(c) for c in cases]
    else:
        keys = list(grid)
        for k in keys:
            if isinstance(grid[k], (str, bytes)) or not hasattr(grid[k], "__iter__"):
                raise ValueError(f"grid[{k!r}] must be a list of values, got {grid[k]!r}")
        values = [list(grid[k]) for k in keys]
        count = 1
        for v in values:
            count *= len(v)
        if count > MAX_CASES:
            sizes = " x ".join(str(len(v)) for v in values)
            raise ValueError(f"{sizes} values make more than {MAX_CASES} cases, the most a sweep runs: sweep fewer values, or split the study")
        out = [dict(zip(keys, combo)) for combo in itertools.product(*values)]
    if not out:
        raise ValueError("the sweep has no case")
    return out


def run_case(toml: str, case: Mapping[str, Any], metrics: Optional[Mapping[str, Callable]] = None, estimate_error: bool = False, keep_series: bool = False, series_file: Optional[str] = None) -> Dict[str, Any]:
    """One case: the scene from ``toml`` with ``case`` applied, run (dynamic) or solved (static);
    its row as a dict (``status`` "ok" or "failed" with a ``message``; the series under
    ``"series"`` when kept, and written to ``series_file`` as CSV when given). Module-level, so
    that it pickles to worker processes."""
    import gmsm

    row: Dict[str, Any] = {}
    start = time.perf_counter()
    try:
        scene = gmsm.Scene.from_toml(toml).with_values(dict(case))
        if scene.dynamic:
            res = gmsm.Simulation(scene).run(progress=False, estimate_error=estimate_error)
        else:
            res = gmsm.solve_static(scene)
        row.update(res.summary())
        for name, f in (metrics or {}).items():
            row[name] = f(res)
        if keep_series and scene.dynamic:
            row["series"] = {c: res[c].copy() for c in res.columns}
        if series_file is not None and scene.dynamic:
            res.to_csv(series_file)
            row["series_file"] = series_file
        row["status"], row["message"] = "ok", ""
    except Exception as e:  # noqa: BLE001 - a failed case is a row, and the sweep goes on
        row["status"] = "failed"
        row["message"] = f"{type(e).__name__}: {e}".strip() or traceback.format_exc(limit=1)
    row["wall_time"] = time.perf_counter() - start
    return row


def run_cases(toml: str, cases: Sequence[Mapping[str, Any]], metrics=None, estimate_error: bool = False, keep_series: bool = False, series_files: Optional[Sequence[str]] = None) -> List[Dict[str, Any]]:
    """Several cases in one task (:func:`run_case` each, in order): on a cluster a task's own
    cost (scheduling, shipping the scene) is then shared by them."""
    files = list(series_files) if series_files is not None else [None] * len(cases)
    return [run_case(toml, c, metrics, estimate_error, keep_series, f) for c, f in zip(cases, files)]


def sweep(
    scene,
    grid: Optional[Mapping[str, Sequence[Any]]] = None,
    cases: Optional[Iterable[Mapping[str, Any]]] = None,
    metrics: Optional[Mapping[str, Callable]] = None,
    executor=None,
    estimate_error: bool = False,
    keep_series: bool = False,
    chunk: Optional[int] = None,
    series_dir: Optional[str] = None,
):
    """Runs ``scene`` for every case and returns a pandas DataFrame, one row per case in case
    order: the case's values (a column per path), then per probe and reaction column ``.min``, ``.max``,
    ``.final``, ``.rms``, ``energy.drift``, Newton statistics, ``steps`` (a static scene: its
    outputs and Newton iterations), ``COLUMN.error`` with ``estimate_error=True``, the user
    ``metrics`` (name -> function of the result), ``status`` ("ok" / "failed"), ``message`` and
    ``wall_time`` (s). A case that fails is a row with its status, and the sweep goes on.

    ``executor``: None runs on a thread pool as wide as the machine's cores (the runs release
    the GIL); any ``concurrent.futures.Executor`` is used as given: a Dask cluster through
    ``distributed.Client(...).get_executor()``, Ray through ``ray.util.multiprocessing`` or its
    executor. ``keep_series=True`` adds a ``series`` column (dict of numpy arrays per case);
    ``series_dir`` writes each case's series to ``series_dir/case_NNNN.csv`` (a
    ``series_file`` column names it; on a cluster the directory must be one the workers share).
    ``chunk``: cases per task (default 1 on the own thread pool; on a given executor about a
    32nd of the cases, which shares a task's overhead: on a 2-process Dask cluster the speed-up
    over one worker went from 1.77 to 1.95 with 10 cases a task).

    Nothing finished is lost: a task whose future fails (a lost worker) is submitted once more,
    then its cases are ``failed`` rows that say why. Ctrl-C stops within about a second (runs on
    this process stop after their step, pending tasks are cancelled) and raises
    KeyboardInterrupt whose ``.partial`` is the table of the cases finished, indexed by case
    number.
    """
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - the extra says how
        raise ImportError("gmsm.sweep needs pandas: pip install 'gmsm[sweep]'") from e
    toml = scene.toml  # with every with_params and with_input written into it
    all_cases = cases_of(grid, cases)
    scene.with_values(all_cases[0])  # a bad path fails here, before any run
    own = executor is None
    if own:
        from concurrent.futures import ThreadPoolExecutor

        executor = ThreadPoolExecutor(max_workers=os.cpu_count() or 1)
    size = chunk if chunk is not None else (1 if own else max(1, len(all_cases) // 32))
    if size < 1:
        raise ValueError(f"chunk must be at least 1, got {chunk}")
    files = None
    if series_dir is not None:
        os.makedirs(series_dir, exist_ok=True)
        files = [os.path.join(series_dir, f"case_{k:04d}.csv") for k in range(len(all_cases))]
    starts = list(range(0, len(all_cases), size))
    parts = [(all_cases[i : i + size], files[i : i + size] if files else None) for i in starts]
    done: Dict[int, List[Dict[str, Any]]] = {}
    try:
        done = _run_parts(executor, toml, parts, metrics, estimate_error, keep_series)
    except KeyboardInterrupt as e:
        finished = getattr(e, "finished", {})
        numbers = [starts[k] + j for k in sorted(finished) for j in range(len(finished[k]))]
        rows = [row for k in sorted(finished) for row in finished[k]]
        partial = _frame(pd, [all_cases[n] for n in numbers], rows, numbers)
        err = KeyboardInterrupt(f"sweep interrupted: {len(rows)} of {len(all_cases)} cases finished (in .partial)")
        err.partial = partial
        raise err from None
    finally:
        if own:
            executor.shutdown(wait=False, cancel_futures=True)
    rows = [row for k in range(len(parts)) for row in done[k]]
    return _frame(pd, all_cases, rows, range(len(all_cases)))


def _frame(pd, cases, rows, numbers):
    """The table: the cases' values, then their rows' columns with status, message and wall time
    last; indexed by case number."""
    params = pd.DataFrame(list(cases), index=list(numbers))
    results = pd.DataFrame(rows, index=list(numbers))
    tail = [c for c in ("status", "message", "wall_time") if c in results.columns]
    order = [c for c in results.columns if c not in tail] + tail
    return pd.concat([params, results[order]], axis=1)


def _lost(part, error):
    """The rows of a task whose future failed twice (a lost worker, a task that could not be
    shipped): each case ``failed`` with what the executor said."""
    message = f"lost: {type(error).__name__}: {error}".strip()
    return [{"status": "failed", "message": message, "wall_time": float("nan")} for _ in part[0]]


def _run_parts(executor, toml, parts, metrics, estimate_error, keep_series):
    """Every part's rows by part number. A future that fails (a lost worker) is submitted once
    more, then becomes rows that say why; the sweep goes on. On Ctrl-C the cases running on this
    process stop after their step, pending tasks are cancelled, and KeyboardInterrupt is raised
    with ``.finished``, the parts done so far."""
    from concurrent.futures import FIRST_COMPLETED, Future, wait

    from . import _gmsm

    def submit(k):
        p, f = parts[k]
        return executor.submit(run_cases, toml, p, metrics, estimate_error, keep_series, f)

    pending = {submit(k): k for k in range(len(parts))}
    done: Dict[int, List[Dict[str, Any]]] = {}
    retried = set()

    def collect(futures):
        for f in futures:
            k = pending.pop(f)
            try:
                done[k] = f.result()
            except KeyboardInterrupt:
                raise
            except BaseException as error:  # noqa: BLE001 - a lost task is a row, not the end
                if k in retried:
                    done[k] = _lost(parts[k], error)
                else:
                    retried.add(k)
                    pending[submit(k)] = k

    try:
        while pending:
            if all(isinstance(f, Future) for f in pending):
                finished, _ = wait(list(pending), timeout=0.2, return_when=FIRST_COMPLETED)
            else:
                # An executor of its own kind (anything whose futures have result()): in order.
                finished = [next(iter(pending))]
            collect(finished)
    except KeyboardInterrupt as e:
        # The runs on this process's threads stop after their step; the rest never start.
        _gmsm._interrupt()
        try:
            for f in list(pending):
                getattr(f, "cancel", lambda: None)()
            real = [f for f in pending if isinstance(f, Future)]
            finished, _ = wait(real, timeout=1.0) if real else ([], [])
            for f in finished:
                k = pending.pop(f)
                if not f.cancelled() and f.exception() is None:
                    done[k] = f.result()
        finally:
            _gmsm._clear_interrupt()
        e.finished = done
        raise
    return done
