//! The geometrically exact planar link (paper Eq. 8) as a state-space ODE in arc length.
//!
//! State, `n = 6` without axial stretch, `n = 8` with it:
//! `[ψ, ψ', h, ν, x, y, e, e']` (indices [`PSI`] … [`DE`]), primes `d/du` on `u ∈ [0, 1]`.
//!
//! ```text
//! ψ'' = (L²/EI) [ Iρ ψ̈ − (1 + e'/L)(ν cos ψ − h sin ψ) ]
//! h'  = L (Aρ ẍ + σ1 ẋ − Aρ g_x − f_x(u))
//! ν'  = L (Aρ ÿ + σ2 ẏ − Aρ g_y − f_y(u))
//! x'  = (L + e') cos ψ,   y' = (L + e') sin ψ
//! e'' = (L/EA) (h cos ψ + ν sin ψ)'                       (expanded with the lines above)
//! ```
//!
//! In a time step the accelerations and velocities are affine in the unknown new position,
//! `ẅ = c_a w − r_w(u)`, `ẇ = c_v w − s_w(u)` (see [`crate::stepping`]), with the history terms
//! `r_w`, `s_w` stored on the RK4 half-step grid ([`InertiaTerms`]), loaded by the link itself
//! from the integrator's fields ([`LinkSystem::load_history`]). Statics drops them.
//!
//! A curved link ([`LinkProps::curvature`]) carries the elastic curvature `ψ' − L κ₀(u)` in the
//! `ψ'` slot, so the first row reads `dψ/du = slot + L κ₀(u)` and nothing else changes
//! ([`crate::shape`]).
//!
//! A rigid link ([`LinkProps::rigid`]) is the limit `EI → ∞` written in the internal moment
//! `m = EI ψ'/L`: its `ψ'` slot holds `m`, with `ψ' = 0` and `m' = L [Iρ ψ̈ − (ν cos ψ − h sin ψ)]`.
//! Its states are then polynomials in `u` of degree 3 at most (positions linear, forces quadratic,
//! the moment cubic), which RK4 integrates exactly: its position and the balances along it are
//! exact, with no stiffness to resolve.
//!
//! Which terms exist is fixed when the link is built ([`build_link`]): stretch, rotary inertia,
//! damping, gravity and inertia are const generic switches, so a link pays only for what it uses.

use gmsm_core::{OdeSystem, TangentProduct};

use crate::integrator::{Field, StepCoefficients};
use crate::shape::Curvature;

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

/// Physical properties of one link, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkProps {
    /// Undeformed length `L`.
    pub length: f64,
    /// Bending stiffness `EI`.
    pub ei: f64,
    /// Axial stiffness `EA`.
    pub ea: f64,
    /// Mass per length `Aρ`.
    pub rho_a: f64,
    /// Rotary inertia per length `Iρ`.
    pub rho_i: f64,
    /// Viscous damping per length along global x and y, `[σ1, σ2]`.
    pub damping: [f64; 2],
    /// Gravity, global, m/s².
    pub gravity: [f64; 2],
    /// A dead distributed load per length `f(u)`, global, N/m: its values at `u = 0` and `u = 1`,
    /// linear between.
    pub load: [[f64; 2]; 2],
    /// Axial stretch (n = 8) or inextensible (n = 6).
    pub stretch: bool,
    /// Keep the rotary inertia term `Iρ ψ̈`.
    pub rotary_inertia: bool,
    /// A rigid link: it does not bend, and the state's `ψ'` slot holds the internal moment `m`
    /// (`ψ ≡` const along it). `ei` is then a reference stiffness for the solver's scales only.
    pub rigid: bool,
    /// The natural curvature `κ₀(u)`: the `ψ'` slot holds `ψ' − L κ₀` ([`crate::shape`]).
    pub curvature: Curvature,
    /// The section's outer fibre, for stresses (`None`: not known, or a rigid link).
    pub fibre: Option<Fibre>,
    /// Dead point loads inside the link, by rising `u`.
    pub point_loads: Vec<PointLoad>,
    /// A distributed load along the link's left normal `(−sin ψ, cos ψ)`, turning with it (a
    /// pressure), N/m: its values at `u = 0` and `u = 1`, linear between. Not conservative.
    pub pressure: [f64; 2],
    /// A rectangle section tapering linearly along the link (`None`: uniform). `ei`, `ea`,
    /// `rho_a`, `rho_i` and `fibre` are then the values at `u = 0`, and the `ψ'` slot holds
    /// `m L / EI(0)`.
    pub taper: Option<Taper>,
    /// What of the link's own loads a load path leaves at full value ([`Fixed`]).
    pub fixed: Fixed,
}

