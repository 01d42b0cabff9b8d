//! The matrix every backend factors: the Jacobian's values at its pattern, each row scaled to
//! unit ∞-norm (see the module docs of [`super`]), computed in one place.

/// A Jacobian in pattern form with its row scales.
pub(super) struct Equilibrated<'a> {
    pub(super) pattern: &'a [(usize, usize)],
    pub(super) values: &'a [f64],
    pub(super) row_scale: &'a [f64],
}

impl Equilibrated<'_> {
    /// `((row, column), scaled value)` in pattern order (duplicates are summed by the backend).
    pub(super) fn entries(&self) -> impl Iterator<Item = ((usize, usize), f64)> + '_ {
        self.pattern.iter().zip(self.values).map(|(&(r, c), v)| ((r, c), v * self.row_scale[r]))
    }
}
