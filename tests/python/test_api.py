"""The Python API: scenes, simulations and results, with consistent shapes and dtypes."""

import pathlib

import numpy as np
import pytest

import gmsm

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_builtin_scenes_and_loading():
    names = gmsm.builtin_scenes()
    assert {"slider_crank", "spin_up", "four_bar", "cantilever"} <= set(names)
    from_file = gmsm.Scene.from_file(ROOT / "scenes" / "slider_crank.toml")
    from_text = gmsm.Scene.from_toml(gmsm.builtin_toml("slider_crank"))
    assert from_file.name == from_text.name == "slider_crank"
    assert from_file.links == ["crank", "rod"]
    assert "slider.x" in from_file.probe_columns
    assert from_file.dynamic and from_file.dt == 0.005 and from_file.subintervals == 20


def test_the_very_flexible_pendulum_reports_its_stiffness():
    s = gmsm.Scene.builtin("very_flexible_pendulum").with_params(t_end=0.002)
    res = gmsm.Simulation(s).run(progress=False)
    # lambda = 851 at dt = 2.5e-4 (the axial exponent), N = ceil(lambda / 3) = 284 of 8 RK4
    # steps each (the scene's step, 5e-4, fitted into them), which resolve it.
    assert res.stats["subintervals"] == 284 and s.step == 5e-4
    assert res.stats["rk4_step"] == 1 / (284 * 8)
    assert 800 < res.stats["stiffness_exponent"] < 900
    tip_y = res["tip.y"]
    t = res["t"]
    # Free fall at first, to the accuracy of Newton's residual tolerance: at this stiffness it
    # is set by rounding (1e-3 eps lambda^4 = 1.2e-7 scaled), and one Newton step from the
    # extrapolated guess meets it (the tip within 3e-8 of the fall).
    assert np.allclose(tip_y, -0.5 * 9.81 * t**2, rtol=1e-7, atol=1e-15)


def test_with_params_overrides_without_editing_toml():
    s = gmsm.Scene.builtin("slider_crank")
    t = s.with_params(dt=0.0025, subintervals=10, step=0.01, t_end=0.1)
    assert (t.dt, t.subintervals, t.step, t.t_end) == (0.0025, 10, 0.01, 0.1)
    assert s.dt == 0.005, "the original is unchanged"
    assert s.with_params(subintervals=0).subintervals == "auto"  # 0 or "auto" choose automatically
    assert s.with_params(subintervals="auto").subintervals == "auto"
    assert gmsm.Scene.builtin("flexible_pendulum").subintervals == "auto"
    res = gmsm.Simulation(s.with_params(subintervals="auto", t_end=0.01)).run(progress=False)
    assert res.stats["subintervals"] >= 4  # the N the run used
    with pytest.raises(ValueError, match="subintervals"):
        s.with_params(subintervals="many")
    # A static scene has no time: t_end and dt do not apply, and say so.
    for key in ("t_end", "dt"):
        with pytest.raises(ValueError, match=f"{key}.*static"):
            gmsm.Scene.builtin("cantilever").with_params(**{key: 1.0})


def test_run_result_arrays_are_consistent():
    sim = gmsm.Simulation(gmsm.Scene.builtin("slider_crank").with_params(t_end=0.2))
    res = sim.run(progress=False)
    assert isinstance(res, gmsm.Result)
    assert res.t.dtype == np.float64 and res.t.ndim == 1
    assert len(res) == len(res.t) == 41
    for c in res.columns:
        assert res[c].shape == res.t.shape and res[c].dtype == np.float64
    assert set(res.energy) == {"kinetic", "strain", "potential", "input_work", "total"}
    assert all(v.shape == res.t.shape for v in res.energy.values())
    assert res.stats["steps"] == 40 and res.stats["mean_iterations"] > 0 and res.stats["wall_time"] > 0
    assert "slider.x" in res and "nope" not in res
    e = res.stats["error_estimate"]
    est = e["columns"]["slider.x"]
    assert est["time_max"] > est["space_max"] > 0, est
    assert e["time_order"] == 2 and e["space_from"] == "2d_2dt"
    assert e["time_until"] is None and e["space_until"] is None
    quick = gmsm.Simulation(gmsm.Scene.builtin("slider_crank").with_params(t_end=0.05)).run(progress=False, estimate_error=False)
    assert "error_estimate" not in quick.stats
    with pytest.raises(KeyError):
        res["nope"]
    assert sim.t == pytest.approx(0.2)


