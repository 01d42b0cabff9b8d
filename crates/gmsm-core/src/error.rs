//! The one error type of the numerical core.
//!
//! Every failure is a value that carries the numbers explaining it; nothing in this crate panics
//! on bad input. A Newton failure keeps the last iterate so that a caller can report or reuse it.

use crate::stats::SolveStats;

/// Everything that can go wrong in the core.
#[derive(Debug, Clone, thiserror::Error)]
pub enum Error {
    /// Newton stopped without meeting its tolerances.
    #[error("{0}")]
    NotConverged(Box<NotConverged>),
    /// The Jacobian (or its factorisation) is singular or numerically singular.
    #[error("singular Jacobian at Newton iteration {iteration}: {detail}")]
    SingularJacobian {
        /// Newton iteration at which the factorisation failed (0 = first).
        iteration: usize,
        /// What the linear solver saw.
        detail: String,
    },
    /// A NaN or infinity appeared while marching an ODE.
    #[error("non-finite value (NaN or Inf) in state component {component} while marching at u = {u}")]
    NonFinite {
        /// Where along the marching variable the value went bad.
        u: f64,
        /// Index of the first offending state component.
        component: usize,
    },
    /// A NaN or infinity appeared in a residual or Jacobian that was not produced by a march.
    #[error("non-finite value (NaN or Inf) in {what}, entry {index}")]
    NonFiniteValue {
        /// Which array held it.
        what: &'static str,
        /// Index of the first offending entry.
        index: usize,
    },
    /// Two sizes that must agree do not.
    #[error("dimension mismatch in {what}: expected {expected}, found {found}")]
    DimensionMismatch {
        /// Which size.
        what: &'static str,
        /// The size required.
        expected: usize,
        /// The size given.
        found: usize,
    },
    /// A dense factorisation found the matrix without the property it needs (a metric that is
    /// not positive definite, an SVD that did not converge).
    #[error("{0}")]
    Factorisation(String),
    /// An option or parameter is outside its valid range.
    #[error("invalid option `{field}`: {reason}")]
    InvalidOption {
        /// Field name as written in the options struct.
        field: &'static str,
        /// The rule it breaks, with the offending value.
        reason: String,
    },
}

/// Why Newton gave up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// `max_iterations` reached.
    MaxIterations,
    /// No step length along the Newton direction reduced the residual, even with a fresh Jacobian.
    LineSearch,
    /// The residual grew by more than `divergence_factor` over the initial one.
    Diverged,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Failure::MaxIterations => "iteration limit reached",
            Failure::LineSearch => "line search found no decrease",
            Failure::Diverged => "residual diverging",
        })
    }
}

/// Details of a Newton failure, boxed inside [`Error::NotConverged`].
#[derive(Debug, Clone)]
pub struct NotConverged {
    /// Why it stopped.
    pub reason: Failure,
    /// Newton iterations taken.
    pub iterations: usize,
    /// ∞-norm of the residual at the last iterate.
    pub residual: f64,
    /// The residual tolerance that was asked for.
    pub tolerance: f64,
    /// The last iterate (not a solution: use it for diagnosis or as a restart guess).
    pub last_iterate: Vec<f64>,
    /// Work done before giving up.
    pub stats: SolveStats,
}

impl std::fmt::Display for NotConverged {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Newton did not converge ({}) after {} iterations: residual {:.3e}, tolerance {:.3e}",
            self.reason, self.iterations, self.residual, self.tolerance
        )
    }
}

impl Error {
    /// The iterations, residual and last iterate when this is a Newton failure.
    pub fn not_converged(&self) -> Option<&NotConverged> {
        match self {
            Error::NotConverged(nc) => Some(nc),
            _ => None,
        }
    }
}

/// A singular-matrix error from a linear solver (Newton fills in its iteration).
pub(crate) fn singular(detail: String) -> Error {
    Error::SingularJacobian { iteration: 0, detail }
}

/// Returns the index of the first non-finite entry, if any.
pub(crate) fn first_non_finite(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}
