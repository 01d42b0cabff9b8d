"""The Rust tests' physics checks, through the Python API, and agreement with the CLI."""

import csv
import subprocess

import numpy as np
import pytest

import gmsm


def test_spin_up_case_1_matches_the_paper():
    res = gmsm.Simulation(gmsm.Scene.builtin("spin_up")).run(progress=False)
    y, t = res["tip.y_local"], res.t
    k = int(np.argmin(y))
    assert y[k] == pytest.approx(-0.280, abs=0.002)
    assert t[k] == pytest.approx(7.0, abs=0.05)
    late = (t >= 15.0 - 1e-9)
    target = 2766.67 * 2.0**2 * 8.0**3 / (3 * 6.895e10)
    assert res["tip.e"][late].mean() == pytest.approx(target, rel=1e-3)


def test_slider_crank_conserves_energy_after_the_pulse():
    res = gmsm.Simulation(gmsm.Scene.builtin("slider_crank")).run(progress=False)
    t, total, work = res.t, res.energy["total"], res.energy["input_work"]
    w12 = work[np.searchsorted(t, 1.2 - 1e-9)]
    assert np.max(np.abs(total - total[0])) <= 1e-3 * w12
    assert res["slider.x"].min() == pytest.approx(0.2, abs=1e-3)  # the crank passes the far dead centre
    assert res.stats["max_iterations"] <= 10


def test_cli_and_python_give_the_same_numbers(tmp_path, gmsm_bin):
    out = tmp_path / "out.csv"
    subprocess.run([gmsm_bin, "run", "slider_crank", "--output", str(out), "--quiet"], check=True)
    with open(out) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    res = gmsm.Simulation(gmsm.Scene.builtin("slider_crank")).run(progress=False)
    assert header == res.columns
    for k, c in enumerate(header):
        np.testing.assert_allclose(data[:, k], res[c], rtol=1e-10, atol=1e-14, err_msg=c)
