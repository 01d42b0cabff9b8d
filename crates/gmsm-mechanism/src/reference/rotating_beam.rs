//! The natural frequencies of a uniform Euler–Bernoulli cantilever spinning at `Ω` about an
//! axis through its root, in the frame that turns with it: the textbook equation
//!
//! `EI w'''' − (T w')' = ρA (ω² + c Ω²) w`,  `T(x) = ρA Ω² (L² − x²) / 2`,
//!
//! with `c = 1` for motion in the plane of rotation (lead-lag: the centrifugal force softens as
//! well as its tension stiffens) and `c = 0` out of it (flap). It leaves out the Coriolis
//! coupling of axial and transverse motion, and the axial stretch. Solved independently of the
//! crate's shooting machinery: the state `(w, w', EI w'', (EI w'')' − T w')` marched by RK4 from
//! the clamped root with the two free root values as unit vectors, `det` of the tip's moment and
//! shear (both zero at a free tip) as the characteristic function of `ω²`, scanned and bisected.
//! The validation target of modes about steady rotation.
//!
//! [`rotating_extensible_frequencies`] adds what the textbook leaves out, for the geometrically
//! exact extensible beam that a planar link with `axial = true` is: the stretch of the
//! centrifugal equilibrium, and the Coriolis force that couples axial and in-plane motion.

/// Motion in the plane of rotation (what a planar scene models) or out of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// In the plane of rotation: `c = 1`.
    LeadLag,
    /// Out of it: `c = 0`.
    Flap,
}

/// RK4 steps along the beam: fourth order, the frequencies to about 1e-12 relative.
const STEPS: usize = 2000;

/// `det` of the tip's `(EI w'', shear)` from the root's two unit starts, at `ω²` (per unit
/// `EI = ρA = L = 1`, speed `lambda = Ω √(ρA L⁴ / EI)`), up to a positive factor.
fn tip_determinant(omega2: f64, lambda: f64, plane: Plane) -> f64 {
    let c = if plane == Plane::LeadLag { 1.0 } else { 0.0 };
    let rhs = |x: f64, y: [f64; 4]| {
        let tension = 0.5 * lambda * lambda * (1.0 - x * x);
        [y[1], y[2], y[3] + tension * y[1], (omega2 + c * lambda * lambda) * y[0]]
    };
    tip_determinant_sign(rhs, [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]], |y| [y[2], y[3]])
}

/// `det [tip(y_1) … tip(y_K)]` of the solutions `y_k` from `starts` at the tip, up to a positive
/// factor: marched by RK4 in [`STEPS`] steps and made orthonormal (Gram–Schmidt, which keeps
/// their span and the determinant's sign) every [`REORTHONORMALISE`] steps. A fast spin's
/// tension makes the solutions grow as `exp(λ u)`, and without it they become parallel to
/// rounding (at `λ = 120` single shooting found a root at 0.2 where the first is 16).
fn tip_determinant_sign<const S: usize, const K: usize>(
    rhs: impl Fn(f64, [f64; S]) -> [f64; S],
    starts: [[f64; S]; K],
    tip: impl Fn(&[f64; S]) -> [f64; K],
) -> f64 {
    let h = 1.0 / STEPS as f64;
    let add = |a: [f64; S], b: [f64; S], f: f64| std::array::from_fn::<f64, S, _>(|i| a[i] + f * b[i]);
    let mut ys = starts;
    for step in 0..STEPS {
        let x = step as f64 * h;
        for y in &mut ys {
            let k1 = rhs(x, *y);
            let k2 = rhs(x + 0.5 * h, add(*y, k1, 0.5 * h));
            let k3 = rhs(x + 0.5 * h, add(*y, k2, 0.5 * h));
            let k4 = rhs(x + h, add(*y, k3, h));
            *y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        }
        if (step + 1) % REORTHONORMALISE == 0 {
            for k in 0..K {
                for j in 0..k {
                    let along: f64 = (0..S).map(|i| ys[k][i] * ys[j][i]).sum();
                    ys[k] = add(ys[k], ys[j], -along);
                }
                let size = ys[k].iter().map(|v| v * v).sum::<f64>().sqrt();
                ys[k].iter_mut().for_each(|v| *v /= size);
            }
        }
    }
    let m: Vec<[f64; K]> = ys.iter().map(&tip).collect();
    // m[k] is column k; the determinant of a 2 × 2 or 3 × 3.
    match K {
        2 => m[0][0] * m[1][1] - m[1][0] * m[0][1],
        3 => {
            let (a, b, c) = (m[0], m[1], m[2]);
            a[0] * (b[1] * c[2] - b[2] * c[1]) - b[0] * (a[1] * c[2] - a[2] * c[1])
                + c[0] * (a[1] * b[2] - a[2] * b[1])
        }
        _ => unreachable!("two or three free root values"),
    }
}

