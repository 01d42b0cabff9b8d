//! What Newton solves: a square system with residuals, a Jacobian of fixed pattern and the
//! scales its norms are taken in.

use crate::error::Error;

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
