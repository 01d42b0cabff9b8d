//! Linear springs and dampers (`[[springs]]`): a rigid bar on a pin held by a spring at its tip
//! (frequency `(k L² / I_O)^(1/2)`, and with a damper the logarithmic decrement), and a slider
//! block on a spring along its guide (`(k / m)^(1/2)`), with their energy audits.

use crate::common;

use std::f64::consts::PI;

use gmsm_mechanism::results::RunResult;

fn run(text: &str) -> RunResult {
    common::run(gmsm_mechanism::scene::from_toml(text, "<springs>").unwrap_or_else(|e| panic!("{e}")))
}

/// The mean period of `y` about zero from its crossings (two per period), linearly interpolated.
fn period_from_crossings(t: &[f64], y: &[f64]) -> f64 {
    let c: Vec<f64> = (1..t.len())
        .filter(|&i| y[i - 1] * y[i] < 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]))
        .collect();
    let periods = (c.len() - 1) / 2;
    (c[2 * periods] - c[0]) / periods as f64
}

/// Peaks (local maxima) of a signal: their times and values.
fn peaks(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    (1..y.len() - 1).filter(|&i| y[i] > y[i - 1] && y[i] >= y[i + 1]).map(|i| (t[i], y[i])).collect()
}

/// A rigid bar 0.5 m of 1 kg pinned at the origin along +x, no gravity, its tip on a spring to
/// the ground point 1 m below it, started turning at 0.1 rad/s.
fn bar_on_a_spring(damping: f64) -> String {
    format!(
        r#"
[scene]
name = "bar_on_a_spring"
[analysis]
t_end = 1.5
dt = 5e-4
integrator = {{ kind = "generalized_alpha", rho_inf = 0.9 }}
subintervals = 1
step = 1.0
[[links]]
name = "bar"
length = 0.5
start = [0.0, 0.0]
rigid = true
mass = 1.0
[[joints]]
name = "pivot"
kind = "ground"
ends = ["bar.start"]
rotation = "free"
[[joints]]
name = "tip"
kind = "free"
ends = ["bar.end"]
[[springs]]
name = "holder"
from = "bar.end"
anchor = [0.5, -1.0]
stiffness = 200.0
damping = {damping}
[[initial.velocity]]
link = "bar"
omega = 0.1
[[probes]]
name = "pivot"
at = "bar.start"
quantities = ["psi"]
"#
    )
}

#[test]
fn a_bar_held_by_a_spring_at_its_tip_oscillates_at_its_linear_frequency_and_balances_energy() {
    let r = run(&bar_on_a_spring(0.0));
    let (t, psi) = (common::col(&r, "t"), common::col(&r, "pivot.psi"));
    let i_o: f64 = 1.0 * 0.25 / 3.0;
    let omega = (200.0 * 0.25 / i_o).sqrt();
    let p = peaks(&t, &psi);
    let period = period_from_crossings(&t, &psi);
    let total = common::col(&r, "energy.total");
    let drift = total.iter().map(|e| (e - total[0]).abs()).fold(0.0, f64::max) / total[0];
    eprintln!(
        "period {period:.6} s vs 2 pi / omega = {:.6} s (relative {:.1e}); amplitude {:.3e} rad vs {:.3e}; energy drift {drift:.1e}",
        2.0 * PI / omega,
        period * omega / (2.0 * PI) - 1.0,
        p[0].1,
        0.1 / omega
    );
    assert!((period * omega / (2.0 * PI) - 1.0).abs() < 1e-4);
    assert!((p[0].1 / (0.1 / omega) - 1.0).abs() < 1e-3);
    assert!(drift < 1e-4, "{drift}");
}

#[test]
fn a_damper_beside_the_spring_gives_the_logarithmic_decrement_and_its_dissipation_balances() {
    let c = 1.0;
    let r = run(&bar_on_a_spring(c));
    let (t, psi) = (common::col(&r, "t"), common::col(&r, "pivot.psi"));
    let i_o: f64 = 1.0 * 0.25 / 3.0;
    let omega = (200.0 * 0.25 / i_o).sqrt();
    let zeta = c * 0.25 / (2.0 * i_o * omega);
    let p = peaks(&t, &psi);
    let measured = (p[0].1 / p[3].1).ln() / 3.0;
    let exact = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
    let (total, damping) = (common::col(&r, "energy.total"), common::col(&r, "energy.damping"));
    let balance =
        total.iter().zip(&damping).map(|(e, d)| (e + d - total[0]).abs()).fold(0.0, f64::max) / total[0];
    eprintln!(
        "zeta {zeta:.4}: decrement {measured:.5} vs {exact:.5} (relative {:.1e}); dissipated {:.1} % of the start; balance {balance:.1e}",
        measured / exact - 1.0,
        100.0 * damping.last().unwrap() / total[0]
    );
    assert!((measured / exact - 1.0).abs() < 2e-3);
    assert!(balance < 1e-3, "{balance}");
}

#[test]
fn a_slider_block_on_a_spring_along_its_guide_oscillates_at_its_linear_frequency() {
    // A block of 0.9 kg on a guide along x, carrying a rigid upright of 0.1 kg (clamped to it),
    // on a spring of 400 N/m to the ground 1 m behind it along the guide, started at 0.2 m/s.
    let text = r#"
[scene]
name = "block_on_a_spring"
[analysis]
t_end = 1.0
dt = 5e-4
integrator = { kind = "generalized_alpha", rho_inf = 0.9 }
subintervals = 1
step = 1.0
[[links]]
name = "upright"
length = 0.2
start = [0.0, 0.0]
angle_deg = 90.0
rigid = true
mass = 0.1
[[joints]]
name = "block"
kind = "slider"
ends = ["upright.start"]
axis = [1.0, 0.0]
rotation = "clamped"
mass = 0.9
[[joints]]
name = "top"
kind = "free"
ends = ["upright.end"]
[[springs]]
name = "return"
from = "upright.start"
anchor = [-1.0, 0.0]
stiffness = 400.0
[[initial.velocity]]
link = "upright"
velocity = [0.2, 0.0]
[[probes]]
name = "block"
at = "upright.start"
quantities = ["x"]
"#;
    let r = run(text);
    let (t, x) = (common::col(&r, "t"), common::col(&r, "block.x"));
    let omega = (400.0f64 / 1.0).sqrt();
    let p = peaks(&t, &x);
    let period = period_from_crossings(&t, &x);
    eprintln!(
        "block: period {period:.6} s vs {:.6} s (relative {:.1e}); amplitude {:.5} m vs {:.5}",
        2.0 * PI / omega,
        period * omega / (2.0 * PI) - 1.0,
        p[0].1,
        0.2 / omega
    );
    assert!((period * omega / (2.0 * PI) - 1.0).abs() < 1e-4);
    assert!((p[0].1 / (0.2 / omega) - 1.0).abs() < 1e-3);
}
