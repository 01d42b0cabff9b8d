//! Newton's method with a backtracking line search and Jacobian reuse.
//!
//! A [`NonlinearProblem`] supplies residuals and, on request, residual and Jacobian together (a
//! shooting march produces both in one pass). The Jacobian has a fixed sparsity pattern, so the
//! [`LinearSolver`] does its symbolic work once per pattern.
//!
//! # Convergence
//! An iterate is accepted when the scaled residual's ∞-norm `max_i |r_i| / s_i` (with `s_i`
//! from [`NonlinearProblem::residual_scale`]) is at most
//! [`residual_tol`](NewtonOptions::residual_tol), or when the Newton correction is negligible:
//! `|Δx_i| ≤ step_tol · (|x_i| + s_i)` for every unknown, with `s_i` the problem's
//! [`unknown_scale`](NonlinearProblem::unknown_scale). The second test ends the iteration when
//! the residual has reached its rounding floor (large forces carry rounding far above an
//! absolute tolerance) without pretending that floor is zero. When even a fresh Jacobian's
//! direction cannot decrease the residual and its correction is below
//! [`stagnation_tol`](NewtonOptions::stagnation_tol), the residual is at its rounding floor and
//! the iterate is accepted as well; far from a solution the same situation is a failure.
//!
//! # Jacobian reuse
//! With [`JacobianUpdate::Reuse`] the factorisation is kept while each step still contracts
//! the residual by [`max_contraction`](JacobianUpdate::Reuse::max_contraction) and is younger
//! than `max_age` steps (modified Newton, the cheap cousin of the paper's Broyden updates).
//! With [`reuse_across_solves`](NewtonOptions::reuse_across_solves) the factorisation also
//! survives from one solve to the next, so a sequence of nearby problems (time steps) often
//! needs no Jacobian at all. A stale Jacobian never causes a failure by itself: when the line
//! search finds no decrease with it, a fresh one is built before giving up.

use crate::error::{Error, Failure, NotConverged};
use crate::linalg::{LinearSolver, LinearSolverKind};

/// A square nonlinear system `F(x) = 0` with a Jacobian of fixed sparsity.
pub trait NonlinearProblem {
    /// Number of unknowns (and of equations).
    fn len(&self) -> usize;

    /// `true` for a system without unknowns.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Positions `(row, column)` of the Jacobian's entries; duplicates are summed. The order is
    /// the order in which [`residual_and_jacobian`](Self::residual_and_jacobian) writes values.
    fn jacobian_pattern(&self) -> Vec<(usize, usize)>;

    /// Writes `F(x)` into `r`.
    fn residual(&mut self, x: &[f64], r: &mut [f64]) -> Result<(), Error>;

    /// Writes `F(x)` into `r` and the Jacobian's values, in pattern order, into `jac`.
    fn residual_and_jacobian(&mut self, x: &[f64], r: &mut [f64], jac: &mut [f64]) -> Result<(), Error>;

    /// Typical magnitude of residual row `i` (default 1). Norms of the residual are taken of
    /// `r_i / scale_i`, so that rows in different units (forces, positions, angles) are
    /// measured against what is small *for them*.
    fn residual_scale(&self, i: usize) -> f64 {
        let _ = i;
        1.0
    }

    /// Typical magnitude of unknown `i`, for the step test (default 1).
    fn unknown_scale(&self, i: usize) -> f64 {
        let _ = i;
        1.0
    }

    /// Cumulative count of ODE right-hand-side evaluations, when the problem marches an ODE.
    fn rhs_evaluations(&self) -> u64 {
        0
    }

    /// Block size when the Jacobian has the multiple-shooting structure (see
    /// [`LinearSolverKind::Bordered`]); `None` (the default) for anything else.
    fn block_size(&self) -> Option<usize> {
        None
    }
}

