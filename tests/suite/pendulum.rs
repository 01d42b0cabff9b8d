//! Rigid-body limit with gravity: a stiff link pinned to the ground, released horizontal at
//! rest, swings like a rigid uniform rod. Gravity acts at t = 0, so this also checks the
//! consistent start (zero initial accelerations would lag by about Δt/2, a first-order error).

use crate::common;

use common::OneLink;

use gmsm_mechanism::stepping::Simulation;

fn scene(dt: f64) -> String {
    let analysis = format!(
        "t_end = 0.3\ndt = {dt}\nintegrator = {{ kind = \"generalized_alpha\", rho_inf = 0.9 }}\n\
         subintervals = 10\ngravity = [0.0, -9.81]"
    );
    OneLink {
        tables: "[[probes]]\nname = \"root\"\nat = \"rod.start\"\nquantities = [\"psi\"]".into(),
        ..OneLink::pendulum("pendulum", analysis)
    }
    .toml()
}

/// Rigid uniform rod: θ̈ = −(3g / 2L) cos θ, θ from the horizontal, RK4 with tiny steps.
fn rigid_angle(t_end: f64, l: f64) -> f64 {
    let f = |_t: f64, z: [f64; 2]| [z[1], -1.5 * 9.81 / l * z[0].cos()];
    let n = 30_000;
    let h = t_end / n as f64;
    (0..n).fold([0.0, 0.0], |z, k| common::rk4_step(&f, k as f64 * h, z, h))[0]
}

#[test]
fn a_stiff_pinned_link_swings_like_a_rigid_rod_with_second_order_error() {
    let exact = rigid_angle(0.3, 0.5);
    let errors: Vec<f64> = [0.01, 0.005]
        .iter()
        .map(|&dt| {
            let model = gmsm_mechanism::scene::from_toml(&scene(dt), "<pendulum>").unwrap();
            let mut sim = Simulation::new(model).unwrap();
            let r = sim.run(None).unwrap();
            let psi = *r.column("root.psi").unwrap().last().unwrap();
            let energy = r.column("energy.total").unwrap();
            let drift = energy.iter().fold(0.0f64, |m, e| m.max((e - energy[0]).abs()));
            eprintln!(
                "dt = {dt}: angle {psi:.6} rad vs rigid {exact:.6}, error {:.2e}; energy drift {drift:.2e} J",
                (psi - exact).abs()
            );
            (psi - exact).abs()
        })
        .collect();
    assert!(errors[1] < 2e-3, "error {}", errors[1]);
    let ratio = errors[0] / errors[1];
    eprintln!("halving dt: error ratio {ratio:.2}");
    assert!(ratio > 3.0, "second order expected, ratio {ratio}");
}
