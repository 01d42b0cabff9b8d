//! Dense factorisations: the partially pivoted LU of a whole matrix (faer), and the least-norm
//! solution of an underdetermined system in a metric (nalgebra's Cholesky and SVD).
//!
//! [`DenseLu`] is the dense backend of the pattern-based [`LinearSolver`](super::LinearSolver),
//! and the analyses that work with whole matrices use it directly (a determinant's sign for the
//! modes' and the path's root finding, shift-and-invert for the modes' pencil, inverse
//! iteration for a branch's tangent): every dense factorisation in gmsm is this one.

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Mat, MatMut, MatRef};
use nalgebra::{DMatrix, DVector};

use super::equilibrated::Equilibrated;
use crate::error::{Error, singular};

/// The LU factorisation `P A = L U` of a square matrix, with partial pivoting.
pub struct DenseLu {
    lu: PartialPivLu<f64>,
}

impl DenseLu {
    /// Factors the square matrix `a`. A zero or non-finite pivot is not an error here:
    /// [`log_det`](Self::log_det) reports it as a zero sign, and [`pivot_range`](Self::pivot_range)
    /// lets a caller apply its own singularity test.
    pub fn new(a: MatRef<'_, f64>) -> Self {
        Self { lu: a.partial_piv_lu() }
    }

    /// Size of the matrix.
    pub fn size(&self) -> usize {
        self.lu.U().nrows()
    }

    /// The smallest and the largest `|pivot|` (the diagonal of `U`).
    pub fn pivot_range(&self) -> (f64, f64) {
        let u = self.lu.U();
        (0..u.nrows())
            .map(|i| u[(i, i)].abs())
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), d| (lo.min(d), hi.max(d)))
    }

    /// `det A` as `(ln |det A|, sign)`: no overflow for large matrices; the sign is 0 (and the
    /// logarithm −∞) when a pivot is zero or not finite.
    pub fn log_det(&self) -> (f64, f64) {
        let u = self.lu.U();
        let n = u.nrows();
        let (mut log, mut sign) = (0.0, 1.0);
        for i in 0..n {
            let d = u[(i, i)];
            if d == 0.0 || !d.is_finite() {
                return (f64::NEG_INFINITY, 0.0);
            }
            log += d.abs().ln();
            sign *= d.signum();
        }
        if permutation_is_odd(self.lu.P().arrays().0) {
            sign = -sign;
        }
        (log, sign)
    }

    /// Solves `A X = B` in place (`B` has one column per right-hand side).
    pub fn solve_in_place(&self, rhs: MatMut<'_, f64>) {
        self.lu.solve_in_place(rhs);
    }

    /// `A⁻¹ B`.
    pub fn solve(&self, rhs: MatRef<'_, f64>) -> Mat<f64> {
        self.lu.solve(rhs)
    }
}

/// `det (A + i B)` of a square complex matrix given by its real and imaginary parts, as
/// `(ln |det|, arg det)` (partially pivoted LU; `ln |det| = −∞` when a pivot is zero or not
/// finite). For the modes about a steady rotation, whose Coriolis force makes the harmonic
/// problem complex: its determinant's zeros are the frequencies.
pub fn complex_log_det(re: MatRef<'_, f64>, im: MatRef<'_, f64>) -> (f64, f64) {
    let n = re.nrows();
    let a = Mat::<faer::c64>::from_fn(n, n, |i, j| faer::c64::new(re[(i, j)], im[(i, j)]));
    let lu = a.partial_piv_lu();
    let u = lu.U();
    let (mut log, mut arg) = (0.0, 0.0);
    for i in 0..n {
        let d = u[(i, i)];
        let size = d.norm();
        if size == 0.0 || !size.is_finite() {
            return (f64::NEG_INFINITY, 0.0);
        }
        log += size.ln();
        arg += d.im.atan2(d.re);
    }
    if permutation_is_odd(lu.P().arrays().0) {
        arg += std::f64::consts::PI;
    }
    (log, arg.rem_euclid(std::f64::consts::TAU))
}

/// Whether the permutation `forward` is odd, by its cycles.
fn permutation_is_odd(forward: &[usize]) -> bool {
    let n = forward.len();
    let mut seen = vec![false; n];
    let mut odd = false;
    for start in 0..n {
        let (mut k, mut length) = (start, 0);
        while !seen[k] {
            seen[k] = true;
            k = forward[k];
            length += 1;
        }
        if length > 0 && length % 2 == 0 {
            odd = !odd;
        }
    }
    odd
}

