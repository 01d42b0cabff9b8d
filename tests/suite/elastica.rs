//! The large-deflection cantilever (inextensible elastica) against Bisshopp and Drucker's
//! elliptic-integral solution: accuracy, fourth-order convergence in the RK4 step, the effect
//! of the number of subintervals, dense vs sparse, analytic vs finite-difference Jacobians, and
//! honest failure.

use gmsm_core::{
    Error, Failure, LinearSolverKind, MultipleShooting, Newton, NewtonOptions, NonlinearProblem,
    ShootingOptions, SolveStats,
};
use gmsm_mechanism::reference::elastica_tip_force;
use gmsm_mechanism::samples::Elastica;

/// Tip `(x, y)`, the converged unknowns and the Newton statistics.
type Solved = ((f64, f64), Vec<f64>, SolveStats);

/// Solves from the straight, unloaded guess; returns the tip `(x, y)`, the unknowns and stats.
fn solve(beam: Elastica, subintervals: usize, max_step: f64, opts: NewtonOptions) -> Result<Solved, Error> {
    let sys = [beam];
    let mut problem = MultipleShooting::new(&sys, &beam, ShootingOptions { subintervals, max_step })?;
    let mut x = problem.guess_from(|u, q| q.copy_from_slice(&[0.0, 0.0, u, 0.0]));
    let stats = Newton::new(opts)?.solve(&mut problem, &mut x)?;
    let tip = problem.end_state(&x)?;
    Ok(((tip[2], tip[3]), x, stats))
}

#[test]
fn tip_matches_the_elliptic_integral_solution() {
    for alpha in [1.0, 2.0, 10.0] {
        let exact = elastica_tip_force(alpha).unwrap();
        let ((x, y), _, stats) =
            solve(Elastica::tip_force(alpha), 5, 0.005, NewtonOptions::default()).unwrap();
        let err = (x - exact.x).abs().max((y - exact.y).abs());
        eprintln!(
            "α = {alpha:>4}: tip ({x:.10}, {y:.10}), error {err:.2e}, {} Newton steps",
            stats.iterations
        );
        assert!(err <= 1e-8, "α = {alpha}: error {err:e}");
    }
}

#[test]
fn error_falls_sixteen_fold_per_halving_of_the_step() {
    for alpha in [1.0, 2.0, 10.0] {
        let exact = elastica_tip_force(alpha).unwrap();
        let errors: Vec<f64> = [0.05, 0.025, 0.0125, 0.00625]
            .iter()
            .map(|&d| {
                let ((x, y), _, _) =
                    solve(Elastica::tip_force(alpha), 5, d, NewtonOptions::default()).unwrap();
                (x - exact.x).hypot(y - exact.y)
            })
            .collect();
        for w in errors.windows(2) {
            let ratio = w[0] / w[1];
            eprintln!("α = {alpha:>4}: error {:.3e} -> {:.3e}, ratio {ratio:.2}", w[0], w[1]);
            assert!((13.0..=19.0).contains(&ratio), "α = {alpha}: ratio {ratio} from {errors:?}");
        }
    }
}

#[test]
fn number_of_subintervals_changes_convergence_not_the_answer() {
    // α = 10 from the straight guess. With N = 1 the problem is a scalar root search in ψ'(0)
    // whose residual ψ'(1) is far from linear: the first Newton step overshoots (ψ'(0) = 10
    // against the true 4.45) and the line search stalls in a local minimum of the residual.
    // More subintervals make each march short and the equations nearly linear in the unknowns.
    // Whatever N, the outcome is either the right tip or a typed non-convergence error.
    let exact = elastica_tip_force(10.0).unwrap();
    let mut converged = Vec::new();
    for n in [1, 2, 5, 20] {
        match solve(Elastica::tip_force(10.0), n, 0.005, NewtonOptions::default()) {
            Ok(((x, y), _, stats)) => {
                let err = (x - exact.x).hypot(y - exact.y);
                eprintln!(
                    "N = {n:>2}: converged in {} iterations ({} backtracks, {} Jacobians), tip error {err:.1e}",
                    stats.iterations, stats.backtracks, stats.jacobian_evaluations
                );
                assert!(err < 1e-8, "N = {n}: converged to a wrong tip, error {err:e}");
                converged.push(n);
            }
            Err(Error::NotConverged(nc)) => eprintln!("N = {n:>2}: failed: {nc}"),
            Err(e) => panic!("N = {n}: unexpected error kind {e:?}"),
        }
    }
    assert!(converged.contains(&5) && converged.contains(&20), "converged for N in {converged:?}");
}

