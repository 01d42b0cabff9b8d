//! Every class of bad scene gives a located error, never a panic.

use super::error::SceneError;
use super::{from_file, from_toml};
use crate::builtin;
use crate::inputs::Input;
use crate::joints::check_equation_counts;
use crate::model::{JointKind, Load};

pub(super) fn slider_crank() -> String {
    builtin::text("slider_crank").unwrap().to_string()
}

/// Loads `text` and returns the error message (the test fails if it loads).
fn error_of(text: &str) -> String {
    match from_toml(text, "bad.toml") {
        Ok(_) => panic!("scene should have been rejected:\n{text}"),
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.starts_with("bad.toml: "), "message must name the file: {msg}");
            msg
        }
    }
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "{msg:?} should mention {p:?}");
    }
}

#[test]
fn malformed_toml_gives_line_and_column() {
    let msg = error_of("[scene]\nname = \"x\"\n[analysis\nkind = 1\n");
    assert_mentions(&msg, &["line 3"]);
}

#[test]
fn unknown_keys_are_rejected_by_name() {
    let text = slider_crank().replace("length = 0.2", "length = 0.2\nlenght = 0.3");
    assert_mentions(&error_of(&text), &["lenght", "line"]);
    let text = slider_crank().replace("[analysis]", "[analysis]\nsolver = \"fast\"");
    assert_mentions(&error_of(&text), &["solver"]);
}

#[test]
fn wrong_types_are_located() {
    let text = slider_crank().replace("length = 0.2", "length = \"short\"");
    assert_mentions(&error_of(&text), &["length", "line"]);
}

#[test]
fn non_positive_or_non_finite_properties_name_table_and_field() {
    for (from, to, parts) in [
        ("length = 0.2", "length = -0.2", vec!["links[0] \"crank\"", "length", "-0.2"]),
        ("length = 0.2", "length = nan", vec!["links[0] \"crank\"", "length"]),
        ("E = 70e9", "E = 0.0", vec!["materials.aluminium", "E"]),
        ("rho = 2710.0", "rho = -1.0", vec!["materials.aluminium", "rho"]),
        ("A = 7.225e-5", "A = 0.0", vec!["sections.bar", "A"]),
        ("I = 4.350e-10", "I = inf", vec!["sections.bar", "I"]),
        ("dt = 0.005", "dt = 0.0", vec!["analysis", "dt"]),
        ("t_end = 3.0", "t_end = -1.0", vec!["analysis", "t_end"]),
        ("subintervals = 20", "subintervals = 0", vec!["analysis", "subintervals"]),
        ("step = 0.005", "step = 1.5", vec!["analysis", "step"]),
        ("step = 0.005", "step = 0.005\nstep_cuts = 40", vec!["analysis", "step_cuts"]),
        ("step = 0.005", "step = 0.005\nenergy_guard = -1.0", vec!["analysis", "energy_guard"]),
        (
            "step = 0.005",
            "step = 0.005\nmarch = \"shifting\"",
            vec!["analysis", "march", "\"plain\" or \"shifted\""],
        ),
        // Each number fine, their products out of range (found by the fuzzer: A = 1e308 made
        // every energy NaN).
        ("A = 7.225e-5", "A = 1e308", vec!["links[0] \"crank\"", "E·A = inf", "out of floating-point range"]),
        (
            "I = 4.350e-10",
            "I = 1e300",
            vec!["links[0] \"crank\"", "E·I = inf", "out of floating-point range"],
        ),
        // A subnormal value has lost its digits (found by the fuzzer: A = 1e-308 made a stress inf).
        ("I = 4.350e-10", "I = 1e-320", vec!["sections.bar", "I", "must be at least"]),
    ] {
        let text = slider_crank().replace(from, to);
        assert_ne!(text, slider_crank(), "replacement {from} did not apply");
        assert_mentions(&error_of(&text), &parts);
    }
}

