//! The dense backend: faer's partially pivoted LU of the full matrix, for small systems.

use faer::Mat;
use faer::linalg::solvers::PartialPivLu;
use faer::prelude::*;

use super::equilibrated::Equilibrated;
use crate::error::{Error, singular};

/// A dense matrix and its factorisation.
pub(super) struct DenseLu {
    a: Mat<f64>,
    lu: Option<PartialPivLu<f64>>,
}

impl DenseLu {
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
        let f = self.a.partial_piv_lu();
        let u = f.U();
        let n = self.a.nrows();
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for i in 0..n {
            let d = u[(i, i)].abs();
            lo = lo.min(d);
            hi = hi.max(d);
        }
        // `lo` is NaN-free here (values were checked finite); a zero pivot fails the test.
        if n > 0 && lo <= hi * f64::EPSILON {
            return Err(singular(format!(
                "dense LU pivot ratio {:.1e} (smallest {lo:.1e}, largest {hi:.1e})",
                lo / hi
            )));
        }
        self.lu = Some(f);
        Ok(())
    }

    pub(super) fn solve(&self, rhs: faer::MatMut<'_, f64>) -> Result<(), Error> {
        match &self.lu {
            Some(lu) => {
                lu.solve_in_place(rhs);
                Ok(())
            }
            None => Err(singular("no dense factorisation held".into())),
        }
    }
}
