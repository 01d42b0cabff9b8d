//! Statics through the full link model, joint library and scene parser, against closed forms.

use gmsm_mechanism::builtin;
use gmsm_mechanism::reference::elastica_tip_force;
use gmsm_mechanism::scene::from_toml;
use gmsm_mechanism::statics::solve_static;

#[test]
fn a_heavier_tip_force_of_twenty_still_matches() {
    // P L²/EI = 20: past the shipped scene's 10, from the straight guess.
    let text = builtin::text("cantilever").unwrap().replace("13.333333333333334", "26.666666666666668");
    let model = from_toml(&text, "<cantilever 20>").unwrap();
    let l = model.links[0].props.length;
    let r = solve_static(&model).unwrap();
    let exact = elastica_tip_force(20.0).unwrap();
    let err =
        (r.probe("tip.x").unwrap() / l - exact.x).abs().max((r.probe("tip.y").unwrap() / l - exact.y).abs());
    eprintln!("cantilever P L²/EI = 20: tip error {err:.2e} L (tip at {:.6}, {:.6} L)", exact.x, exact.y);
    assert!(err <= 1e-8, "{err:e}");
}

#[test]
fn shipped_cantilever_matches_bisshopp_drucker() {
    let model = builtin::load("cantilever").unwrap();
    let l = model.links[0].props.length;
    let r = solve_static(&model).unwrap();
    let exact = elastica_tip_force(10.0).unwrap();
    let (x, y) = (r.probe("tip.x").unwrap() / l, r.probe("tip.y").unwrap() / l);
    let err = (x - exact.x).abs().max((y - exact.y).abs());
    eprintln!("cantilever P L²/EI = 10: tip ({x:.10}, {y:.10}) L, error {err:.2e} L");
    assert!(err <= 1e-8, "error {err:e}");
    assert!((r.probe("tip.psi").unwrap() - exact.angle).abs() <= 1e-8);
}

/// A single clamped link with a loaded free end, as scene text.
fn one_link(force: &str, moment: &str, axial: bool) -> String {
    format!(
        r#"
[scene]
name = "bar"
[analysis]
kind = "static"
subintervals = 4
[materials.m]
E = 1e7
rho = 1000.0
[sections.s]
A = 1e-4
I = 1e-9
[[links]]
name = "bar"
length = 1.0
material = "m"
section = "s"
start = [0.0, 0.0]
axial = {axial}
[[joints]]
name = "root"
kind = "ground"
ends = ["bar.start"]
rotation = "clamped"
[[joints]]
name = "tip"
kind = "free"
ends = ["bar.end"]
force = {force}
moment = {moment}
[[probes]]
name = "tip"
at = "bar.end"
quantities = ["x", "y", "psi"{extra}]
"#,
        extra = if axial { ", \"e\"" } else { "" }
    )
}

#[test]
fn an_end_moment_of_two_pi_rolls_the_link_into_a_circle() {
    // EI = 0.01 N m², L = 1: M = 2π EI / L.
    let m = std::f64::consts::TAU * 0.01;
    let model = from_toml(&one_link("[0.0, 0.0]", &m.to_string(), false), "<circle>").unwrap();
    let r = solve_static(&model).unwrap();
    let (x, y, psi) = (r.probe("tip.x").unwrap(), r.probe("tip.y").unwrap(), r.probe("tip.psi").unwrap());
    eprintln!("full circle: tip ({x:.3e}, {y:.3e}), angle {psi:.12}");
    assert!((psi - std::f64::consts::TAU).abs() < 1e-9);
    assert!(x.abs() < 1e-8 && y.abs() < 1e-8);
}

/// The `deflection` probe at mid-span of a link bent into an arc of angle `θ` by an end moment:
/// the sagitta `(1 − cos θ/2) L/θ` to the right of the chord, from a half turn to past a full
/// one, where the ends meet (the chord has no direction there; it was 5 % off).
#[test]
fn the_deflection_of_a_link_curled_until_its_ends_meet_is_its_sagitta() {
    use std::f64::consts::PI;
    for theta in [PI, 1.5 * PI, 1.98 * PI, 2.0 * PI, 2.4 * PI] {
        let text = one_link("[0.0, 0.0]", &(theta * 0.01).to_string(), false).replace(
            "[[probes]]\nname = \"tip\"",
            "[[probes]]\nname = \"mid\"\nat = { link = \"bar\", u = 0.5 }\nquantities = [\"deflection\"]\n[[probes]]\nname = \"tip\"",
        );
        let r = solve_static(&from_toml(&text, "<arc>").unwrap()).unwrap();
        let (got, sagitta) = (r.probe("mid.deflection").unwrap(), (1.0 - (theta / 2.0).cos()) / theta);
        eprintln!("arc of {:.2} pi: mid-span deflection {got:.9} against -{sagitta:.9}", theta / PI);
        assert!((got + sagitta).abs() < 1e-8, "{got} vs -{sagitta}");
    }
}

#[test]
fn axial_tip_force_stretches_by_f_l_over_ea() {
    // EA = 1e3 N: a 2 N pull stretches the 1 m bar by 2 mm, and the tip moves with it.
    let model = from_toml(&one_link("[2.0, 0.0]", "0.0", true), "<pull>").unwrap();
    assert_eq!(model.links[0].props.dim(), 8);
    let r = solve_static(&model).unwrap();
    let (e, x) = (r.probe("tip.e").unwrap(), r.probe("tip.x").unwrap());
    eprintln!("axial pull: e(1) = {e:.12e} m, x(1) = {x:.12}");
    assert!((e - 2e-3).abs() < 1e-12, "e = {e}");
    assert!((x - 1.002).abs() < 1e-12, "x = {x}");
}

#[test]
fn a_static_scene_that_is_a_mechanism_says_so_and_which_joint_lets_it_move() {
    // Pinned at the root, the cantilever turns freely: the static Jacobian is singular. The
    // message named a missing or repeated boundary condition, and an "initial" static solve.
    let text = builtin::text("cantilever").unwrap().replace("rotation = \"clamped\"", "rotation = \"free\"");
    let e = solve_static(&from_toml(&text, "<pinned cantilever>").unwrap()).unwrap_err().to_string();
    eprintln!("{e}");
    for part in ["static solve failed", "mechanism", "1 free motion", "\"root\" (ground, free rotation)"] {
        assert!(e.contains(part), "{part:?} missing from: {e}");
    }
    assert!(!e.contains("initial static") && !e.contains("boundary condition"), "{e}");
}
