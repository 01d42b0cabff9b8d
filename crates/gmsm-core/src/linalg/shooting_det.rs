//! The determinant of a multiple-shooting matrix by block elimination, in `O(N n³)`.
//!
//! The matrix of [`MultipleShooting`](crate::MultipleShooting) has `N` block columns (the
//! unknowns at the subinterval starts, `n` each) and `N` block rows: the boundary conditions,
//! in block columns 0 and `N − 1`, then each continuity condition `j` in block columns `j` and
//! `j + 1`. Gaussian elimination with partial pivoting, block column by block column, only
//! ever sees `2n` candidate rows (the `n` rows carried from the last step and continuity row
//! block `j`) and three block columns (`j`, `j + 1` and `N − 1`): the pivots, and so the
//! determinant, are those of a dense partially pivoted LU (the rows it picks from are the only
//! ones with entries in the column), at a cost linear in `N` instead of cubic. The modes' polish
//! evaluates `det J(ω²)` dozens of times per mode, and a spinning blade's tension can ask for
//! hundreds of subintervals.

use faer::c64;

/// `det` of the shooting matrix with `subintervals` block columns of `n`, given by its entries
/// `(row, column, value)` (repeats add up), as `(ln |det|, arg det)`; `ln |det| = −∞` when it
/// is singular. Entries outside the shooting structure are a caller's error and are ignored.
pub fn shooting_log_det(
    n: usize,
    subintervals: usize,
    entries: impl IntoIterator<Item = (usize, usize, c64)>,
) -> (f64, f64) {
    let big_n = subintervals;
    let last = big_n - 1;
    // Per block row: the blocks in its two block columns, row-major n × n each. Row block 0
    // (the boundary) holds columns 0 and N − 1; row block j + 1 columns j and j + 1.
    let mut low = vec![vec![c64::new(0.0, 0.0); n * n]; big_n];
    let mut high = vec![vec![c64::new(0.0, 0.0); n * n]; big_n];
    for (r, c, v) in entries {
        let (rb, cb, i, k) = (r / n, c / n, r % n, c % n);
        let (first, second) = if rb == 0 { (0, last) } else { (rb - 1, rb) };
        if cb == first {
            low[rb][i * n + k] += v;
        } else if cb == second {
            high[rb][i * n + k] += v;
        }
    }
    if big_n == 1 {
        // Both boundary blocks are the one column block.
        let m: Vec<c64> = low[0].iter().zip(&high[0]).map(|(a, b)| a + b).collect();
        let mut rows: Vec<Vec<c64>> = m.chunks(n).map(<[c64]>::to_vec).collect();
        return eliminate(&mut rows, n).unwrap_or((f64::NEG_INFINITY, 0.0));
    }
    // The working rows: columns [block j | block j + 1 | block N − 1] (3n; the last two are one
    // when j + 1 = N − 1). The carry starts as the boundary rows.
    let width = 3 * n;
    let zero = c64::new(0.0, 0.0);
    let mut carry: Vec<Vec<c64>> = (0..n)
        .map(|i| {
            let mut row = vec![zero; width];
            row[..n].copy_from_slice(&low[0][i * n..(i + 1) * n]);
            row[2 * n..].copy_from_slice(&high[0][i * n..(i + 1) * n]);
            row
        })
        .collect();
    let (mut log, mut arg) = (0.0, 0.0);
    for j in 0..last {
        // Continuity block j: block j (−Φ_j) and block j + 1 (I), in row block j + 1.
        let mut rows = std::mem::take(&mut carry);
        for i in 0..n {
            let mut row = vec![zero; width];
            row[..n].copy_from_slice(&low[j + 1][i * n..(i + 1) * n]);
            let next = if j + 1 == last { 2 * n } else { n };
            row[next..next + n].copy_from_slice(&high[j + 1][i * n..(i + 1) * n]);
            rows.push(row);
        }
        let Some((l, a)) = eliminate(&mut rows, n) else { return (f64::NEG_INFINITY, 0.0) };
        (log, arg) = (log + l, arg + a);
        // The rows left over carry blocks j + 1 and N − 1, shifted into place.
        carry = rows
            .drain(n..)
            .map(|row| {
                let mut shifted = vec![zero; width];
                if j + 1 == last {
                    shifted[..n].copy_from_slice(&row[2 * n..]);
                } else {
                    shifted[..n].copy_from_slice(&row[n..2 * n]);
                    shifted[2 * n..].copy_from_slice(&row[2 * n..]);
                }
                shifted
            })
            .collect();
    }
    // Block N − 1 alone is left, in the first n columns.
    let Some((l, a)) = eliminate(&mut carry, n) else { return (f64::NEG_INFINITY, 0.0) };
    (log + l, (arg + a).rem_euclid(std::f64::consts::TAU))
}

/// Partially pivoted elimination of the first `columns` columns of `rows` (at least that many
/// rows): the pivots' `(Σ ln |p|, Σ arg p)`, with `π` for every row swap; `None` at a zero or
/// non-finite pivot. The rows below the pivots are left reduced.
fn eliminate(rows: &mut [Vec<c64>], columns: usize) -> Option<(f64, f64)> {
    let (mut log, mut arg) = (0.0, 0.0);
    for k in 0..columns {
        let p = (k..rows.len()).max_by(|&a, &b| rows[a][k].norm().total_cmp(&rows[b][k].norm()))?;
        let pivot = rows[p][k];
        let size = pivot.norm();
        if size == 0.0 || !size.is_finite() {
            return None;
        }
        if p != k {
            rows.swap(p, k);
            arg += std::f64::consts::PI;
        }
        log += size.ln();
        arg += pivot.im.atan2(pivot.re);
        let (top, rest) = rows.split_at_mut(k + 1);
        let head = &top[k];
        for row in rest {
            let f = row[k] / pivot;
            if f != c64::new(0.0, 0.0) {
                for (x, h) in row[k..].iter_mut().zip(&head[k..]) {
                    *x -= f * h;
                }
            }
        }
    }
    Some((log, arg))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::complex_log_det;
    use faer::Mat;

    /// A random matrix with the shooting structure, for N = 1, 2, 3 and 5: the same determinant
    /// as the dense complex LU's.
    #[test]
    fn the_block_elimination_gives_the_dense_determinant() {
        let mut state = 12345u64;
        let mut random = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let n = 3;
        for big_n in [1, 2, 3, 5] {
            let m = n * big_n;
            let (mut re, mut im) = (Mat::<f64>::zeros(m, m), Mat::<f64>::zeros(m, m));
            let mut entries = Vec::new();
            for rb in 0..big_n {
                let blocks = if rb == 0 { vec![0, big_n - 1] } else { vec![rb - 1, rb] };
                for cb in blocks {
                    for i in 0..n {
                        for k in 0..n {
                            let v = c64::new(random(), random());
                            let (r, c) = (rb * n + i, cb * n + k);
                            re[(r, c)] += v.re;
                            im[(r, c)] += v.im;
                            entries.push((r, c, v));
                        }
                    }
                }
            }
            let (dense_log, dense_arg) = complex_log_det(re.as_ref(), im.as_ref());
            let (log, arg) = shooting_log_det(n, big_n, entries);
            let turn = (arg - dense_arg).rem_euclid(std::f64::consts::TAU);
            assert!((log - dense_log).abs() < 1e-12, "N = {big_n}: {log} vs {dense_log}");
            assert!(turn.min(std::f64::consts::TAU - turn) < 1e-12, "N = {big_n}: {arg} vs {dense_arg}");
        }
    }
}
