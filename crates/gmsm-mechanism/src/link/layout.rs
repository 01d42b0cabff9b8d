//! Where each quantity sits in a planar link's state: `[ψ, ψ', h, ν, x, y, e, e']`.

/// Index of ψ in a link state.
pub const PSI: usize = 0;
/// Index of ψ' = dψ/du.
pub const DPSI: usize = 1;
/// Index of h, the internal force along global x.
pub const H: usize = 2;
/// Index of ν, the internal force along global y.
pub const NU: usize = 3;
/// Index of x.
pub const X: usize = 4;
/// Index of y.
pub const Y: usize = 5;
/// Index of e, the axial displacement (stretching links only).
pub const E: usize = 6;
/// Index of e' = de/du.
pub const DE: usize = 7;