/// The dense backend of [`LinearSolver`](super::LinearSolver): the matrix scattered from its
/// pattern, and its factorisation.
pub(super) struct DenseBackend {
    a: Mat<f64>,
    lu: Option<DenseLu>,
}

impl DenseBackend {
    pub(super) fn new(n: usize) -> Self {
        Self { a: Mat::zeros(n, n), lu: None }
    }

    /// Factors the matrix `m`. A pivot ratio at rounding level is a singular matrix.
    pub(super) fn factor(&mut self, m: &Equilibrated<'_>) -> Result<(), Error> {
        self.lu = None;
        self.a.fill(0.0);
        for ((r, c), v) in m.entries() {
            self.a.col_as_slice_mut(c)[r] += v;
        }
        let lu = DenseLu::new(self.a.as_ref());
        let (lo, hi) = lu.pivot_range();
        // `lo` is NaN-free here (values were checked finite); a zero pivot fails the test.
        if self.a.nrows() > 0 && lo <= hi * f64::EPSILON {
            return Err(singular(format!(
                "dense LU pivot ratio {:.1e} (smallest {lo:.1e}, largest {hi:.1e})",
                lo / hi
            )));
        }
        self.lu = Some(lu);
        Ok(())
    }

    pub(super) fn solve(&self, rhs: MatMut<'_, f64>) -> Result<(), Error> {
        match &self.lu {
            Some(lu) => {
                lu.solve_in_place(rhs);
                Ok(())
            }
            None => Err(singular("no dense factorisation held".into())),
        }
    }
}

/// The solution `z` of `A z = b` of least `zᵀ M z` (`M` symmetric positive definite): the
/// system's least-squares solution where it is inconsistent, its least-norm one in the metric
/// of `M` where it leaves directions free. By the Cholesky factor `M = L Lᵀ` and the SVD of
/// `A L⁻ᵀ`, singular values below `1e-10` of the largest taken as zero. The systems are small
/// (three unknowns a link: the initial velocities' rigid motions) and nalgebra's SVD serves them
/// (it gave these results before this function was the one place for them).
///
/// Fails when `M` is not positive definite or the SVD does not converge. A caller checks
/// `A z − b` for a system that must be consistent.
pub fn least_norm_solution(
    a: MatRef<'_, f64>,
    b: &[f64],
    metric: MatRef<'_, f64>,
) -> Result<Vec<f64>, Error> {
    let (rows, n) = (a.nrows(), metric.nrows());
    if a.ncols() != n || b.len() != rows {
        return Err(Error::DimensionMismatch { what: "least-norm system", expected: n, found: a.ncols() });
    }
    let a = DMatrix::from_fn(rows, n, |r, c| a[(r, c)]);
    let b = DVector::from_column_slice(b);
    let m = DMatrix::from_fn(n, n, |r, c| metric[(r, c)]);
    let factorisation = |what: &str| Error::Factorisation(what.to_string());
    let chol = m.cholesky().ok_or_else(|| factorisation("the metric is not positive definite"))?;
    // z = L⁻ᵀ y with y the least-norm solution of (A L⁻ᵀ) y = b.
    let l_inv_t =
        chol.l().transpose().try_inverse().ok_or_else(|| factorisation("the metric is singular"))?;
    let scaled = &a * &l_inv_t;
    let svd = scaled.svd(true, true);
    let tol = 1e-10 * svd.singular_values.max();
    let y = svd.solve(&b, tol).map_err(|e| Error::Factorisation(format!("the SVD solve failed: {e}")))?;
    Ok((&l_inv_t * y).iter().copied().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `det [[1, i], [2i, 3]] = 3 + 2` and `det [[0, 1 + i], [2, 1]] = −2 − 2i` (a row swap).
    #[test]
    fn a_complex_determinant_has_its_modulus_and_argument() {
        for (re, im, det) in [
            ([[1.0, 0.0], [0.0, 3.0]], [[0.0, 1.0], [2.0, 0.0]], (5.0f64, 0.0f64)),
            ([[0.0, 1.0], [2.0, 1.0]], [[0.0, 1.0], [0.0, 0.0]], (-2.0, -2.0)),
        ] {
            let (re, im) = (Mat::from_fn(2, 2, |i, j| re[i][j]), Mat::from_fn(2, 2, |i, j| im[i][j]));
            let (log, arg) = complex_log_det(re.as_ref(), im.as_ref());
            let (x, y) = (log.exp() * arg.cos(), log.exp() * arg.sin());
            assert!((x - det.0).abs() < 1e-14 && (y - det.1).abs() < 1e-14, "{x} + {y} i vs {det:?}");
        }
    }
}
