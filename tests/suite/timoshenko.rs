//! Paper Example 1: the Timoshenko cantilever (Eq. 13–14) by single shooting.
//!
//! The u-ODE is linear with a nilpotent system matrix (`A⁴ = 0`) and a constant load, so its
//! solution is a quartic polynomial and RK4, whose one-step map is the Taylor series up to
//! fourth order, reproduces it exactly for any step `d`. The comparison with Eq. 14 is
//! therefore at round-off level, and Newton on this linear problem takes exactly one step.

use gmsm_core::{LinearSolverKind, MultipleShooting, Newton, NewtonOptions, ShootingOptions};
use gmsm_mechanism::reference::{TimoshenkoCantilever, timoshenko_cantilever};
use gmsm_mechanism::samples::Timoshenko;

fn beam() -> TimoshenkoCantilever {
    // A stubby beam (L/h ≈ 5) so that shear contributes about a fifth of the tip deflection.
    TimoshenkoCantilever { length: 2.0, ei: 5.0e3, kga: 2.0e4, distributed_load: 300.0, tip_force: -800.0 }
}

#[test]
fn single_shooting_reproduces_eq_14_to_round_off_for_any_step() {
    let b = beam();
    let sys = [Timoshenko(b)];
    let (w_tip, _) = timoshenko_cantilever(&b, b.length);
    let scale = w_tip.abs();
    for d in [1.0, 0.3, 0.07, 0.005, 0.0007] {
        let mut problem =
            MultipleShooting::new(&sys, &sys[0], ShootingOptions { subintervals: 1, max_step: d }).unwrap();
        let mut x = vec![0.0; 4];
        let stats = Newton::new(NewtonOptions::default()).unwrap().solve(&mut problem, &mut x).unwrap();
        // Linear problem: one Jacobian, one factorisation, one step, one trial residual.
        assert_eq!(stats.iterations, 1, "d = {d}: {stats:?}");
        assert_eq!(stats.jacobian_evaluations, 1);
        assert_eq!(stats.factorizations, 1);
        assert_eq!(stats.residual_evaluations, 1);

        let (us, states) = problem.profile(&x).unwrap();
        let mut worst: f64 = 0.0;
        for (u, q) in us.iter().zip(&states) {
            let (w, psi) = timoshenko_cantilever(&b, u * b.length);
            worst = worst.max((q[0] - w).abs() / scale).max((q[2] - psi).abs() / scale);
        }
        let tip = problem.end_state(&x).unwrap();
        let tip_err = (tip[0] - w_tip).abs() / scale;
        eprintln!(
            "d = {d}: tip error {tip_err:.2e}, worst profile error {worst:.2e} (relative to the tip deflection)"
        );
        assert!(tip_err <= 1e-12, "d = {d}: tip error {tip_err:e}");
        assert!(worst <= 1e-12, "d = {d}: profile error {worst:e}");
    }
}

#[test]
fn shear_matters_in_this_beam() {
    // Guards the test above against a beam so slender that shear would go unchecked.
    let b = beam();
    let (w, _) = timoshenko_cantilever(&b, b.length);
    let euler = TimoshenkoCantilever { kga: f64::INFINITY, ..b };
    let (w_euler, _) = timoshenko_cantilever(&euler, b.length);
    assert!(((w - w_euler) / w).abs() > 0.05, "shear share {}", (w - w_euler) / w);
}

#[test]
fn dense_and_sparse_agree_with_more_subintervals() {
    let b = beam();
    let sys = [Timoshenko(b)];
    let mut sols = Vec::new();
    for kind in [LinearSolverKind::Dense, LinearSolverKind::Sparse] {
        let mut problem =
            MultipleShooting::new(&sys, &sys[0], ShootingOptions { subintervals: 8, max_step: 0.01 })
                .unwrap();
        let mut x = vec![0.0; 32];
        let opts = NewtonOptions { linear_solver: kind, ..Default::default() };
        let stats = Newton::new(opts).unwrap().solve(&mut problem, &mut x).unwrap();
        assert_eq!(stats.linear_solver, Some(kind));
        assert_eq!(stats.iterations, 1);
        sols.push(x);
    }
    for (a, b) in sols[0].iter().zip(&sols[1]) {
        assert!((a - b).abs() <= 1e-10 * (1.0 + a.abs()));
    }
}
