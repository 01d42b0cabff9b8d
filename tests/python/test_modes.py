"""gmsm.modes: natural frequencies about a static equilibrium, from Python."""

import math

import numpy as np

import gmsm


def test_cantilever_modes_from_python_match_the_closed_form():
    toml = """
[scene]
name = "cantilever_modes"
[analysis]
kind = "static"
subintervals = 4
step = 0.002
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = { b = 0.02, t = 0.002 }
[[links]]
name = "beam"
length = 0.5
material = "steel"
section = "strip"
start = [0.0, 0.0]
[[joints]]
name = "root"
kind = "ground"
ends = ["beam.start"]
rotation = "clamped"
[[joints]]
name = "tip"
kind = "free"
ends = ["beam.end"]
"""
    res = gmsm.modes(gmsm.Scene.from_toml(toml), 2)
    ei = 200e9 * 0.02 * 0.002**3 / 12
    rho_a = 7850.0 * 0.02 * 0.002
    exact = 1.875104068711961**2 * math.sqrt(ei / (rho_a * 0.5**4)) / (2 * math.pi)
    assert isinstance(res, gmsm.ModesResult) and len(res) == 2
    assert abs(res.frequencies[0] - exact) < 1e-7 * exact
    assert res.unstable == 0
    mode = res[0]
    assert mode.kind == "elastic" and mode.frequency == res.frequencies[0]
    shape = mode.shapes["beam"]
    assert shape.link == "beam" and shape.u.shape == shape.dy.shape and shape.dy.dtype == np.float64
    # Scaled so that the largest displacement, or rotation times the link's length, is 1.
    largest = max(np.abs(shape.dy).max(), np.abs(0.5 * shape.dpsi).max())
    assert abs(largest - 1.0) < 1e-12
    frame = res.to_frame()
    assert list(frame.columns) == ["frequency", "omega2", "kind"] and frame.index.name == "mode"
    assert frame.loc[1, "frequency"] == res.frequencies[0]
    assert "2 modes, unstable=0" in repr(res).splitlines()[0] and "Hz" in repr(res)


def test_a_load_path_from_python_ends_at_its_end_value_and_plots(tmp_path):
    toml = gmsm.builtin_toml("cantilever")
    scene = gmsm.Scene.from_toml(toml)
    res = gmsm.path(scene, to=0.5, max_points=200)
    assert isinstance(res, gmsm.PathResult)
    assert res.kinds[0] == "start" and res.kinds[-1] == "end"
    assert abs(res.lam[-1] - 0.5) < 1e-12 and res["lambda"] is not None
    assert all(u == 0 for u in res.unstable)
    frame = res.to_frame()
    assert len(frame) == len(res) and {"lambda", "kind", "unstable"} <= set(frame.columns)
    assert "points" in repr(res) and res.stop
    from gmsm import plot

    x = next(c for c in res.columns if c.endswith(".dy") or c.endswith(".y"))
    plot.path(res, x=x, path=str(tmp_path / "path.png"))
    assert (tmp_path / "path.png").stat().st_size > 1000


FREE_FREE = """
[scene]
name = "free_free"
[analysis]
kind = "static"
subintervals = 4
step = 0.002
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = { b = 0.02, t = 0.002 }
[[links]]
name = "beam"
length = 0.5
material = "steel"
section = "strip"
start = [0.0, 0.0]
[[joints]]
name = "left"
kind = "free"
ends = ["beam.start"]
[[joints]]
name = "right"
kind = "free"
ends = ["beam.end"]
"""


def test_a_floating_beam_has_three_rigid_modes_then_free_free_frequencies():
    res = gmsm.modes(gmsm.Scene.from_toml(FREE_FREE), 4)
    kinds = [m.kind for m in res]
    assert kinds == ["rigid", "rigid", "rigid", "elastic"]
    ei = 200e9 * 0.02 * 0.002**3 / 12
    rho_a = 7850.0 * 0.02 * 0.002
    exact = 4.730040744862704**2 * math.sqrt(ei / (rho_a * 0.5**4)) / (2 * math.pi)
    assert abs(res.frequencies[3] - exact) < 1e-7 * exact
    assert res.linearised_about.startswith("the static equilibrium at t = 0") and res.notes == []
    spinning = gmsm.modes(gmsm.Scene.builtin("spin_up"), 1)
    assert spinning.linearised_about.startswith("the steady rotation at 2.000000 rad/s")


def test_a_path_scales_only_its_named_loads_from_python():
    toml = FREE_FREE.replace('kind = "free"\nends = ["beam.start"]', 'kind = "ground"\nends = ["beam.start"]\nrotation = "clamped"')
    toml = toml.replace('kind = "static"', 'kind = "static"\ngravity = [0.0, -9.81]')
    toml += 'force = [0.0, -10.0]\n[[probes]]\nname = "tip"\nat = "beam.end"\nquantities = ["dy"]\n'
    toml += '[path]\nloads = ["right"]\nstability = false\n'
    res = gmsm.path(gmsm.Scene.from_toml(toml))
    dy = res["tip.dy"]
    # The weight acts from the start; the tip force grows with the load factor.
    assert dy[0] < -1e-3 and dy[-1] < dy[0]
