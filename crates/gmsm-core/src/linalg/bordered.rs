//! LU of the multiple-shooting matrix by block columns: Gaussian elimination with partial
//! pivoting that never leaves the structure.
//!
//! With `N` blocks of size `n` (unknowns `μ_0 … μ_{N-1}`), the shooting Jacobian has boundary
//! rows `[A, 0, …, 0, B]` (on `μ_0` and `μ_{N-1}`) and continuity rows `j = 0 … N-2` with `P_j`
//! on `μ_j` and `R_j` on `μ_{j+1}` (`−Φ_j` and `I` for shooting). Eliminating column block `j`
//! only involves the rows that have entries there: the `n` boundary-derived rows still
//! unpivoted (the *carry*, with entries on `μ_j` and `μ_{N-1}`) and continuity row block `j`.
//! Partial pivoting over those `2n` rows is therefore exactly partial pivoting of the whole
//! matrix in this column order, with the same stability, and the fill stays in the carry's
//! border block. The work is `O(N n³)` in dense `2n × 3n` panels, without the index chasing
//! of a general sparse LU; it pays while the blocks are small (a few links), because it treats
//! `Φ_j`, block diagonal over links, as dense.

use super::equilibrated::Equilibrated;

/// Which structure slot a Jacobian pattern entry lands in.
#[derive(Debug, Clone, Copy)]
enum Slot {
    /// Boundary rows on `μ_0` (row, column within the block).
    A(usize),
    /// Boundary rows on `μ_{N-1}`.
    B(usize),
    /// Continuity block `j`, on `μ_j`: offset into `p`.
    P(usize),
    /// Continuity block `j`, on `μ_{j+1}`: offset into `r`.
    R(usize),
}

/// The factorisation; storage is allocated once per pattern.
#[derive(Debug)]
pub(crate) struct BorderedLu {
    n: usize,
    blocks: usize,
    slots: Vec<Slot>,
    a: Vec<f64>,
    b: Vec<f64>,
    p: Vec<f64>,
    r: Vec<f64>,
    /// Per panel `j`, the eliminated `2n × 3n` work array: rows `0..n` are `U`'s rows for block
    /// `j` (`[U_jj | U_j,j+1 | U_j,border]`), the strict lower part of columns `0..n` holds the
    /// multipliers.
    panels: Vec<f64>,
    /// Per panel, the pivot row chosen at each of its `n` eliminations.
    pivots: Vec<usize>,
    /// The last `n × n` block (LU in place) and its pivots.
    last: Vec<f64>,
    last_pivots: Vec<usize>,
    /// Per panel, the `n` eliminated right-hand-side entries.
    y: Vec<f64>,
    work: Vec<f64>,
}

impl BorderedLu {
    /// Maps `pattern` onto the structure, or `None` when an entry lies outside it.
    pub(crate) fn new(n: usize, blocks: usize, pattern: &[(usize, usize)]) -> Option<Self> {
        if n == 0 || blocks < 2 {
            return None;
        }
        let mut slots = Vec::with_capacity(pattern.len());
        for &(row, col) in pattern {
            let (rb, ri) = (row / n, row % n);
            let (cb, ci) = (col / n, col % n);
            let slot = if rb == 0 {
                match cb {
                    0 => Slot::A(ri * n + ci),
                    c if c == blocks - 1 => Slot::B(ri * n + ci),
                    _ => return None,
                }
            } else {
                let j = rb - 1;
                match cb {
                    c if c == j => Slot::P(j * n * n + ri * n + ci),
                    c if c == j + 1 => Slot::R(j * n * n + ri * n + ci),
                    _ => return None,
                }
            };
            slots.push(slot);
        }
        let per = n * n;
        Some(Self {
            n,
            blocks,
            slots,
            a: vec![0.0; per],
            b: vec![0.0; per],
            p: vec![0.0; (blocks - 1) * per],
            r: vec![0.0; (blocks - 1) * per],
            panels: vec![0.0; (blocks - 1) * 6 * per],
            pivots: vec![0; (blocks - 1) * n],
            last: vec![0.0; per],
            last_pivots: vec![0; n],
            y: vec![0.0; (blocks - 1) * n],
            work: vec![0.0; 2 * n],
        })
    }

