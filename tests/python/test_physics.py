"""The Rust tests' physics checks, through the Python API, and agreement with the CLI."""

import csv
import json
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
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    res = gmsm.Simulation(gmsm.Scene.builtin("slider_crank")).run(progress=False)
    assert header == res.columns
    for k, c in enumerate(header):
        np.testing.assert_allclose(data[:, k], res[c], rtol=1e-10, atol=1e-14, err_msg=c)


def test_the_error_estimate_has_the_same_names_and_numbers_in_json_and_python(tmp_path, gmsm_bin):
    # One name for each quantity: a run's JSON output and Python's res.stats["error_estimate"]
    # are the same object (wall times aside, which differ between runs).
    out = tmp_path / "out.json"
    subprocess.run([gmsm_bin, "run", "slider_crank", "--t-end", "0.3", "--output", str(out), "--quiet"], check=True)
    with open(out) as f:
        cli = json.load(f)["error_estimate"]
    py = gmsm.Simulation(gmsm.Scene.builtin("slider_crank").with_params(t_end=0.3)).run(progress=False).stats["error_estimate"]

    def same(a, b, where):
        if isinstance(a, dict):
            assert isinstance(b, dict) and set(a) == set(b), (where, a, b)
            for k in a:
                if "wall_time" not in k:
                    same(a[k], b[k], f"{where}.{k}")
        elif isinstance(a, float):
            assert b == pytest.approx(a, rel=1e-10, abs=1e-300), where
        else:
            assert a == b, where

    same(cli, py, "error_estimate")
    assert set(cli["columns"]["slider.x"]) == {"space_max", "space_end", "time_max", "time_end", "extrapolated_max", "extrapolated_end"}
