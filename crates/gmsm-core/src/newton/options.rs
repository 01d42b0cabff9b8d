//! Newton's settings, with their documented defaults, validated once when a solver is built.

use crate::error::Error;
use crate::linalg::LinearSolverKind;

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

impl JacobianUpdate {
    /// Whether to rebuild after a step, with the Jacobian `age` steps old, that contracted the
    /// residual by `contraction`.
    pub(super) fn rebuild_after(self, age: usize, contraction: f64) -> bool {
        match self {
            JacobianUpdate::EveryIteration => true,
            JacobianUpdate::Reuse { max_age, max_contraction } => {
                age >= max_age || contraction > max_contraction
            }
        }
    }
}

/// A tolerance relative to the guess: the scaled residual may end at `fraction` of the
/// guess's, but never above `at_most` (the absolute [`residual_tol`](NewtonOptions::residual_tol)
/// still suffices when it is the larger).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeTolerance {
    /// Of the guess's scaled residual.
    pub fraction: f64,
    /// The most this tolerance can be.
    pub at_most: f64,
}

/// Newton settings. `Default` gives the documented values.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonOptions {
    /// Tolerance on the scaled residual's ∞-norm. Default `1e-10`.
    pub residual_tol: f64,
    /// A looser tolerance for a poor guess: the residual reduced by a fraction of the guess's
    /// (an inexact Newton criterion; time steps tie it to how far their guess is off). Default
    /// none.
    pub relative_tol: Option<RelativeTolerance>,
    /// Relative step tolerance (see the module docs). Default `1e-12`.
    pub step_tol: f64,
    /// Most Newton steps per solve. Default 50.
    pub max_iterations: usize,
    /// Fewest Newton steps per solve, taken even from a guess that meets the tolerance.
    /// Default 0. A scaled tolerance can exceed the whole change a problem asks for: a time
    /// step of `τ = 6e-7 s` after a release (forces against the inertial scale `ρA L c_a`,
    /// `c_a = 5e12 s⁻²`) accepted the state at rest without a step.
    pub min_iterations: usize,
    /// Backtracking (halving) line search on the residual norm. Default on. Off: every finite
    /// full step is taken.
    pub line_search: bool,
    /// Smallest step length the line search tries before giving up. Default `1/1024`.
    pub min_step_length: f64,
    /// Stop as diverged when the residual exceeds this multiple of the initial one. Default 1e8.
    pub divergence_factor: f64,
    /// Jacobian rebuild policy. Default [`JacobianUpdate::EveryIteration`].
    pub jacobian: JacobianUpdate,
    /// Stagnation: when no step length decreases the residual even with a fresh Jacobian, but
    /// the full Newton correction is below this (relative, as `step_tol`), the iterate is at the
    /// accuracy rounding allows and is accepted. Default `1e-9`.
    pub stagnation_tol: f64,
    /// Dense, sparse, or chosen by size. Default [`LinearSolverKind::Auto`].
    pub linear_solver: LinearSolverKind,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            residual_tol: 1e-10,
            relative_tol: None,
            step_tol: 1e-12,
            max_iterations: 50,
            min_iterations: 0,
            line_search: true,
            min_step_length: 1.0 / 1024.0,
            divergence_factor: 1e8,
            jacobian: JacobianUpdate::EveryIteration,
            stagnation_tol: 1e-9,
            linear_solver: LinearSolverKind::Auto,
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
        if let Some(r) = self.relative_tol {
            positive("relative_tol.fraction", r.fraction)?;
            positive("relative_tol.at_most", r.at_most)?;
        }
        if self.min_step_length > 1.0 {
            return Err(Error::InvalidOption {
                field: "min_step_length",
                reason: format!("must be at most 1, got {}", self.min_step_length),
            });
        }
        if self.min_iterations > self.max_iterations {
            return Err(Error::InvalidOption {
                field: "min_iterations",
                reason: format!(
                    "must be at most max_iterations ({}), got {}",
                    self.max_iterations, self.min_iterations
                ),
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
