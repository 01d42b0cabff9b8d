//! The energy audit reports what is in play: the drift of the balance against the energy that
//! moves through the mechanism (not against rounding), the energy dissipated by damping as its
//! own column so that the balance closes, and an energy guard that one stiff link cannot blind.

use crate::common;

use common::{col, run, scene};
use gmsm_mechanism::scene::from_toml;
use gmsm_mechanism::stepping::diagnostics::energy_guard_floor;

/// `m g L / 2` of the shipped strip pendulum (aluminium, 1 m x 20 x 2 mm).
fn strip_mgl_2() -> f64 {
    2700.0 * 0.02 * 0.002 * 1.0 * 9.81 * 0.5
}

#[test]
fn a_pendulums_drift_is_measured_against_the_energy_in_play() {
    // Released from rest with no energy at t = 0: the scale was 2.2e-308 J before, and the
    // "relative drift" 1e303.
    let r = run(scene("flexible_pendulum", None, Some(2.0)));
    let e = r.energy_drift().unwrap();
    let rel = e.relative().unwrap();
    eprintln!("strip pendulum 0-2 s: drift {:.3e} J, {rel:.2e} of {:.4e} J in play", e.drift, e.in_play);
    assert!((e.in_play / strip_mgl_2() - 1.0).abs() < 1e-3, "in play {} vs m g L / 2", e.in_play);
    assert!(rel.abs() < 1e-4, "{rel:e}");
    assert!(e.dissipated.is_none() && !r.columns.iter().any(|c| c == "energy.damping"));
}

#[test]
fn damping_is_its_own_column_and_closes_the_balance() {
    let text = gmsm_mechanism::builtin::text("flexible_pendulum")
        .unwrap()
        .replace("section = \"strip\"", "section = \"strip\"\ndamping = [0.05, 0.05]")
        .replace("t_end = 5.0", "t_end = 2.0");
    let r = run(from_toml(&text, "<damped strip>").unwrap());
    let (total, damping) = (col(&r, "energy.total"), col(&r, "energy.damping"));
    let dissipated = damping[damping.len() - 1];
    let balance: Vec<f64> = total.iter().zip(&damping).map(|(t, d)| t + d).collect();
    let worst = balance.iter().fold(0.0f64, |m, b| m.max((b - balance[0]).abs()));
    eprintln!(
        "damped strip 0-2 s: dissipated {dissipated:.4e} J ({:.1} % of m g L / 2), balance kept to {:.2e} of it",
        100.0 * dissipated / strip_mgl_2(),
        worst / dissipated
    );
    assert!(damping.windows(2).all(|w| w[1] >= w[0]), "dissipation never decreases");
    assert!(dissipated > 0.1 * strip_mgl_2(), "a visible share is dissipated: {dissipated:e}");
    assert!(worst < 1e-3 * dissipated, "the balance closes: {worst:e}");
    assert_eq!(r.energy_drift().unwrap().dissipated, Some(dissipated));
}

#[test]
fn one_stiff_link_does_not_blind_the_energy_guard() {
    // A flexible arm carrying a stiff payload link (E = 7e14): Σ EI/L is 9e7 J, and the guard's
    // old floor of 1e-6 of it (93 J) was above all the energy this mechanism ever has.
    let text = r#"
[scene]
name = "arm_payload"
[analysis]
t_end = 1.0
dt = 0.005
gravity = [0.0, -9.81]
[materials.al]
E = 70e9
rho = 2700.0
[materials.stiff]
E = 7e14
rho = 7800.0
[sections.strip]
rectangle = { b = 0.02, t = 0.002 }
[sections.block]
rectangle = { b = 0.02, t = 0.02 }
[[links]]
name = "arm"
length = 0.8
material = "al"
section = "strip"
start = [0.0, 0.0]
[[links]]
name = "payload"
length = 0.1
material = "stiff"
section = "block"
start = [0.8, 0.0]
[[joints]]
name = "pivot"
kind = "ground"
ends = ["arm.start"]
rotation = "free"
[[joints]]
name = "mount"
kind = "weld"
ends = ["arm.end", "payload.start"]
[[joints]]
name = "tip"
kind = "free"
ends = ["payload.end"]
"#;
    let model = from_toml(text, "<arm>").unwrap();
    // The energy in play: the drop of the mechanism's centre of mass over 0.1 s of free fall
    // is already far above the floor.
    let arm_mass = 2700.0 * 0.02 * 0.002 * 0.8 + 7800.0 * 0.02 * 0.02 * 0.1;
    let floor = energy_guard_floor(&model);
    eprintln!("arm with stiff payload: guard floor {floor:.2e} J, m g L {:.2e} J", arm_mass * 9.81 * 0.9);
    assert!(floor < 1e-3 * arm_mass * 9.81 * 0.9, "{floor:e}");
    let r = run(model);
    assert!(r.energy_drift().unwrap().relative().unwrap().abs() < 1e-3);
}

#[test]
fn a_scene_that_names_no_integrator_runs_the_flexible_pendulum() {
    // The shipped strip pendulum names no integrator; undamped Newmark (the old default) stopped
    // it with "energy balance broken" at 1.95 s.
    let m = scene("flexible_pendulum", None, None);
    assert_eq!(m.analysis.integrator, gmsm_mechanism::model::DEFAULT_INTEGRATOR);
    let r = run(m);
    assert_eq!(r.stats.steps, 1000);
    let y = col(&r, "tip.y");
    assert!(y.iter().any(|&v| v < -0.99), "the tip swings through the bottom");
}