/// The loads of a link a load path's `λ` does not scale (`[path] loads` names the others):
/// they act at full value all along the path, a preload.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Fixed {
    /// The distributed load and the pressure.
    pub load: bool,
    /// Gravity.
    pub gravity: bool,
}

/// A rectangle section whose width `b` and thickness `t` vary linearly from `u = 0` to `u = 1`:
/// `A ∝ b t`, `I ∝ b t³`, the outer fibre at `t/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Taper {
    /// `b` at `u = 0` and `u = 1`, m.
    pub b: [f64; 2],
    /// `t` at `u = 0` and `u = 1`, m.
    pub t: [f64; 2],
}

impl Taper {
    fn at(v: [f64; 2], u: f64) -> f64 {
        v[0] + (v[1] - v[0]) * u
    }

    /// `A(u)/A(0)`.
    #[inline]
    pub fn area_ratio(&self, u: f64) -> f64 {
        Self::at(self.b, u) * Self::at(self.t, u) / (self.b[0] * self.t[0])
    }

    /// `I(u)/I(0)`.
    #[inline]
    pub fn inertia_ratio(&self, u: f64) -> f64 {
        Self::at(self.b, u) * Self::at(self.t, u).powi(3) / (self.b[0] * self.t[0].powi(3))
    }

    /// `t(u)/t(0)`.
    #[inline]
    pub fn depth_ratio(&self, u: f64) -> f64 {
        Self::at(self.t, u) / self.t[0]
    }
}

/// A dead point force and moment at `u` inside a link (`0 < u < 1`): the internal force and
/// moment step there, `h(u⁺) − h(u⁻) = −F_x`, `ν` likewise, `m(u⁺) − m(u⁻) = −M` (a free end
/// beyond `u` carries nothing). The shooting grid puts a node at `u`, and the step is a jump in
/// its continuity equations ([`gmsm_core::BoundaryConditions::jump`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLoad {
    /// Where, `0 < u < 1`.
    pub u: f64,
    /// Force, global x and y, N.
    pub force: [f64; 2],
    /// Moment, counter-clockwise, N m.
    pub moment: f64,
    /// At full value all along a load path (not one `[path] loads` names).
    pub fixed: bool,
}

/// What the outer-fibre stress `N/A ∓ m c/I` needs of a section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fibre {
    /// Area `A`, m².
    pub area: f64,
    /// Second moment `I`, m⁴.
    pub inertia: f64,
    /// Distance `c` of the outer fibres from the neutral axis, m (`t/2` for a rectangle).
    pub distance: f64,
}

impl LinkProps {
    /// The section forces at state `q`: axial `N` (tension positive), shear `Q` (along the left
    /// normal) and moment `m` (counter-clockwise), as the part beyond the point exerts them on
    /// the part before it (at a free end they are the applied load).
    pub fn section_forces(&self, q: &[f64]) -> [f64; 3] {
        let (s, c) = q[PSI].sin_cos();
        [q[H] * c + q[NU] * s, q[NU] * c - q[H] * s, self.moment_factor() * q[DPSI]]
    }
}

impl LinkProps {
    /// The internal moment per unit of the state's `ψ'` slot: `EI/L` (`m = EI ψ'/L`), or 1 for
    /// a rigid link, whose slot holds `m` itself. Every joint equation and observable reads the
    /// moment through it, so they serve both kinds.
    pub fn moment_factor(&self) -> f64 {
        if self.rigid { 1.0 } else { self.ei / self.length }
    }

    /// `(A(u)/A(0), I(u)/I(0))`: (1, 1) for a uniform link.
    #[inline]
    pub fn section_ratios(&self, u: f64) -> (f64, f64) {
        self.taper.map_or((1.0, 1.0), |t| (t.area_ratio(u), t.inertia_ratio(u)))
    }

