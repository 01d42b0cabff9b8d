//! Closed-form solutions the solver is validated against.
//!
//! - [`timoshenko_cantilever`]: the paper's Example 1 (Eq. 14), linear, with shear.
//! - [`elastica_tip_force`]: the inextensible cantilever under a dead tip force perpendicular
//!   to its undeformed axis, in Bisshopp and Drucker's elliptic-integral form (Q. Appl. Math. 3
//!   (1945) 272), evaluated with Carlson's symmetric integrals to full double precision.
//! - [`rotating_beam::rotating_cantilever_frequencies`]: a uniform cantilever spinning about its
//!   root, its in-plane (lead-lag) or out-of-plane (flap) modes, by an independent shooting
//!   solve of the classic stiffened-beam equation.

pub mod rotating_beam;

use std::f64::consts::FRAC_PI_2;

/// A uniform cantilever with shear deformation (Timoshenko), clamped at `x = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimoshenkoCantilever {
    /// Length `L`.
    pub length: f64,
    /// Bending stiffness `EI`.
    pub ei: f64,
    /// Shear stiffness `κGA`.
    pub kga: f64,
    /// Uniform transverse load per length `f`.
    pub distributed_load: f64,
    /// Transverse tip force `F`.
    pub tip_force: f64,
}

/// Deflection `w(x)` and cross-section rotation `ψ(x)` of the Timoshenko cantilever (paper
/// Eq. 14).
pub fn timoshenko_cantilever(b: &TimoshenkoCantilever, x: f64) -> (f64, f64) {
    let (l, f, p) = (b.length, b.distributed_load, b.tip_force);
    let m0 = 0.5 * f * l * l + p * l; // root moment
    let q0 = p + f * l; // root shear
    let w = m0 / (2.0 * b.ei) * x * x - q0 / (6.0 * b.ei) * x.powi(3)
        + f / (24.0 * b.ei) * x.powi(4)
        + (q0 * x - 0.5 * f * x * x) / b.kga;
    let psi = m0 / b.ei * x - q0 / (2.0 * b.ei) * x * x + f / (6.0 * b.ei) * x.powi(3);
    (w, psi)
}

/// Tip of an inextensible elastica under a perpendicular dead tip force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticaTip {
    /// Tip coordinate along the undeformed axis, in units of `L`.
    pub x: f64,
    /// Tip coordinate along the force, in units of `L` (the deflection).
    pub y: f64,
    /// Tangent angle at the tip, radians.
    pub angle: f64,
}

