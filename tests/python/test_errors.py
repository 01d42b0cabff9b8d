"""Every error path: bad scenes are ValueErrors with located messages, solver failures are
SolverErrors that keep what was computed."""

import pathlib

import pytest

import gmsm


def test_bad_scene_text_names_table_and_field():
    text = gmsm.builtin_toml("slider_crank").replace("length = 0.2", "length = -0.2")
    with pytest.raises(gmsm.SceneError, match=r'links\[0\] "crank"\] length: must be positive') as info:
        gmsm.Scene.from_toml(text)
    e = info.value
    assert isinstance(e, ValueError)
    assert (e.file, e.table, e.key) == ("<string>", 'links[0] "crank"', "length")
    assert text.splitlines()[e.line - 1].strip() == "length = -0.2"


def test_unknown_key_and_malformed_toml():
    with pytest.raises(ValueError, match="lenght"):
        gmsm.Scene.from_toml(gmsm.builtin_toml("slider_crank").replace("length = 0.2", "lenght = 0.2"))
    with pytest.raises(gmsm.SceneError, match="line") as info:
        gmsm.Scene.from_toml("[scene\nname = 1\n")
    assert info.value.line == 1 and info.value.file == "<string>"


def test_missing_file_and_unknown_builtin():
    with pytest.raises(ValueError, match="no built-in scene"):
        gmsm.Scene.builtin("nope")
    with pytest.raises(FileNotFoundError) as info:
        gmsm.Scene.from_file("/nonexistent/scene.toml")
    assert info.value.filename == "/nonexistent/scene.toml"
    with pytest.raises(IsADirectoryError):
        gmsm.Scene.from_file(pathlib.Path(__file__).parent)
    # Text that is a path: from_toml says to use from_file, not that TOML is malformed.
    with pytest.raises(ValueError, match="from_file"):
        gmsm.Scene.from_toml("/nonexistent/scene.toml")
    with pytest.raises(ValueError):
        gmsm.builtin_toml("nope")


def test_bad_overrides():
    s = gmsm.Scene.builtin("slider_crank")
    # A key the table does not take: the override is named (it has no line in the file).
    with pytest.raises(gmsm.SceneError, match=r"override `links.rod.lenth`: unknown field `lenth`") as info:
        s.with_values({"links.rod.lenth": 1.0})
    assert info.value.key == "links.rod.lenth" and info.value.line is None
    with pytest.raises(ValueError, match="dt"):
        s.with_params(dt=-1.0)
    with pytest.raises(ValueError, match="step"):
        s.with_params(step=2.0)
    with pytest.raises(ValueError, match="t_end"):
        s.with_params(t_end=float("nan"))
    with pytest.raises(ValueError, match="t_end"):
        gmsm.Simulation(s).run(t_end=-1.0, progress=False)
    with pytest.raises(ValueError):
        gmsm.Simulation(s).run(t_end=0.01, progress=False, snapshot_every=0)


def test_static_scene_is_not_a_simulation_and_vice_versa():
    with pytest.raises(ValueError, match="static"):
        gmsm.Simulation(gmsm.Scene.builtin("cantilever"))
    with pytest.raises(ValueError, match="dynamic"):
        gmsm.solve_static(gmsm.Scene.builtin("slider_crank"))


def test_solver_failure_is_a_solver_error_with_the_partial_result():
    # The four-bar with undamped Newmark: a period-2-4 dt oscillation grows until Newton fails.
    text = gmsm.builtin_toml("four_bar").replace(
        'integrator = { kind = "generalized_alpha", rho_inf = 0.9 }',
        'integrator = { kind = "newmark", a1 = 0.5, a2 = 0.5 }',
    )
    sim = gmsm.Simulation(gmsm.Scene.from_toml(text))
    with pytest.raises(gmsm.SolverError) as info:
        sim.run(progress=False)
    e = info.value
    assert isinstance(e, RuntimeError)
    assert ("instability" in str(e) or "energy balance broken" in str(e)) and "generalized_alpha" in str(e)
    assert 0.5 < e.t < 2.0
    partial = e.partial
    assert isinstance(partial, gmsm.Result)
    assert len(partial) > 50 and partial.t[-1] < e.t
    assert partial["B.dx"].shape == partial.t.shape


