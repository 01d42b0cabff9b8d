//! A link's physical properties (SI units): stiffnesses, masses, damping, loads, its unstressed
//! shape, a taper, point loads and the outer fibre for stresses.

use super::layout::{DE, DPSI, H, NU, PSI};
use crate::shape::Curvature;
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
    /// The end that may lie along a flat obstacle in statics, whose free fraction is then one
    /// more state ([`Lying`]); `None` for most links.
    pub lying: Option<Lying>,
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

impl PointLoad {
    /// The point of a grid of `points` equally spaced points over `u ∈ [0, 1]` nearest to the
    /// load: where it acts (the model puts a grid point there, `Model::subintervals_fitting_loads`).
    pub fn nearest_point(&self, points: usize) -> usize {
        (self.u * (points - 1) as f64).round() as usize
    }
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
    /// `λ_b = (Aρ L⁴ c_a / EI)^{1/4}`, the bending exponent of a time step's u-ODE; 0 for a
    /// rigid link (its u-ODE has no growing solutions: its states are polynomials in `u`).
    pub fn bending_exponent(&self, ca: f64) -> f64 {
        if self.rigid { 0.0 } else { (self.rho_a * self.length.powi(4) * ca / self.ei).powf(0.25) }
    }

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

    /// State dimension: the beam's ([`Self::beam_dim`]), and the free fraction of a lying link.
    pub fn dim(&self) -> usize {
        self.beam_dim() + usize::from(self.lying.is_some())
    }

    /// The beam's state dimension: 8 with stretch, 6 without.
    pub fn beam_dim(&self) -> usize {
        if self.stretch { 8 } else { 6 }
    }
}

/// Which end of a link may lie along the obstacle its joint touches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lying {
    /// The end at `u = 1` (else the start, `u = 0`).
    pub at_end: bool,
    /// The surface's curvature along the link, towards rising `u`, 1/m (0 on a line): the
    /// lying part's, an arc.
    pub curvature: f64,
}

impl Lying {
    /// `u` on the link of the free part's `v` at free fraction `sigma`.
    pub fn link_u(&self, v: f64, sigma: f64) -> f64 {
        if self.at_end { sigma * v } else { 1.0 - sigma + sigma * v }
    }

    /// `u` of the lift-off point at free fraction `sigma`.
    pub fn lift_off_u(&self, sigma: f64) -> f64 {
        if self.at_end { sigma } else { 1.0 - sigma }
    }
}