/// The tip of a cantilever of length `L`, clamped along `+x`, under a dead tip force `P` along
/// `+y`, for `α = P L² / EI > 0`.
///
/// With `k² = (1 + sin φ₀)/2` and `sin θ₁ = 1/(k√2)` the tip angle `φ₀` solves
/// `√α = K(k) − F(θ₁, k)`; then `x/L = √(2 sin φ₀ / α)` and
/// `y/L = 1 − (2/√α)(E(k) − E(θ₁, k))`. Returns `None` for `α` not positive and finite.
///
/// ```
/// let tip = gmsm_mechanism::reference::elastica_tip_force(1.0).unwrap();
/// assert!((tip.y - 0.30172).abs() < 1e-5); // Bisshopp & Drucker's table
/// ```
pub fn elastica_tip_force(alpha: f64) -> Option<ElasticaTip> {
    if !(alpha.is_finite() && alpha > 0.0) {
        return None;
    }
    let root = alpha.sqrt();
    let modulus = |phi0: f64| {
        let k2 = 0.5 * (1.0 + phi0.sin());
        let theta1 = (1.0 / (2.0 * k2).sqrt()).min(1.0).asin();
        (k2, theta1)
    };
    let length_gap = |phi0: f64| {
        let (k2, theta1) = modulus(phi0);
        elliptic_f(FRAC_PI_2, k2) - elliptic_f(theta1, k2) - root
    };
    // The gap rises monotonically from -√α at φ₀ = 0 to +∞ as φ₀ → π/2: bisect to round-off.
    let (mut lo, mut hi) = (0.0, FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if length_gap(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let phi0 = 0.5 * (lo + hi);
    let (k2, theta1) = modulus(phi0);
    let x = (2.0 * phi0.sin() / alpha).sqrt();
    let y = 1.0 - 2.0 / root * (elliptic_e(FRAC_PI_2, k2) - elliptic_e(theta1, k2));
    Some(ElasticaTip { x, y, angle: phi0 })
}

/// Incomplete elliptic integral of the first kind `F(φ, m)`, parameter `m = k²`.
pub fn elliptic_f(phi: f64, m: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    s * carlson_rf(c * c, 1.0 - m * s * s, 1.0)
}

/// Incomplete elliptic integral of the second kind `E(φ, m)`, parameter `m = k²`.
pub fn elliptic_e(phi: f64, m: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    let (x, y) = (c * c, 1.0 - m * s * s);
    s * carlson_rf(x, y, 1.0) - m * s.powi(3) / 3.0 * carlson_rd(x, y, 1.0)
}

/// Carlson's `R_F(x, y, z)` by the duplication theorem (error below 1e-16 at this tolerance).
pub fn carlson_rf(mut x: f64, mut y: f64, mut z: f64) -> f64 {
    loop {
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lambda = sx * (sy + sz) + sy * sz;
        x = 0.25 * (x + lambda);
        y = 0.25 * (y + lambda);
        z = 0.25 * (z + lambda);
        let mean = (x + y + z) / 3.0;
        let (dx, dy, dz) = ((mean - x) / mean, (mean - y) / mean, (mean - z) / mean);
        if dx.abs().max(dy.abs()).max(dz.abs()) < 1e-3 {
            let e2 = dx * dy - dz * dz;
            let e3 = dx * dy * dz;
            return (1.0 + (e2 / 24.0 - 0.1 - 3.0 / 44.0 * e3) * e2 + e3 / 14.0) / mean.sqrt();
        }
    }
}

/// Carlson's `R_D(x, y, z)` by the duplication theorem.
pub fn carlson_rd(mut x: f64, mut y: f64, mut z: f64) -> f64 {
    let (mut sum, mut fac) = (0.0, 1.0);
    loop {
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lambda = sx * (sy + sz) + sy * sz;
        sum += fac / (sz * (z + lambda));
        fac *= 0.25;
        x = 0.25 * (x + lambda);
        y = 0.25 * (y + lambda);
        z = 0.25 * (z + lambda);
        let mean = 0.2 * (x + y + 3.0 * z);
        let (dx, dy, dz) = ((mean - x) / mean, (mean - y) / mean, (mean - z) / mean);
        if dx.abs().max(dy.abs()).max(dz.abs()) < 1e-3 {
            let (c1, c2, c3, c4) = (3.0 / 14.0, 1.0 / 6.0, 9.0 / 22.0, 3.0 / 26.0);
            let (c5, c6) = (0.25 * c3, 1.5 * c4);
            let ea = dx * dy;
            let eb = dz * dz;
            let ec = ea - eb;
            let ed = ea - 6.0 * eb;
            let ee = ed + ec + ec;
            let series =
                1.0 + ed * (-c1 + c5 * ed - c6 * dz * ee) + dz * (c2 * ee + dz * (-c3 * ec + dz * c4 * ea));
            return 3.0 * sum + fac * series / (mean * mean.sqrt());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn complete_integrals_match_known_values() {
        // K(m = 1/2) and E(m = 1/2) (Abramowitz & Stegun 17.3).
        assert!((elliptic_f(FRAC_PI_2, 0.5) - 1.854_074_677_301_372).abs() < 1e-14);
        assert!((elliptic_e(FRAC_PI_2, 0.5) - 1.350_643_881_047_675).abs() < 1e-14);
        // m = 0: F = E = φ.
        assert!((elliptic_f(0.7, 0.0) - 0.7).abs() < 1e-15);
        assert!((elliptic_e(0.7, 0.0) - 0.7).abs() < 1e-15);
    }

    #[test]
    fn incomplete_integrals_match_quadrature() {
        // Composite Simpson on the defining integrals, 20000 panels.
        let (phi, m) = (1.1, 0.8);
        let n = 20_000;
        let h = phi / n as f64;
        let (mut f, mut e) = (0.0, 0.0);
        for i in 0..=n {
            let t = i as f64 * h;
            let w = phi * crate::grid::simpson_weight(i, n + 1);
            let d = (1.0 - m * t.sin().powi(2)).sqrt();
            f += w / d;
            e += w * d;
        }
        assert!((elliptic_f(phi, m) - f).abs() < 1e-13);
        assert!((elliptic_e(phi, m) - e).abs() < 1e-13);
    }

    #[test]
    fn elastica_matches_bisshopp_drucker_table() {
        // α, vertical deflection / L (Bisshopp & Drucker 1945, five digits).
        for (alpha, dv) in [(1.0, 0.30172), (2.0, 0.49346), (10.0, 0.81061)] {
            let tip = elastica_tip_force(alpha).unwrap();
            assert!((tip.y - dv).abs() < 2e-5, "α = {alpha}: y = {}", tip.y);
        }
        // Small loads: the linear cantilever y = α/3.
        let tip = elastica_tip_force(1e-4).unwrap();
        assert!((tip.y - 1e-4 / 3.0).abs() < 1e-11);
        assert!(elastica_tip_force(0.0).is_none() && elastica_tip_force(f64::NAN).is_none());
    }

    #[test]
    fn timoshenko_satisfies_its_boundary_conditions() {
        let b =
            TimoshenkoCantilever { length: 2.0, ei: 3.0, kga: 7.0, distributed_load: 1.5, tip_force: 0.5 };
        let (w0, psi0) = timoshenko_cantilever(&b, 0.0);
        assert_eq!((w0, psi0), (0.0, 0.0));
        // Moment free tip: ψ'(L) = 0, by central difference.
        let h = 1e-5;
        let dpsi = (timoshenko_cantilever(&b, b.length + h).1 - timoshenko_cantilever(&b, b.length - h).1)
            / (2.0 * h);
        assert!(dpsi.abs() < 1e-8);
    }
}