def test_a_result_is_read_without_copies_and_as_a_data_frame():
    res = gmsm.Simulation(gmsm.Scene.builtin("slider_crank").with_params(t_end=0.1)).run(progress=False)
    a, b = res["slider.x"], res["slider.x"]
    # Views of one table made once: the same memory on every access, and read-only.
    assert np.shares_memory(a, b) and np.shares_memory(res.t, res["t"])
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0] = 1.0
    frame = res.to_frame()
    assert frame.index.name == "t" and np.array_equal(frame.index.to_numpy(), res.t)
    assert list(frame.columns) == [c for c in res.columns if c != "t"]
    assert {"slider.x", "energy.total", "J1.M"} <= set(frame.columns)
    assert np.array_equal(frame["slider.x"].to_numpy(), a)
    # The error estimate by the JSON's names.
    e = res.error_estimate
    assert e == res.stats["error_estimate"]
    assert set(e["columns"]["slider.x"]) >= {"space_max", "space_end", "time_max", "time_end"}
    quick = gmsm.Simulation(gmsm.Scene.builtin("slider_crank").with_params(t_end=0.02))
    assert quick.run(progress=False, estimate_error=False).error_estimate is None


def test_the_package_has_a_version():
    assert gmsm.__version__.count(".") == 2 and gmsm.__version__[0].isdigit()


def test_step_state_shape_probes_energy():
    sim = gmsm.Simulation(gmsm.Scene.builtin("slider_crank"))
    t = sim.step()
    assert t == pytest.approx(0.005) and sim.t == t
    st = sim.state("rod")
    assert {"u", "x", "y", "psi", "psi_prime", "h", "nu", "moment"} <= set(st)
    assert st["u"][0] == 0.0 and st["u"][-1] == 1.0
    assert st["x"][0] == pytest.approx(0.6, abs=1e-6)  # the slider end
    sh = sim.shape("crank", n=11)
    assert sh["x"].shape == (11,)
    assert sh["x"][-1] == pytest.approx(0.2, abs=1e-6)
    probes = sim.probes()
    assert set(probes) == set(gmsm.Scene.builtin("slider_crank").probe_columns)
    e = sim.energy()
    assert e["total"] == pytest.approx(e["kinetic"] + e["strain"] + e["potential"] - e["input_work"])
    with pytest.raises(KeyError):
        sim.state("piston")
    with pytest.raises(ValueError):
        sim.shape("rod", n=1)


def test_stretching_link_state_has_axial_fields():
    sim = gmsm.Simulation(gmsm.Scene.builtin("spin_up"))
    sim.step()
    assert {"e", "e_prime"} <= set(sim.state("beam"))


def test_to_csv(tmp_path):
    res = gmsm.Simulation(gmsm.Scene.builtin("slider_crank").with_params(t_end=0.05)).run(progress=False)
    path = tmp_path / "out.csv"
    res.to_csv(str(path))
    lines = path.read_text().splitlines()
    assert lines[0].split(",") == res.columns
    assert len(lines) == len(res) + 1


def test_solve_static_matches_the_elastica():
    r = gmsm.solve_static(gmsm.Scene.builtin("cantilever"))
    # Bisshopp & Drucker, P L^2/EI = 10: tip at (0.4450044022, 0.8106090249) L, L = 0.5 m.
    assert r["tip.x"] == pytest.approx(0.5 * 0.4450044022, abs=1e-8)
    assert r["tip.y"] == pytest.approx(0.5 * 0.8106090249, abs=1e-8)
    assert r["energy.strain"] > 0


def test_precision_report_sweeps_the_knobs():
    report = gmsm.precision(gmsm.Scene.builtin("slider_crank"), probe="slider.x", t_end=0.3)
    assert isinstance(report, gmsm.PrecisionResult)
    assert report.column == "slider.x" and report.reference_error >= 0
    knobs = [p.knob for p in report]
    assert knobs.count("dt") == knobs.count("step") == knobs.count("subintervals") == 4
    dt = [p for p in report if p.knob == "dt"]
    frame = report.to_frame()
    assert len(frame) == 12 and list(frame.columns)[:3] == ["knob", "value", "wall_time"]
    assert str(report) == report.table and report.table.startswith("work-precision of slider.x")
    # Second order in time: halving dt divides the error by about 4.
    ratio = dt[1].max_error / dt[2].max_error
    assert 3.0 < ratio < 5.5, ratio
    with pytest.raises(ValueError, match="no column"):
        gmsm.precision(gmsm.Scene.builtin("slider_crank"), probe="nope", t_end=0.05)


