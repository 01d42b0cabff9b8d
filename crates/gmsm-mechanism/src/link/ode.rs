//! The link ODE (paper Eq. 8) with its analytic Jacobian and tangent products, specialised by
//! const switches for the terms in use ([`build_link`]).

use gmsm_core::{Error, March, MarchStats, OdeSystem, TangentProduct};

use super::layout::{DE, DPSI, E, H, NU, PSI, X, Y};
use super::lying::LyingLink;
use super::props::LinkProps;
use super::shifted;
use super::system::{InertiaTerms, LinkSystem};
use crate::integrator::{Field, StepCoefficients};
/// Builds the link ODE with exactly the terms in use: stretch and rotary inertia from `props`,
/// damping and gravity when non-zero, inertia when `dynamic`.
pub fn build_link(props: LinkProps, dynamic: bool) -> Box<dyn LinkSystem> {
    match props.lying {
        Some(lying) => Box::new(LyingLink { inner: build_beam(props, dynamic), lying }),
        None => build_beam(props, dynamic),
    }
}

/// The beam's own ODE ([`build_link`] without the lying end).
fn build_beam(props: LinkProps, dynamic: bool) -> Box<dyn LinkSystem> {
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

    /// `Aρ(u)`.
    #[inline(always)]
    fn rho_a(&self, u: f64) -> f64 {
        match self.props.taper {
            None => self.props.rho_a,
            Some(t) => self.props.rho_a * t.area_ratio(u),
        }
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
        let rho_a = self.rho_a(u);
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
            curv += self.rho_i(u) * (t.ca_psi * q[PSI] - t.rpsi[k]);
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
            d_curv_dpsi += self.rho_i(u) * self.inertia.ca_psi;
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

    /// A time step marches the deviation from the predicted shape where it has one
    /// (`shifted.rs`); everything else the plain RK4.
    fn march(&self, job: March<'_>) -> Result<MarchStats, Error> {
        if self.marched_shifted() {
            shifted::march_shifted(self, &self.inertia.prediction, self.inertia.per_unit, job)
        } else {
            gmsm_core::rk4(self, job)
        }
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
        (t.ca, t.ca_psi, t.cv, t.per_unit) = (c.ca, c.ca, c.cv, (points - 1) as f64);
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
        t.prediction.clear();
        if shifted::wanted(&self.props, c, 2.0 / t.per_unit) {
            let p = &self.props;
            let bend = !p.rigid && p.taper.is_none() && p.curvature.is_straight() && !RO;
            let breaks: Vec<usize> =
                p.point_loads.iter().map(|l| 2 * l.nearest_point(points / 2 + 1)).collect();
            let (rx, ry, per_unit) = (&t.rx, &t.ry, t.per_unit);
            let psi_hat = |k: usize| if bend && k % 2 == 0 { psi.terms(k, c).0 / c.ca } else { 0.0 };
            let predicted = |k: usize| [rx[k] / c.ca, ry[k] / c.ca, psi_hat(k)];
            t.prediction.update(points, predicted, per_unit, bend, &breaks);
        }
    }

    fn load_harmonic(&mut self, s: f64, s_rotary: f64, x: &[f64], y: &[f64], psi: &[f64]) {
        if !DY {
            return;
        }
        let t = &mut self.inertia;
        (t.ca, t.ca_psi, t.cv, t.per_unit) = (-s, -s_rotary, 0.0, (x.len() - 1) as f64);
        t.prediction.clear();
        let about = |w: &[f64], s: f64| w.iter().map(|w| -s * w).collect::<Vec<_>>();
        (t.rx, t.ry) = (about(x, s), about(y, s));
        if RO {
            t.rpsi = about(psi, s_rotary);
        }
        if DA {
            (t.sx, t.sy) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        }
    }

    fn marched_shifted(&self) -> bool {
        DY && !self.inertia.prediction.is_empty()
    }

    fn acceleration_gain(&self, u: f64, q: &[f64], gain: &mut [[f64; 2]]) {
        gain.fill([0.0; 2]);
        if !DY {
            return;
        }
        // h' and ν' hold L Aρ ẍ and L Aρ ÿ (force_rates); with stretch e'' holds their
        // component along the tangent.
        let m = self.props.length * self.rho_a(u);
        gain[H][0] = m;
        gain[NU][1] = m;
        if ST {
            let (s, c) = libm::sincos(q[PSI]);
            gain[DE] = [self.l_ea * c * m, self.l_ea * s * m];
        }
    }
}
