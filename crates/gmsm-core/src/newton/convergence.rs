//! When a Newton iterate is a solution and when the iteration has failed: the tests of the
//! module docs ([`super`]), each in one place.

use super::options::{NewtonOptions, RelativeTolerance};
use crate::error::Failure;

/// What the test says of the iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Verdict {
    /// Go on.
    Continue,
    /// The iterate is accepted.
    Converged,
    /// Give up, for this reason.
    Failed(Failure),
}

/// How small a Newton correction `Δx` is: `|Δx_i| ≤ tol · (|x_i| + s_i)` for every unknown.
#[derive(Debug, Clone, Copy)]
pub(super) struct Correction {
    /// Below `step_tol`: once taken, the iterate is converged.
    pub(super) negligible: bool,
    /// Below `stagnation_tol`: when no step length decreases the residual even with a fresh
    /// Jacobian, the residual sits at its rounding floor.
    pub(super) stagnant: bool,
}

/// The tolerances of [`NewtonOptions`] that decide convergence and failure.
#[derive(Debug, Clone, Copy)]
pub(super) struct ConvergenceTest {
    residual_tol: f64,
    relative_tol: Option<RelativeTolerance>,
    step_tol: f64,
    stagnation_tol: f64,
    divergence_factor: f64,
    max_iterations: usize,
    min_iterations: usize,
}

impl ConvergenceTest {
    pub(super) fn new(o: &NewtonOptions) -> Self {
        Self {
            residual_tol: o.residual_tol,
            relative_tol: o.relative_tol,
            step_tol: o.step_tol,
            stagnation_tol: o.stagnation_tol,
            divergence_factor: o.divergence_factor,
            max_iterations: o.max_iterations,
            min_iterations: o.min_iterations,
        }
    }

    /// The tolerance for a solve whose guess has the scaled residual `norm0`: the absolute one,
    /// or the relative one when that is looser.
    pub(super) fn for_guess(mut self, norm0: f64) -> Self {
        if let Some(r) = self.relative_tol {
            self.residual_tol = self.residual_tol.max((r.fraction * norm0).min(r.at_most));
        }
        self
    }

    /// Whether the scaled residual norm meets the tolerance.
    pub(super) fn residual_met(&self, norm: f64) -> bool {
        norm <= self.residual_tol
    }

    /// Before a step, at residual `norm` after `iterations` steps.
    pub(super) fn before_step(&self, norm: f64, iterations: usize) -> Verdict {
        if self.residual_met(norm) && iterations >= self.min_iterations {
            Verdict::Converged
        } else if iterations >= self.max_iterations {
            Verdict::Failed(Failure::MaxIterations)
        } else {
            Verdict::Continue
        }
    }

    /// The size of the correction `dx` at `x`; `scale(i)` is the unknown's typical magnitude.
    pub(super) fn correction(&self, dx: &[f64], x: &[f64], scale: impl Fn(usize) -> f64) -> Correction {
        let within =
            |tol: f64| dx.iter().zip(x).enumerate().all(|(i, (d, x))| d.abs() <= tol * (x.abs() + scale(i)));
        Correction { negligible: within(self.step_tol), stagnant: within(self.stagnation_tol) }
    }

    /// After a step with correction `c` that brought the residual to `norm` (from `norm0` at
    /// the start of the solve).
    pub(super) fn after_step(&self, norm: f64, norm0: f64, c: Correction) -> Verdict {
        if c.negligible {
            Verdict::Converged
        } else if norm > self.divergence_factor * norm0.max(self.residual_tol) {
            Verdict::Failed(Failure::Diverged)
        } else {
            Verdict::Continue
        }
    }
}