#[test]
fn missing_section_fields_and_unknown_references() {
    let text = slider_crank().replace("I = 4.350e-10\n", "");
    assert_mentions(&error_of(&text), &["sections.bar", "I", "missing"]);
    let text = slider_crank().replace(
        "material = \"aluminium\"\nsection = \"bar\"\nstart = [0.0, 0.0]",
        "material = \"steel\"\nsection = \"bar\"\nstart = [0.0, 0.0]",
    );
    assert_mentions(&error_of(&text), &["links[0]", "material", "steel"]);
    let text = slider_crank().replace("rotation = { torque = \"M\" }", "rotation = { torque = \"Q\" }");
    assert_mentions(&error_of(&text), &["joints[0] \"J1\"", "rotation.torque", "Q"]);
}

#[test]
fn unknown_joint_type() {
    let text = slider_crank().replace("kind = \"pin\"", "kind = \"hinge\"");
    assert_mentions(&error_of(&text), &["joints[1] \"J2\"", "kind", "hinge"]);
}

#[test]
fn link_ends_used_twice_or_not_at_all() {
    let text = slider_crank().replace("ends = [\"rod.start\"]", "ends = [\"crank.end\"]");
    assert_mentions(&error_of(&text), &["crank.end", "already used by joint \"J2\""]);
    let text = slider_crank().replace(
        "[[joints]]\nname = \"J3\"\nkind = \"slider\"\nends = [\"rod.start\"]\naxis = [1.0, 0.0]\n",
        "",
    );
    assert_mentions(&error_of(&text), &["rod.start", "not attached"]);
    let text = slider_crank().replace("ends = [\"rod.start\"]", "ends = [\"rod.middle\"]");
    assert_mentions(&error_of(&text), &["rod.middle", "start", "end"]);
}

#[test]
fn a_mechanism_not_connected_to_ground() {
    let text = slider_crank()
        .replace(
            "kind = \"ground\"\nends = [\"crank.start\"]\nrotation = { torque = \"M\" }",
            "kind = \"free\"\nends = [\"crank.start\"]",
        )
        .replace(
            "kind = \"slider\"\nends = [\"rod.start\"]\naxis = [1.0, 0.0]",
            "kind = \"free\"\nends = [\"rod.start\"]",
        );
    assert_mentions(&error_of(&text), &["not connected to ground", "crank", "rod"]);
}

#[test]
fn duplicate_names_and_bad_probes() {
    let text = slider_crank().replace("name = \"rod\"", "name = \"crank\"");
    assert_mentions(&error_of(&text), &["duplicate link name"]);
    let text = slider_crank().replace("at = { link = \"rod\", u = 0.5 }", "at = { link = \"rod\", u = 1.5 }");
    assert_mentions(&error_of(&text), &["probes[2] \"rod_mid\"", "at.u", "1.5"]);
    let text = slider_crank().replace("at = { link = \"rod\", u = 0.5 }", "at = { link = \"bar\", u = 0.5 }");
    assert_mentions(&error_of(&text), &["probes[2]", "bar"]);
    let text = slider_crank().replace("quantities = [\"psi\"]", "quantities = [\"speed\"]");
    assert_mentions(&error_of(&text), &["quantities[0]", "speed"]);
    let text = slider_crank().replace("quantities = [\"psi\"]", "quantities = [\"y_local\"]");
    assert_mentions(&error_of(&text), &["y_local", "frame"]);
}

#[test]
fn ground_point_must_match_the_link_and_offsets_must_match_the_geometry() {
    let text = slider_crank()
        .replace("rotation = { torque = \"M\" }", "rotation = { torque = \"M\" }\nat = [0.1, 0.0]");
    assert_mentions(&error_of(&text), &["joints[0]", "at"]);
    let text = builtin::text("four_bar").unwrap().replace("start = [0.4, 0.5]", "start = [0.45, 0.5]");
    assert_mentions(&error_of(&text), &["joints[2] \"J3\"", "coincident", "plate"]);
}

