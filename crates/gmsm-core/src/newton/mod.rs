//! Newton's method with a backtracking line search and Jacobian reuse.
//!
//! A [`NonlinearProblem`] supplies residuals and, on request, residual and Jacobian together (a
//! shooting march produces both in one pass). The Jacobian has a fixed sparsity pattern, so the
//! [`LinearSolver`] does its symbolic work once per pattern.
//!
//! # Convergence
//! An iterate is accepted when the scaled residual's ∞-norm `max_i |r_i| / s_i` (with `s_i`
//! from [`NonlinearProblem::residual_scale`]) is at most
//! [`residual_tol`](NewtonOptions::residual_tol) (or the looser
//! [`relative_tol`](NewtonOptions::relative_tol) of a poor guess), or when the Newton correction
//! is negligible:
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
//! than `max_age` steps (modified Newton, the cheap cousin of the paper's Broyden updates). Each
//! solve starts from a fresh Jacobian. A stale Jacobian never causes a failure by itself: when
//! the line search finds no decrease with it, a fresh one is built before giving up.

mod convergence;
mod line_search;
mod options;
mod problem;

pub use self::options::{JacobianUpdate, NewtonOptions, RelativeTolerance};
pub use self::problem::NonlinearProblem;
use self::{
    convergence::{ConvergenceTest, Verdict},
    line_search::LineSearch,
};
use crate::error::{Error, NotConverged};
use crate::linalg::LinearSolver;
use crate::stats::SolveStats;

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

    /// Changes the relative tolerance (`None`: converge to the residual tolerance whatever the
    /// first residual). A step whose result is read to more digits than its residual's, such as
    /// a start-up's pre-step whose accelerations are its displacement less `τ v` over `τ²`,
    /// uses this.
    pub fn set_relative_tol(&mut self, tol: Option<RelativeTolerance>) -> Result<(), Error> {
        let mut o = self.options.clone();
        o.relative_tol = tol;
        o.validate()?;
        self.options = o;
        Ok(())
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
        let (test, line_search) = (ConvergenceTest::new(&opts), LineSearch::new(&opts));
        let mut stats =
            SolveStats { linear_solver: self.solver.as_ref().map(|s| s.kind()), ..Default::default() };
        self.refresh(problem, x, &mut stats)?;
        check_residual(&self.r)?;
        let (mut norm, mut fresh) = (inf_norm(&self.r, &self.inv_scale), true);
        let norm0 = norm;
        let test = test.for_guess(norm0);

        loop {
            let verdict = test.before_step(norm, stats.iterations);
            if let Some(end) = self.conclude(verdict, problem, x, stats, norm, rhs_start) {
                return end;
            }
            if let Err(e) = self.direction() {
                if fresh {
                    return Err(with_iteration(e, stats.iterations));
                }
                self.refresh(problem, x, &mut stats)?;
                fresh = true;
                continue;
            }
            let correction = test.correction(&self.dx, x, |i| problem.unknown_scale(i));
            let trial = |lambda: f64| {
                stats.residual_evaluations += 1;
                self.trial(problem, x, lambda)
            };
            let accepted = line_search.search(norm, correction.negligible, trial, &mut stats.backtracks)?;
            let Some(trial) = accepted else {
                if !fresh {
                    self.refresh(problem, x, &mut stats)?;
                    norm = inf_norm(&self.r, &self.inv_scale);
                    fresh = true;
                    continue;
                }
                // Stagnant: the residual sits at its rounding floor, nothing left to gain.
                let verdict = if correction.stagnant && line_search.enabled() {
                    Verdict::Converged
                } else {
                    Verdict::Failed(line_search.failure())
                };
                return self.conclude(verdict, problem, x, stats, norm, rhs_start).expect("a final verdict");
            };

            stats.iterations += 1;
            x.copy_from_slice(&self.x_try);
            std::mem::swap(&mut self.r, &mut self.r_try);
            let contraction = trial / norm;
            norm = trial;
            let verdict = test.after_step(norm, norm0, correction);
            if let Some(end) = self.conclude(verdict, problem, x, stats, norm, rhs_start) {
                return end;
            }
            if test.residual_met(norm) && stats.iterations >= opts.min_iterations {
                continue; // reported at the top of the loop, without a useless Jacobian
            }
            self.jac_age += 1;
            fresh = opts.jacobian.rebuild_after(self.jac_age, contraction);
            if fresh {
                self.refresh(problem, x, &mut stats)?;
                norm = inf_norm(&self.r, &self.inv_scale);
            }
        }
    }

    /// The scaled residual norm at `x + λ Δx` (∞ where it is not finite), the residual into
    /// `r_try`.
    fn trial<P: NonlinearProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        x: &[f64],
        lambda: f64,
    ) -> Result<f64, Error> {
        for i in 0..x.len() {
            self.x_try[i] = x[i] + lambda * self.dx[i];
        }
        match problem.residual(&self.x_try, &mut self.r_try) {
            Ok(()) => Ok(nan_is_infinite(inf_norm(&self.r_try, &self.inv_scale))),
            Err(Error::NonFinite { .. }) | Err(Error::NonFiniteValue { .. }) => Ok(f64::INFINITY),
            Err(e) => Err(e),
        }
    }

    /// The Newton direction `Δx = −J⁻¹ r` from the held factorisation.
    fn direction(&mut self) -> Result<(), Error> {
        self.dx.copy_from_slice(&self.r);
        held(&mut self.solver)?.solve_in_place(&mut self.dx)?;
        for d in &mut self.dx {
            *d = -*d;
        }
        Ok(())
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

    /// The end of a solve that `verdict` calls for, `None` to go on: the statistics (with the
    /// work since `rhs_start` and the final `residual`), or the failure with the last iterate.
    fn conclude<P: NonlinearProblem + ?Sized>(
        &self,
        verdict: Verdict,
        problem: &P,
        x: &[f64],
        mut stats: SolveStats,
        residual: f64,
        rhs_start: u64,
    ) -> Option<Result<SolveStats, Error>> {
        stats.rhs_evaluations = problem.rhs_evaluations() - rhs_start;
        stats.residual = residual;
        match verdict {
            Verdict::Continue => None,
            Verdict::Converged => Some(Ok(stats)),
            Verdict::Failed(reason) => Some(Err(Error::NotConverged(Box::new(NotConverged {
                reason,
                iterations: stats.iterations,
                residual,
                tolerance: self.options.residual_tol,
                last_iterate: x.to_vec(),
                stats,
            })))),
        }
    }
}

/// The linear solver that [`Newton::prepare`] set up.
fn held(solver: &mut Option<LinearSolver>) -> Result<&mut LinearSolver, Error> {
    solver
        .as_mut()
        .ok_or_else(|| Error::SingularJacobian { iteration: 0, detail: "no linear solver prepared".into() })
}

/// A NaN residual norm counts as infinite: never a decrease.
fn nan_is_infinite(v: f64) -> f64 {
    if v.is_nan() { f64::INFINITY } else { v }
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
mod tests;
