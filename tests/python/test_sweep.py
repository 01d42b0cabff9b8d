"""gmsm.sweep: a design study's rows equal single runs, a failing case is a row with its status,
and the table is the same on a thread pool, a process pool and a Dask cluster."""

import math
from concurrent.futures import ProcessPoolExecutor

import pytest

import gmsm

pd = pytest.importorskip("pandas", reason="gmsm.sweep needs pandas (gmsm[sweep])")

GRID = {"materials.aluminium.E": [7e9, 70e9], "links.crank.damping": [[0.0, 0.0], [0.5, 0.5]]}


def scene():
    return gmsm.Scene.builtin("slider_crank").with_values({"analysis.t_end": 0.2})


def without_wall_time(table):
    return table.drop(columns=["wall_time"])


def test_a_sweeps_rows_equal_single_runs():
    table = gmsm.sweep(scene(), grid=GRID, metrics={"slider_travel": lambda r: float(r["slider.x"].max() - r["slider.x"].min())})
    assert len(table) == 4 and list(table["status"]) == ["ok"] * 4
    assert list(table.columns[:2]) == list(GRID)
    for _, row in table.iterrows():
        case = {k: row[k] for k in GRID}
        single = gmsm.Simulation(scene().with_values(case)).run(progress=False, estimate_error=False)
        x = single["slider.x"]
        assert row["slider.x.max"] == x.max() and row["slider.x.final"] == x[-1]
        assert row["slider.x.rms"] == pytest.approx(math.sqrt((x * x).mean()), rel=1e-15)
        assert row["slider_travel"] == pytest.approx(x.max() - x.min(), rel=1e-15)
        assert row["steps"] == single.stats["steps"] == 40


def test_a_failing_case_is_a_row_with_its_status_and_the_sweep_goes_on():
    table = gmsm.sweep(scene(), cases=[{"links.rod.length": 0.4}, {"links.rod.length": 0.3}, {"analysis.dt": 0.01}])
    assert list(table["status"]) == ["ok", "failed", "ok"]
    assert "pin" in table["message"][1] and table["message"][0] == ""
    with pytest.raises(ValueError, match="no `links` entry"):
        gmsm.sweep(scene(), cases=[{"links.shaft.length": 0.4}])


def test_threads_and_processes_give_the_same_table():
    threads = gmsm.sweep(scene(), grid=GRID)
    with ProcessPoolExecutor(max_workers=2) as pool:
        processes = gmsm.sweep(scene(), grid=GRID, executor=pool)
    pd.testing.assert_frame_equal(without_wall_time(threads), without_wall_time(processes))


def test_a_dask_local_cluster_gives_the_same_table():
    distributed = pytest.importorskip("distributed", reason="the Dask test needs gmsm[dask]")
    threads = gmsm.sweep(scene(), grid=GRID)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            on_dask = gmsm.sweep(scene(), grid=GRID, executor=client.get_executor())
    pd.testing.assert_frame_equal(without_wall_time(threads), without_wall_time(on_dask))


def test_the_cli_sweep_gives_the_same_table(gmsm_bin, tmp_path):
    import subprocess

    out = tmp_path / "sweep.csv"
    args = [gmsm_bin, "sweep", "slider_crank", "--set", "analysis.t_end=0.2", "--jobs", "2", "-q", "-o", str(out)]
    args += ["--set", "materials.aluminium.E=7e9,70e9", "--set", "links.crank.damping=[0.0, 0.0],[0.5, 0.5]"]
    subprocess.run(args, check=True)
    cli = pd.read_csv(out, comment="#")  # its last line says how the sweep ended
    py = gmsm.sweep(scene(), grid=GRID)
    metrics = [c for c in py.columns if c not in GRID and c not in ("status", "message", "wall_time")]
    assert [c for c in cli.columns if c in metrics] == metrics
    for c in metrics:
        # The CLI writes 13 significant digits.
        assert list(cli[c]) == pytest.approx(list(py[c]), rel=1e-12, abs=1e-300), c
    assert list(cli["status"]) == list(py["status"])


def test_ray_gives_the_same_table():
    ray = pytest.importorskip("ray", reason="Ray is not installed here (gmsm[ray]); the CI installs gmsm[dask] only")

    class RayExecutor:
        """The few lines docs/sweeps.md gives: submit() returning something with result()."""

        def submit(self, fn, *args):
            ref = ray.remote(fn).remote(*args)
            return type("Future", (), {"result": lambda self: ray.get(ref)})()

    ray.init(num_cpus=2, include_dashboard=False)
    try:
        on_ray = gmsm.sweep(scene(), grid=GRID, executor=RayExecutor())
    finally:
        ray.shutdown()
    pd.testing.assert_frame_equal(without_wall_time(gmsm.sweep(scene(), grid=GRID)), without_wall_time(on_ray))


def test_series_are_kept_or_written_per_case(tmp_path):
    table = gmsm.sweep(scene(), cases=[{"analysis.dt": 0.005}, {"analysis.dt": 0.01}], keep_series=True, series_dir=str(tmp_path / "runs"))
    assert [len(s["t"]) for s in table["series"]] == [41, 21]
    files = list(table["series_file"])
    assert files == [str(tmp_path / "runs" / "case_0000.csv"), str(tmp_path / "runs" / "case_0001.csv")]
    written = pd.read_csv(files[1])
    assert list(written["slider.x"]) == pytest.approx(list(table["series"][1]["slider.x"]), rel=1e-12)


class FlakyExecutor:
    """An executor whose futures fail as a lost worker's do: the first `lose` submits of each
    listed case number fail before running."""

    def __init__(self, lose):
        from concurrent.futures import ThreadPoolExecutor

        self.pool, self.lose, self.submits = ThreadPoolExecutor(max_workers=2), dict(lose), []

    def submit(self, fn, toml, cases, *args):
        from concurrent.futures import Future

        key = repr(cases)
        self.submits.append(key)
        if self.submits.count(key) <= self.lose.get(key, 0):
            f = Future()
            f.set_exception(ConnectionError("worker lost"))
            return f
        return self.pool.submit(fn, toml, cases, *args)


def test_a_lost_future_is_retried_once_then_a_row_that_says_so():
    cases = [{"analysis.dt": 0.01}, {"analysis.dt": 0.005}, {"analysis.dt": 0.0025}]
    key = lambda k: repr([cases[k]])  # noqa: E731 - one case a task (chunk=1)
    flaky = FlakyExecutor({key(0): 1, key(2): 5})
    table = gmsm.sweep(scene(), cases=cases, executor=flaky, chunk=1)
    assert list(table["status"]) == ["ok", "ok", "failed"]
    assert table["message"][2] == "lost: ConnectionError: worker lost"
    assert flaky.submits.count(key(0)) == 2 and flaky.submits.count(key(2)) == 2
    alone = gmsm.sweep(scene(), cases=cases[:1])
    assert table["slider.x.final"][0] == alone["slider.x.final"][0]


def test_a_grid_of_too_many_cases_is_refused_before_it_is_built():
    axis = [float(k) for k in range(1000)]
    with pytest.raises(ValueError, match="1000 x 1000 x 1000 values make more than 1000000 cases"):
        gmsm.sweep(scene(), grid={"analysis.dt": axis, "analysis.t_end": axis, "analysis.step": axis})