#[test]
fn over_and_under_constrained_joints_are_named() {
    // Not reachable from a file (every joint kind brings its own count); models edited in
    // code are checked by the same function.
    let mut m = builtin::load("slider_crank").unwrap();
    m.joints[1].kind = JointKind::Free { force: [Load::None; 2], moment: Load::None, follower: [0.0; 2] };
    let e = SceneError::count("edited", check_equation_counts(&m).unwrap_err());
    assert!(
        matches!(&e, SceneError::ConstraintCount { joint, expected: 6, found: 3, state: "under", .. } if joint == "J2"),
        "{e}"
    );
    assert!(e.to_string().contains("under-constrained"), "{e}");
    check_equation_counts(&builtin::load("four_bar").unwrap()).unwrap();
}

/// The slider crank with its torque `M` replaced by `definition` (TOML lines of `[inputs.M]`
/// and any further input tables).
/// `[inputs.M]` as a sum of every motion input kind (a torque small enough for the crank).
pub(super) const MOTION_INPUTS: &str = "[inputs.M]\nkind = \"sum\"\nof = [\"pulse\", \"move\", \"motor\"]\n\n\
    [inputs.pulse]\nkind = \"expression\"\nvalue = \"0.01 * sin(pi * t / 1.2) * (t < 1.2)\"\n\n\
    [inputs.move]\nkind = \"cycloidal\"\namplitude = 0.002\nduration = 0.5\nstart = 0.1\n\n\
    [inputs.motor]\nkind = \"ramp\"\nrate = 0.001\nstart = 1.0\n";

pub(super) fn crank_with_torque(definition: &str) -> String {
    let text = builtin::text("slider_crank").unwrap();
    let old = "[inputs.M]\nkind = \"sine_pulse\"\namplitude = 0.01\nhalf_period = 1.2\nuntil = 1.2\n";
    assert!(text.contains(old));
    text.replace(old, definition)
}

#[test]
fn motion_input_kinds_load_and_their_mistakes_are_located() {
    let ok = crank_with_torque(MOTION_INPUTS);
    let m = from_toml(&ok, "ok.toml").unwrap_or_else(|e| panic!("{e}"));
    let sum = m.inputs.iter().find(|i| matches!(i, Input::Sum(_))).unwrap();
    // At 0.6 s: the pulse at its peak, the move (0.1-0.6 s) complete, the motor not started.
    let want = 0.01 * (std::f64::consts::PI * 0.6 / 1.2).sin() + 0.002 + 0.0;
    assert!((sum.value(0.6) - want).abs() < 1e-15, "{} vs {want}", sum.value(0.6));
    for (definition, parts) in [
        (
            "[inputs.M]\nkind = \"expression\"\nvalue = \"omega * t\"\n",
            &["inputs.M", "value", "unknown name \"omega\""][..],
        ),
        ("[inputs.M]\nkind = \"expression\"\nvalue = \"-t^2\"\n", &["inputs.M", "value", "minus sign"]),
        ("[inputs.M]\nkind = \"sum\"\nof = [\"M\"]\n", &["inputs.M", "of", "sums itself: M -> M"]),
        ("[inputs.M]\nkind = \"sum\"\nof = [\"N\"]\n", &["inputs.M", "of", "no input \"N\""]),
        ("[inputs.M]\nkind = \"sum\"\nof = []\n", &["inputs.M", "of", "names no input"]),
        ("[inputs.M]\nkind = \"cycloidal\"\namplitude = 1.0\nduration = 0.0\n", &["inputs.M", "duration"]),
        ("[inputs.M]\nkind = \"ramp\"\nrate = nan\n", &["inputs.M", "rate"]),
    ] {
        assert_mentions(&error_of(&crank_with_torque(definition)), parts);
    }
}

/// The slider crank with a body or spring at every joint: hub inertia and a spring to ground,
/// a pin with a mass and a spring between its ends, a slider block.
pub(super) fn crank_with_bodies() -> String {
    slider_crank()
        .replace("rotation = { torque = \"M\" }", "rotation = { torque = \"M\" }\ninertia = 1e-4\nspring = { stiffness = 0.01, damping = 1e-4 }")
        .replace(
            "ends = [\"crank.end\", \"rod.end\"]",
            "ends = [\"crank.end\", \"rod.end\"]\nmass = 0.01\nspring = { stiffness = 0.02, rest_angle = 0.1 }",
        )
        .replace("axis = [1.0, 0.0]", "axis = [1.0, 0.0]\nmass = 0.02")
}