/// RK4 steps between two Gram–Schmidt passes of [`tip_determinant_sign`].
const REORTHONORMALISE: usize = 20;

/// The `count` lowest dimensionless frequencies `ω √(ρA L⁴ / EI)` of the cantilever spinning at
/// the dimensionless speed `lambda = Ω √(ρA L⁴ / EI)`, in the rotating frame.
pub fn rotating_cantilever_frequencies(lambda: f64, plane: Plane, count: usize) -> Vec<f64> {
    bisect_roots(|omega: f64| tip_determinant(omega * omega, lambda, plane), count)
}

/// An extensible cantilever spinning about its root, uniform and of one material (so that its
/// sections' `Iρ / (Aρ L²)` is `EI / (EA L²)`), per unit `EI = ρA = L = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extensible {
    /// The speed `Ω √(ρA L⁴ / EI)`.
    pub lambda: f64,
    /// The axial stiffness `EA L² / EI`.
    pub alpha: f64,
    /// Whether the Coriolis force is counted.
    pub coriolis: bool,
    /// Whether the sections' rotary inertia `Iρ ψ̈` is.
    pub rotary_inertia: bool,
    /// A point mass at the tip, `M / (ρA L)`.
    pub tip_mass: f64,
}

/// The `count` lowest dimensionless in-plane frequencies `ω √(ρA L⁴ / EI)` of `beam` in the
/// rotating frame.
///
/// The beam: `x' = (1 + ε) cos ψ`, `y' = (1 + ε) sin ψ`, `EA ε = h cos ψ + ν sin ψ`,
/// `EI ψ'' = −(1 + ε)(ν cos ψ − h sin ψ)`, `(h, ν)' = ρA a` (per unit length at rest, `a` the
/// absolute acceleration). Its equilibrium turning about its root is straight, with
/// `N = EA (cos k s / cos k − 1)`, `k = Ω √(ρA / EA) L` (per unit `L`). About it, with `δx`
/// real and `δy = i Y`, `δν = i V`, `δψ = i P` (the Coriolis force puts the two motions a
/// quarter period apart), the perturbation obeys the real system
///
/// `δx' = δh / EA`, `δh' = −ρA (ω² + Ω²) δx + 2 ρA ω Ω Y`,
/// `Y' = (1 + ε) P`, `V' = −ρA (ω² + Ω²) Y + 2 ρA ω Ω δx`, `EI P'' = −(1 + ε)(V − N P) − Iρ ω² P`
/// (the sections' turning feels no centrifugal force),
///
/// clamped at the root (`δx = Y = P = 0`) and free at the tip but for its mass `M`, which the
/// tip's force accelerates (`n(L) = −M a`): `δh = M (ω² + Ω²) δx − 2 M ω Ω Y`,
/// `V = M (ω² + Ω²) Y − 2 M ω Ω δx`, `P' = 0`. With it the equilibrium is `x = A sin k s`,
/// `N = EA (A k cos k s − 1)`, `A = EA / (EA k cos k − M Ω² L sin k)` (per unit `L`). The
/// root's three free values as unit vectors, RK4, and the tip's 3 × 3 determinant bisected in
/// `ω`.
pub fn rotating_extensible_frequencies(beam: Extensible, count: usize) -> Vec<f64> {
    let Extensible { lambda, alpha, coriolis, rotary_inertia, tip_mass } = beam;
    let k = lambda / alpha.sqrt();
    let amplitude = alpha / (alpha * k * k.cos() - tip_mass * lambda * lambda * k.sin());
    let coupling = if coriolis { 2.0 * lambda } else { 0.0 };
    let rho_i = if rotary_inertia { 1.0 / alpha } else { 0.0 };
    let det = |omega: f64| {
        let inertia = omega * omega + lambda * lambda;
        let rhs = |s: f64, y: [f64; 6]| {
            let strain = amplitude * k * (k * s).cos() - 1.0;
            let tension = alpha * strain;
            let [dx, dh, yy, v, p, q] = y;
            [
                dh / alpha,
                -inertia * dx + coupling * omega * yy,
                (1.0 + strain) * p,
                -inertia * yy + coupling * omega * dx,
                q,
                -(1.0 + strain) * (v - tension * p) - rho_i * omega * omega * p,
            ]
        };
        let unit = |i: usize| std::array::from_fn::<f64, 6, _>(|j| f64::from(u8::from(j == i)));
        tip_determinant_sign(rhs, [unit(1), unit(3), unit(5)], |y| {
            let [dx, dh, yy, v, _, q] = *y;
            [
                dh - tip_mass * (inertia * dx - coupling * omega * yy),
                v - tip_mass * (inertia * yy - coupling * omega * dx),
                q,
            ]
        })
    };
    bisect_roots(det, count)
}