    /// Factors the matrix with `values` in pattern order, each row scaled by `row_scale`.
    /// Returns the smallest and largest pivot magnitudes.
    pub(crate) fn factor(&mut self, m: &Equilibrated<'_>) -> (f64, f64) {
        let (n, per) = (self.n, self.n * self.n);
        for v in [&mut self.a, &mut self.b, &mut self.p, &mut self.r] {
            v.fill(0.0);
        }
        for (slot, (_, v)) in self.slots.iter().zip(m.entries()) {
            match *slot {
                Slot::A(k) => self.a[k] += v,
                Slot::B(k) => self.b[k] += v,
                Slot::P(k) => self.p[k] += v,
                Slot::R(k) => self.r[k] += v,
            }
        }
        let w = 3 * n;
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for j in 0..self.blocks - 1 {
            let (done, rest) = self.panels.split_at_mut(j * 6 * per);
            let panel = &mut rest[..6 * per];
            // Carry rows: from the boundary rows for j = 0, else the previous panel's lower half;
            // nothing on μ_{j+1} yet.
            for i in 0..n {
                let row = &mut panel[i * w..(i + 1) * w];
                row[n..2 * n].fill(0.0);
                if j == 0 {
                    row[..n].copy_from_slice(&self.a[i * n..(i + 1) * n]);
                    row[2 * n..].copy_from_slice(&self.b[i * n..(i + 1) * n]);
                } else {
                    let prev = &done[(j - 1) * 6 * per..];
                    row[..n].copy_from_slice(&prev[(n + i) * w + n..(n + i) * w + 2 * n]);
                    row[2 * n..].copy_from_slice(&prev[(n + i) * w + 2 * n..(n + i + 1) * w]);
                }
            }
            // Continuity rows: P_j on μ_j, R_j on μ_{j+1}, which is the border for the last panel.
            let r_col = if j + 2 == self.blocks { 2 * n } else { n };
            for i in 0..n {
                let row = &mut panel[(n + i) * w..(n + i + 1) * w];
                row[n..].fill(0.0);
                row[..n].copy_from_slice(&self.p[j * per + i * n..j * per + (i + 1) * n]);
                row[r_col..r_col + n].copy_from_slice(&self.r[j * per + i * n..j * per + (i + 1) * n]);
            }
            let (l1, h1) = eliminate(panel, w, &mut self.pivots[j * n..(j + 1) * n]);
            lo = lo.min(l1);
            hi = hi.max(h1);
        }
        // The last block: the final carry's border part (μ_{N-1} and the border coincide).
        let prev = &self.panels[(self.blocks - 2) * 6 * per..];
        for i in 0..n {
            self.last[i * n..(i + 1) * n].copy_from_slice(&prev[(n + i) * w + 2 * n..(n + i + 1) * w]);
        }
        let (l2, h2) = eliminate(&mut self.last, n, &mut self.last_pivots);
        (lo.min(l2), hi.max(h2))
    }

    /// Solves in place (`x` holds the scaled right-hand side on entry).
    pub(crate) fn solve(&mut self, x: &mut [f64]) {
        let (n, per, w) = (self.n, self.n * self.n, 3 * self.n);
        let blocks = self.blocks;
        // Forward: carry the boundary rows' right-hand side through the panels.
        self.work[..n].copy_from_slice(&x[..n]);
        for j in 0..blocks - 1 {
            self.work[n..].copy_from_slice(&x[(j + 1) * n..(j + 2) * n]);
            let panel = &self.panels[j * 6 * per..(j + 1) * 6 * per];
            forward(panel, w, &self.pivots[j * n..(j + 1) * n], &mut self.work);
            self.y[j * n..(j + 1) * n].copy_from_slice(&self.work[..n]);
            self.work.copy_within(n..2 * n, 0);
        }
        // The last block.
        let last = &mut x[(blocks - 1) * n..];
        last.copy_from_slice(&self.work[..n]);
        forward(&self.last, n, &self.last_pivots, last);
        for i in (0..n).rev() {
            let row = &self.last[i * n..(i + 1) * n];
            last[i] = (last[i] - dot(&row[i + 1..], &last[i + 1..])) / row[i];
        }
        // Backward: U_jj μ_j = y_j − U_j,j+1 μ_{j+1} − U_j,border μ_{N-1}.
        for j in (0..blocks - 1).rev() {
            let panel = &self.panels[j * 6 * per..(j + 1) * 6 * per];
            let (head, tail) = x.split_at_mut((j + 1) * n);
            let xj = &mut head[j * n..];
            let next = &tail[..n];
            let border = &tail[tail.len() - n..];
            for i in (0..n).rev() {
                let row = &panel[i * w..(i + 1) * w];
                let mut s = self.y[j * n + i];
                if j + 2 < blocks {
                    s -= dot(&row[n..2 * n], next);
                }
                s -= dot(&row[2 * n..], border);
                s -= dot(&row[i + 1..n], &xj[i + 1..]);
                xj[i] = s / row[i];
            }
        }
    }
}

/// The dot product `Σ aᵢ bᵢ` of two vectors (of the shorter's length).
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Gaussian elimination with partial pivoting of the first `pivots.len()` columns of the
/// row-major array `a` (rows of width `w`), in place: rows are swapped whole, multipliers are
/// stored below the diagonal. Returns the smallest and largest pivot magnitudes (a zero pivot
/// is skipped and reported through the smallest).
fn eliminate(a: &mut [f64], w: usize, pivots: &mut [usize]) -> (f64, f64) {
    let rows = a.len() / w;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for (k, pivot) in pivots.iter_mut().enumerate() {
        let p = (k..rows).max_by(|&x, &y| a[x * w + k].abs().total_cmp(&a[y * w + k].abs())).unwrap_or(k);
        *pivot = p;
        if p != k {
            for c in 0..w {
                a.swap(k * w + c, p * w + c);
            }
        }
        let d = a[k * w + k];
        lo = lo.min(d.abs());
        hi = hi.max(d.abs());
        if d == 0.0 {
            continue;
        }
        let (upper, lower) = a.split_at_mut((k + 1) * w);
        let pivot_row = &upper[k * w..(k + 1) * w];
        for row in lower.chunks_exact_mut(w) {
            let l = row[k] / d;
            row[k] = l;
            if l != 0.0 {
                for (x, &u) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                    *x -= l * u;
                }
            }
        }
    }
    (lo, hi)
}