/// Keys no shipped scene uses: a rigid link given its mass and inertia, an initial velocity,
/// a spline torque.
pub(super) const RIGID_AND_SAMPLED: &str = r#"
[scene]
name = "rigid_and_sampled"
[analysis]
t_end = 0.1
dt = 0.005
subintervals = 4
gravity = [0.0, -9.81]
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = { b = 0.02, t = 0.002 }
[[links]]
name = "bar"
length = 0.3
start = [0.0, 0.0]
rigid = true
mass = 0.5
inertia = 0.01
[[links]]
name = "strip"
length = 0.4
material = "steel"
section = "strip"
start = [0.3, 0.0]
load = [0.0, -1.0]
load_end = [0.5, 0.0]
[inputs.M]
kind = "spline"
t = [0.0, 0.05, 0.1, 0.2]
value = [0.0, 0.2, 0.1, 0.0]
[[joints]]
name = "hub"
kind = "ground"
ends = ["bar.start"]
rotation = { torque = "M" }
[[joints]]
name = "elbow"
kind = "pin"
ends = ["bar.end", "strip.start"]
spring = { stiffness = 5.0 }
[[joints]]
name = "tip"
kind = "free"
ends = ["strip.end"]
mass = 0.05
[[initial.velocity]]
link = "bar"
omega = 1.0
[[springs]]
name = "tie"
from = "bar.start"
to = "strip.end"
stiffness = 50.0
damping = 0.1
[[springs]]
name = "return"
from = "strip.end"
anchor = [0.7, -0.5]
stiffness = 20.0
rest_length = 0.45
[[probes]]
name = "tip"
at = "strip.end"
quantities = ["x", "y", "deflection"]
"#;

/// Shapes and section forces: an arc welded to a link of polynomial curvature and one of a
/// curvature table, a section given with its outer fibre, stress probes.
pub(super) const SHAPES: &str = r#"
[scene]
name = "shapes"
[analysis]
kind = "static"
subintervals = 2
stability = true
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = { b = 0.02, t = 0.002 }
[sections.narrow]
rectangle = { b = 0.01, t = 0.0015 }
[sections.tube]
A = 4e-5
I = 1.3e-11
c = 0.001
[[links]]
name = "arc"
length = 0.3
material = "steel"
section = "strip"
section_end = "narrow"
start = [0.0, 0.0]
radius = 0.2
[[links]]
name = "wave"
length = 0.3
material = "steel"
section = "tube"
start = [0.1994989973208109, 0.18585255966645942]
angle = 1.5
curvature = [0.0, -4.0, 2.0]
pressure = 2.0
pressure_end = -1.0
[[links]]
name = "hook"
length = 0.1
material = "steel"
section = "strip"
start = [0.15, 0.42]
angle_deg = 180.0
curvature_table = { u = [0.0, 0.5, 1.0], value = [0.0, 10.0, 20.0] }
[[joints]]
name = "root"
kind = "ground"
ends = ["arc.start"]
rotation = "clamped"
[[joints]]
name = "joint"
kind = "weld"
ends = ["arc.end", "wave.start"]
[[joints]]
name = "bend"
kind = "plate"
ends = ["wave.end", "hook.start"]
rotation = "clamped"
[[joints]]
name = "tip"
kind = "free"
ends = ["hook.end"]
force = [0.5, -2.0]
moment = 0.01
follower = [-0.2, 1.0]
[[loads]]
name = "press"
link = "arc"
u = 0.25
force = [0.0, -1.0]
moment = 0.02
[[loads]]
name = "twist"
link = "hook"
u = 0.5
moment = -0.01
[[probes]]
name = "mid"
at = { link = "wave", u = 0.5 }
quantities = ["axial", "shear", "moment", "stress", "stress_left", "stress_right", "deflection"]
[path]
to = 1.0
step = 0.1
max_points = 4
stop = { output = "mid.moment", min = -1e3, max = 1e3 }
loads = ["press", "tip", "wave"]
"#;

