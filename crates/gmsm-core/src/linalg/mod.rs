//! Dense, sparse and block-structured LU behind one interface; every dense factorisation of
//! gmsm ([`DenseLu`], [`least_norm_solution`]).
//!
//! A Jacobian is handed over as a fixed *pattern* of `(row, column)` positions (duplicates
//! allowed: they are summed) and, per factorisation, the values in pattern order. The dense
//! backend scatters them into a full matrix and uses faer's partially pivoted LU; the sparse
//! backend builds the compressed-column structure and faer's symbolic LU (with its fill-reducing
//! ordering) once, then only refactors numerically, reusing all storage. The block backend
//! ([`LinearSolverKind::Bordered`], `linalg/bordered.rs`) does partial-pivoting elimination in dense
//! panels along the multiple-shooting structure, for problems that say they have it.
//!
//! Rows are equilibrated (scaled to unit ∞-norm) before factoring: the shooting equations mix
//! forces, angles and positions, and equilibration makes pivoting and the singularity test
//! independent of those units. The solution is unchanged.

mod bordered;
mod dense;
mod equilibrated;
pub(crate) mod kind;
mod pattern;
mod shooting_det;
mod sparse;

use faer::Mat;

pub use self::bordered::dot;
pub use self::dense::{DenseLu, complex_log_det, least_norm_solution};
pub use self::kind::{AUTO_BORDERED_MAX_BLOCK, AUTO_DENSE_MAX, LinearSolverKind};
pub use self::pattern::PatternMatrix;
pub use self::shooting_det::shooting_log_det;
use self::{bordered::BorderedLu, dense::DenseBackend, equilibrated::Equilibrated, sparse::SparseLu};
use crate::error::{Error, singular};

/// An LU factorisation of a square matrix with a fixed pattern.
pub struct LinearSolver {
    n: usize,
    pattern: Vec<(usize, usize)>,
    row_scale: Vec<f64>,
    rhs: Mat<f64>,
    backend: Backend,
    factored: bool,
}

enum Backend {
    Dense(Box<DenseBackend>),
    Sparse(Box<SparseLu>),
    Bordered(Box<BorderedLu>),
}

impl std::fmt::Debug for LinearSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinearSolver")
            .field("n", &self.n)
            .field("kind", &self.kind())
            .field("pattern_len", &self.pattern.len())
            .field("factored", &self.factored)
            .finish()
    }
}

impl LinearSolver {
    /// Prepares a solver for `n × n` matrices with nonzeros at `pattern`.
    ///
    /// The sparse backend does its symbolic analysis here, once.
    pub fn new(kind: LinearSolverKind, n: usize, pattern: &[(usize, usize)]) -> Result<Self, Error> {
        Self::with_blocks(kind, n, pattern, None)
    }

    /// [`new`](Self::new) for a matrix known to have the multiple-shooting structure in blocks
    /// of `block` unknowns: [`Auto`](LinearSolverKind::Auto) then picks the block-column LU
    /// when the blocks are at most [`AUTO_BORDERED_MAX_BLOCK`] and there are at least two.
    pub fn with_blocks(
        kind: LinearSolverKind,
        n: usize,
        pattern: &[(usize, usize)],
        block: Option<usize>,
    ) -> Result<Self, Error> {
        if let Some(&(r, c)) = pattern.iter().find(|&&(r, c)| r >= n || c >= n) {
            return Err(Error::DimensionMismatch {
                what: "Jacobian pattern entry (row or column beyond the matrix size)",
                expected: n,
                found: r.max(c),
            });
        }
        // The block LU when asked for (or chosen by Auto) and the pattern fits it; otherwise
        // Bordered falls back to sparse, Auto to its size rule.
        let block_lu = block
            .filter(|&b| kind.tries_blocks(n, block) && b > 0 && n % b == 0)
            .and_then(|b| BorderedLu::new(b, n / b, pattern));
        let backend = match (block_lu, kind.without_blocks(n)) {
            (Some(b), _) => Backend::Bordered(Box::new(b)),
            (None, LinearSolverKind::Dense) => Backend::Dense(Box::new(DenseBackend::new(n))),
            (None, _) => Backend::Sparse(Box::new(SparseLu::new(n, pattern)?)),
        };
        Ok(Self {
            n,
            pattern: pattern.to_vec(),
            row_scale: vec![1.0; n],
            rhs: Mat::zeros(n, 1),
            backend,
            factored: false,
        })
    }