/// Applies [`eliminate`]'s row operations to the vector `x` (one entry per row of `a`).
fn forward(a: &[f64], w: usize, pivots: &[usize], x: &mut [f64]) {
    // Rows were swapped whole (multipliers included), so all swaps come first.
    for (k, &p) in pivots.iter().enumerate() {
        x.swap(k, p);
    }
    for k in 0..pivots.len() {
        let xk = x[k];
        for (i, xi) in x.iter_mut().enumerate().skip(k + 1) {
            *xi -= a[i * w + k] * xk;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shooting-shaped matrix with random-ish values, as pattern + values, and its dense form.
    fn shooting_matrix(n: usize, blocks: usize, seed: u64) -> (Vec<(usize, usize)>, Vec<f64>, Vec<f64>) {
        let size = n * blocks;
        let mut state = seed;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut pattern = Vec::new();
        for r in 0..n {
            for c in 0..n {
                pattern.push((r, c));
                pattern.push((r, (blocks - 1) * n + c));
            }
        }
        for j in 0..blocks - 1 {
            for r in 0..n {
                for c in 0..n {
                    pattern.push(((j + 1) * n + r, j * n + c));
                }
                pattern.push(((j + 1) * n + r, (j + 1) * n + r));
            }
        }
        let values: Vec<f64> = pattern.iter().map(|_| 3.0 * next()).collect();
        let mut dense = vec![0.0; size * size];
        for (&(r, c), v) in pattern.iter().zip(&values) {
            dense[r * size + c] += v;
        }
        (pattern, values, dense)
    }

    #[test]
    fn solves_shooting_shaped_systems_like_a_dense_solve() {
        for (n, blocks) in [(1, 2), (3, 2), (4, 3), (6, 7), (8, 20)] {
            let (pattern, values, dense) = shooting_matrix(n, blocks, (n * 31 + blocks) as u64);
            let mut lu = BorderedLu::new(n, blocks, &pattern).unwrap();
            let scale = vec![1.0; n * blocks];
            let m = Equilibrated { pattern: &pattern, values: &values, row_scale: &scale };
            let (lo, hi) = lu.factor(&m);
            assert!(lo > 0.0 && hi.is_finite());
            let x_true: Vec<f64> = (0..n * blocks).map(|i| (i as f64 * 0.37).sin()).collect();
            let size = n * blocks;
            let mut rhs: Vec<f64> =
                (0..size).map(|r| (0..size).map(|c| dense[r * size + c] * x_true[c]).sum()).collect();
            lu.solve(&mut rhs);
            let err = rhs.iter().zip(&x_true).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(err < 1e-9, "n = {n}, N = {blocks}: error {err:e}");
        }
    }

    #[test]
    fn a_singular_matrix_is_a_typed_error_through_the_linear_solver() {
        use crate::linalg::{LinearSolver, LinearSolverKind};
        let (n, blocks) = (3, 4);
        let (pattern, mut values, _) = shooting_matrix(n, blocks, 7);
        // Boundary row 1 := boundary row 0: rank deficient, though no row is zero.
        let row0: Vec<f64> =
            pattern.iter().zip(&values).filter(|((r, _), _)| *r == 0).map(|(_, v)| *v).collect();
        let mut k = 0;
        for ((r, _), v) in pattern.iter().zip(values.iter_mut()) {
            if *r == 1 {
                *v = row0[k];
                k += 1;
            }
        }
        let mut solver =
            LinearSolver::with_blocks(LinearSolverKind::Auto, n * blocks, &pattern, Some(n)).unwrap();
        assert_eq!(solver.kind(), LinearSolverKind::Bordered);
        let err = solver.factor(&values).unwrap_err();
        assert!(matches!(err, crate::Error::SingularJacobian { .. }), "{err}");
        assert!(!solver.is_factored());
    }

    #[test]
    fn entries_outside_the_structure_are_refused() {
        let (mut pattern, _, _) = shooting_matrix(2, 4, 1);
        assert!(BorderedLu::new(2, 4, &pattern).is_some());
        pattern.push((5, 0)); // continuity block 1 reaching back to μ_0
        assert!(BorderedLu::new(2, 4, &pattern).is_none());
        assert!(BorderedLu::new(2, 1, &[(0, 0)]).is_none(), "one block is a dense problem");
    }
}