    /// The outer fibre at `u` (`None` when the section has none).
    pub fn fibre_at(&self, u: f64) -> Option<Fibre> {
        let f = self.fibre?;
        Some(match self.taper {
            None => f,
            Some(t) => Fibre {
                area: f.area * t.area_ratio(u),
                inertia: f.inertia * t.inertia_ratio(u),
                distance: f.distance * t.depth_ratio(u),
            },
        })
    }

    /// Adds `lambda` times the part of the state's step across `load` (`q(u⁺) − q(u⁻)`) that
    /// does not depend on the state: all of it but a stretching link's axial strain
    /// ([`axial_strain_step`](Self::axial_strain_step)).
    pub fn add_jump(&self, load: &PointLoad, lambda: f64, jump: &mut [f64]) {
        jump[H] -= lambda * load.force[0];
        jump[NU] -= lambda * load.force[1];
        jump[DPSI] -= lambda * load.moment / self.moment_factor();
    }

    /// Adds the whole step across `load` where the tangent angle is `psi` to `jump`.
    pub fn add_jump_at(&self, load: &PointLoad, psi: f64, jump: &mut [f64]) {
        self.add_jump(load, 1.0, jump);
        if self.stretch {
            jump[DE] += self.axial_strain_step(load.force, psi).0;
        }
    }

    /// The step of a stretching link's axial strain `e'` across a point force `force` where
    /// the tangent angle is `ψ`, and its derivative in `ψ`: `e' = (L/EA) N` holds on both sides
    /// (the axial relation at `u = 1`, carried along by the ODE), and the axial force
    /// `N = h cos ψ + ν sin ψ` steps by minus the force's tangential part. Zero without stretch.
    pub fn axial_strain_step(&self, force: [f64; 2], psi: f64) -> (f64, f64) {
        if !self.stretch {
            return (0.0, 0.0);
        }
        let (s, c) = psi.sin_cos();
        let k = self.length / self.ea;
        (-k * (force[0] * c + force[1] * s), k * (force[0] * s - force[1] * c))
    }

    /// State dimension: 8 with stretch, 6 without.
    pub fn dim(&self) -> usize {
        if self.stretch { 8 } else { 6 }
    }
}

/// History terms of one time step on the half-step grid (`2 m N + 1` points for `N`
/// subintervals of `m` RK4 steps): `ẍ = c_a x − rx[k]`, `ẋ = c_v x − sx[k]`, likewise y and ψ.
/// Only the link writes them ([`LinkSystem::load_history`]), and only those its terms use.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InertiaTerms {
    /// Acceleration coefficient `c_a` (∝ 1/Δt²).
    ca: f64,
    /// Velocity coefficient `c_v` (∝ 1/Δt).
    cv: f64,
    /// Grid points per unit `u` (`2 m N`): point `k` sits at `u = k / per_unit`.
    per_unit: f64,
    /// `r_x` per grid point.
    rx: Vec<f64>,
    /// `r_y` per grid point.
    ry: Vec<f64>,
    /// `r_ψ` per grid point (rotary inertia only).
    rpsi: Vec<f64>,
    /// `s_x` per grid point (damping only).
    sx: Vec<f64>,
    /// `s_y` per grid point (damping only).
    sy: Vec<f64>,
}

