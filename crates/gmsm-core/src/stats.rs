//! What the solvers report about their work: a leaf that the marchers, the shooting problem,
//! Newton and its errors all use, so that none of them imports another for its statistics.

use crate::linalg::kind::LinearSolverKind;

/// Work done by one march.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MarchStats {
    /// RK4 steps taken.
    pub steps: usize,
    /// Right-hand-side evaluations, including those spent on finite-difference Jacobians.
    pub rhs_evaluations: u64,
    /// Jacobian evaluations (analytic or finite-difference).
    pub jacobian_evaluations: u64,
}

impl std::ops::AddAssign for MarchStats {
    fn add_assign(&mut self, o: Self) {
        self.steps += o.steps;
        self.rhs_evaluations += o.rhs_evaluations;
        self.jacobian_evaluations += o.jacobian_evaluations;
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
