//! Newton on small systems: convergence and work counts, reuse, failures, options.

use super::*;
use crate::error::Failure;
use crate::linalg::LinearSolverKind;
/// Rosenbrock-like system with a counter: F = [10(y - x²), 1 - x].
struct Rosen {
    calls: u64,
}
impl NonlinearProblem for Rosen {
    fn len(&self) -> usize {
        2
    }
    fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
        vec![(0, 0), (0, 1), (1, 0)]
    }
    fn residual(&mut self, x: &[f64], r: &mut [f64]) -> Result<(), Error> {
        self.calls += 1;
        r[0] = 10.0 * (x[1] - x[0] * x[0]);
        r[1] = 1.0 - x[0];
        Ok(())
    }
    fn residual_and_jacobian(&mut self, x: &[f64], r: &mut [f64], j: &mut [f64]) -> Result<(), Error> {
        self.residual(x, r)?;
        j.copy_from_slice(&[-20.0 * x[0], 10.0, -1.0]);
        Ok(())
    }
    fn rhs_evaluations(&self) -> u64 {
        self.calls
    }
}

#[test]
fn full_newton_converges_and_counts_work() {
    let mut newton = Newton::new(NewtonOptions::default()).unwrap();
    let mut x = [-1.2, 1.0];
    let s = newton.solve(&mut Rosen { calls: 0 }, &mut x).unwrap();
    assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12);
    assert_eq!(s.factorizations, s.jacobian_evaluations);
    assert!(s.iterations >= 2 && s.iterations <= 15, "{s:?}");
    assert_eq!(s.rhs_evaluations as usize, s.residual_evaluations + s.jacobian_evaluations);
    assert_eq!(s.linear_solver, Some(LinearSolverKind::Dense));
}

#[test]
fn chord_steps_keep_the_jacobian_within_a_solve_and_each_solve_starts_fresh() {
    let opts = NewtonOptions {
        jacobian: JacobianUpdate::Reuse { max_age: 20, max_contraction: 0.9 },
        ..Default::default()
    };
    let mut newton = Newton::new(opts).unwrap();
    let mut x = [0.9, 0.8];
    let first = newton.solve(&mut Rosen { calls: 0 }, &mut x).unwrap();
    assert!(first.jacobian_evaluations < first.iterations, "{first:?}");
    // The next solve, however near, builds its own Jacobian first.
    let mut y = [x[0] + 1e-4, x[1]];
    let second = newton.solve(&mut Rosen { calls: 0 }, &mut y).unwrap();
    assert!(second.jacobian_evaluations >= 1, "{second:?}");
    assert!((y[0] - 1.0).abs() < 1e-9);
}

#[test]
fn failure_carries_iterations_residual_and_last_iterate() {
    let opts = NewtonOptions { max_iterations: 1, ..Default::default() };
    let mut x = [-1.2, 1.0];
    let err = Newton::new(opts).unwrap().solve(&mut Rosen { calls: 0 }, &mut x).unwrap_err();
    let nc = err.not_converged().expect("a Newton failure");
    assert_eq!(nc.reason, Failure::MaxIterations);
    assert_eq!(nc.iterations, 1);
    assert!(nc.residual > 1e-10);
    assert_eq!(nc.last_iterate, x.to_vec());
    assert!(err.to_string().contains("did not converge"), "{err}");
}

#[test]
fn no_root_is_a_line_search_failure() {
    // F(x) = x² + 1 has no real root.
    struct NoRoot;
    impl NonlinearProblem for NoRoot {
        fn len(&self) -> usize {
            1
        }
        fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
            vec![(0, 0)]
        }
        fn residual(&mut self, x: &[f64], r: &mut [f64]) -> Result<(), Error> {
            r[0] = x[0] * x[0] + 1.0;
            Ok(())
        }
        fn residual_and_jacobian(&mut self, x: &[f64], r: &mut [f64], j: &mut [f64]) -> Result<(), Error> {
            self.residual(x, r)?;
            j[0] = 2.0 * x[0];
            Ok(())
        }
    }
    let mut x = [0.5];
    let err = Newton::new(NewtonOptions::default()).unwrap().solve(&mut NoRoot, &mut x).unwrap_err();
    let nc = err.not_converged().unwrap();
    assert!(matches!(nc.reason, Failure::LineSearch | Failure::MaxIterations), "{nc}");
    assert!(nc.residual >= 1.0);
    // Starting on the extremum, the Jacobian is singular: a distinct error.
    let mut x = [0.0];
    let err = Newton::new(NewtonOptions::default()).unwrap().solve(&mut NoRoot, &mut x).unwrap_err();
    assert!(matches!(err, Error::SingularJacobian { iteration: 0, .. }), "{err:?}");
}

