//! What the shooting solver and the time stepper see of a link: the [`LinkSystem`] trait, and
//! the history terms a time step loads into it.

use gmsm_core::OdeSystem;

use super::layout::grid_point;
use super::props::LinkProps;
use super::shifted::Prediction;
use crate::integrator::{Field, StepCoefficients};
/// History terms of one time step on the half-step grid (`2 m N + 1` points for `N`
/// subintervals of `m` RK4 steps): `ẍ = c_a x − rx[k]`, `ẋ = c_v x − sx[k]`, likewise y and ψ.
/// Only the link writes them ([`LinkSystem::load_history`]), and only those its terms use.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InertiaTerms {
    /// Acceleration coefficient `c_a` (∝ 1/Δt²).
    pub(super) ca: f64,
    /// The rotary inertia's `c_a`: `ca` in a time step; apart about a steady rotation, where
    /// the translation feels the centrifugal force and the section's turning does not.
    pub(super) ca_psi: f64,
    /// Velocity coefficient `c_v` (∝ 1/Δt).
    pub(super) cv: f64,
    /// Grid points per unit `u` (`2 m N`): point `k` sits at `u = k / per_unit`.
    pub(super) per_unit: f64,
    /// `r_x` per grid point.
    pub(super) rx: Vec<f64>,
    /// `r_y` per grid point.
    pub(super) ry: Vec<f64>,
    /// `r_ψ` per grid point (rotary inertia only).
    pub(super) rpsi: Vec<f64>,
    /// `s_x` per grid point (damping only).
    pub(super) sx: Vec<f64>,
    /// `s_y` per grid point (damping only).
    pub(super) sy: Vec<f64>,
    /// The shape the step's march is shifted by (empty: marched as it is).
    pub(super) prediction: Prediction,
}

impl InertiaTerms {
    /// Index of the grid point at `u` (the marcher only evaluates there).
    #[inline(always)]
    pub(super) fn index(&self, u: f64) -> usize {
        grid_point(u, self.per_unit, self.rx.len())
    }
}

/// A link's ODE as the shooting solver sees it, with access to its history terms.
pub trait LinkSystem: OdeSystem + Send + Sync {
    /// The link's properties.
    fn props(&self) -> &LinkProps;
    /// The history terms, `None` for a static link.
    fn inertia(&self) -> Option<&InertiaTerms>;
    /// Loads the history of a time step with coefficients `c` from the integrator's fields
    /// x, y and ψ on the half-step grid (a static link has no history and ignores it).
    fn load_history(&mut self, c: &StepCoefficients, x: &Field, y: &Field, psi: &Field);
    /// Harmonic motion about the positions `x`, `y`, `ψ` on the half-step grid: `ẍ = −s (x −
    /// x(u))`, likewise y, and `ψ̈ = −s_rotary (ψ − ψ(u))`, undamped (`s = s_rotary = ω²` about
    /// an equilibrium at rest). The march from the equilibrium then stays on it, and the
    /// shooting Jacobian there is the linearised problem with harmonic inertia
    /// ([`crate::modes`]). A static link has no inertia and ignores it.
    fn load_harmonic(&mut self, s: f64, s_rotary: f64, x: &[f64], y: &[f64], psi: &[f64]);
    /// `∂q'/∂a` at `(u, q)` for an acceleration `a = (a_x, a_y)` added to the link's material
    /// at `u` (row `i` of `gain` is state `i`'s rate per unit `a_x` and `a_y`): how the Coriolis
    /// force enters the modes about a steady rotation (modes/coriolis.rs). Zero without inertia.
    fn acceleration_gain(&self, u: f64, q: &[f64], gain: &mut [[f64; 2]]);
    /// Whether the time step loaded last is marched in the deviation from its predicted shape
    /// (`analysis.march = "shifted"` where it holds, `shifted.rs`).
    fn marched_shifted(&self) -> bool {
        false
    }
}
