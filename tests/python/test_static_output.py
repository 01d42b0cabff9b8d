"""A static solve's outputs: the mapping of probes, reactions and strain energy, the deformed
shape along every link with its section forces, JSON, and the plot of it."""

import json

import numpy as np
import pytest

import gmsm

ARC = """
[scene]
name = "arc"
[analysis]
kind = "static"
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = { b = 0.02, t = 0.002 }
[[links]]
name = "beam"
length = 0.3141592653589793
material = "steel"
section = "strip"
start = [0.0, 0.0]
radius = 0.2
[[joints]]
name = "root"
kind = "ground"
ends = ["beam.start"]
rotation = "clamped"
[[joints]]
name = "tip"
kind = "free"
ends = ["beam.end"]
force = [0.0, -5.0]
[[loads]]
name = "press"
link = "beam"
u = 0.5
force = [1.0, 0.0]
[[probes]]
name = "tip"
at = "beam.end"
quantities = ["x", "y", "psi"]
"""


@pytest.fixture(scope="module")
def res():
    return gmsm.solve_static(gmsm.Scene.from_toml(ARC))


def test_outputs_read_like_a_dict(res):
    assert "tip.x" in res and "root.Fx" in res and "energy.strain" in res
    assert list(res) == res.keys() and len(res) == len(res.items())
    # The ground holds the loads: -5 N down at the tip, +1 N along x at mid-span.
    assert res["root.Fx"] == pytest.approx(-1.0, abs=1e-9)
    assert res["root.Fy"] == pytest.approx(5.0, abs=1e-9)
    assert res.reactions["root"]["M"] == res["root.M"]
    assert res.strain_energy == res["energy.strain"] > 0
    assert res.newton_iterations >= 1 and res.load_steps >= 1
    with pytest.raises(KeyError, match="outputs"):
        res["tip.z"]


def test_the_shape_along_the_link_carries_the_section_forces(res):
    s = res.shape("beam")
    assert {"u", "x", "y", "psi", "axial", "shear", "moment", "stress", "x0", "y0"} <= set(s)
    assert s["u"][0] == 0.0 and s["u"][-1] == 1.0
    assert s["x"][-1] == pytest.approx(res["tip.x"]) and s["y"][-1] == pytest.approx(res["tip.y"])
    # The unstressed quarter circle ends at (R, R).
    assert s["x0"][-1] == pytest.approx(0.2) and s["y0"][-1] == pytest.approx(0.2)
    # The point load at u = 0.5 appears twice: the shear and axial force step by it there.
    k = int(np.flatnonzero(s["u"] == 0.5)[0])
    step = np.hypot(s["axial"][k + 1] - s["axial"][k], s["shear"][k + 1] - s["shear"][k])
    assert step == pytest.approx(1.0, rel=1e-9)
    # At the free end the section forces are the load: 5 N, no moment.
    assert np.hypot(s["axial"][-1], s["shear"][-1]) == pytest.approx(5.0) and abs(s["moment"][-1]) < 1e-9
    with pytest.raises(KeyError, match="links"):
        res.shape("bean")


def test_json_holds_everything(res):
    doc = json.loads(res.to_json())
    assert doc["outputs"]["root.Fy"] == pytest.approx(5.0)
    assert doc["shapes"][0]["link"] == "beam" and len(doc["shapes"][0]["x"]) == len(res.shape("beam")["x"])
    assert doc["reactions"][0]["joint"] == "root"


def test_the_static_shape_plot(tmp_path, res):
    pytest.importorskip("matplotlib")
    import gmsm.plot

    path = tmp_path / "arc.png"
    gmsm.plot.static_shape(res, path=str(path))
    assert path.stat().st_size > 1000
    gmsm.plot.static_shape(res, color_by=None, scale=5.0, path=str(path))
    assert path.stat().st_size > 1000


FINGER_ON_A_STOP = """
[scene]
name = "finger_on_a_stop"
[analysis]
kind = "static"
[materials.steel]
E = 200e9
rho = 7850.0
[sections.leaf]
rectangle = { b = 0.01, t = 0.0005 }
[[links]]
name = "finger"
length = 0.08
material = "steel"
section = "leaf"
start = [0.0, 0.0]
[[joints]]
name = "root"
kind = "ground"
ends = ["finger.start"]
rotation = "free"
spring = { stiffness = 0.05 }
stops = [-0.05, 0.2]
[[joints]]
name = "tip"
kind = "free"
ends = ["finger.end"]
force = [0.0, -2.0]
"""


def test_a_joint_on_its_stop_reports_where_it_rests_and_what_the_stop_pushes_with():
    r = gmsm.solve_static(gmsm.Scene.from_toml(FINGER_ON_A_STOP))
    s = r.stops["root"]
    assert s["at"] == "lower"
    assert s["travel"] == pytest.approx(-0.05, abs=1e-12)
    # The tip force's moment about the hub, less the spring's k * 0.05, is the stop's.
    moment = r.reactions["root"]["M"]
    assert s["reaction"] == pytest.approx(moment - 0.05 * 0.05, rel=1e-9)
    assert r["root.stop"] == s["reaction"] and r["root.travel"] == s["travel"]
    assert json.loads(r.to_json())["stops"][0]["at"] == "lower"


