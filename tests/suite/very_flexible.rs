//! The very flexible pendulum of the ANCF literature (Berzeri and Shabana 2000; the shipped
//! `very_flexible_pendulum`): E = 0.7 MPa, so soft that the consistent-start pre-step used to be
//! unsolvable (its u-ODE's axial exponent `L (ρA c/EA)^{1/2}` was left out of the stiffness, and
//! at τ = dt/512 no grid resolves it). Run here at the cheaper settings its scene file names
//! (dt = 1e-3, step = 1e-3); the convergence study over 0-2 s is in docs/benchmarks.md.

use crate::common;

use common::{col, run, scene};
use gmsm_mechanism::model::Subintervals;

const G: f64 = 9.81;
const LENGTH: f64 = 1.2;

#[test]
fn the_very_flexible_pendulum_falls_freely_until_the_axial_wave_arrives_and_keeps_its_energy() {
    let mut m = scene("very_flexible_pendulum", Some(1e-3), Some(0.6));
    m.analysis.step = 1e-3;
    m.analysis.subintervals = Subintervals::Count(200);
    let (rho_a, ea) = (m.links[0].props.rho_a, m.links[0].props.ea);
    let r = run(m);
    let (t, x, y, e) = (col(&r, "t"), col(&r, "tip.x"), col(&r, "tip.y"), col(&r, "tip.e"));
    let total = col(&r, "energy.total");
    // Nothing holds the tip until the axial wave from the pin reaches it at L / c: until then it
    // falls exactly as a free body, y = -g t²/2, and has not moved along x (a start without the
    // consistent initial accelerations lags by a step).
    let arrival = LENGTH / (ea / rho_a).sqrt();
    assert!((0.10..0.11).contains(&arrival), "{arrival}");
    for k in 0..t.len() {
        if t[k] > 0.0 && t[k] < 0.95 * arrival {
            let free = -0.5 * G * t[k] * t[k];
            assert!((y[k] / free - 1.0).abs() < 1e-9, "t = {}: tip y {} against {free}", t[k], y[k]);
            assert!((x[k] - LENGTH).abs() < 1e-6, "t = {}: tip x {}", t[k], x[k]);
        }
    }
    let after = t.iter().position(|&s| s >= 1.4 * arrival).unwrap();
    assert!(x[after] < LENGTH - 1e-3, "the tip has not been pulled in after the wave: {}", x[after]);
    // Down to the bottom of the first swing: the rod stretches by more than a tenth of its
    // length, and the energy balance holds to 1e-3 of m g L / 2 (70 J).
    let mgl2 = rho_a * LENGTH * G * LENGTH / 2.0;
    let drift = total.iter().map(|v| (v - total[0]).abs()).fold(0.0, f64::max) / mgl2;
    let stretch = e.iter().fold(0.0f64, |m, v| m.max(*v)) / LENGTH;
    eprintln!(
        "L/c = {arrival:.4} s; to 0.6 s: energy balance {drift:.1e} of m g L / 2, largest stretch {stretch:.3}"
    );
    assert!(drift < 1e-3, "{drift:e}");
    assert!(stretch > 0.1, "{stretch}");
}

#[test]
fn the_very_flexible_pendulum_converges_in_the_time_step() {
    // The tip at t = 0.3 s for dt, dt/2 and dt/4 (N and step fixed): the differences fall
    // about fourfold, second order (0-1 s in the study: 7.0e-3, 2.1e-3, 5.2e-4 m against
    // dt = 1.25e-4 for dt = 1e-3, 5e-4, 2.5e-4).
    let tip = |dt: f64| {
        let mut m = scene("very_flexible_pendulum", Some(dt), Some(0.3));
        m.analysis.step = 5e-4;
        m.analysis.subintervals = Subintervals::Count(300);
        let r = run(m);
        let (x, y) = (col(&r, "tip.x"), col(&r, "tip.y"));
        (*x.last().unwrap(), *y.last().unwrap())
    };
    let (a, b, c) = (tip(2e-3), tip(1e-3), tip(5e-4));
    let (d1, d2) = ((a.0 - b.0).hypot(a.1 - b.1), (b.0 - c.0).hypot(b.1 - c.1));
    eprintln!("tip at 0.3 s: {a:?} {b:?} {c:?}; differences {d1:.2e} then {d2:.2e} (ratio {:.2})", d1 / d2);
    assert!(d1 / d2 > 2.5, "{d1:e} then {d2:e}");
}

#[test]
fn a_held_very_soft_cantilever_is_released_with_the_substeps_its_grid_resolves() {
    // The same rod clamped, without gravity, its tip held up by 5 cm before t = 0: the release
    // sub-steps used to start at dt/64, where the axial exponent (λ ∝ 1/h) left the grid a
    // singular shooting matrix; now they start at the shortest sub-step the grid resolves.
    let text = gmsm_mechanism::builtin::text("very_flexible_pendulum")
        .unwrap()
        .replace("rotation = \"free\"", "rotation = \"clamped\"")
        .replace("gravity = [0.0, -9.81]", "gravity = [0.0, 0.0]")
        + "\n[[initial.hold]]\nat = \"rod.end\"\ndy = 0.05\n";
    let mut m =
        gmsm_mechanism::scene::from_toml(&text, "held soft cantilever").unwrap_or_else(|e| panic!("{e}"));
    (m.analysis.dt, m.analysis.t_end, m.analysis.step) = (1e-3, 0.2, 1e-3);
    m.analysis.subintervals = Subintervals::Count(200);
    let ei = m.links[0].props.ei;
    let r = run(m);
    let (strain, total) = (col(&r, "energy.strain"), col(&r, "energy.total"));
    // Held: the strain energy of a tip deflection δ, 3 EI δ² / (2 L³) (linear; δ/L = 4 %).
    let delta = 0.05;
    let linear = 3.0 * ei * delta * delta / (2.0 * LENGTH.powi(3));
    assert!((strain[0] / linear - 1.0).abs() < 1e-2, "{} against {linear}", strain[0]);
    let drift = total.iter().map(|v| (v - total[0]).abs()).fold(0.0, f64::max) / strain[0];
    eprintln!(
        "held soft cantilever: strain {:.4e} J (linear {linear:.4e}), balance {drift:.1e} to 0.2 s",
        strain[0]
    );
    assert!(drift < 1e-3, "{drift:e}");
}
