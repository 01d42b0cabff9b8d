"""Stops in a run through the Python API: each impact is in the result's statistics, and the
energy impacts take is a column of the balance."""

import math

import gmsm

PENDULUM = """
[scene]
name = "pendulum_on_stop"
[analysis]
t_end = 0.6
dt = 1e-3
gravity = [0.0, -9.81]
[[links]]
name = "bar"
length = 0.5
start = [0.0, 0.0]
rigid = true
mass = 2.0
inertia = 0.1
[[joints]]
name = "pivot"
kind = "ground"
ends = ["bar.start"]
rotation = "free"
stops = [-1.5707963267948966, 1.0]
restitution = 0.5
[[joints]]
name = "tip"
kind = "free"
ends = ["bar.end"]
"""


def test_a_pendulum_striking_its_stop_lists_the_impact_and_counts_its_loss():
    result = gmsm.Simulation(gmsm.Scene.from_toml(PENDULUM)).run()
    (impact,) = result.stats["contact_events"]
    assert impact["joint"] == "pivot" and impact["kind"] == "impact"
    # Newton's law: the rebound at half the striking speed; the drop of L/2 gives that speed.
    assert math.isclose(impact["rate_after"], -0.5 * impact["rate_before"], rel_tol=1e-4)
    i_o = 0.1 + 2.0 * 0.25**2
    assert math.isclose(-impact["rate_before"], math.sqrt(2 * 2.0 * 9.81 * 0.25 / i_o), rel_tol=1e-4)
    lost = result["energy.impacts"]
    assert math.isclose(lost[-1], impact["loss"], rel_tol=1e-12)
