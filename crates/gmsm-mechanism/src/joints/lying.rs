//! The equations of a touching end that may lie along its flat obstacle ([`crate::link::Lying`]):
//! the joint set reads the lift-off state where it reads the end's.
//!
//! - The end's two force balances (turned to the surface, [`super::ContactRow`]) are those of
//!   the end with the lying part's own load `(1 − σ) L w` carried to it: along the surface
//!   nothing may remain (frictionless), and the normal force is the whole contact force, what
//!   the surface pushes on the lying part and on the lift-off point together.
//! - The moment condition stays: zero at the lift-off, where the curvature must be the flat
//!   surface's.
//! - One more equation, for the free fraction `σ`: a stop on `σ` at 1 whose balance is the
//!   angle at which the free part meets the surface. Closed (`σ = 1`) while the end touches with
//!   its tangent coming from the free side (a point contact) or does not touch at all; open
//!   (`σ < 1`) with the tangent along the surface there.

use nalgebra::Vector2;

use super::constraint::{EndSlot, end_position, get};
use crate::link::{Fixed, PSI};
use crate::model::Shape;

/// What the equations of a lying end need of its link.
#[derive(Debug, Clone, PartialEq)]
pub struct LyingEnd {
    /// The free fraction's index in the link's state.
    pub sigma: usize,
    /// Weight per length `Aρ g` at full load, N/m.
    pub weight: Vector2<f64>,
    /// The distributed load per length at full load, N/m.
    pub load: Vector2<f64>,
    /// Which of them a load path keeps at full value.
    pub fixed: Fixed,
}

impl LyingEnd {
    /// The lying part's own load `(1 − σ) L w` at end `end` of the stacked end states, with
    /// `factor(fixed)` the load factor of a load (N).
    pub fn lying_part_load(
        &self,
        end: &EndSlot,
        q0: &[f64],
        q1: &[f64],
        factor: impl Fn(bool) -> f64,
    ) -> Vector2<f64> {
        let sigma = get(end, self.sigma, q0, q1);
        let w = self.weight * factor(self.fixed.gravity) + self.load * factor(self.fixed.load);
        w * ((1.0 - sigma) * end.length)
    }
}

/// The balance of the free fraction's stop at end `end`: `min(−α, −w/L)`, with `α` the sine of
/// the angle at which the free part meets the surface `shape` from its free side (positive:
/// it comes from outside, a point contact) and `w = g − c N` the contact's complementarity
/// argument (its gap less the normal force times its compliance: negative where it touches).
/// Non-positive (the stop closed at `σ = 1`) where `α ≥ 0` or the end is apart; zero with
/// `σ < 1` only where `α = 0` while it touches.
pub fn lift_off_balance(end: &EndSlot, shape: &Shape, q0: &[f64], q1: &[f64], w: f64) -> f64 {
    let normal = shape.normal(end_position(end, q0, q1));
    let (s, c) = get(end, PSI, q0, q1).sin_cos();
    let alpha = -end.sign() * (normal.x * c + normal.y * s);
    (-alpha).min(-w / end.length)
}
