//! A link's unstressed shape: its natural curvature `κ₀(u)` (an arc, a polynomial, a table over
//! `u`) and the geometry that follows from it.
//!
//! The link's `ψ'` slot holds the *elastic* part of the curvature, `ψ' − ψ₀'` with
//! `ψ₀' = L κ₀(u)` (method-notes §7): the bending moment stays `m = (EI/L) · slot`, so every joint
//! condition written on the slot (a free end's moment, a pin's zero moment, a torque input) holds
//! for a curved link unchanged, and only the kinematic row `dψ/du = slot + L κ₀(u)` gains a term.
//! The unstressed tangent angle is `ψ₀(u) = ψ_s + L ∫₀ᵘ κ₀`, the unstressed neutral axis
//! `r₀(u) = r_s + L ∫₀ᵘ (cos ψ₀, sin ψ₀)`: exact chords for an arc, Gauss–Legendre otherwise.

use nalgebra::{Point2, Vector2};

/// The natural curvature `κ₀(u)` of a link, 1/m (positive turns the tangent counter-clockwise).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Curvature {
    /// Straight: `κ₀ = 0`.
    #[default]
    Straight,
    /// `κ₀(u) = Σ c_k u^k` (one coefficient: a circular arc of radius `1/c₀`).
    Polynomial(Vec<f64>),
    /// Piecewise linear through `(u_k, κ_k)` with `u` from 0 to 1 strictly increasing.
    Table {
        /// Sample points, `u₀ = 0 < … < u_last = 1`.
        u: Vec<f64>,
        /// `κ₀` at them, 1/m.
        kappa: Vec<f64>,
    },
}

impl Curvature {
    /// A circular arc of constant curvature `kappa` (1/m); zero is straight.
    pub fn arc(kappa: f64) -> Self {
        if kappa == 0.0 { Self::Straight } else { Self::Polynomial(vec![kappa]) }
    }

    /// Whether the link is straight when unstressed.
    pub fn is_straight(&self) -> bool {
        matches!(self, Self::Straight)
    }

    /// `κ₀(u)`, 1/m.
    #[inline]
    pub fn at(&self, u: f64) -> f64 {
        match self {
            Self::Straight => 0.0,
            Self::Polynomial(c) => c.iter().rev().fold(0.0, |acc, &ck| acc * u + ck),
            Self::Table { u: us, kappa } => {
                let k = us.partition_point(|&x| x <= u).saturating_sub(1).min(us.len() - 2);
                let t = (u - us[k]) / (us[k + 1] - us[k]);
                kappa[k] + t * (kappa[k + 1] - kappa[k])
            }
        }
    }

    /// `∫₀ᵘ κ₀`, 1/m (times `L`, the unstressed turn of the tangent from the start to `u`).
    pub fn integral(&self, u: f64) -> f64 {
        match self {
            Self::Straight => 0.0,
            Self::Polynomial(c) => {
                c.iter().enumerate().rev().fold(0.0, |acc, (k, &ck)| acc * u + ck / (k + 1) as f64) * u
            }
            Self::Table { u: us, kappa } => {
                let mut sum = 0.0;
                for k in 0..us.len() - 1 {
                    if u <= us[k] {
                        break;
                    }
                    let b = u.min(us[k + 1]);
                    let kb = self.at(b);
                    sum += 0.5 * (kappa[k] + kb) * (b - us[k]);
                }
                sum
            }
        }
    }

    /// The constant curvature of an arc, `None` for any other shape.
    fn constant(&self) -> Option<f64> {
        match self {
            Self::Straight => Some(0.0),
            Self::Polynomial(c) if c.len() == 1 => Some(c[0]),
            _ => None,
        }
    }
}

/// The unstressed geometry of a link of length `length` from `start` at angle `angle` with
/// curvature `curvature`.
#[derive(Debug, Clone, Copy)]
pub struct Unstressed<'a> {
    /// Position of `u = 0`.
    pub start: Point2<f64>,
    /// Tangent angle at `u = 0`, rad.
    pub angle: f64,
    /// Arc length, m.
    pub length: f64,
    /// Natural curvature.
    pub curvature: &'a Curvature,
}

