//! Reactions in dynamic runs: the torque that drives a slider crank at constant speed, from
//! its first step, under each integrator, against the rigid-body ODE of the same mechanism; and
//! the input work as the time integral of torque times speed.
//!
//! The crank and the rod are rigid, so every position is fixed by the drive and only the
//! accelerations (the time integrator's history) decide the forces. Those are the outputs that a
//! start off the integrator's smooth solution spoils (`Scheme::smooth_offsets`): at dt = 1e-4
//! the default generalized-α read the torque 20 % off for 50 steps, and Newmark 0.5/0.5 let the
//! error grow linearly, to 33 times the torque's amplitude after 0.126 s.

use gmsm_mechanism::accuracy::run_with_error_estimate;
use gmsm_mechanism::results::RunResult;
use gmsm_mechanism::stepping::Simulation;

use crate::common::col;

const CRANK: f64 = 0.15;
const ROD: f64 = 0.30;
const SPEED: f64 = 150.0;
/// The rod's mass: steel, 6 mm round.
const ROD_MASS: f64 = 7870.0 * 2.8274334e-5 * ROD;
const BLOCK: f64 = 0.0334;

/// The shipped flexible slider crank with a rigid rod, under `integrator`, at `dt`.
fn rigid_crank(integrator: &str, dt: f64) -> String {
    let text = gmsm_mechanism::builtin::text("flexible_slider_crank").unwrap();
    let text = text.replace("section = \"rod\"", "section = \"rod\"\nrigid = true");
    let text = text.replace("integrator = { kind = \"generalized_alpha\", rho_inf = 0.9 }", integrator);
    text.replace("dt = 1e-4", &format!("dt = {dt}"))
}

/// The generalized mass `M(θ)` of the rod and the block (the crank's kinetic energy is constant):
/// `K = ½ M(θ) θ̇²`, from the exact kinematics by central differences.
fn generalized_mass(theta: f64) -> f64 {
    let at = |t: f64| {
        let (a, phi) = ([CRANK * t.cos(), CRANK * t.sin()], (-CRANK * t.sin() / ROD).asin());
        let bx = a[0] + ROD * phi.cos();
        [(a[0] + bx) / 2.0, a[1] / 2.0, phi, bx]
    };
    let h = 1e-5;
    let (p, m) = (at(theta + h), at(theta - h));
    let d: Vec<f64> = p.iter().zip(&m).map(|(p, m)| (p - m) / (2.0 * h)).collect();
    ROD_MASS * (d[0] * d[0] + d[1] * d[1]) + ROD_MASS * ROD * ROD / 12.0 * d[2] * d[2] + BLOCK * d[3] * d[3]
}

/// The drive's torque at constant speed: `T θ̇ = dK/dt`, so `T = ½ M'(θ) θ̇²`.
fn torque(t: f64) -> f64 {
    let (theta, h) = (SPEED * t, 1e-3);
    0.5 * (generalized_mass(theta + h) - generalized_mass(theta - h)) / (2.0 * h) * SPEED * SPEED
}

/// The largest error of `hub.M` against [`torque`], over all rows and over the first 50 steps,
/// relative to the torque's amplitude; the amplitude.
fn torque_errors(r: &RunResult) -> (f64, f64, f64) {
    let (t, m) = (col(r, "t"), col(r, "hub.M"));
    let amplitude = t.iter().fold(0.0f64, |a, &t| a.max(torque(t).abs()));
    let errors: Vec<f64> = t.iter().zip(&m).map(|(&t, m)| (m - torque(t)).abs() / amplitude).collect();
    let largest = |e: &[f64]| e.iter().fold(0.0f64, |a, &e| a.max(e));
    (largest(&errors), largest(&errors[..51]), amplitude)
}

#[test]
fn a_crank_driven_at_constant_speed_reports_its_torque_from_the_first_step_under_each_integrator() {
    for (name, integrator, bound) in [
        ("generalized-alpha 0.9", "integrator = { kind = \"generalized_alpha\", rho_inf = 0.9 }", 1e-3),
        ("Newmark 0.5/0.5", "integrator = { kind = \"newmark\", a1 = 0.5, a2 = 0.5 }", 1e-2),
    ] {
        let mut previous: Option<f64> = None;
        for dt in [2e-4, 1e-4, 5e-5] {
            let scene = rigid_crank(integrator, dt);
            let model = gmsm_mechanism::scene::from_toml(&scene, "<rigid slider crank>").unwrap();
            let (r, estimate) =
                run_with_error_estimate(&mut Simulation::new(model).unwrap(), None, |_, _| {});
            let (r, estimate) = (r.unwrap(), estimate.unwrap());
            let (all, first, amplitude) = torque_errors(&r);
            let estimated = estimate.column("hub.M").unwrap().time.unwrap().0 / amplitude;
            eprintln!(
                "{name}, dt = {dt}: hub.M against the rigid-body torque {all:.2e} of its amplitude \
                 ({first:.2e} over the first 50 steps); estimated {estimated:.2e}"
            );
            assert!(all < bound, "{name} at dt = {dt}: the torque is {all:.2e} of its amplitude off");
            assert!(
                all < 3.0 * estimated,
                "{name} at dt = {dt}: the estimate {estimated:.2e} misses {all:.2e}"
            );
            if name.starts_with("generalized") {
                if let Some(p) = previous {
                    assert!(p / all > 3.0, "{name}: second order in dt, got a ratio {:.2}", p / all);
                }
                previous = Some(all);
            }
            // The input work is the time integral of the drive's torque times its speed.
            let (t, m, work) = (col(&r, "t"), col(&r, "hub.M"), col(&r, "energy.input_work"));
            let integral: f64 =
                (1..t.len()).map(|k| 0.5 * (m[k] + m[k - 1]) * SPEED * (t[k] - t[k - 1])).sum();
            let end = *work.last().unwrap();
            let scale = t.iter().map(|&t| torque(t).abs() * SPEED * dt).sum::<f64>();
            eprintln!("  input work {end:.6e} J, the integral of hub.M times the speed {integral:.6e} J");
            assert!((integral - end).abs() < 1e-3 * scale, "input work {end} against {integral}");
        }
    }
}