/// When the Jacobian is rebuilt.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum JacobianUpdate {
    /// Full Newton: a fresh Jacobian at every iterate.
    #[default]
    EveryIteration,
    /// Modified Newton: keep the factorisation while it works.
    Reuse {
        /// Rebuild after this many steps with one Jacobian.
        max_age: usize,
        /// Rebuild when a step reduces the residual by less than this factor
        /// (`‖r_new‖ > max_contraction · ‖r_old‖`).
        max_contraction: f64,
    },
}

/// Newton settings. `Default` gives the documented values.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonOptions {
    /// Tolerance on the scaled residual's ∞-norm. Default `1e-10`.
    pub residual_tol: f64,
    /// Relative step tolerance (see the module docs). Default `1e-12`.
    pub step_tol: f64,
    /// Most Newton steps per solve. Default 50.
    pub max_iterations: usize,
    /// Backtracking (halving) line search on the residual norm. Default on. Off: every finite
    /// full step is taken.
    pub line_search: bool,
    /// Smallest step length the line search tries before giving up. Default `1/1024`.
    pub min_step_length: f64,
    /// Stop as diverged when the residual exceeds this multiple of the initial one. Default 1e8.
    pub divergence_factor: f64,
    /// Jacobian rebuild policy. Default [`JacobianUpdate::EveryIteration`].
    pub jacobian: JacobianUpdate,
    /// Keep the factorisation from the previous solve as the starting Jacobian. Default off.
    pub reuse_across_solves: bool,
    /// Stagnation: when no step length decreases the residual even with a fresh Jacobian, but
    /// the full Newton correction is below this (relative, as `step_tol`), the iterate is at the
    /// accuracy rounding allows and is accepted. Default `1e-9`.
    pub stagnation_tol: f64,
    /// Dense, sparse, or chosen by size. Default [`LinearSolverKind::Auto`].
    pub linear_solver: LinearSolverKind,
    /// When a direction came from a kept factorisation (see
    /// [`reuse_across_solves`](Self::reuse_across_solves)), evaluate the full-step trial with
    /// its Jacobian. If the trial is accepted but not converged (the usual case in time
    /// stepping: the kept Jacobian's step gets close, a fresh one finishes), the fresh Jacobian
    /// is then already there and the residual pass that would precede it is saved; when the
    /// trial converges or is rejected, the Jacobian was spent for nothing. Only with
    /// [`JacobianUpdate::EveryIteration`]. Default off.
    pub speculative_jacobian: bool,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            residual_tol: 1e-10,
            step_tol: 1e-12,
            max_iterations: 50,
            line_search: true,
            min_step_length: 1.0 / 1024.0,
            divergence_factor: 1e8,
            jacobian: JacobianUpdate::EveryIteration,
            reuse_across_solves: false,
            stagnation_tol: 1e-9,
            linear_solver: LinearSolverKind::Auto,
            speculative_jacobian: false,
        }
    }
}

impl NewtonOptions {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), Error> {
        let positive = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidOption { field, reason: format!("must be positive and finite, got {v}") })
            }
        };
        positive("residual_tol", self.residual_tol)?;
        positive("step_tol", self.step_tol)?;
        positive("min_step_length", self.min_step_length)?;
        positive("divergence_factor", self.divergence_factor)?;
        positive("stagnation_tol", self.stagnation_tol)?;
        if self.min_step_length > 1.0 {
            return Err(Error::InvalidOption {
                field: "min_step_length",
                reason: format!("must be at most 1, got {}", self.min_step_length),
            });
        }
        if self.max_iterations == 0 {
            return Err(Error::InvalidOption {
                field: "max_iterations",
                reason: "must be at least 1".into(),
            });
        }
        if let JacobianUpdate::Reuse { max_age, max_contraction } = self.jacobian {
            if max_age == 0 {
                return Err(Error::InvalidOption {
                    field: "jacobian.max_age",
                    reason: "must be at least 1".into(),
                });
            }
            if !(max_contraction > 0.0 && max_contraction <= 1.0) {
                return Err(Error::InvalidOption {
                    field: "jacobian.max_contraction",
                    reason: format!("must lie in (0, 1], got {max_contraction}"),
                });
            }
        }
        Ok(())
    }
}

