//! Motion inputs: each kind drives a run as its closed form says.

use crate::common;

use common::{col, run};
use gmsm_mechanism::builtin;
use gmsm_mechanism::scene::from_toml;

#[test]
fn an_expression_torque_runs_the_slider_crank_as_the_sine_pulse_does() {
    // The paper's torque M = 0.01 sin(pi t / 1.2) for t < 1.2 s, written as an expression.
    let pulse = builtin::text("slider_crank").unwrap();
    let old = "kind = \"sine_pulse\"\namplitude = 0.01\nhalf_period = 1.2\nuntil = 1.2\n";
    assert!(pulse.contains(old));
    let expression =
        pulse.replace(old, "kind = \"expression\"\nvalue = \"0.01 * sin(pi * t / 1.2) * (t < 1.2)\"\n");
    let a = run(from_toml(pulse, "pulse").unwrap());
    let b = run(from_toml(&expression, "expression").unwrap());
    let (xa, xb) = (col(&a, "slider.x"), col(&b, "slider.x"));
    let worst = xa.iter().zip(&xb).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
    assert!(worst <= 1e-12, "slider x differs by {worst:e}");
    let (wa, wb) = (col(&a, "energy.input_work"), col(&b, "energy.input_work"));
    assert!((wa.last().unwrap() - wb.last().unwrap()).abs() <= 1e-12 * wa.last().unwrap().abs());
}

#[test]
fn a_cycloidal_move_turns_the_hub_rest_to_rest_and_its_work_is_what_the_arm_keeps() {
    // An aluminium strip on a driven hub, turned a quarter turn in 0.5 s by the cycloidal
    // profile phi = A (s - sin(2 pi s) / 2 pi), s = t / T: the hub angle is the profile, and
    // the drive's work is the energy the arm keeps after the move (kinetic + strain).
    let text = r#"
[scene]
name = "hub_move"
[analysis]
t_end = 0.8
dt = 0.002
[materials.al]
E = 70e9
rho = 2700.0
[sections.strip]
rectangle = { b = 0.02, t = 0.005 }
[[links]]
name = "arm"
length = 0.5
material = "al"
section = "strip"
start = [0.0, 0.0]
[[joints]]
name = "hub"
kind = "ground"
ends = ["arm.start"]
rotation = { angle = "move" }
[[joints]]
name = "tip"
kind = "free"
ends = ["arm.end"]
[inputs.move]
kind = "cycloidal"
amplitude = 1.5707963267948966
duration = 0.5
[[probes]]
name = "hub"
at = "arm.start"
quantities = ["psi"]
"#;
    let r = run(from_toml(text, "hub_move").unwrap());
    let (t, psi) = (col(&r, "t"), col(&r, "hub.psi"));
    let (amplitude, duration) = (std::f64::consts::FRAC_PI_2, 0.5);
    for (t, psi) in t.iter().zip(&psi) {
        let s = (t / duration).clamp(0.0, 1.0);
        let phi = amplitude * (s - (std::f64::consts::TAU * s).sin() / std::f64::consts::TAU);
        assert!((psi - phi).abs() < 1e-12, "t = {t}: hub {psi} against {phi}");
    }
    let (total, work) = (col(&r, "energy.total"), col(&r, "energy.input_work"));
    let kept = total.last().unwrap() + work.last().unwrap(); // total = K + S - W
    let w = *work.last().unwrap();
    eprintln!(
        "cycloidal hub move: drive work {w:.4e} J, kept {kept:.4e} J, balance {:.1e}",
        (kept - w).abs() / w.abs()
    );
    assert!(w > 0.0 && (kept - w).abs() < 1e-3 * w, "work {w} against kept {kept}");
}