def test_too_few_subintervals_are_raised_and_reported():
    # dt = 1e-4 on the spin-up wants N = 52; N = 5 (31 per subinterval) would converge on a
    # wrong answer for a while, so it is raised at the start, and the stats say so.
    text = gmsm.builtin_toml("spin_up").replace(
        'integrator = { kind = "newmark", a1 = 0.5, a2 = 0.5 }',
        'integrator = { kind = "generalized_alpha", rho_inf = 0.9 }',
    )
    assert "generalized_alpha" in text
    scene = gmsm.Scene.from_toml(text).with_params(dt=1e-4, subintervals=5, t_end=0.01)
    res = gmsm.Simulation(scene).run(progress=False)
    assert res.stats["subintervals_raised_from"] == 5 and res.stats["subintervals"] == 52
    kept = gmsm.Simulation(scene.with_params(subintervals=20)).run(progress=False)
    assert kept.stats["subintervals_raised_from"] is None and kept.stats["subintervals"] == 20


def test_an_instability_carries_the_check_runs_verdict():
    # Undamped Newmark on the rubber crank: the check run with dt/2 fails sooner.
    scene = gmsm.Scene.builtin("slider_crank_rubber").with_params(t_end=4.0)
    with pytest.raises(gmsm.SolverError) as info:
        gmsm.Simulation(scene).run(progress=False)
    e = info.value
    assert e.kind == "instability" and e.verdict == "integrator", (e.kind, e.verdict, str(e))
    assert 3.0 < e.t < 4.0 and "generalized_alpha" in str(e)


def test_precision_with_an_unknown_probe_is_a_value_error_before_any_run():
    with pytest.raises(ValueError, match='no column "nope"; columns: slider.x'):
        gmsm.precision(gmsm.Scene.builtin("slider_crank"), probe="nope")


# Every entry point that can fail raises SolverError with every attribute the stub declares.

STUB_ATTRIBUTES = ("t", "iterations", "residual", "partial", "kind", "verdict")


def assert_complete(e, kind):
    assert isinstance(e, gmsm.SolverError) and isinstance(e, RuntimeError)
    for name in STUB_ATTRIBUTES:
        assert hasattr(e, name), f"SolverError lacks .{name}"
    assert e.kind == kind, (e.kind, str(e))
    assert isinstance(e.partial, gmsm.Result)
    assert e.t is None or isinstance(e.t, float)
    assert e.verdict is None or e.kind == "instability"


def newmark_four_bar():
    return gmsm.Scene.from_toml(
        gmsm.builtin_toml("four_bar").replace(
            'integrator = { kind = "generalized_alpha", rho_inf = 0.9 }',
            'integrator = { kind = "newmark", a1 = 0.5, a2 = 0.5 }',
        )
    )


def test_a_start_that_fails_is_a_solver_error_at_t_0():
    # The coupler cannot be pulled 3 m: the held equilibrium does not exist.
    scene = gmsm.Scene.from_toml(gmsm.builtin_toml("four_bar").replace("dx = 0.11", "dx = 3.0"))
    with pytest.raises(gmsm.SolverError) as info:
        gmsm.Simulation(scene)
    e = info.value
    assert_complete(e, "static_failed")
    assert e.t == 0.0 and len(e.partial) == 0 and "B.dx" in e.partial
    assert e.iterations is not None and e.residual > 0


def test_a_step_that_fails_is_a_solver_error_with_the_state_reached():
    sim = gmsm.Simulation(newmark_four_bar())
    with pytest.raises(gmsm.SolverError) as info:
        for _ in range(2000):
            sim.step()
    e = info.value
    assert_complete(e, e.kind)
    assert e.kind in ("instability", "energy_growth") and 0.5 < e.t < 2.0
    assert len(e.partial) == 1 and e.partial.t[0] == pytest.approx(sim.t)


def test_a_run_that_fails_is_a_solver_error_with_its_rows():
    with pytest.raises(gmsm.SolverError) as info:
        gmsm.Simulation(newmark_four_bar()).run(progress=False, estimate_error=False)
    e = info.value
    assert_complete(e, e.kind)
    assert e.kind in ("instability", "energy_growth") and len(e.partial) > 50


def test_a_static_solve_that_fails_is_a_solver_error_without_a_time():
    # A cantilever pinned at its root is a mechanism: the Jacobian is singular.
    scene = gmsm.Scene.from_toml(
        gmsm.builtin_toml("cantilever").replace('rotation = "clamped"', 'rotation = "free"')
    )
    with pytest.raises(gmsm.SolverError) as info:
        gmsm.solve_static(scene)
    e = info.value
    assert_complete(e, "static_failed")
    assert e.t is None and len(e.partial) == 0


def test_a_precision_report_whose_reference_fails_is_a_solver_error():
    # The reference (dt/4) of undamped Newmark on the four-bar grows its instability sooner.
    with pytest.raises(gmsm.SolverError) as info:
        gmsm.precision(newmark_four_bar(), probe="B.dx", t_end=1.5)
    e = info.value
    assert "reference run failed" in str(e)
    assert_complete(e, e.kind)
    assert e.kind in ("instability", "energy_growth") and len(e.partial) > 10
