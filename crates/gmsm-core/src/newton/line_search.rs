//! Backtracking along the Newton direction on the scaled residual's ∞-norm.

use super::options::NewtonOptions;
use crate::error::{Error, Failure};

/// Step lengths `1, 1/2, 1/4, …` down to `min_step_length`, each accepted when it decreases
/// the residual norm by the fraction `1e-4 λ` (Armijo).
#[derive(Debug, Clone, Copy)]
pub(super) struct LineSearch {
    enabled: bool,
    min_step_length: f64,
}

impl LineSearch {
    pub(super) fn new(o: &NewtonOptions) -> Self {
        Self { enabled: o.line_search, min_step_length: o.min_step_length }
    }

    /// Whether it backtracks at all (off: every finite full step is taken).
    pub(super) fn enabled(&self) -> bool {
        self.enabled
    }

    /// The step lengths tried from residual norm `norm`: `trial(λ)` evaluates the norm at
    /// `x + λ Δx` (∞ where it is not finite). A finite trial is taken without a decrease when
    /// the correction is `negligible` or the search is off. Returns the accepted norm, or
    /// `None` when no length would do; each halving is counted in `backtracks`.
    pub(super) fn search(
        &self,
        norm: f64,
        negligible: bool,
        mut trial: impl FnMut(f64) -> Result<f64, Error>,
        backtracks: &mut usize,
    ) -> Result<Option<f64>, Error> {
        let mut lambda = 1.0;
        loop {
            let value = trial(lambda)?;
            let decrease = value <= (1.0 - 1e-4 * lambda) * norm;
            if decrease || (value.is_finite() && (negligible || !self.enabled)) {
                return Ok(Some(value));
            }
            if !self.enabled {
                return Ok(None);
            }
            lambda *= 0.5;
            if lambda < self.min_step_length {
                return Ok(None);
            }
            *backtracks += 1;
        }
    }

    /// Why Newton stops when [`search`](Self::search) found nothing with a fresh Jacobian.
    pub(super) fn failure(&self) -> Failure {
        if self.enabled { Failure::LineSearch } else { Failure::Diverged }
    }
}
