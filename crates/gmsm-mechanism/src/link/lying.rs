//! A link whose end lies along an obstacle (a free end on a flat, or a clamp's wrap): the part
//! next to that end rests on the surface, and only the rest of the link (its free part) bends.
//!
//! Where the free part leaves the surface (the lift-off point) is an unknown of the solve: the
//! free fraction `σ` of the link's length, one more state of the link that the march carries
//! unchanged (`σ' = 0`). The free part is marched on its own coordinate `v ∈ [0, 1]`, which
//! maps to the link's `u` as `u = σ v` (the link's end lies) or `u = 1 − σ + σ v` (its start
//! lies), so its ODE is the link's scaled by `σ`:
//!
//! ```text
//! dq/dv = σ f(u(v), q),   dσ/dv = 0
//! ```
//!
//! and the Jacobian gains the column `∂(σ f)/∂σ = f` (a link admitted here is uniform along its
//! length, so `f` does not depend on `u` itself). The joint equations then read the lift-off
//! state where they read the end's: the surface's tangent and curvature there, and the lying
//! part's load passed along it (joints/lying.rs). After the solve `grid::resample` puts the
//! solution back on the link's own grid, the lying part from its closed form ([`lying_state`]):
//! along the surface, carrying only a tangential force that its own load changes.
//!
//! Only statics and load paths use it: runs and modes keep the end's point contact
//! ([`crate::model::Model::point_contacts_only`]), and the stability count is taken only where
//! nothing lies.

use gmsm_core::OdeSystem;

use super::layout::{DPSI, H, NU, PSI, X, Y};
use super::props::{LinkProps, Lying};
use super::system::{InertiaTerms, LinkSystem};
use crate::integrator::{Field, StepCoefficients};

/// The free part's ODE: the link's (`inner`, of dimension `n`) scaled by `σ = q[n]`.
pub(super) struct LyingLink {
    pub(super) inner: Box<dyn LinkSystem>,
    pub(super) lying: Lying,
}

impl OdeSystem for LyingLink {
    fn dim(&self) -> usize {
        self.inner.dim() + 1
    }

    fn rhs(&self, v: f64, q: &[f64], dq: &mut [f64]) {
        let n = self.inner.dim();
        let sigma = q[n];
        self.inner.rhs(self.lying.link_u(v, sigma), &q[..n], &mut dq[..n]);
        dq[..n].iter_mut().for_each(|d| *d *= sigma);
        dq[n] = 0.0;
    }

    fn has_analytic_jacobian(&self) -> bool {
        self.inner.has_analytic_jacobian()
    }

    fn jacobian(&self, v: f64, q: &[f64], jac: &mut [f64]) {
        let n = self.inner.dim();
        let (m, sigma) = (n + 1, q[n]);
        let u = self.lying.link_u(v, sigma);
        let mut inner = vec![0.0; n * n];
        let mut f = vec![0.0; n];
        self.inner.rhs_and_jacobian(u, &q[..n], &mut f, &mut inner);
        jac.fill(0.0);
        for i in 0..n {
            for j in 0..n {
                jac[i * m + j] = sigma * inner[i * n + j];
            }
            jac[i * m + n] = f[i];
        }
    }

    fn typical_magnitude(&self, i: usize) -> f64 {
        if i < self.inner.dim() { self.inner.typical_magnitude(i) } else { 1.0 }
    }
}

impl LinkSystem for LyingLink {
    fn props(&self) -> &LinkProps {
        self.inner.props()
    }

    fn inertia(&self) -> Option<&InertiaTerms> {
        self.inner.inertia()
    }

    fn load_history(&mut self, _: &StepCoefficients, _: &Field, _: &Field, _: &Field) {
        debug_assert!(false, "a lying link is static only: runs keep the end's point contact");
    }

    /// The stability count about an equilibrium where nothing lies (`σ = 1`, so `v = u` and
    /// the history grid is the link's); one where part of the link lies is refused before
    /// ([`crate::modes`]).
    fn load_harmonic(&mut self, s: f64, s_rotary: f64, x: &[f64], y: &[f64], psi: &[f64]) {
        self.inner.load_harmonic(s, s_rotary, x, y, psi);
    }