#[test]
fn options_are_validated() {
    let bad = [
        NewtonOptions { residual_tol: 0.0, ..Default::default() },
        NewtonOptions { step_tol: f64::NAN, ..Default::default() },
        NewtonOptions { max_iterations: 0, ..Default::default() },
        NewtonOptions { min_step_length: 2.0, ..Default::default() },
        NewtonOptions {
            jacobian: JacobianUpdate::Reuse { max_age: 0, max_contraction: 0.5 },
            ..Default::default()
        },
        NewtonOptions {
            jacobian: JacobianUpdate::Reuse { max_age: 3, max_contraction: 1.5 },
            ..Default::default()
        },
    ];
    for o in bad {
        assert!(matches!(Newton::new(o), Err(Error::InvalidOption { .. })));
    }
    let mut x = [0.0; 3];
    let err =
        Newton::new(NewtonOptions::default()).unwrap().solve(&mut Rosen { calls: 0 }, &mut x).unwrap_err();
    assert!(matches!(err, Error::DimensionMismatch { expected: 2, found: 3, .. }));
}

#[test]
fn min_iterations_steps_from_a_guess_that_already_meets_the_tolerance() {
    // The guess is 1e-11 off the root: within the default tolerance, so no step is taken,
    // unless one is asked for; that step lands on the root to rounding.
    let guess = [1.0 + 1e-12, 1.0 + 2e-12];
    let solve = |min_iterations: usize| {
        let mut newton = Newton::new(NewtonOptions { min_iterations, ..Default::default() }).unwrap();
        let mut x = guess;
        let s = newton.solve(&mut Rosen { calls: 0 }, &mut x).unwrap();
        (s.iterations, x)
    };
    let (none, x0) = solve(0);
    assert_eq!((none, x0), (0, guess));
    let (one, x1) = solve(1);
    assert_eq!(one, 1);
    assert!((x1[0] - 1.0).abs() < 1e-15 && (x1[1] - 1.0).abs() < 1e-15, "{x1:?}");
    let bad = NewtonOptions { min_iterations: 60, ..Default::default() };
    assert!(Newton::new(bad).is_err());
}

/// `F(x) = x³`: Newton converges only linearly to the triple root (`x` by 2/3, `F` by 8/27 a step).
struct Cube;
impl NonlinearProblem for Cube {
    fn len(&self) -> usize {
        1
    }
    fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
        vec![(0, 0)]
    }
    fn residual(&mut self, x: &[f64], r: &mut [f64]) -> Result<(), Error> {
        r[0] = x[0].powi(3);
        Ok(())
    }
    fn residual_and_jacobian(&mut self, x: &[f64], r: &mut [f64], j: &mut [f64]) -> Result<(), Error> {
        self.residual(x, r)?;
        j[0] = 3.0 * x[0] * x[0];
        Ok(())
    }
    fn rhs_evaluations(&self) -> u64 {
        0
    }
}

#[test]
fn a_relative_tolerance_stops_a_poor_guess_sooner_but_never_above_its_cap() {
    let solve = |relative_tol: Option<RelativeTolerance>| {
        let opts =
            NewtonOptions { residual_tol: 1e-15, step_tol: 1e-300, relative_tol, ..Default::default() };
        let mut x = [1.0];
        let s = Newton::new(opts).unwrap().solve(&mut Cube, &mut x).unwrap();
        (s.iterations, s.residual)
    };
    let (tight, r_tight) = solve(None);
    let (loose, r_loose) = solve(Some(RelativeTolerance { fraction: 1e-3, at_most: 1.0 }));
    let (capped, r_capped) = solve(Some(RelativeTolerance { fraction: 1e-3, at_most: 1e-9 }));
    eprintln!(
        "x^3 from 1: {tight} steps to {r_tight:.1e}, relative {loose} to {r_loose:.1e}, capped {capped} to {r_capped:.1e}"
    );
    // 8/27 a step: 29 steps to 1e-15, 6 to 1e-3 of the guess's 1, 18 to the cap 1e-9.
    assert_eq!((tight, loose, capped), (29, 6, 18));
    assert!(r_tight <= 1e-15 && r_loose <= 1e-3 && r_capped <= 1e-9);
}