def test_a_tip_pressed_onto_a_floor_reports_its_contact():
    text = FINGER_ON_A_STOP.replace('stops = [-0.05, 0.2]\n', "").replace(
        'force = [0.0, -2.0]', 'force = [0.0, -2.0]\ntouches = "floor"'
    ) + '[[obstacles]]\nname = "floor"\nkind = "line"\npoint = [0.0, -0.01]\nnormal = [0.0, 1.0]\n'
    r = gmsm.solve_static(gmsm.Scene.from_toml(text))
    c = r.contacts["tip"]
    assert c["obstacle"] == "floor" and c["touching"]
    assert c["point"][1] == pytest.approx(-0.01, abs=1e-12)
    # The floor and the hub share the tendon's 2 N.
    assert c["force"] + r.reactions["root"]["Fy"] == pytest.approx(2.0, rel=1e-9)
    assert r["tip.contact"] == c["force"] and r["tip.gap"] == c["gap"]
    assert r.obstacles == [{"name": "floor", "kind": "line", "point": [0.0, -0.01], "normal": [0.0, 1.0]}]
    assert json.loads(r.to_json())["obstacles"][0]["kind"] == "line"


def test_the_static_shape_plot_draws_obstacles_and_contact_forces(tmp_path):
    import gmsm.plot

    text = FINGER_ON_A_STOP.replace('stops = [-0.05, 0.2]\n', "").replace(
        'force = [0.0, -2.0]', 'force = [0.0, -2.0]\ntouches = "peg"'
    ) + '[[obstacles]]\nname = "peg"\nkind = "circle"\ncenter = [0.07, -0.03]\nradius = 0.01\n'
    r = gmsm.solve_static(gmsm.Scene.from_toml(text))
    assert r.contacts["tip"]["touching"]
    path = tmp_path / "peg.png"
    gmsm.plot.static_shape(r, path=str(path))
    assert path.stat().st_size > 1000


def test_a_load_path_marks_where_the_stop_closes_and_plots_it(tmp_path):
    import gmsm.plot

    res = gmsm.path(gmsm.Scene.from_toml(FINGER_ON_A_STOP))
    (event,) = res.events
    assert event["kind"] == "contact"
    k = event["index"]
    # The spring turns the hub to its stop at 0.05 rad, where it carries k * 0.05; from there
    # the stop takes the rest of the moment.
    assert res["root.travel"][k] == pytest.approx(-0.05, abs=1e-12)
    assert res["root.M"][k] == pytest.approx(0.05 * 0.05, rel=1e-9)
    assert all(res["root.stop"][:k] == 0.0) and all(res["root.stop"][k + 1 :] > 0.0)
    assert res.unstable == [0] * len(res.kinds)
    path = tmp_path / "closing.png"
    gmsm.plot.path(res, x="root.travel", path=str(path))
    assert path.stat().st_size > 1000


def test_friction_holds_a_pressed_tip_where_it_touched_and_reports_its_force():
    text = FINGER_ON_A_STOP.replace('stops = [-0.05, 0.2]\n', "").replace(
        'force = [0.0, -2.0]', 'force = [0.5, -2.0]\ntouches = "floor"'
    ) + '[[obstacles]]\nname = "floor"\nkind = "line"\npoint = [0.0, -0.01]\nnormal = [0.0, 1.0]\nfriction = 0.5\n'
    r = gmsm.solve_static(gmsm.Scene.from_toml(text))
    c = r.contacts["tip"]
    assert c["touching"] and c["mu"] == 0.5
    # Within mu N it sticks where it touched: no slip, and the friction takes the pull along the floor.
    assert abs(c["friction"]) <= 0.5 * c["force"] and c["sticking"] == (abs(c["friction"]) < 0.5 * c["force"])
    assert r["tip.friction"] == c["friction"] and r["tip.slip"] == c["slip"]
    with pytest.raises(Exception, match="friction"):
        gmsm.modes(gmsm.Scene.from_toml(text), count=1)



def test_a_strip_lifted_off_a_floor_lies_along_it_from_where_it_leaves_it(tmp_path):
    import gmsm.plot

    scene = gmsm.Scene.builtin("strip_lift_off").with_values({"links.strip.start": [0.0, 0.002]})
    r = gmsm.solve_static(scene)
    c = r.contacts["tip"]
    assert c["touching"] and r["tip.lying"] == c["lying"]
    # Lifted 2 mm by a clamp: it leaves the floor (72 EI h / q)^(1/4) from the lift.
    ei, q = 210e9 * 0.02 * 1e-9 / 12, 7850.0 * 2e-5 * 9.81
    assert 1.5 - c["lying"] == pytest.approx((72 * ei * 0.002 / q) ** 0.25, rel=2e-5)
    assert c["lift_off_u"] == pytest.approx(1 - c["lying"] / 1.5, rel=1e-12)
    # The lying part is flat on the floor, the free part above it.
    shape = r.shape("strip")
    u, y = np.asarray(shape["u"]), np.asarray(shape["y"])
    assert np.all(np.abs(y[u > c["lift_off_u"] + 1e-9]) < 1e-12) and np.all(y[u < c["lift_off_u"]] > 0)
    path = tmp_path / "lifted.png"
    gmsm.plot.static_shape(r, path=str(path))
    assert path.stat().st_size > 1000


def test_a_strip_clamped_on_a_drum_wraps_onto_it_under_a_tip_force():
    # A drum of 5 m and a push of EI/(a R): at small deflection the free part's root moment
    # P a reaches EI/R with a = 0.15 m.
    values = {
        "obstacles.drum.center": [0.0, -5.0],
        "obstacles.drum.radius": 5.0,
        "joints.tip.force": [0.0, -0.4666666666666667],
    }
    r = gmsm.solve_static(gmsm.Scene.builtin("strip_on_drum").with_values(values))
    c = r.contacts["clamp"]
    assert c["touching"] and 0.3 - c["lying"] == pytest.approx(0.15, rel=1e-3)
    assert r["clamp.lying"] == c["lying"] and c["lift_off_u"] == pytest.approx(c["lying"] / 0.3, rel=1e-12)