/// Work done by one solve (returned on success, and inside every Newton failure).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolveStats {
    /// Newton steps taken.
    pub iterations: usize,
    /// Residual-only evaluations (line-search trials included).
    pub residual_evaluations: usize,
    /// Residual-and-Jacobian evaluations.
    pub jacobian_evaluations: usize,
    /// LU factorisations.
    pub factorizations: usize,
    /// Step halvings in the line search.
    pub backtracks: usize,
    /// ODE right-hand-side evaluations spent in this solve (when the problem counts them).
    pub rhs_evaluations: u64,
    /// Scaled ∞-norm of the final residual.
    pub residual: f64,
    /// Which linear algebra was used.
    pub linear_solver: Option<LinearSolverKind>,
}

impl std::ops::AddAssign for SolveStats {
    /// Accumulates work counts; the residual and solver kind are taken from `o`.
    fn add_assign(&mut self, o: Self) {
        self.iterations += o.iterations;
        self.residual_evaluations += o.residual_evaluations;
        self.jacobian_evaluations += o.jacobian_evaluations;
        self.factorizations += o.factorizations;
        self.backtracks += o.backtracks;
        self.rhs_evaluations += o.rhs_evaluations;
        self.residual = o.residual;
        self.linear_solver = o.linear_solver.or(self.linear_solver);
    }
}

/// A Newton solver that keeps its factorisation and buffers between solves.
///
/// ```
/// use gmsm_core::{Error, Newton, NewtonOptions, NonlinearProblem};
/// // x² = 2, y = x + 1.
/// struct P;
/// impl NonlinearProblem for P {
///     fn len(&self) -> usize { 2 }
///     fn jacobian_pattern(&self) -> Vec<(usize, usize)> { vec![(0, 0), (1, 0), (1, 1)] }
///     fn residual(&mut self, x: &[f64], r: &mut [f64]) -> Result<(), Error> {
///         r[0] = x[0] * x[0] - 2.0;
///         r[1] = x[1] - x[0] - 1.0;
///         Ok(())
///     }
///     fn residual_and_jacobian(&mut self, x: &[f64], r: &mut [f64], j: &mut [f64]) -> Result<(), Error> {
///         self.residual(x, r)?;
///         j.copy_from_slice(&[2.0 * x[0], -1.0, 1.0]);
///         Ok(())
///     }
/// }
/// let mut x = [1.0, 0.0];
/// let stats = Newton::new(NewtonOptions::default()).unwrap().solve(&mut P, &mut x).unwrap();
/// assert!((x[0] - 2f64.sqrt()).abs() < 1e-10 && stats.iterations <= 6);
/// ```
#[derive(Debug)]
pub struct Newton {
    options: NewtonOptions,
    solver: Option<LinearSolver>,
    pattern: Vec<(usize, usize)>,
    jac_age: usize,
    r: Vec<f64>,
    r_try: Vec<f64>,
    x_try: Vec<f64>,
    dx: Vec<f64>,
    jac: Vec<f64>,
    inv_scale: Vec<f64>,
}

impl Newton {
    /// A solver with validated options.
    pub fn new(options: NewtonOptions) -> Result<Self, Error> {
        options.validate()?;
        Ok(Self {
            options,
            solver: None,
            pattern: Vec::new(),
            jac_age: 0,
            r: Vec::new(),
            r_try: Vec::new(),
            x_try: Vec::new(),
            dx: Vec::new(),
            jac: Vec::new(),
            inv_scale: Vec::new(),
        })
    }

    /// The options in force.
    pub fn options(&self) -> &NewtonOptions {
        &self.options
    }

    /// Changes the residual tolerance (kept factorisations stay valid). A sequence of problems
    /// whose residual scale changes, such as time steps of different length, uses this.
    pub fn set_residual_tol(&mut self, tol: f64) -> Result<(), Error> {
        let mut o = self.options.clone();
        o.residual_tol = tol;
        o.validate()?;
        self.options = o;
        Ok(())
    }