    /// The backend in use (never `Auto`).
    pub fn kind(&self) -> LinearSolverKind {
        match self.backend {
            Backend::Dense(_) => LinearSolverKind::Dense,
            Backend::Sparse(_) => LinearSolverKind::Sparse,
            Backend::Bordered(_) => LinearSolverKind::Bordered,
        }
    }

    /// Matrix size.
    pub fn size(&self) -> usize {
        self.n
    }

    /// `true` once a factorisation is held.
    pub fn is_factored(&self) -> bool {
        self.factored
    }

    /// Factors the matrix whose values, in pattern order, are `values`.
    ///
    /// Fails with [`Error::SingularJacobian`] (reported with `iteration = 0`; Newton fills in its
    /// own count) when a pivot vanishes or the values are not finite.
    pub fn factor(&mut self, values: &[f64]) -> Result<(), Error> {
        self.factored = false;
        if values.len() != self.pattern.len() {
            return Err(Error::DimensionMismatch {
                what: "Jacobian values",
                expected: self.pattern.len(),
                found: values.len(),
            });
        }
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteValue { what: "Jacobian", index });
        }
        self.row_scale.fill(0.0);
        for (&(r, _), v) in self.pattern.iter().zip(values) {
            self.row_scale[r] = self.row_scale[r].max(v.abs());
        }
        if let Some(row) = self.row_scale.iter().position(|&s| s == 0.0) {
            return Err(singular(format!("row {row} of the Jacobian is zero")));
        }
        for s in &mut self.row_scale {
            *s = 1.0 / *s;
        }
        let m = Equilibrated { pattern: &self.pattern, values, row_scale: &self.row_scale };
        match &mut self.backend {
            Backend::Dense(d) => d.factor(&m)?,
            Backend::Sparse(s) => s.factor(&m)?,
            Backend::Bordered(b) => {
                let (lo, hi) = b.factor(&m);
                if lo <= hi * f64::EPSILON {
                    return Err(singular(format!(
                        "block LU pivot ratio {:.1e} (smallest {lo:.1e}, largest {hi:.1e})",
                        lo / hi
                    )));
                }
            }
        }
        self.factored = true;
        Ok(())
    }

    /// Solves `A x = rhs` in place with the held factorisation.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) -> Result<(), Error> {
        if rhs.len() != self.n {
            return Err(Error::DimensionMismatch {
                what: "right-hand side",
                expected: self.n,
                found: rhs.len(),
            });
        }
        if !self.factored {
            return Err(singular("no factorisation held (factor failed or was invalidated)".into()));
        }
        let b = self.rhs.col_as_slice_mut(0);
        for ((bi, ri), s) in b.iter_mut().zip(rhs.iter()).zip(&self.row_scale) {
            *bi = ri * s;
        }
        match &mut self.backend {
            Backend::Dense(d) => d.solve(self.rhs.as_mut())?,
            Backend::Sparse(s) => s.solve(self.rhs.as_mut()),
            Backend::Bordered(b) => b.solve(self.rhs.col_as_slice_mut(0)),
        }
        rhs.copy_from_slice(self.rhs.col_as_slice(0));
        if rhs.iter().any(|x| !x.is_finite()) {
            return Err(singular("the solution of the linear system is not finite".into()));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3×3 nonsymmetric matrix with a duplicated entry, in pattern form.
    fn sample() -> (Vec<(usize, usize)>, Vec<f64>) {
        let pattern = vec![(0, 0), (0, 2), (1, 0), (1, 1), (2, 1), (2, 2), (0, 0)];
        let values = vec![1.0, 2.0, -1.0, 3.0, 4.0, 1e-3, 1.0];
        (pattern, values)
    }

    #[test]
    fn dense_and_sparse_solve_the_same_system() {
        let (pattern, values) = sample();
        let b = [1.0, 2.0, 3.0];
        let mut sols = Vec::new();
        for kind in [LinearSolverKind::Dense, LinearSolverKind::Sparse] {
            let mut s = LinearSolver::new(kind, 3, &pattern).unwrap();
            assert_eq!(s.kind(), kind);
            s.factor(&values).unwrap();
            let mut x = b;
            s.solve_in_place(&mut x).unwrap();
            // Residual check against the matrix itself (the duplicate (0,0) sums to 2).
            let a = [[2.0, 0.0, 2.0], [-1.0, 3.0, 0.0], [0.0, 4.0, 1e-3]];
            for i in 0..3 {
                let ax: f64 = (0..3).map(|j| a[i][j] * x[j]).sum();
                assert!((ax - b[i]).abs() < 1e-12, "{kind:?} row {i}: {ax}");
            }
            sols.push(x);
            // Refactoring with new values reuses the structure.
            let scaled: Vec<f64> = values.iter().map(|v| 2.0 * v).collect();
            s.factor(&scaled).unwrap();
            let mut y = b;
            s.solve_in_place(&mut y).unwrap();
            for i in 0..3 {
                assert!((2.0 * y[i] - sols.last().unwrap()[i]).abs() < 1e-12);
            }
        }
        for i in 0..3 {
            assert!((sols[0][i] - sols[1][i]).abs() < 1e-12);
        }
    }

    #[test]
    fn auto_picks_by_size() {
        let p: Vec<_> = (0..5).map(|i| (i, i)).collect();
        assert_eq!(LinearSolver::new(LinearSolverKind::Auto, 5, &p).unwrap().kind(), LinearSolverKind::Dense);
        let n = AUTO_DENSE_MAX + 1;
        let p: Vec<_> = (0..n).map(|i| (i, i)).collect();
        assert_eq!(
            LinearSolver::new(LinearSolverKind::Auto, n, &p).unwrap().kind(),
            LinearSolverKind::Sparse
        );
    }

    #[test]
    fn singular_matrices_are_errors_not_garbage() {
        // Two equal rows.
        let pattern = vec![(0, 0), (0, 1), (1, 0), (1, 1)];
        let values = vec![1.0, 2.0, 1.0, 2.0];
        for kind in [LinearSolverKind::Dense, LinearSolverKind::Sparse] {
            let mut s = LinearSolver::new(kind, 2, &pattern).unwrap();
            let r = s.factor(&values).and_then(|_| s.solve_in_place(&mut [1.0, 1.0]));
            assert!(matches!(r, Err(Error::SingularJacobian { .. })), "{kind:?}: {r:?}");
        }
        // A structurally empty row.
        let mut s = LinearSolver::new(LinearSolverKind::Sparse, 2, &[(0, 0), (0, 1)]).unwrap();
        assert!(matches!(s.factor(&[1.0, 1.0]), Err(Error::SingularJacobian { .. })));
        // Non-finite values.
        let mut s = LinearSolver::new(LinearSolverKind::Dense, 1, &[(0, 0)]).unwrap();
        assert!(matches!(s.factor(&[f64::NAN]), Err(Error::NonFiniteValue { .. })));
        assert!(matches!(s.solve_in_place(&mut [1.0]), Err(Error::SingularJacobian { .. })));
    }

    #[test]
    fn bad_sizes_are_errors() {
        assert!(matches!(
            LinearSolver::new(LinearSolverKind::Dense, 2, &[(0, 2)]),
            Err(Error::DimensionMismatch { .. })
        ));
        let mut s = LinearSolver::new(LinearSolverKind::Dense, 1, &[(0, 0)]).unwrap();
        assert!(matches!(s.factor(&[1.0, 2.0]), Err(Error::DimensionMismatch { .. })));
        s.factor(&[1.0]).unwrap();
        assert!(matches!(s.solve_in_place(&mut [1.0, 2.0]), Err(Error::DimensionMismatch { .. })));
    }
}
