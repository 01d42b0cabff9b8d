//! The sparse backend: faer's LU with its fill-reducing ordering, analysed once per pattern and
//! refactored numerically into the same storage for every new set of values.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{LuRef, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{Conj, Par};

use super::equilibrated::Equilibrated;
use crate::error::{Error, singular};

/// A sparse LU with its storage, for one pattern.
pub(super) struct SparseLu {
    /// For each pattern entry, its slot in the compressed-column values.
    slots: Vec<usize>,
    mat: SparseColMat<usize, f64>,
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    factor_scratch: MemBuffer,
    solve_scratch: MemBuffer,
}

impl SparseLu {
    pub(super) fn new(n: usize, pattern: &[(usize, usize)]) -> Result<Self, Error> {
        // Compressed columns: sort the distinct positions by (column, row).
        let mut order: Vec<usize> = (0..pattern.len()).collect();
        order.sort_unstable_by_key(|&k| (pattern[k].1, pattern[k].0));
        let mut slots = vec![0; pattern.len()];
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::with_capacity(pattern.len());
        let mut last = None;
        for &k in &order {
            let (r, c) = pattern[k];
            if last != Some((r, c)) {
                row_idx.push(r);
                col_ptr[c + 1] += 1;
                last = Some((r, c));
            }
            slots[k] = row_idx.len() - 1;
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        let nnz = row_idx.len();
        let symbolic_mat = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let mat = SparseColMat::new(symbolic_mat, vec![0.0; nnz]);
        let symbolic = factorize_symbolic_lu(mat.symbolic(), Default::default())
            .map_err(|e| singular(format!("sparse symbolic LU failed: {e:?}")))?;
        let factor_scratch =
            MemBuffer::new(symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()));
        let solve_scratch = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        Ok(Self { slots, mat, symbolic, numeric: NumericLu::new(), factor_scratch, solve_scratch })
    }

    pub(super) fn factor(&mut self, m: &Equilibrated<'_>) -> Result<(), Error> {
        let val = self.mat.val_mut();
        val.fill(0.0);
        for (&slot, (_, v)) in self.slots.iter().zip(m.entries()) {
            val[slot] += v;
        }
        self.symbolic
            .factorize_numeric_lu(
                &mut self.numeric,
                self.mat.as_ref(),
                Par::Seq,
                MemStack::new(&mut self.factor_scratch),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|e| singular(format!("sparse LU: {e:?}")))
    }

    pub(super) fn solve(&mut self, rhs: faer::MatMut<'_, f64>) {
        LuRef::new_unchecked(&self.symbolic, &self.numeric).solve_in_place_with_conj(
            Conj::No,
            rhs,
            Par::Seq,
            MemStack::new(&mut self.solve_scratch),
        );
    }
}