/// Holds on a slider (along its guide) and on a ground support (a settlement), along a path
/// that scales the slider's alone.
pub(super) const HELD: &str = r#"
[scene]
name = "held"
[analysis]
kind = "static"
subintervals = 2
step = 0.01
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
axial = true
[[joints]]
name = "root"
kind = "ground"
ends = ["beam.start"]
rotation = "clamped"
[[joints]]
name = "guide"
kind = "slider"
ends = ["beam.end"]
axis = [0.0, 1.0]
[[initial.hold]]
at = "beam.end"
dy = 0.002
[[initial.hold]]
at = "beam.start"
dy = -0.0005
[path]
to = 1.0
max_points = 4
loads = ["beam.end"]
"#;

/// A floating strip: a free-free beam, for its modes.
pub(super) const FLOATING: &str = r#"
[scene]
name = "floating"
[analysis]
kind = "static"
subintervals = 2
step = 0.01
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = { b = 0.02, t = 0.002 }
[[links]]
name = "float"
length = 0.2
material = "steel"
section = "strip"
start = [0.0, 1.0]
[[joints]]
name = "a"
kind = "free"
ends = ["float.start"]
[[joints]]
name = "b"
kind = "free"
ends = ["float.end"]
"#;

#[test]
fn the_held_scene_loads_and_solves() {
    let m = from_toml(HELD, "ok.toml").unwrap_or_else(|e| panic!("{e}"));
    let r = crate::statics::solve_static(&m).unwrap_or_else(|e| panic!("{e}"));
    assert!(r.unknowns.iter().all(|v| v.is_finite()));
    let m = from_toml(FLOATING, "ok.toml").unwrap_or_else(|e| panic!("{e}"));
    let r = crate::modes::natural_modes(&m, 4).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.modes.iter().filter(|m| m.kind == crate::results::ModeKind::Rigid).count(), 3);
}

#[test]
fn the_shapes_scene_loads_and_solves() {
    let m = from_toml(SHAPES, "ok.toml").unwrap_or_else(|e| panic!("{e}"));
    let r = crate::statics::solve_static(&m).unwrap_or_else(|e| panic!("{e}"));
    assert!(r.probes.iter().all(|(_, v)| v.is_finite()) && r.probes.len() == 7, "{:?}", r.probes);
}

#[test]
fn the_rigid_and_sampled_scene_loads_and_runs() {
    let m = from_toml(RIGID_AND_SAMPLED, "ok.toml").unwrap_or_else(|e| panic!("{e}"));
    assert!(m.links[0].props.rigid && (m.links[0].props.rho_a - 0.5 / 0.3).abs() < 1e-12);
    assert_eq!(m.initial_velocities.len(), 1);
    assert!(matches!(m.inputs[0], Input::Spline(_)));
    assert_eq!(m.springs.len(), 2);
    for (from, to, parts) in [
        ("stiffness = 50.0", "stiffness = -50.0", &["springs[0] \"tie\"", "stiffness", "negative"][..]),
        ("to = \"strip.end\"", "to = \"strip.middle\"", &["springs[0]", "to", "start\" or \"end\""]),
        (
            "to = \"strip.end\"",
            "to = \"strip.end\"\nanchor = [0.0, 1.0]",
            &["springs[0]", "to", "one of them"],
        ),
        ("to = \"strip.end\"", "to = \"bar.start\"", &["springs[0]", "coincide"]),
        ("rest_length = 0.45", "rest_length = -1.0", &["springs[1] \"return\"", "rest_length"]),
        ("name = \"return\"", "name = \"tie\"", &["springs[1]", "name", "unique"]),
    ] {
        assert_mentions(&error_of(&RIGID_AND_SAMPLED.replace(from, to)), parts);
    }
    let r = crate::stepping::Simulation::new(m).unwrap().run(None).unwrap();
    let total = r.column("energy.total").unwrap();
    let work = r.column("energy.input_work").unwrap();
    let scale = r
        .column("energy.kinetic")
        .unwrap()
        .iter()
        .fold(0.0f64, |m, k| m.max(*k))
        .max(work.iter().fold(0.0, |m: f64, w| m.max(w.abs())));
    let drift = total.iter().map(|e| (e - total[0]).abs()).fold(0.0, f64::max) / scale;
    assert!(drift < 1e-2, "energy balance {drift}");
}

