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

/// The point of the half-step grid at `u`, on a grid of `per_unit` intervals per unit `u` and
/// `points` points (the marcher evaluates a link only there): truncation of `u per_unit + ½`,
/// which rounds for `u ≥ 0` (`f64::round` is a library call on baseline x86-64), through `u32`,
/// whose saturating conversion is shorter than `usize`'s; every RK4 stage reads it.
#[inline(always)]
pub(crate) fn grid_point(u: f64, per_unit: f64, points: usize) -> usize {
    let x = u * per_unit;
    debug_assert!((x - x.round()).abs() < 1e-6, "u = {u} is off the history grid");
    ((x + 0.5) as u32 as usize).min(points.saturating_sub(1))
}