impl InertiaTerms {
    /// Index of the grid point at `u` (the marcher only evaluates there).
    #[inline]
    fn index(&self, u: f64) -> usize {
        let x = u * self.per_unit;
        debug_assert!((x - x.round()).abs() < 1e-6, "u = {u} is off the history grid");
        // Truncation of x + ½ rounds (u ≥ 0); `f64::round` is a library call on baseline x86-64.
        ((x + 0.5).max(0.0) as usize).min(self.rx.len().saturating_sub(1))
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
    /// Harmonic motion at `s = ω²` about the positions `x`, `y`, `ψ` on the half-step grid:
    /// `ẍ = −s (x − x(u))`, likewise y and ψ, undamped. The march from the equilibrium then
    /// stays on it, and the shooting Jacobian there is the linearised problem with harmonic
    /// inertia ([`crate::modes`]). A static link has no inertia and ignores it.
    fn load_harmonic(&mut self, s: f64, x: &[f64], y: &[f64], psi: &[f64]);
}

/// Builds the link ODE with exactly the terms in use: stretch and rotary inertia from `props`,
/// damping and gravity when non-zero, inertia when `dynamic`.
pub fn build_link(props: LinkProps, dynamic: bool) -> Box<dyn LinkSystem> {
    let damped = props.damping != [0.0, 0.0];
    // Gravity and a distributed load are one term: a force per length along the link.
    let gravity = props.gravity != [0.0, 0.0] || props.load != [[0.0; 2]; 2] || props.pressure != [0.0; 2];
    let rotary = props.rotary_inertia && props.rho_i != 0.0 && dynamic;
    let stretch = props.stretch;
    macro_rules! pick {
        ($($s:literal $r:literal $d:literal $g:literal $y:literal),* $(,)?) => {
            match (stretch, rotary, damped && dynamic, gravity, dynamic) {
                $(($s, $r, $d, $g, $y) => Box::new(Link::<$s, $r, $d, $g, $y>::new(props)),)*
                _ => unreachable!("every combination is listed"),
            }
        };
    }
    pick!(
        false false false false false, false false false true false,
        true false false false false, true false false true false,
        false false false false true, false false false true true,
        false false true false true, false false true true true,
        false true false false true, false true false true true,
        false true true false true, false true true true true,
        true false false false true, true false false true true,
        true false true false true, true false true true true,
        true true false false true, true true false true true,
        true true true false true, true true true true true,
    )
}

/// The link ODE, specialised by const switches: STretch, ROtary inertia, DAmping, GRavity,
/// DYnamics.
pub struct Link<const ST: bool, const RO: bool, const DA: bool, const GR: bool, const DY: bool> {
    props: LinkProps,
    inertia: InertiaTerms,
    /// `ψ'` per unit of the slot: 1, or 0 for a rigid link (whose slot holds the moment).
    slope: f64,
    /// The slot's rate per unit of `Iρ ψ̈ − (ν cos ψ − h sin ψ)`: `L²/EI`, or `L` for a rigid link.
    l2_ei: f64,
    l_ea: f64,
}

impl<const ST: bool, const RO: bool, const DA: bool, const GR: bool, const DY: bool>
    Link<ST, RO, DA, GR, DY>
{
    fn new(props: LinkProps) -> Self {
        let (slope, l2_ei) =
            if props.rigid { (0.0, props.length) } else { (1.0, props.length * props.length / props.ei) };
        let l_ea = props.length / props.ea;
        Self { props, inertia: InertiaTerms::default(), slope, l2_ei, l_ea }
    }

    /// `dψ/du` per unit of the slot at `u`: the slot is `m L / EI(0)`, so `EI(0)/EI(u)`.
    #[inline(always)]
    fn slope_at(&self, u: f64) -> f64 {
        match self.props.taper {
            None => self.slope,
            Some(t) => self.slope / t.inertia_ratio(u),
        }
    }

    /// The pressure at `u`, N/m.
    #[inline(always)]
    fn pressure_at(&self, u: f64) -> f64 {
        let [p0, p1] = self.props.pressure;
        p0 + (p1 - p0) * u
    }

    /// `Iρ(u)`.
    #[inline(always)]
    fn rho_i(&self, u: f64) -> f64 {
        match self.props.taper {
            None => self.props.rho_i,
            Some(t) => self.props.rho_i * t.inertia_ratio(u),
        }
    }

    /// `(h', ν')` at grid point `u` and their derivatives with respect to x and y.
    #[inline(always)]
    fn force_rates(&self, u: f64, q: &[f64], s: f64, c: f64) -> (f64, f64, f64) {
        let p = &self.props;
        let l = p.length;
        let (mut dh, mut dnu) = (0.0, 0.0);
        let mut dstiff = 0.0;
        let rho_a = match p.taper {
            None => p.rho_a,
            Some(t) => p.rho_a * t.area_ratio(u),
        };
        if DY {
            let t = &self.inertia;
            let k = t.index(u);
            dh = rho_a * (t.ca * q[X] - t.rx[k]);
            dnu = rho_a * (t.ca * q[Y] - t.ry[k]);
            dstiff = rho_a * t.ca;
            if DA {
                dh += p.damping[0] * (t.cv * q[X] - t.sx[k]);
                dnu += p.damping[1] * (t.cv * q[Y] - t.sy[k]);
            }
        }
        if GR {
            let [f0, f1] = p.load;
            dh -= rho_a * p.gravity[0] + f0[0] + (f1[0] - f0[0]) * u;
            dnu -= rho_a * p.gravity[1] + f0[1] + (f1[1] - f0[1]) * u;
            if p.pressure != [0.0; 2] {
                // f = p(u) (−sin ψ, cos ψ).
                let pn = self.pressure_at(u);
                dh += pn * s;
                dnu -= pn * c;
            }
        }
        (l * dh, l * dnu, l * dstiff)
    }

    #[inline(always)]
    fn rhs_with(&self, u: f64, q: &[f64], s: f64, c: f64, dq: &mut [f64]) {
        let l = self.props.length;
        let (h, nu) = (q[H], q[NU]);
        let de = if ST { q[DE] } else { 0.0 };
        let bend = nu * c - h * s;
        let mut curv = if ST { -(1.0 + de / l) * bend } else { -bend };
        if RO {
            let t = &self.inertia;
            let k = t.index(u);
            curv += self.rho_i(u) * (t.ca * q[PSI] - t.rpsi[k]);
        }
        let (dh, dnu, _) = self.force_rates(u, q, s, c);
        dq[PSI] = self.slope_at(u) * q[DPSI];
        if !self.props.curvature.is_straight() {
            dq[PSI] += l * self.props.curvature.at(u);
        }
        dq[DPSI] = self.l2_ei * curv;
        dq[H] = dh;
        dq[NU] = dnu;
        dq[X] = (l + de) * c;
        dq[Y] = (l + de) * s;
        if ST {
            // (h cos ψ + ν sin ψ)' with ψ' = dψ/du, the natural curvature's part included.
            let w = dq[PSI];
            dq[E] = q[DE];
            dq[DE] = self.l_ea * (dh * c - h * s * w + dnu * s + nu * c * w);
        }
    }

    /// The nonzeros of `∂f/∂q` at `(u, q)`: the Jacobian is sparse (16 of 64 entries with
    /// stretch, 10 of 36 without), and the variational march multiplies by it four times per
    /// RK4 step, so it is applied from this list rather than as a dense matrix.
    #[inline(always)]
    fn tangent_with(&self, u: f64, q: &[f64], s: f64, c: f64) -> Tangent {
        let l = self.props.length;
        let (h, nu) = (q[H], q[NU]);
        let de = if ST { q[DE] } else { 0.0 };
        let sf = if ST { 1.0 + de / l } else { 1.0 };
        let (dh, dnu, dstiff) = self.force_rates(u, q, s, c);
        let (mut dh_dx, mut dnu_dy) = (dstiff, dstiff);
        if DA && DY {
            dh_dx += l * self.props.damping[0] * self.inertia.cv;
            dnu_dy += l * self.props.damping[1] * self.inertia.cv;
        }
        let mut d_curv_dpsi = sf * (nu * s + h * c);
        if RO {
            d_curv_dpsi += self.rho_i(u) * self.inertia.ca;
        }
        let mut t = Tangent {
            psi_slope: self.slope_at(u),
            dpsi: [self.l2_ei * d_curv_dpsi, self.l2_ei * sf * s, -self.l2_ei * sf * c, 0.0],
            dh_dx,
            dnu_dy,
            x_psi: -(l + de) * s,
            y_psi: (l + de) * c,
            de: [0.0; 6],
            force_psi: [0.0; 2],
        };
        if GR && self.props.pressure != [0.0; 2] {
            let pn = self.pressure_at(u);
            t.force_psi = [l * pn * c, l * pn * s];
        }
        if ST {
            t.dpsi[3] = -self.l2_ei * (nu * c - h * s) / l;
            // dψ/du, as in the rhs.
            let mut w = t.psi_slope * q[DPSI];
            if !self.props.curvature.is_straight() {
                w += l * self.props.curvature.at(u);
            }
            let k = self.l_ea;
            t.de = [
                k * (-dh * s - h * c * w + dnu * c - nu * s * w + c * t.force_psi[0] + s * t.force_psi[1]),
                k * (-h * s + nu * c) * t.psi_slope,
                -k * s * w,
                k * c * w,
                k * c * dh_dx,
                k * s * dnu_dy,
            ];
        }
        t
    }

    #[inline(always)]
    fn jacobian_with(&self, u: f64, q: &[f64], s: f64, c: f64, jac: &mut [f64]) {
        let n = if ST { 8 } else { 6 };
        let t = self.tangent_with(u, q, s, c);
        jac[..n * n].fill(0.0);
        let at = |i: usize, j: usize| i * n + j;
        jac[at(PSI, DPSI)] = t.psi_slope;
        jac[at(DPSI, PSI)] = t.dpsi[0];
        jac[at(DPSI, H)] = t.dpsi[1];
        jac[at(DPSI, NU)] = t.dpsi[2];
        jac[at(H, X)] = t.dh_dx;
        jac[at(NU, Y)] = t.dnu_dy;
        jac[at(H, PSI)] = t.force_psi[0];
        jac[at(NU, PSI)] = t.force_psi[1];
        jac[at(X, PSI)] = t.x_psi;
        jac[at(Y, PSI)] = t.y_psi;
        if ST {
            jac[at(DPSI, DE)] = t.dpsi[3];
            jac[at(X, DE)] = c;
            jac[at(Y, DE)] = s;
            jac[at(E, DE)] = 1.0;
            jac[at(DE, 0)..at(DE, 0) + 6].copy_from_slice(&t.de);
        }
    }

    /// `out = J · phi` for row-major `n × n` `phi`, from the nonzeros alone.
    #[inline(always)]
    fn apply_tangent(&self, t: &Tangent, s: f64, c: f64, phi: &[f64], out: &mut [f64]) {
        let n = if ST { 8 } else { 6 };
        let row = |i: usize| &phi[i * n..(i + 1) * n];
        let (p_psi, p_dpsi, p_h, p_nu, p_x, p_y) = (row(PSI), row(DPSI), row(H), row(NU), row(X), row(Y));
        let (out_psi, rest) = out[..n * n].split_at_mut(n);
        let (out_dpsi, rest) = rest.split_at_mut(n);
        let (out_h, rest) = rest.split_at_mut(n);
        let (out_nu, rest) = rest.split_at_mut(n);
        let (out_x, rest) = rest.split_at_mut(n);
        let (out_y, rest) = rest.split_at_mut(n);
        for j in 0..n {
            out_psi[j] = t.psi_slope * p_dpsi[j];
            out_dpsi[j] = t.dpsi[0] * p_psi[j] + t.dpsi[1] * p_h[j] + t.dpsi[2] * p_nu[j];
            out_h[j] = t.dh_dx * p_x[j];
            out_nu[j] = t.dnu_dy * p_y[j];
            out_x[j] = t.x_psi * p_psi[j];
            out_y[j] = t.y_psi * p_psi[j];
        }
        if GR && self.props.pressure != [0.0; 2] {
            for j in 0..n {
                out_h[j] += t.force_psi[0] * p_psi[j];
                out_nu[j] += t.force_psi[1] * p_psi[j];
            }
        }
        if ST {
            let p_de = row(DE);
            let (out_e, out_de) = rest.split_at_mut(n);
            for j in 0..n {
                out_dpsi[j] += t.dpsi[3] * p_de[j];
                out_x[j] += c * p_de[j];
                out_y[j] += s * p_de[j];
                out_e[j] = p_de[j];
                out_de[j] = t.de[0] * p_psi[j]
                    + t.de[1] * p_dpsi[j]
                    + t.de[2] * p_h[j]
                    + t.de[3] * p_nu[j]
                    + t.de[4] * p_x[j]
                    + t.de[5] * p_y[j];
            }
        }
    }
}

/// Nonzeros of a link's Jacobian besides the constant ones (`∂ψ/∂ψ'`, `∂e/∂e'`, and
/// `∂(x, y)'/∂e'` = `(cos ψ, sin ψ)`).
struct Tangent {
    /// `∂ψ'/∂(slot)`: 1, `EI(0)/EI(u)` for a tapered link, 0 for a rigid one.
    psi_slope: f64,
    /// Row ψ'': columns ψ, h, ν, e'.
    dpsi: [f64; 4],
    /// `∂h'/∂x`.
    dh_dx: f64,
    /// `∂ν'/∂y`.
    dnu_dy: f64,
    /// `∂x'/∂ψ`.
    x_psi: f64,
    /// `∂y'/∂ψ`.
    y_psi: f64,
    /// Row e'': columns ψ, ψ', h, ν, x, y.
    de: [f64; 6],
    /// `(∂h'/∂ψ, ∂ν'/∂ψ)` of a pressure (zero without).
    force_psi: [f64; 2],
}

impl<const ST: bool, const RO: bool, const DA: bool, const GR: bool, const DY: bool> OdeSystem
    for Link<ST, RO, DA, GR, DY>
{
    fn dim(&self) -> usize {
        if ST { 8 } else { 6 }
    }

    #[inline(always)]
    fn rhs(&self, u: f64, q: &[f64], dq: &mut [f64]) {
        let (s, c) = libm::sincos(q[PSI]);
        self.rhs_with(u, q, s, c, dq);
    }

    fn has_analytic_jacobian(&self) -> bool {
        true
    }

    fn jacobian(&self, u: f64, q: &[f64], jac: &mut [f64]) {
        let (s, c) = libm::sincos(q[PSI]);
        self.jacobian_with(u, q, s, c, jac);
    }

    /// One `sin_cos` for both: it dominated the variational march's profile.
    fn rhs_and_jacobian(&self, u: f64, q: &[f64], dq: &mut [f64], jac: &mut [f64]) {
        let (s, c) = libm::sincos(q[PSI]);
        self.rhs_with(u, q, s, c, dq);
        self.jacobian_with(u, q, s, c, jac);
    }

    /// The product from the Jacobian's nonzeros: the dense product was 19 % of the spin-up's
    /// profile.
    #[inline(always)]
    fn rhs_and_tangent(&self, u: f64, q: &[f64], dq: &mut [f64], product: TangentProduct<'_>) {
        let (s, c) = libm::sincos(q[PSI]);
        self.rhs_with(u, q, s, c, dq);
        let t = self.tangent_with(u, q, s, c);
        self.apply_tangent(&t, s, c, product.phi, product.out);
    }

    /// Forces are measured against `max(EI/L², Aρ L² c_a)`: in a time step the inertial force
    /// of moving a link by its own length can dwarf `EI/L²`, and rounding in the forces grows
    /// with it; positions against `L`.
    fn typical_magnitude(&self, i: usize) -> f64 {
        let p = &self.props;
        let force = || {
            let elastic = p.ei / (p.length * p.length);
            if DY { elastic.max(p.rho_a * p.length * p.length * self.inertia.ca) } else { elastic }
        };
        match i {
            H | NU => force(),
            // A rigid link's slot holds its moment.
            DPSI if p.rigid => force() * p.length,
            X | Y | E | DE => p.length,
            _ => 1.0,
        }
    }
}

impl<const ST: bool, const RO: bool, const DA: bool, const GR: bool, const DY: bool> LinkSystem
    for Link<ST, RO, DA, GR, DY>
{
    fn props(&self) -> &LinkProps {
        &self.props
    }
    fn inertia(&self) -> Option<&InertiaTerms> {
        if DY { Some(&self.inertia) } else { None }
    }

    fn load_history(&mut self, c: &StepCoefficients, x: &Field, y: &Field, psi: &Field) {
        if !DY {
            return;
        }
        let t = &mut self.inertia;
        let points = x.w.len();
        (t.ca, t.cv, t.per_unit) = (c.ca, c.cv, (points - 1) as f64);
        for (v, used) in
            [(&mut t.rx, true), (&mut t.ry, true), (&mut t.rpsi, RO), (&mut t.sx, DA), (&mut t.sy, DA)]
        {
            if used {
                v.resize(points, 0.0);
            }
        }
        for k in 0..points {
            let (rx, sx) = x.terms(k, c);
            let (ry, sy) = y.terms(k, c);
            (t.rx[k], t.ry[k]) = (rx, ry);
            if DA {
                (t.sx[k], t.sy[k]) = (sx, sy);
            }
            if RO {
                t.rpsi[k] = psi.terms(k, c).0;
            }
        }
    }

    fn load_harmonic(&mut self, s: f64, x: &[f64], y: &[f64], psi: &[f64]) {
        if !DY {
            return;
        }
        let t = &mut self.inertia;
        (t.ca, t.cv, t.per_unit) = (-s, 0.0, (x.len() - 1) as f64);
        let at_rest = |w: &[f64]| w.iter().map(|w| -s * w).collect::<Vec<_>>();
        (t.rx, t.ry) = (at_rest(x), at_rest(y));
        if RO {
            t.rpsi = at_rest(psi);
        }
        if DA {
            (t.sx, t.sy) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Scheme;
    use crate::model::Integrator;
    use gmsm_core::testing::check_jacobian;

    fn props(stretch: bool, rotary: bool, damping: f64, gravity: f64) -> LinkProps {
        // A rigid link for the inextensible variants with gravity, so that both kinds are checked.
        LinkProps {
            rigid: !stretch && gravity != 0.0 && damping == 0.0,
            load: [[0.0, 0.1 * gravity], [0.2 * gravity, -0.3 * gravity]],
            length: 0.4,
            ei: 30.0,
            ea: 5e6,
            rho_a: 0.2,
            rho_i: 1e-6,
            damping: [damping, 0.5 * damping],
            gravity: [0.3 * gravity, gravity],
            stretch,
            rotary_inertia: rotary,
            curvature: if stretch { Curvature::Polynomial(vec![0.5, -1.0]) } else { Curvature::Straight },
            fibre: None,
            fixed: Default::default(),
            point_loads: Vec::new(),
            pressure: [0.4 * gravity, -0.2 * gravity],
            taper: (!stretch && gravity != 0.0 && damping != 0.0)
                .then_some(Taper { b: [0.02, 0.01], t: [0.002, 0.0015] }),
        }
    }

    #[test]
    fn analytic_jacobian_matches_finite_differences_for_every_variant() {
        for stretch in [false, true] {
            for rotary in [false, true] {
                for damping in [0.0, 0.7] {
                    for gravity in [0.0, -9.81] {
                        for dynamic in [false, true] {
                            let mut link = build_link(props(stretch, rotary, damping, gravity), dynamic);
                            // A history on 11 points (u = k / 10) with c_a = 4e4, c_v = 200.
                            let ramp = |a: f64| (0..11).map(|k| a + 0.1 * k as f64).collect::<Vec<_>>();
                            let field = |a: f64| Field {
                                w: ramp(a),
                                v: ramp(3.0 * a),
                                a: ramp(0.2),
                                acc: ramp(-0.1),
                            };
                            let c = Scheme::of(Integrator::Newmark { a1: 0.5, a2: 0.5 }).at(0.01);
                            link.load_history(&c, &field(1.0), &field(-2.0), &field(0.5));
                            let n = link.dim();
                            let q: Vec<f64> =
                                [0.7, -0.3, 12.0, -4.0, 0.2, 0.1, 1e-5, 2e-5].into_iter().take(n).collect();
                            let mut a = vec![0.0; n * n];
                            link.jacobian(0.3, &q, &mut a);
                            check_jacobian(&link, 0.3, &q, 1e-6).unwrap_or_else(|e| {
                                panic!("S{stretch} R{rotary} D{damping} G{gravity} Y{dynamic}: {e}")
                            });
                            let (mut dq, mut dq2, mut a2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n * n]);
                            link.rhs(0.3, &q, &mut dq);
                            link.rhs_and_jacobian(0.3, &q, &mut dq2, &mut a2);
                            assert_eq!((&dq, &a), (&dq2, &a2), "rhs_and_jacobian must equal rhs + jacobian");
                            let phi: Vec<f64> = (0..n * n).map(|k| ((k * 7919) % 23) as f64 - 11.0).collect();
                            let (mut dq3, mut tangent, mut scratch) =
                                (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * n]);
                            let product =
                                TangentProduct { phi: &phi, out: &mut tangent, scratch: &mut scratch };
                            link.rhs_and_tangent(0.3, &q, &mut dq3, product);
                            assert_eq!(dq3, dq, "rhs_and_tangent's rhs");
                            for i in 0..n {
                                for j in 0..n {
                                    let dense: f64 = (0..n).map(|k| a[i * n + k] * phi[k * n + j]).sum();
                                    let t = tangent[i * n + j];
                                    assert!((t - dense).abs() <= 1e-12 * (1.0 + dense.abs()), "J·Φ[{i},{j}]");
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn statics_ignores_inertia_and_history() {
        let link = build_link(props(false, true, 0.7, 0.0), false);
        assert!(link.inertia().is_none());
        let mut dq = [0.0; 6];
        link.rhs(0.5, &[0.0, 0.0, 1.0, 2.0, 0.0, 0.0], &mut dq);
        assert_eq!((dq[H], dq[NU]), (0.0, 0.0));
    }
}