#[test]
fn a_failed_solve_is_an_error_with_the_last_iterate_not_a_wrong_answer() {
    let opts = NewtonOptions { max_iterations: 2, ..Default::default() };
    let err = solve(Elastica::tip_force(10.0), 5, 0.005, opts).unwrap_err();
    let nc = err.not_converged().unwrap_or_else(|| panic!("expected NotConverged, got {err:?}"));
    assert_eq!(nc.reason, Failure::MaxIterations);
    assert_eq!(nc.iterations, 2);
    assert!(nc.residual > 1e-10 && nc.residual.is_finite());
    assert_eq!(nc.last_iterate.len(), 4 * 5);
    assert!(err.to_string().contains("2 iterations"), "{err}");
    // The last iterate really is not a solution.
    let beam = Elastica::tip_force(10.0);
    let sys = [beam];
    let mut problem =
        MultipleShooting::new(&sys, &beam, ShootingOptions { subintervals: 5, max_step: 0.005 }).unwrap();
    let mut r = vec![0.0; 20];
    problem.residual(&nc.last_iterate, &mut r).unwrap();
    let norm = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!((norm - nc.residual).abs() <= 1e-12 * norm, "{norm} vs {}", nc.residual);
}

#[test]
fn dense_sparse_and_block_paths_give_the_same_solution() {
    let mut sols = Vec::new();
    for kind in [LinearSolverKind::Dense, LinearSolverKind::Sparse, LinearSolverKind::Bordered] {
        let opts = NewtonOptions { linear_solver: kind, ..Default::default() };
        let (_, x, stats) = solve(Elastica::tip_force(10.0), 20, 0.005, opts).unwrap();
        assert_eq!(stats.linear_solver, Some(kind));
        sols.push(x);
    }
    for (other, name) in [(&sols[1], "sparse"), (&sols[2], "block")] {
        let diff = sols[0].iter().zip(other).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(diff <= 1e-10, "dense vs {name} differ by {diff:e}");
    }
}

#[test]
fn shooting_jacobian_matches_finite_differences_of_the_residual() {
    let beam = Elastica { fx: -2.0, fy: 6.0, moment: 0.5, finite_difference: false };
    let sys = [beam];
    let mut problem =
        MultipleShooting::new(&sys, &beam, ShootingOptions { subintervals: 3, max_step: 0.01 }).unwrap();
    let n = problem.len();
    let x: Vec<f64> = (0..n).map(|i| 0.1 * ((i * 7 % 5) as f64) - 0.2).collect();
    let pattern = problem.jacobian_pattern();
    let (mut r, mut vals) = (vec![0.0; n], vec![0.0; pattern.len()]);
    problem.residual_and_jacobian(&x, &mut r, &mut vals).unwrap();
    let mut analytic = vec![0.0; n * n];
    for (&(i, j), v) in pattern.iter().zip(&vals) {
        analytic[i * n + j] += v;
    }
    let h = 1e-6;
    let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[j] += h;
        xm[j] -= h;
        problem.residual(&xp, &mut rp).unwrap();
        problem.residual(&xm, &mut rm).unwrap();
        for i in 0..n {
            let fd = (rp[i] - rm[i]) / (2.0 * h);
            assert!((analytic[i * n + j] - fd).abs() < 1e-7, "J[{i},{j}] = {} vs {fd}", analytic[i * n + j]);
        }
    }
}

#[test]
fn finite_difference_and_analytic_jacobians_reach_the_same_solution() {
    let analytic = solve(Elastica::tip_force(2.0), 4, 0.01, NewtonOptions::default()).unwrap();
    let fd_beam = Elastica { finite_difference: true, ..Elastica::tip_force(2.0) };
    let fd = solve(fd_beam, 4, 0.01, NewtonOptions::default()).unwrap();
    let diff = analytic.1.iter().zip(&fd.1).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(diff <= 1e-10, "{diff:e}");
    // Finite differences cost four extra right-hand sides per stage for this 4-state system.
    assert!(fd.2.rhs_evaluations > 3 * analytic.2.rhs_evaluations);
}

#[test]
fn work_counts_are_exact() {
    // N = 5, d = 0.005: every march covers [0, 1] in 200 RK4 steps of 4 stages.
    let ((_, _), _, s) = solve(Elastica::tip_force(10.0), 5, 0.005, NewtonOptions::default()).unwrap();
    assert_eq!(s.rhs_evaluations, 800 * (s.residual_evaluations + s.jacobian_evaluations) as u64);
    assert_eq!(s.factorizations, s.jacobian_evaluations);
    assert_eq!(s.residual_evaluations, s.iterations + s.backtracks);
}

#[test]
fn an_end_moment_of_two_pi_rolls_the_beam_into_a_full_circle() {
    // ψ = m u, so the tip returns to the root with ψ(1) = 2π.
    let m = std::f64::consts::TAU;
    let beam = Elastica::end_moment(m);
    let sys = [beam];
    let mut problem =
        MultipleShooting::new(&sys, &beam, ShootingOptions { subintervals: 4, max_step: 0.005 }).unwrap();
    let mut x = problem.guess_from(|u, q| q.copy_from_slice(&[0.0, 0.0, u, 0.0]));
    Newton::new(NewtonOptions::default()).unwrap().solve(&mut problem, &mut x).unwrap();
    let tip = problem.end_state(&x).unwrap();
    assert!((tip[0] - m).abs() < 1e-12, "tip angle {}", tip[0]);
    // RK4 on x' = cos(m u) with d = 0.005: error ~ (m d)^4 / 2880 ≈ 3e-10.
    assert!(tip[2].abs() < 1e-9 && tip[3].abs() < 1e-9, "tip ({}, {})", tip[2], tip[3]);
}
