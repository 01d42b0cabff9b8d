"""Scene.with_values: parameter overrides by dotted path, validated like a file; and a Scene
pickles as its TOML text."""

import pickle

import pytest

import gmsm


def test_with_values_edits_every_kind_of_path_and_runs_like_the_edited_file():
    scene = gmsm.Scene.builtin("four_bar")
    changed = scene.with_values(
        {
            "materials.spring_steel.E": 190e9,  # a [materials.NAME] table
            "sections.leg.rectangle.t": 0.00055,  # an inline table
            "joints.J3.mass": 0.01,  # an array table by its entry's name (a key added)
            "initial.hold.0.dx": 0.1,  # an array table by index
            "analysis.t_end": 0.05,
        }
    )
    assert changed.t_end == 0.05 and scene.t_end == 2.0
    text = changed.toml
    assert "E = 190000000000.0" in text and "t = 0.00055" in text and "mass = 0.01" in text
    by_hand = gmsm.Scene.from_toml(text)
    run = lambda s: gmsm.Simulation(s).run(progress=False, estimate_error=False)
    a, b = run(changed), run(by_hand)
    assert (a["B.dx"] == b["B.dx"]).all() and a["B.dx"][-1] != run(scene.with_values({"analysis.t_end": 0.05}))["B.dx"][-1]


def test_a_bad_override_is_a_value_error_that_says_where():
    scene = gmsm.Scene.builtin("four_bar")
    for values, says in [
        ({"links.leg.length": 0.1}, "no `links` entry named \"leg\""),
        ({"materials.steel.E": 1.0}, "`materials` has: spring_steel"),
        ({"links.left.length": -1.0}, "must be positive"),
        ({"links.left.lenght": 0.2}, "unknown field `lenght`"),
        ({"links.left.length": "long"}, "length"),
        ({"links.left.length": object()}, "not a scene value"),
    ]:
        with pytest.raises(ValueError) as e:
            scene.with_values(values)
        assert says in str(e.value), (values, str(e.value))
    # Changes made in code are written into the TOML: with_values composes with them.
    both = scene.with_params(dt=0.001).with_values({"analysis.t_end": 1.0})
    assert (both.dt, both.t_end) == (0.001, 1.0) and "dt = 0.001" in both.toml


def test_a_scene_pickles_as_its_toml():
    scene = gmsm.Scene.builtin("slider_crank").with_values({"analysis.t_end": 0.1})
    back = pickle.loads(pickle.dumps(scene))
    assert back.toml == scene.toml and back.t_end == 0.1
    changed = scene.with_params(dt=0.001, subintervals="auto")
    back = pickle.loads(pickle.dumps(changed))
    assert (back.dt, back.subintervals, back.t_end) == (0.001, "auto", 0.1)