    /// Drops any kept factorisation (e.g. after the problem changed abruptly).
    pub fn forget_jacobian(&mut self) {
        if let Some(s) = &mut self.solver {
            s.invalidate();
        }
    }

    /// Solves `F(x) = 0` in place from the guess in `x`.
    ///
    /// On failure `x` holds the last iterate, which is also inside the error.
    pub fn solve<P: NonlinearProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        x: &mut [f64],
    ) -> Result<SolveStats, Error> {
        let n = problem.len();
        if x.len() != n {
            return Err(Error::DimensionMismatch { what: "Newton unknowns", expected: n, found: x.len() });
        }
        let rhs_start = problem.rhs_evaluations();
        self.prepare(problem, n)?;
        let opts = self.options.clone();
        let mut stats =
            SolveStats { linear_solver: self.solver.as_ref().map(|s| s.kind()), ..Default::default() };
        let finish = |stats: &mut SolveStats, problem: &P, residual: f64| {
            stats.rhs_evaluations = problem.rhs_evaluations() - rhs_start;
            stats.residual = residual;
        };

        let keep = opts.reuse_across_solves && self.solver.as_ref().is_some_and(|s| s.is_factored());
        let mut fresh = !keep;
        if keep {
            problem.residual(x, &mut self.r)?;
            stats.residual_evaluations += 1;
        } else {
            self.refresh(problem, x, &mut stats)?;
        }
        check_residual(&self.r)?;
        let mut norm = inf_norm(&self.r, &self.inv_scale);
        let norm0 = norm;

        loop {
            if norm <= opts.residual_tol {
                finish(&mut stats, problem, norm);
                return Ok(stats);
            }
            if stats.iterations >= opts.max_iterations {
                return Err(self.failure(Failure::MaxIterations, problem, x, stats, norm, rhs_start));
            }
            // Newton direction.
            self.dx.copy_from_slice(&self.r);
            let solved = held(&mut self.solver)?.solve_in_place(&mut self.dx);
            if let Err(e) = solved {
                if fresh {
                    return Err(with_iteration(e, stats.iterations));
                }
                self.refresh(problem, x, &mut stats)?;
                fresh = true;
                continue;
            }
            for d in &mut self.dx {
                *d = -*d;
            }
            let relative_step =
                |tol: f64| (0..n).all(|i| self.dx[i].abs() <= tol * (x[i].abs() + problem.unknown_scale(i)));
            let negligible = relative_step(opts.step_tol);
            let stagnant = relative_step(opts.stagnation_tol);

            // Line search on the residual's ∞-norm.
            let mut lambda = 1.0;
            let mut jacobian_at_trial;
            let accepted = loop {
                for i in 0..n {
                    self.x_try[i] = x[i] + lambda * self.dx[i];
                }
                jacobian_at_trial = !fresh
                    && lambda == 1.0
                    && opts.speculative_jacobian
                    && opts.jacobian == JacobianUpdate::EveryIteration;
                let evaluated = if jacobian_at_trial {
                    stats.jacobian_evaluations += 1;
                    problem.residual_and_jacobian(&self.x_try, &mut self.r_try, &mut self.jac)
                } else {
                    stats.residual_evaluations += 1;
                    problem.residual(&self.x_try, &mut self.r_try)
                };
                let trial = match evaluated {
                    Ok(()) => inf_norm(&self.r_try, &self.inv_scale),
                    Err(Error::NonFinite { .. }) | Err(Error::NonFiniteValue { .. }) => f64::INFINITY,
                    Err(e) => return Err(e),
                };
                let trial = if trial.is_nan() { f64::INFINITY } else { trial };
                let decrease = trial <= (1.0 - 1e-4 * lambda) * norm;
                if decrease || (trial.is_finite() && (negligible || !opts.line_search)) {
                    break Some(trial);
                }
                if !opts.line_search {
                    break None;
                }
                lambda *= 0.5;
                if lambda < opts.min_step_length {
                    break None;
                }
                stats.backtracks += 1;
            };
            let Some(trial) = accepted else {
                if !fresh {
                    self.refresh(problem, x, &mut stats)?;
                    norm = inf_norm(&self.r, &self.inv_scale);
                    fresh = true;
                    continue;
                }
                if stagnant && opts.line_search {
                    // The residual sits at its rounding floor: nothing left to gain.
                    finish(&mut stats, problem, norm);
                    return Ok(stats);
                }
                let reason = if opts.line_search { Failure::LineSearch } else { Failure::Diverged };
                return Err(self.failure(reason, problem, x, stats, norm, rhs_start));
            };

            stats.iterations += 1;
            x.copy_from_slice(&self.x_try);
            std::mem::swap(&mut self.r, &mut self.r_try);
            let contraction = trial / norm;
            norm = trial;
            if negligible {
                finish(&mut stats, problem, norm);
                return Ok(stats);
            }
            if norm > opts.divergence_factor * norm0.max(opts.residual_tol) {
                return Err(self.failure(Failure::Diverged, problem, x, stats, norm, rhs_start));
            }
            if norm <= opts.residual_tol {
                continue; // reported at the top of the loop, without a useless Jacobian
            }
            self.jac_age += 1;
            let rebuild = match opts.jacobian {
                JacobianUpdate::EveryIteration => true,
                JacobianUpdate::Reuse { max_age, max_contraction } => {
                    self.jac_age >= max_age || contraction > max_contraction
                }
            };
            fresh = rebuild;
            if rebuild && jacobian_at_trial {
                self.factor(&mut stats)?;
            } else if rebuild {
                self.refresh(problem, x, &mut stats)?;
                norm = inf_norm(&self.r, &self.inv_scale);
            }
        }
    }

    /// Sizes the buffers and (re)builds the linear solver when the pattern changed.
    fn prepare<P: NonlinearProblem + ?Sized>(&mut self, problem: &P, n: usize) -> Result<(), Error> {
        let pattern = problem.jacobian_pattern();
        let same = self.solver.as_ref().is_some_and(|s| s.size() == n) && pattern == self.pattern;
        if !same {
            let kind = self.options.linear_solver;
            self.solver = Some(LinearSolver::with_blocks(kind, n, &pattern, problem.block_size())?);
            self.pattern = pattern;
        }
        for v in [&mut self.r, &mut self.r_try, &mut self.x_try, &mut self.dx] {
            v.resize(n, 0.0);
        }
        self.inv_scale.clear();
        for i in 0..n {
            let s = problem.residual_scale(i);
            if !(s.is_finite() && s > 0.0) {
                return Err(Error::InvalidOption {
                    field: "residual_scale",
                    reason: format!("row {i} has scale {s}; scales must be positive and finite"),
                });
            }
            self.inv_scale.push(1.0 / s);
        }
        self.jac.resize(self.pattern.len(), 0.0);
        Ok(())
    }

    /// Residual and Jacobian at `x`, factored.
    fn refresh<P: NonlinearProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        x: &[f64],
        stats: &mut SolveStats,
    ) -> Result<(), Error> {
        problem.residual_and_jacobian(x, &mut self.r, &mut self.jac)?;
        stats.jacobian_evaluations += 1;
        self.factor(stats)
    }

    /// Factors the Jacobian values in `self.jac`.
    fn factor(&mut self, stats: &mut SolveStats) -> Result<(), Error> {
        stats.factorizations += 1;
        self.jac_age = 0;
        held(&mut self.solver)?.factor(&self.jac).map_err(|e| with_iteration(e, stats.iterations))
    }

    fn failure<P: NonlinearProblem + ?Sized>(
        &self,
        reason: Failure,
        problem: &P,
        x: &[f64],
        mut stats: SolveStats,
        residual: f64,
        rhs_start: u64,
    ) -> Error {
        stats.rhs_evaluations = problem.rhs_evaluations() - rhs_start;
        stats.residual = residual;
        Error::NotConverged(Box::new(NotConverged {
            reason,
            iterations: stats.iterations,
            residual,
            tolerance: self.options.residual_tol,
            last_iterate: x.to_vec(),
            stats,
        }))
    }
}