#[test]
fn bodies_and_springs_load_and_their_mistakes_are_located() {
    let m = from_toml(&crank_with_bodies(), "ok.toml").unwrap_or_else(|e| panic!("{e}"));
    let (hub, pin, slider) = (&m.joints[0], &m.joints[1], &m.joints[2]);
    assert_eq!(hub.body.map(|b| b.inertia), Some(1e-4));
    assert_eq!(hub.spring.map(|s| (s.stiffness, s.damping, s.rest_angle)), Some((0.01, 1e-4, 0.0)));
    assert_eq!(pin.body.map(|b| b.mass), Some(0.01));
    assert_eq!(pin.spring.map(|s| s.rest_angle), Some(0.1));
    assert_eq!(slider.body.map(|b| b.mass), Some(0.02));
    assert!(m.is_damped());
    check_equation_counts(&m).unwrap();
    let bad = |from: &str, to: &str| error_of(&crank_with_bodies().replace(from, to));
    for (from, to, parts) in [
        ("mass = 0.02", "mass = -1.0", &["joints[2] \"J3\"", "mass", "negative"][..]),
        ("mass = 0.02", "inertia = 1.0", &["J3", "inertia", "without turning"]),
        ("mass = 0.02", "spring = { stiffness = 1.0 }", &["J3", "spring", "pin"]),
        ("mass = 0.01\n", "inertia = 0.01\n", &["J2", "inertia", "weld"]),
        ("stiffness = 0.02, ", "", &["J2", "spring.stiffness", "missing"]),
        ("stiffness = 0.02", "stiffness = 0.02, preload = 1.0", &["J2", "preload"]),
        ("damping = 1e-4", "damping = nan", &["J1", "spring.damping", "finite"]),
        ("inertia = 1e-4", "mass = 1.0", &["J1", "mass", "carried by the ground"]),
        ("rotation = { torque = \"M\" }", "rotation = \"clamped\"", &["J1", "does not move"]),
        ("rotation = { torque = \"M\" }", "rotation = { angle = \"M\" }", &["J1", "prescribes"]),
        (
            "mass = 0.01\n",
            "mass = 0.01\ncenter_of_mass = [0.0, 0.0, 0.0]\n",
            &["J2", "center_of_mass", "planar"],
        ),
    ] {
        assert_mentions(&bad(from, to), parts);
    }
}

#[test]
fn a_missing_file_is_an_io_error() {
    let e = from_file("/nonexistent/scene.toml").unwrap_err();
    assert!(matches!(e, SceneError::Io { .. }));
    assert!(e.to_string().contains("/nonexistent/scene.toml"));
}

#[test]
fn a_hold_on_a_grounded_end_is_rejected_at_load() {
    let text = builtin::text("four_bar")
        .unwrap()
        .replace("at = \"coupler.end\"            # J3", "at = \"left.start\"");
    assert_mentions(&error_of(&text), &["initial.hold", "J1", "support", "static scene"]);
}