def test_warnings_name_what_looks_like_a_unit_mistake():
    assert all(gmsm.Scene.builtin(n).warnings == [] for n in gmsm.builtin_scenes())
    text = gmsm.builtin_toml("cantilever").replace("E = 200e9", "E = 200.0")
    scene = gmsm.Scene.from_toml(text)
    (w,) = scene.warnings
    assert "materials.steel" in w and "E" in w and "Pa" in w


def test_extrapolated_values_are_closer_to_a_fine_run_than_the_run_itself():
    base = gmsm.Scene.builtin("slider_crank").with_values({"analysis.t_end": 1.0, "analysis.step": 0.05, "analysis.subintervals": "auto"})
    plain = gmsm.Simulation(base).run(progress=False, estimate_error=False)
    # estimate_error=False does not stop it: the extrapolation is made of the estimate's runs.
    x = gmsm.Simulation(base.with_values({"analysis.extrapolate": True})).run(progress=False, estimate_error=False)
    assert x.stats["error_estimate"]["extrapolated"] and len(x["t"]) == len(plain["t"])
    # The reference at dt / 8 and d / 4 (at a fixed d the space error grows as 1/dt^2),
    # extrapolated too.
    fine = gmsm.Simulation(base.with_values({"analysis.dt": 0.000625, "analysis.step": 0.0125, "analysis.extrapolate": True})).run(progress=False)
    on_fine = lambda r: np.interp(r["t"], fine["t"], fine["slider.x"])
    e_plain = np.max(np.abs(plain["slider.x"] - on_fine(plain)))
    e_x = np.max(np.abs(x["slider.x"] - on_fine(x)))
    # Measured: 1.26e-5 and 7.6e-8.
    assert e_plain > 1e-5 and e_x < e_plain / 100, (e_plain, e_x)
    # The extrapolated values' own estimate (from a run with 4 dt), within a factor 3.
    est = x.stats["error_estimate"]["columns"]["slider.x"]["extrapolated_max"]
    assert e_x / 3 < est < 3 * e_x, (est, e_x)


def test_values_extrapolated_in_space_only_lose_their_space_error():
    # The released four-bar, whose time error extrapolation cannot take out (docs/benchmarks.md),
    # marched plain, whose space error is a series in d^4 (tests/suite/extrapolate.rs).
    values = {"analysis.t_end": 0.2, "analysis.dt": 0.000625, "analysis.step": 0.01, "analysis.march": "plain"}
    base = gmsm.Scene.builtin("four_bar").with_values(values)
    plain = gmsm.Simulation(base).run(progress=False, estimate_error=False)
    x = gmsm.Simulation(base.with_values({"analysis.extrapolate": "space"})).run(progress=False)
    assert x.stats["error_estimate"]["extrapolated"] and x.stats["error_estimate"]["extrapolation"] == "space" and len(x["t"]) == len(plain["t"])
    # At the same dt and d / 8 the runs differ by their space errors alone.
    fine = gmsm.Simulation(base.with_values({"analysis.step": 0.00125})).run(progress=False, estimate_error=False)
    space_plain = np.max(np.abs(plain["B.dx"] - fine["B.dx"]))
    space_x = np.max(np.abs(x["B.dx"] - fine["B.dx"]))
    assert space_x < space_plain / 3, (space_plain, space_x)
    # What is left is estimated as the run's time error and a space remainder.
    est = x.stats["error_estimate"]["columns"]["B.dx"]
    assert est["time_max"] <= est["extrapolated_max"] <= est["time_max"] + est["space_max"], est


def test_a_tolerance_picks_the_steps_and_reports_the_search():
    scene = gmsm.Scene.builtin("slider_crank").with_values({"analysis.tolerance": 1e-4, "analysis.tolerance_on": ["slider.x"]})
    sim = gmsm.Simulation(scene)
    res = sim.run(progress=False)
    report = res.stats["tolerance"]
    chosen = report["attempts"][report["chosen"]]
    assert report["met"] and report["columns"] == ["slider.x"]
    assert 1e-5 <= chosen["time_error"] + chosen["space_error"] <= 1e-4
    # The result is the chosen attempt's: its steps, and the simulation left at its end.
    assert abs(res.t[1] - res.t[0] - chosen["dt"]) < 1e-12
    assert abs(sim.t - 3.0) < 1e-9
    est = res.stats["error_estimate"]["columns"]["slider.x"]
    assert est["time_max"] + est["space_max"] <= 1e-4
