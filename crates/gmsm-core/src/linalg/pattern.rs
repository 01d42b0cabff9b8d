//! A matrix in pattern form: the values at `(row, column)` positions, duplicates summed, as
//! [`MultipleShooting`](crate::MultipleShooting) writes its Jacobian and
//! [`LinearSolver`](super::LinearSolver) takes it.

use faer::Mat;

/// A square matrix in pattern form.
#[derive(Debug, Clone, Default)]
pub struct PatternMatrix {
    /// `(row, column)` of every value; duplicates are summed.
    pub pattern: Vec<(usize, usize)>,
    /// The values, in pattern order.
    pub values: Vec<f64>,
}

impl PatternMatrix {
    /// The `n × n` dense matrix (duplicates summed).
    pub fn dense(&self, n: usize) -> Mat<f64> {
        let mut a = Mat::<f64>::zeros(n, n);
        for (&(r, c), v) in self.pattern.iter().zip(&self.values) {
            a[(r, c)] += v;
        }
        a
    }
}