    fn acceleration_gain(&self, _: f64, _: &[f64], gain: &mut [[f64; 2]]) {
        gain.fill([0.0; 2]);
    }
}

/// The free fraction `σ` in a lying link's state.
pub fn free_fraction(props: &LinkProps, q: &[f64]) -> f64 {
    q[props.beam_dim()]
}

/// `∫ t ds` over arc length `s` of an arc of curvature `kappa` leaving at angle `theta`: its
/// chord, m (along a line, `s t`).
pub fn arc_chord(theta: f64, kappa: f64, s: f64) -> [f64; 2] {
    if (kappa * s).abs() > 1e-6 {
        let ((s0, c0), (s1, c1)) = (theta.sin_cos(), (theta + kappa * s).sin_cos());
        [(s1 - s0) / kappa, (c0 - c1) / kappa]
    } else {
        // The chord of a nearly straight arc, to rounding: along the mean angle, shortened by
        // (κ s)²/24.
        let mid = theta + 0.5 * kappa * s;
        let short = 1.0 - (kappa * s).powi(2) / 24.0;
        [s * short * mid.cos(), s * short * mid.sin()]
    }
}

/// The two parts of the lying part's load per length along the link, N/m: its weight `Aρ g`
/// and its distributed load `f` (uniform on a link that may lie), as `props` give them.
pub fn lying_load_parts(props: &LinkProps) -> [[f64; 2]; 2] {
    let [gx, gy] = props.gravity;
    [[props.rho_a * gx, props.rho_a * gy], props.load[0]]
}

/// The lying part's load per length along the link `w = Aρ g + f` at a solve's load factor
/// (the props as the solve ramped them), N/m: its component along the surface is what the
/// tangential force carries along the lying part (the surface takes the normal one).
pub fn lying_load(props: &LinkProps) -> [f64; 2] {
    let [weight, load] = lying_load_parts(props);
    [weight[0] + load[0], weight[1] + load[1]]
}

/// How much of a lying link lies on its obstacle at free fraction `sigma`, m.
pub fn lying_length(props: &LinkProps, sigma: f64) -> f64 {
    (1.0 - sigma) * props.length
}

/// The link's state at `u` on its lying part, from the lift-off state `q` (free fraction `σ`
/// in it), with its derivative in `u`. The lying part follows the surface: an arc of the
/// surface's curvature `κ` (straight on a line) tangent at the lift-off, its moment `EI κ`
/// constant, so it carries no shear: only a tangential force `N`, which its own load `w`
/// changes by `−w·t` per length ([`lying_load`]).
pub fn lying_state(props: &LinkProps, lying: Lying, q: &[f64], u: f64) -> (Vec<f64>, Vec<f64>) {
    let sigma = free_fraction(props, q);
    let (l, kappa, w) = (props.length, lying.curvature, lying_load(props));
    let s = (u - lying.lift_off_u(sigma)) * l;
    let theta = q[PSI];
    let psi = theta + kappa * s;
    let (s0, c0) = theta.sin_cos();
    let (s1, c1) = psi.sin_cos();
    let chord = arc_chord(theta, kappa, s);
    let tension = c0 * q[H] + s0 * q[NU] - (w[0] * chord[0] + w[1] * chord[1]);
    let mut state = q.to_vec();
    state[PSI] = psi;
    state[DPSI] = l * kappa;
    (state[H], state[NU]) = (tension * c1, tension * s1);
    (state[X], state[Y]) = (q[X] + chord[0], q[Y] + chord[1]);
    let mut rates = vec![0.0; q.len()];
    let rate = -l * (w[0] * c1 + w[1] * s1);
    let turn = l * kappa;
    rates[PSI] = turn;
    rates[H] = rate * c1 - tension * turn * s1;
    rates[NU] = rate * s1 + tension * turn * c1;
    (rates[X], rates[Y]) = (l * c1, l * s1);
    (state, rates)
}