/// Gauss–Legendre nodes and weights on [0, 1], 5 points (exact to degree 9).
const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_004, 0.118_463_442_528_094_54),
    (0.230_765_344_947_158_45, 0.239_314_335_249_683_23),
    (0.5, 0.284_444_444_444_444_44),
    (0.769_234_655_052_841_6, 0.239_314_335_249_683_23),
    (0.953_089_922_969_332, 0.118_463_442_528_094_54),
];

impl Unstressed<'_> {
    /// `ψ₀(u)`, rad.
    pub fn angle_at(&self, u: f64) -> f64 {
        if self.curvature.is_straight() {
            return self.angle;
        }
        self.angle + self.length * self.curvature.integral(u)
    }

    /// `r₀(u)`.
    pub fn position(&self, u: f64) -> Point2<f64> {
        let l = self.length;
        if let Some(k) = self.curvature.constant() {
            // The chord of an arc: length L u sinc(a), at the mean angle, a = κ L u / 2.
            let a = 0.5 * k * l * u;
            let sinc = if a.abs() < 1e-4 { 1.0 - a * a / 6.0 } else { a.sin() / a };
            let mean = self.angle + a;
            let chord = if k == 0.0 { l * u } else { l * u * sinc };
            return self.start + Vector2::new(mean.cos(), mean.sin()) * chord;
        }
        // Composite Gauss–Legendre on panels of at most 1/64 in u, at most 0.05 rad of turn.
        let turn = (0..=16).map(|k| self.curvature.at(k as f64 / 16.0).abs()).fold(0.0, f64::max) * l;
        let panels = ((u * 64.0f64.max(20.0 * turn)).ceil() as usize).max(1);
        let h = u / panels as f64;
        let mut r = Vector2::zeros();
        for p in 0..panels {
            for (x, w) in GAUSS5 {
                let psi = self.angle_at((p as f64 + x) * h);
                r += Vector2::new(psi.cos(), psi.sin()) * (w * h * l);
            }
        }
        self.start + r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arc_closes_into_a_circle_and_a_quadrature_agrees_with_its_chords() {
        let (r, l) = (0.3, 0.3 * std::f64::consts::TAU);
        let arc = Curvature::arc(1.0 / r);
        let g = Unstressed { start: Point2::new(1.0, 2.0), angle: 0.4, length: l, curvature: &arc };
        assert!((g.position(1.0) - g.start).norm() < 1e-15);
        assert!((g.angle_at(1.0) - 0.4 - std::f64::consts::TAU).abs() < 1e-14);
        // The same arc as a table and as a polynomial with a zero term: numerical integration.
        let table = Curvature::Table { u: vec![0.0, 0.5, 1.0], kappa: vec![1.0 / r; 3] };
        let poly = Curvature::Polynomial(vec![1.0 / r, 0.0]);
        for c in [&table, &poly] {
            let q = Unstressed { curvature: c, ..g };
            for u in [0.1, 0.37, 1.0] {
                assert!((q.position(u) - g.position(u)).norm() < 1e-14, "{c:?} at {u}");
                assert!((q.angle_at(u) - g.angle_at(u)).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn polynomial_and_table_integrals_are_exact() {
        let p = Curvature::Polynomial(vec![1.0, -2.0, 3.0]);
        assert_eq!(p.at(0.5), 1.0 - 1.0 + 0.75);
        assert!((p.integral(0.5) - (0.5 - 0.25 + 0.125)).abs() < 1e-15);
        let t = Curvature::Table { u: vec![0.0, 0.25, 1.0], kappa: vec![0.0, 1.0, 1.0] };
        assert_eq!(t.at(0.125), 0.5);
        assert!((t.integral(1.0) - (0.125 + 0.75)).abs() < 1e-15);
        assert!((t.integral(0.125) - 0.5 * 0.5 * 0.125).abs() < 1e-15);
    }
}