/// The linear solver that [`Newton::prepare`] set up.
fn held(solver: &mut Option<LinearSolver>) -> Result<&mut LinearSolver, Error> {
    solver
        .as_mut()
        .ok_or_else(|| Error::SingularJacobian { iteration: 0, detail: "no linear solver prepared".into() })
}

/// `max_i |v_i| · w_i`, NaN if any entry is NaN.
fn inf_norm(v: &[f64], w: &[f64]) -> f64 {
    v.iter().zip(w).fold(0.0f64, |m, (x, s)| if x.is_nan() { f64::NAN } else { m.max(x.abs() * s) })
}

fn check_residual(r: &[f64]) -> Result<(), Error> {
    match crate::error::first_non_finite(r) {
        Some(index) => Err(Error::NonFiniteValue { what: "residual at the initial guess", index }),
        None => Ok(()),
    }
}

fn with_iteration(e: Error, iteration: usize) -> Error {
    match e {
        Error::SingularJacobian { detail, .. } => Error::SingularJacobian { iteration, detail },
        e => e,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn reuse_across_solves_skips_the_jacobian_for_a_nearby_problem() {
        let opts = NewtonOptions {
            jacobian: JacobianUpdate::Reuse { max_age: 20, max_contraction: 0.9 },
            reuse_across_solves: true,
            ..Default::default()
        };
        let mut newton = Newton::new(opts).unwrap();
        let mut x = [0.9, 0.8];
        let first = newton.solve(&mut Rosen { calls: 0 }, &mut x).unwrap();
        assert!(first.jacobian_evaluations >= 1);
        let mut y = [x[0] + 1e-4, x[1]];
        let second = newton.solve(&mut Rosen { calls: 0 }, &mut y).unwrap();
        assert_eq!(second.jacobian_evaluations, 0, "{second:?}");
        assert!((y[0] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn speculative_jacobian_saves_the_residual_pass_before_a_fresh_jacobian() {
        let run = |speculative_jacobian: bool| {
            let opts =
                NewtonOptions { reuse_across_solves: true, speculative_jacobian, ..Default::default() };
            let mut newton = Newton::new(opts).unwrap();
            newton.solve(&mut Rosen { calls: 0 }, &mut [0.9, 0.8]).unwrap();
            let mut y = [1.05, 1.12];
            let stats = newton.solve(&mut Rosen { calls: 0 }, &mut y).unwrap();
            (y, stats)
        };
        let ((plain_x, plain), (spec_x, spec)) = (run(false), run(true));
        assert!((plain_x[0] - spec_x[0]).abs() < 1e-12 && (plain_x[1] - spec_x[1]).abs() < 1e-12);
        assert_eq!(plain.iterations, spec.iterations, "{plain:?} vs {spec:?}");
        assert!(spec.residual_evaluations < plain.residual_evaluations, "{plain:?} vs {spec:?}");
        assert!(
            spec.residual_evaluations + spec.jacobian_evaluations
                < plain.residual_evaluations + plain.jacobian_evaluations,
            "{plain:?} vs {spec:?}"
        );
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
            fn residual_and_jacobian(
                &mut self,
                x: &[f64],
                r: &mut [f64],
                j: &mut [f64],
            ) -> Result<(), Error> {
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
        let err = Newton::new(NewtonOptions::default())
            .unwrap()
            .solve(&mut Rosen { calls: 0 }, &mut x)
            .unwrap_err();
        assert!(matches!(err, Error::DimensionMismatch { expected: 2, found: 3, .. }));
    }
}
