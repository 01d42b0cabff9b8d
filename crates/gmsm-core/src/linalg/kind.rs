//! Which linear algebra backs the Newton solves, and the rule `Auto` follows: a leaf, so that
//! the statistics can say which backend ran without depending on the solvers.

/// Which linear algebra backs the Newton solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LinearSolverKind {
    /// Dense up to [`AUTO_DENSE_MAX`] unknowns, sparse above.
    #[default]
    Auto,
    /// Dense LU with partial pivoting.
    Dense,
    /// Sparse LU: symbolic factorisation once, numeric refactorisation per Jacobian.
    Sparse,
    /// Block-column LU of the multiple-shooting structure (boundary rows on the first and last
    /// blocks, block-bidiagonal continuity rows), with partial pivoting; needs the block size
    /// (see [`LinearSolver::with_blocks`](super::LinearSolver::with_blocks)). Falls back to
    /// sparse when the pattern does not fit.
    Bordered,
}

/// Largest system [`LinearSolverKind::Auto`] solves densely. Chosen from the shooting benchmark
/// (`cargo bench --bench shooting`, elastica): the sparse path was already as fast as the dense
/// one at 40 unknowns (289 µs vs 322 µs per solve) and 52× faster at 800 (0.86 ms vs 45 ms);
/// below a few dozen unknowns the dense LU is simplest and costs nothing measurable.
pub const AUTO_DENSE_MAX: usize = 32;

/// Largest block (stacked state of all links) for which [`LinearSolverKind::Auto`] uses the
/// block-column LU on a multiple-shooting Jacobian. Measured on whole runs against the sparse
/// LU (N = 20): one stretching link (8 states) 10 % faster, the slider crank (12) 3 % faster,
/// the four-bar (18) 7 % slower, a 4-link chain (24) 3 % slower: it treats the block-diagonal
/// `Φ` of several links as dense.
pub const AUTO_BORDERED_MAX_BLOCK: usize = 16;

impl LinearSolverKind {
    /// Whether a solver of `n` unknowns in blocks of `block` (a multiple-shooting Jacobian)
    /// tries the block-column LU: when asked for, or chosen by `Auto` for blocks of at most
    /// [`AUTO_BORDERED_MAX_BLOCK`] and at least two of them. The pattern must still fit it.
    pub(crate) fn tries_blocks(self, n: usize, block: Option<usize>) -> bool {
        let small_blocks = block.is_some_and(|b| b <= AUTO_BORDERED_MAX_BLOCK && b < n);
        match self {
            LinearSolverKind::Bordered => true,
            LinearSolverKind::Auto => small_blocks,
            _ => false,
        }
    }

    /// The backend when the block LU is not used: dense when asked for, or by `Auto` up to
    /// [`AUTO_DENSE_MAX`] unknowns; sparse otherwise (`Bordered` falls back to it).
    pub(crate) fn without_blocks(self, n: usize) -> LinearSolverKind {
        match self {
            LinearSolverKind::Dense => LinearSolverKind::Dense,
            LinearSolverKind::Auto if n <= AUTO_DENSE_MAX => LinearSolverKind::Dense,
            _ => LinearSolverKind::Sparse,
        }
    }
}