#[test]
fn every_vector_has_exactly_two_entries_and_the_error_says_the_model_is_planar() {
    // (replace, with, what the message must also name: the key's line or the key itself)
    let sc = slider_crank();
    let cases = [
        ("[analysis]", "[analysis]\ngravity = [0.0, 0.0, -9.81]", "gravity ="),
        ("start = [0.0, 0.0]", "start = [0.0, 0.0, 0.0]", "start ="),
        ("start = [0.0, 0.0]", "start = [0.0]", "start ="),
        ("angle = 0.0", "angle = 0.0\ndamping = [0.1, 0.1, 0.1]", "damping ="),
        ("axis = [1.0, 0.0]", "axis = [1.0, 0.0, 0.0]", "in `axis`"),
        ("axis = [1.0, 0.0]", "axis = [1.0, 0.0]\nat = [0.6, 0.0, 0.0]", "in `at`"),
        ("rotation = { torque = \"M\" }", "rotation = { torque = \"M\" }\nat = [0.0]", "in `at`"),
        ("kind = \"pin\"", "kind = \"pin\"\nforce = [0.0, 1.0, 0.0]", "in `force`"),
    ];
    for (from, to, names) in cases {
        let text = sc.replacen(from, to, 1);
        assert_ne!(text, sc, "replacement {from} did not apply");
        assert_mentions(&error_of(&text), &["planar", "two entries", names]);
    }
    let plate = sc.replace(
        "kind = \"pin\"",
        "kind = \"plate\"\nrotation = \"free\"\noffsets = [[0.0, 0.0], [0.0, 0.0, 1.0]]",
    );
    assert_mentions(&error_of(&plate), &["planar", "in `offsets`"]);
    let free = builtin::text("cantilever")
        .unwrap()
        .replace("force = [0.0, 13.333333333333334]", "force = [0.0, 13.333333333333334, 0.0]");
    assert_mentions(&error_of(&free), &["planar", "in `force`"]);
}

#[test]
fn values_that_look_like_unit_mistakes_warn_and_name_the_field_and_the_likely_intent() {
    for (name, _) in builtin::SCENES {
        assert_eq!(builtin::load(name).unwrap().warnings, Vec::<String>::new(), "{name}");
    }
    let cantilever = builtin::text("cantilever").unwrap();
    for (from, to, parts) in [
        ("length = 0.5", "length = 500.0", vec!["links[0] \"beam\"", "length", "mm"]),
        ("angle = 0.0", "angle = 90.0", vec!["links[0] \"beam\"", "angle", "angle_deg = 90"]),
        ("E = 200e9", "E = 200.0", vec!["materials.steel", "E", "GPa", "Pa"]),
        ("rho = 7850.0", "rho = 7.85", vec!["materials.steel", "rho", "g/cm³"]),
        ("t = 0.001 }", "t = 0.1 }", vec!["links[0] \"beam\"", "section", "not a slender"]),
        ("step = 0.005", "step = 0.005\ngravity = [0.0, -9810.0]", vec!["analysis", "gravity", "m/s²"]),
    ] {
        let text = cantilever.replace(from, to);
        assert_ne!(text, cantilever, "{from}");
        // A warning, not an error: the scene still loads.
        let m = from_toml(&text, "units.toml").unwrap_or_else(|e| panic!("{e}"));
        let all = m.warnings.join("\n");
        assert_eq!(m.warnings.len(), 1, "{all}");
        assert_mentions(&all, &parts);
        // A scale warning says how to skip the scale checks; an angle or a thick section not.
        let scale = parts[1] != "angle" && parts[1] != "section";
        assert_eq!(all.contains("units = \"none\""), scale, "{all}");
        // In numbers without units only the angle and the slenderness are checked.
        let unit_free = text.replacen("[scene]", "[scene]\nunits = \"none\"", 1);
        let m = from_toml(&unit_free, "units.toml").unwrap_or_else(|e| panic!("{e}"));
        let expected = usize::from(parts[1] == "angle" || parts[1] == "section");
        assert_eq!(m.warnings.len(), expected, "units = none, {from} -> {to}: {:?}", m.warnings);
    }
    let wrong = cantilever.replacen("[scene]", "[scene]\nunits = \"cm\"", 1);
    assert_mentions(&from_toml(&wrong, "units.toml").unwrap_err().to_string(), &["units", "si", "none"]);
}

