"""Bodies, springs and drives from Python: the shipped scenes that use them, and inputs given as
sampled arrays."""

import numpy as np
import pytest

import gmsm


def test_the_robot_arm_with_hub_inertia_and_a_payload_balances_its_energy():
    # At a step that resolves the strain energy: the default step of the shifted march, 0.0185
    # at the scene's dt, leaves a space error of 2.5e-5 of the input work in the balance (its
    # estimate says 9.3e-7 J), 5.2e-7 at 0.005 (plain at its default 0.0049: 9.2e-7).
    scene = gmsm.Scene.builtin("robot_arm_payload").with_params(t_end=1.5, step=0.005)
    res = gmsm.Simulation(scene).run(progress=False)
    e = res.energy
    work = np.abs(e["input_work"]).max()
    assert work > 0.01
    assert np.abs(e["total"] - e["total"][0]).max() < 1e-5 * work
    assert 0.2 < res["hub.psi"][-1] < 0.25  # a rigid arm would stop 0.23 rad on


def test_a_drive_given_as_samples_follows_the_profile_it_samples():
    scene = gmsm.Scene.builtin("robot_arm_payload_move").with_params(t_end=1.5)
    assert scene.inputs == ["move"]
    # The shipped cycloidal move, 0.5 rad in 1 s, sampled every 10 ms and held after.
    t = np.linspace(0.0, 2.0, 201)
    s = np.clip(t, 0.0, 1.0)
    move = 0.5 * (s - np.sin(2 * np.pi * s) / (2 * np.pi))
    sampled = scene.with_input("move", t, move)
    exact = gmsm.Simulation(scene).run(progress=False)
    spline = gmsm.Simulation(sampled).run(progress=False)
    assert np.abs(spline["hub.psi"] - exact["hub.psi"]).max() < 1e-6
    peak = np.abs(exact["tip.y_local"]).max()
    assert np.abs(spline["tip.y_local"] - exact["tip.y_local"]).max() < 1e-3 * peak
    # Piecewise linear samples make kinks in the angle: still close, less so.
    linear = gmsm.Simulation(scene.with_input("move", t, move, smooth=False)).run(progress=False)
    assert np.abs(linear["hub.psi"] - exact["hub.psi"]).max() < 1e-4


def test_sampled_input_mistakes_are_value_errors_that_say_what_is_wrong():
    scene = gmsm.Scene.builtin("robot_arm_payload_move")
    with pytest.raises(ValueError, match='no input "torque".*move'):
        scene.with_input("torque", [0.0, 1.0], [0.0, 1.0])
    with pytest.raises(ValueError, match=r"t\[2\].*increase"):
        scene.with_input("move", [0.0, 1.0, 1.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="one value per time"):
        scene.with_input("move", [0.0, 1.0], [0.0])
    with pytest.raises(ValueError, match="two samples"):
        scene.with_input("move", [0.0], [0.0])


def test_a_scene_given_a_sampled_input_in_code_is_its_toml_and_sweeps():
    scene = gmsm.Scene.builtin("robot_arm_payload_move").with_params(t_end=0.3)
    t = np.linspace(0.0, 1.0, 11)
    sampled = scene.with_input("move", t, 0.5 * t * t)
    assert 'kind = "spline"' in sampled.toml and sampled.t_end == 0.3
    direct = gmsm.Simulation(sampled).run(progress=False, estimate_error=False)
    again = gmsm.Simulation(gmsm.Scene.from_toml(sampled.toml)).run(progress=False, estimate_error=False)
    assert np.array_equal(direct["tip.y_local"], again["tip.y_local"])
    table = gmsm.sweep(sampled, grid={"analysis.dt": [0.002, 0.004]})
    assert len(table) == 2