/// The `count` lowest roots `ω > 0` of `det`, scanned in steps of 0.02 and bisected to rounding
/// (neighbouring modes are at least about 2 apart).
fn bisect_roots(det: impl Fn(f64) -> f64, count: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let (mut w, mut f) = (1e-3, det(1e-3));
    while out.len() < count {
        let next = w + 0.02;
        let g = det(next);
        if f.signum() != g.signum() {
            let (mut lo, mut hi, mut flo) = (w, next, f);
            while hi - lo > 1e-14 * hi {
                let mid = 0.5 * (lo + hi);
                let fm = det(mid);
                if fm.signum() == flo.signum() {
                    (lo, flo) = (mid, fm);
                } else {
                    hi = mid;
                }
            }
            out.push(0.5 * (lo + hi));
        }
        (w, f) = (next, g);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At rest: the cantilever's `(β L)²` (1.8751², 4.6941², 7.8548²). Spinning, flap: Wright,
    /// Smith, Thresher and Wang's table (J. Appl. Mech. 49 (1982)), 3.6816 at `λ = 1`, 4.1373
    /// at 2, 4.7973 at 3; lead-lag is flap with `ω²` lowered by `λ²` exactly (the two equations
    /// differ by that term alone).
    #[test]
    fn at_rest_the_cantilever_and_spinning_the_published_flap_frequencies() {
        let rest = rotating_cantilever_frequencies(0.0, Plane::Flap, 3);
        for (got, beta) in rest.iter().zip([1.875104068711961, 4.694091132974175, 7.854757438237613]) {
            assert!((got / (beta * beta) - 1.0).abs() < 1e-10, "{got} vs {}", beta * beta);
        }
        for (lambda, published) in [(1.0, 3.6816), (2.0, 4.1373), (3.0, 4.7973)] {
            let flap = rotating_cantilever_frequencies(lambda, Plane::Flap, 1)[0];
            let lag = rotating_cantilever_frequencies(lambda, Plane::LeadLag, 1)[0];
            eprintln!("lambda {lambda}: flap {flap:.6} (published {published}), lead-lag {lag:.6}");
            assert!((flap - published).abs() < 1e-4, "{flap} vs {published}");
            assert!((lag * lag + lambda * lambda - flap * flap).abs() < 1e-8 * flap * flap);
        }
    }

    /// The paper's spin-up beams at their final speeds (docs/paths-and-modes.md): the first
    /// in-plane frequency in rotation against the one at rest, 4.1 % and 15.9 % above it.
    #[test]
    fn the_spin_up_beams_are_stiffer_spinning() {
        for (rho_a, ei, l, speed, above) in [
            (2766.67 * 7.299e-5, 6.895e10 * 8.214e-9, 8.0, 2.0, 0.041),
            (3000.0 * 4e-4, 7e10 * 1.997e-7, 10.0, 6.0, 0.159),
        ] {
            let scale = f64::sqrt(rho_a * l * l * l * l / ei);
            let rest = rotating_cantilever_frequencies(0.0, Plane::LeadLag, 1)[0] / scale;
            let spinning = rotating_cantilever_frequencies(speed * scale, Plane::LeadLag, 1)[0] / scale;
            eprintln!("at {speed} rad/s: {spinning:.4} rad/s spinning, {rest:.4} at rest");
            assert!((1.0 - rest / spinning - above).abs() < 1e-3, "{rest} vs {spinning}");
        }
    }

    /// Nearly inextensible (`EA L²/EI = 1e8`), the extensible beam is the textbook's, with the
    /// Coriolis force or without; soft in stretch, the Coriolis force lowers the first in-plane
    /// frequency (it couples it to the axial motion above).
    #[test]
    fn a_stiff_extensible_beam_is_the_textbooks_and_a_soft_one_feels_the_coriolis_force() {
        for lambda in [1.0, 3.0] {
            let textbook = rotating_cantilever_frequencies(lambda, Plane::LeadLag, 2);
            for coriolis in [false, true] {
                let beam = Extensible { lambda, alpha: 1e8, coriolis, rotary_inertia: false, tip_mass: 0.0 };
                let stiff = rotating_extensible_frequencies(beam, 2);
                for (a, b) in stiff.iter().zip(&textbook) {
                    assert!((a / b - 1.0).abs() < 1e-6, "{a} vs {b}");
                }
            }
            let soft =
                Extensible { lambda, alpha: 60.0, coriolis: true, rotary_inertia: false, tip_mass: 0.0 };
            let with = rotating_extensible_frequencies(soft, 1)[0];
            let without = rotating_extensible_frequencies(Extensible { coriolis: false, ..soft }, 1)[0];
            eprintln!(
                "lambda {lambda}, EA L^2/EI = 60: {with:.6} with the Coriolis force, {without:.6} without"
            );
            assert!(with < without);
        }
    }
}