/// A dynamic scene that gives no `step` has one that follows `dt`, here and under an override
/// of `dt`; a step given by the scene or the override stays as given. Marched plain: the
/// shifted march's rule is the next test's.
#[test]
fn the_step_follows_dt_when_no_step_is_given() {
    use crate::model::{DEFAULT_STEP, Overrides, STEP_PER_LINK_TIME};
    let text = builtin::text("robot_arm_payload_move")
        .unwrap()
        .replace("[analysis]", "[analysis]\nmarch = \"plain\"");
    let arm = from_toml(&text, "<arm>").unwrap();
    // Aluminium 1 m x 50 x 3 mm: EI = 7.875 N m², rho A = 0.405 kg/m.
    let omega = (7.875f64 / 0.405).sqrt();
    let follows = arm.analysis.step_follows_dt.expect("the scene gives no step");
    assert!((follows - omega).abs() < 1e-12 * omega, "{follows}");
    assert_eq!(arm.analysis.step, DEFAULT_STEP, "at its own dt the step is the default");
    let with = |m: &crate::model::Model, dt: f64, step: Option<f64>| {
        let mut m = m.clone();
        let o = Overrides { dt: Some(dt), step, ..Default::default() };
        super::apply_overrides(&mut m, &o, "test").unwrap();
        m.analysis
    };
    let a = with(&arm, 5e-4, None);
    assert!((a.step - STEP_PER_LINK_TIME * omega * 5e-4).abs() < 1e-15, "{}", a.step);
    let a = with(&arm, 5e-4, Some(0.004));
    assert_eq!((a.step, a.step_follows_dt), (0.004, None));
    let four_bar = from_toml(builtin::text("four_bar").unwrap(), "<four_bar>").unwrap();
    assert_eq!(four_bar.analysis.step_follows_dt, None);
    assert_eq!(with(&four_bar, 1e-4, None).step, four_bar.analysis.step);
}

/// Marched shifted (the default), a scene's step follows `dt` at `λ d = 0.85 · 0.354 ≈ 0.3`
/// (λ of the fastest-bending link at `dt`), at most 0.02; with an undamped integrator (marched
/// plain) it is the plain rule's.
#[test]
fn a_shifted_runs_step_follows_its_bending_exponent() {
    use crate::integrator::Scheme;
    use crate::model::{Overrides, SHIFTED_MAX_LAMBDA_STEP, SHIFTED_STEP_SHARE, STEP_PER_LINK_TIME};
    let text = builtin::text("hub_strip_move").unwrap();
    let hub = from_toml(text, "<hub>").unwrap();
    assert_eq!(hub.analysis.march, crate::model::SpaceMarch::shifted(), "the default");
    let omega = hub.analysis.step_follows_dt.expect("the scene gives no step");
    let at = |m: &crate::model::Model, dt: f64| {
        let mut m = m.clone();
        super::apply_overrides(&mut m, &Overrides { dt: Some(dt), ..Default::default() }, "test").unwrap();
        let lambda = m.links[0].props.bending_exponent(Scheme::of(m.analysis.integrator).ca(dt));
        (m.analysis.step, lambda)
    };
    let (d, lambda) = at(&hub, 2.5e-4);
    assert!((lambda * d - SHIFTED_STEP_SHARE * SHIFTED_MAX_LAMBDA_STEP).abs() < 1e-12, "{d} {lambda}");
    assert_eq!(at(&hub, 2e-3).0, 0.02, "capped");
    let (d, lambda) = at(&hub, 1e-5);
    assert!((lambda * d - SHIFTED_STEP_SHARE * SHIFTED_MAX_LAMBDA_STEP).abs() < 1e-12, "{d} {lambda}");
    let plain_rule = |dt: f64| STEP_PER_LINK_TIME * omega * dt;
    let undamped = text.replace("[analysis]", "[analysis]\nintegrator = { kind = \"newmark\" }");
    let undamped = from_toml(&undamped, "<undamped>").unwrap();
    assert!((at(&undamped, 2.5e-4).0 - plain_rule(2.5e-4)).abs() < 1e-15);
}
