"""Plotting functions write non-empty files (Agg backend)."""

import pytest

import gmsm
import gmsm.plot


@pytest.fixture(scope="module")
def res():
    sim = gmsm.Simulation(gmsm.Scene.builtin("four_bar").with_params(t_end=0.1))
    return sim.run(progress=False, snapshot_every=4)


def test_time_series_and_energies(tmp_path, res):
    for name, fn in [("ts.png", gmsm.plot.time_series), ("e.png", gmsm.plot.energies)]:
        path = tmp_path / name
        fn(res, path=str(path))
        assert path.stat().st_size > 1000


def test_snapshots_and_animation(tmp_path, res):
    assert len(res.snapshots) == 6  # t = 0 and every 4th of 20 steps
    t0, links = res.snapshots[0]
    assert t0 == 0.0 and set(links) == {"left", "coupler", "right"}
    path = tmp_path / "shapes.png"
    gmsm.plot.snapshots(res, path=str(path))
    assert path.stat().st_size > 1000
    gif = tmp_path / "four_bar.gif"
    gmsm.plot.animate(res, str(gif), fps=10)
    assert gif.stat().st_size > 1000


def test_animate_runs_a_simulation(tmp_path):
    sim = gmsm.Simulation(gmsm.Scene.builtin("slider_crank"))
    gif = tmp_path / "crank.gif"
    gmsm.plot.animate(sim, str(gif), t_end=0.05, every=5)
    assert gif.stat().st_size > 1000


def test_snapshots_need_recorded_shapes():
    res = gmsm.Simulation(gmsm.Scene.builtin("slider_crank").with_params(t_end=0.01)).run(progress=False)
    with pytest.raises(ValueError, match="snapshot_every"):
        gmsm.plot.snapshots(res)
