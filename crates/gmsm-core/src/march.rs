//! Fixed-step marchers: classical RK4 (the paper's), and RK4 carrying the variational equations.
//!
//! The step `max_step` (the paper's `d`) need not divide the span: the span is cut into
//! `ceil(span / max_step)` equal steps, so every step is at most `max_step` and the grid is
//! uniform (later issues store history on exactly this grid).
//!
//! The variational march integrates `Φ' = J(u, q) Φ`, `Φ(u0) = I`, with the *same* RK4 stages
//! as the state. Because Runge–Kutta methods commute with linearisation, the result is the exact
//! derivative of the discrete RK4 map `q(u1) = M(q(u0))` (up to the accuracy of `J`), which is
//! what Newton needs for quadratic convergence on the discrete shooting equations.

use crate::error::{Error, first_non_finite};
use crate::ode::{OdeSystem, TangentProduct};
use crate::stats::MarchStats;

/// Number of equal RK4 steps of length at most `max_step` covering `span`.
///
/// A span that is a whole number of steps up to rounding (`1/0.005`) is not given an extra step.
pub fn steps_for(span: f64, max_step: f64) -> usize {
    let ratio = span.abs() / max_step;
    ((ratio - 1e-9 * ratio.max(1.0)).ceil() as usize).max(1)
}

/// Checks a step and a span before marching.
pub(crate) fn check_step(u0: f64, u1: f64, max_step: f64) -> Result<(), Error> {
    if !(max_step.is_finite() && max_step > 0.0) {
        return Err(Error::InvalidOption {
            field: "max_step",
            reason: format!("the RK4 step must be positive and finite, got {max_step}"),
        });
    }
    if !(u0.is_finite() && u1.is_finite()) {
        return Err(Error::InvalidOption {
            field: "span",
            reason: format!("the marching span must be finite, got [{u0}, {u1}]"),
        });
    }
    if steps_for(u1 - u0, max_step) > 100_000_000 {
        return Err(Error::InvalidOption {
            field: "max_step",
            reason: format!("step {max_step} needs more than 1e8 steps over [{u0}, {u1}]"),
        });
    }
    Ok(())
}

/// Scratch space for the marchers, reused between calls so the march loop never allocates.
#[derive(Debug, Default, Clone)]
pub struct Rk4Workspace {
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
    jac: Vec<f64>,
    kphi: [Vec<f64>; 4],
    phi_stage: Vec<f64>,
}

impl Rk4Workspace {
    /// An empty workspace; it grows to the system's size on first use.
    pub fn new() -> Self {
        Self::default()
    }

    fn fit(&mut self, n: usize, variational: bool) {
        for k in &mut self.k {
            k.resize(n, 0.0);
        }
        self.stage.resize(n, 0.0);
        if variational {
            self.jac.resize(n * n, 0.0);
            for k in &mut self.kphi {
                k.resize(n * n, 0.0);
            }
            self.phi_stage.resize(n * n, 0.0);
        }
    }
}

fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), Error> {
    if expected == found { Ok(()) } else { Err(Error::DimensionMismatch { what, expected, found }) }
}

/// Checks a march state after every step. The sum is a branch-free screen (any non-finite
/// entry makes it non-finite); only when it fails is the culprit looked for, and a sum that
/// merely overflowed passes.
#[inline(always)]
fn check_finite(q: &[f64], u: f64) -> Result<(), Error> {
    if q.iter().sum::<f64>().is_finite() {
        return Ok(());
    }
    match first_non_finite(q) {
        Some(component) => Err(Error::NonFinite { u, component }),
        None => Ok(()),
    }
}

/// The span of a march: from `u0` to `u1` in equal RK4 steps of at most `max_step` (the
/// paper's `d`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Start.
    pub u0: f64,
    /// End (may lie below the start: the march then runs backwards).
    pub u1: f64,
    /// Largest RK4 step.
    pub max_step: f64,
}

impl Span {
    /// From `u0` to `u1` in steps of at most `max_step`.
    pub fn new(u0: f64, u1: f64, max_step: f64) -> Self {
        Self { u0, u1, max_step }
    }
}

/// One march, everything it needs besides the system: the state `q` advanced in place over
/// `span` and, for a variational march, the state-transition matrix `Φ = ∂q(u1)/∂q(u0)`
/// (row-major `n × n`, overwritten: it starts as the identity). Every grid point `(u, q(u))`,
/// the start included, is handed to `observe`.
pub struct March<'a> {
    /// Where and in what steps.
    pub span: Span,
    /// The state, advanced in place.
    pub q: &'a mut [f64],
    /// `Φ` for a variational march; `None` marches the state alone.
    pub phi: Option<&'a mut [f64]>,
    /// Scratch space.
    pub ws: &'a mut Rk4Workspace,
    /// Called at every grid point.
    pub observe: &'a mut dyn FnMut(f64, &[f64]),
}

/// Runs `job` with classical RK4 (and the variational equations when it carries a `Φ`): the
/// one marcher behind [`OdeSystem::march`], [`rk4_march`] and [`rk4_march_variational`].
///
/// ```
/// use gmsm_core::{FnSystem, March, Rk4Workspace, Span, rk4};
/// let sys = FnSystem::new(1, |_u, _q: &[f64], dq: &mut [f64]| dq[0] = 1.0);
/// let mut seen = Vec::new();
/// let job = March {
///     span: Span::new(0.0, 1.0, 0.3),
///     q: &mut [0.0],
///     phi: None,
///     ws: &mut Rk4Workspace::new(),
///     observe: &mut |u, q| seen.push((u, q[0])),
/// };
/// rk4(&sys, job).unwrap();
/// assert_eq!(seen.len(), 5); // 1 / 0.3 → 4 equal steps of 0.25
/// assert!((seen[2].1 - 0.5).abs() < 1e-15);
/// ```
pub fn rk4<S: OdeSystem + ?Sized>(sys: &S, job: March<'_>) -> Result<MarchStats, Error> {
    let March { span, q, phi, ws, observe } = job;
    let n = sys.dim();
    check_len("march state", n, q.len())?;
    if let Some(phi) = &phi {
        check_len("state-transition matrix", n * n, phi.len())?;
    }
    check_step(span.u0, span.u1, span.max_step)?;
    ws.fit(n, phi.is_some());
    match phi {
        None => plain(sys, span, q, ws, observe),
        Some(phi) => variational(sys, span, q, phi, ws, observe),
    }
}

/// Marches `q` over `span` with classical RK4, in place.
///
/// ```
/// use gmsm_core::{FnSystem, Rk4Workspace, Span, rk4_march};
/// let sys = FnSystem::new(1, |_u, q: &[f64], dq: &mut [f64]| dq[0] = q[0]);
/// let mut q = [1.0];
/// rk4_march(&sys, Span::new(0.0, 1.0, 0.01), &mut q, &mut Rk4Workspace::new()).unwrap();
/// assert!((q[0] - 1f64.exp()).abs() < 1e-9);
/// ```
pub fn rk4_march<S: OdeSystem + ?Sized>(
    sys: &S,
    span: Span,
    q: &mut [f64],
    ws: &mut Rk4Workspace,
) -> Result<MarchStats, Error> {
    rk4(sys, March { span, q, phi: None, ws, observe: &mut |_, _| {} })
}

/// Marches `q` and the state-transition matrix `Φ = ∂q(u1)/∂q(u0)` over `span`.
///
/// `phi` (row-major `n × n`) is overwritten: it starts as the identity. The Jacobian comes from
/// [`OdeSystem::jacobian`], analytic where the system has one, finite differences otherwise.
///
/// ```
/// use gmsm_core::{FnSystem, Rk4Workspace, Span, rk4_march_variational};
/// // q' = 2q: Φ = e^2 for the unit span.
/// let sys = FnSystem::new(1, |_u, q: &[f64], dq: &mut [f64]| dq[0] = 2.0 * q[0]);
/// let (mut q, mut phi) = ([1.0], [0.0]);
/// let span = Span::new(0.0, 1.0, 0.01);
/// rk4_march_variational(&sys, span, &mut q, &mut phi, &mut Rk4Workspace::new()).unwrap();
/// assert!((phi[0] - 2f64.exp()).abs() < 1e-7);
/// ```
pub fn rk4_march_variational<S: OdeSystem + ?Sized>(
    sys: &S,
    span: Span,
    q: &mut [f64],
    phi: &mut [f64],
    ws: &mut Rk4Workspace,
) -> Result<MarchStats, Error> {
    rk4(sys, March { span, q, phi: Some(phi), ws, observe: &mut |_, _| {} })
}

/// The RK4 loop for the state alone (sizes checked, workspace fitted).
fn plain<S: OdeSystem + ?Sized>(
    sys: &S,
    span: Span,
    q: &mut [f64],
    ws: &mut Rk4Workspace,
    observe: &mut dyn FnMut(f64, &[f64]),
) -> Result<MarchStats, Error> {
    let Span { u0, u1, max_step } = span;
    let steps = steps_for(u1 - u0, max_step);
    let h = (u1 - u0) / steps as f64;
    let Rk4Workspace { k, stage, .. } = ws;
    let [k1, k2, k3, k4] = k;
    observe(u0, q);
    for s in 0..steps {
        let u = u0 + s as f64 * h;
        sys.rhs(u, q, k1);
        axpy_into(stage, q, 0.5 * h, k1);
        sys.rhs(u + 0.5 * h, stage, k2);
        axpy_into(stage, q, 0.5 * h, k2);
        sys.rhs(u + 0.5 * h, stage, k3);
        axpy_into(stage, q, h, k3);
        sys.rhs(u + h, stage, k4);
        rk4_combine(q, h, [k1, k2, k3, k4]);
        let u_next = if s + 1 == steps { u1 } else { u0 + (s + 1) as f64 * h };
        check_finite(q, u_next)?;
        observe(u_next, q);
    }
    Ok(MarchStats { steps, rhs_evaluations: 4 * steps as u64, jacobian_evaluations: 0 })
}

/// The RK4 loop for the state and `Φ` with the same stages (sizes checked, workspace fitted).
fn variational<S: OdeSystem + ?Sized>(
    sys: &S,
    span: Span,
    q: &mut [f64],
    phi: &mut [f64],
    ws: &mut Rk4Workspace,
    observe: &mut dyn FnMut(f64, &[f64]),
) -> Result<MarchStats, Error> {
    let Span { u0, u1, max_step } = span;
    let n = sys.dim();
    phi.fill(0.0);
    for i in 0..n {
        phi[i * n + i] = 1.0;
    }
    let steps = steps_for(u1 - u0, max_step);
    let h = (u1 - u0) / steps as f64;
    let Rk4Workspace { k, stage, jac, kphi, phi_stage } = ws;
    let [k1, k2, k3, k4] = k;
    let [p1, p2, p3, p4] = kphi;
    let mut stage_at = |u: f64, q: &[f64], dq: &mut [f64], phi: &[f64], out: &mut [f64]| {
        sys.rhs_and_tangent(u, q, dq, TangentProduct { phi, out, scratch: &mut jac[..] })
    };
    observe(u0, q);
    for s in 0..steps {
        let u = u0 + s as f64 * h;
        stage_at(u, q, k1, phi, p1);

        axpy_into(stage, q, 0.5 * h, k1);
        axpy_into(phi_stage, phi, 0.5 * h, p1);
        stage_at(u + 0.5 * h, stage, k2, phi_stage, p2);

        axpy_into(stage, q, 0.5 * h, k2);
        axpy_into(phi_stage, phi, 0.5 * h, p2);
        stage_at(u + 0.5 * h, stage, k3, phi_stage, p3);

        axpy_into(stage, q, h, k3);
        axpy_into(phi_stage, phi, h, p3);
        stage_at(u + h, stage, k4, phi_stage, p4);
        rk4_combine(q, h, [k1, k2, k3, k4]);
        rk4_combine(phi, h, [p1, p2, p3, p4]);
        let u_next = if s + 1 == steps { u1 } else { u0 + (s + 1) as f64 * h };
        check_finite(q, u_next)?;
        check_finite(phi, u_next).map_err(|e| match e {
            Error::NonFinite { u, component } => Error::NonFinite { u, component: component / n },
            e => e,
        })?;
        observe(u_next, q);
    }
    let jac_evals = 4 * steps as u64;
    let fd_rhs = if sys.has_analytic_jacobian() { 0 } else { jac_evals * (n as u64 + 1) };
    Ok(MarchStats { steps, rhs_evaluations: 4 * steps as u64 + fd_rhs, jacobian_evaluations: jac_evals })
}

/// The RK4 update `x += h/6 (k1 + 2 k2 + 2 k3 + k4)`, without index checks.
#[inline]
fn rk4_combine(x: &mut [f64], h: f64, [k1, k2, k3, k4]: [&[f64]; 4]) {
    let w = h / 6.0;
    for ((((xi, a), b), c), d) in x.iter_mut().zip(k1).zip(k2).zip(k3).zip(k4) {
        *xi += w * (a + 2.0 * (b + c) + d);
    }
}

/// `out = x + a * y`.
#[inline]
fn axpy_into(out: &mut [f64], x: &[f64], a: f64, y: &[f64]) {
    for ((o, xi), yi) in out.iter_mut().zip(x).zip(y) {
        *o = xi + a * yi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::FnSystem;

    fn oscillator() -> impl OdeSystem {
        FnSystem::new(2, |_u, q: &[f64], dq: &mut [f64]| {
            dq[0] = q[1];
            dq[1] = -q[0];
        })
    }

    #[test]
    fn steps_cover_the_span_without_a_spurious_extra_step() {
        assert_eq!(steps_for(1.0, 0.005), 200);
        assert_eq!(steps_for(0.05, 0.005), 10);
        assert_eq!(steps_for(1.0, 0.3), 4);
        assert_eq!(steps_for(1.0, 5.0), 1);
        assert_eq!(steps_for(-1.0, 0.5), 2);
    }

    #[test]
    fn rk4_is_fourth_order_with_steps_that_do_not_divide_the_span() {
        let sys = oscillator();
        let err = |d: f64| {
            let mut q = [1.0, 0.0];
            rk4_march(&sys, Span::new(0.0, 3.0, d), &mut q, &mut Rk4Workspace::new()).unwrap();
            (q[0] - 3f64.cos()).abs()
        };
        // 3 / 0.07 is not whole: the span is cut into 43 equal steps.
        let (e1, e2) = (err(0.14), err(0.07));
        let ratio = e1 / e2;
        assert!((13.0..19.0).contains(&ratio), "ratio {ratio}");
    }

    #[test]
    fn marching_backwards_works() {
        let sys = oscillator();
        let mut q = [3f64.cos(), -3f64.sin()];
        rk4_march(&sys, Span::new(3.0, 0.0, 0.001), &mut q, &mut Rk4Workspace::new()).unwrap();
        assert!((q[0] - 1.0).abs() < 1e-11 && q[1].abs() < 1e-11);
    }

    #[test]
    fn variational_matrix_is_the_derivative_of_the_discrete_map() {
        // Nonlinear: pendulum. Compare Φ with central differences of the RK4 map itself.
        let sys = FnSystem::new(2, |_u, q: &[f64], dq: &mut [f64]| {
            dq[0] = q[1];
            dq[1] = -4.0 * q[0].sin();
        });
        let q0 = [1.1, 0.3];
        let mut ws = Rk4Workspace::new();
        let (mut q, mut phi) = (q0, [0.0; 4]);
        let stats =
            rk4_march_variational(&sys, Span::new(0.0, 2.0, 0.05), &mut q, &mut phi, &mut ws).unwrap();
        assert_eq!(stats.steps, 40);
        assert_eq!(stats.jacobian_evaluations, 160);
        assert_eq!(stats.rhs_evaluations, 160 + 160 * 3);
        for j in 0..2 {
            let h = 1e-6;
            let (mut qp, mut qm) = (q0, q0);
            qp[j] += h;
            qm[j] -= h;
            rk4_march(&sys, Span::new(0.0, 2.0, 0.05), &mut qp, &mut ws).unwrap();
            rk4_march(&sys, Span::new(0.0, 2.0, 0.05), &mut qm, &mut ws).unwrap();
            for i in 0..2 {
                let fd = (qp[i] - qm[i]) / (2.0 * h);
                assert!((phi[i * 2 + j] - fd).abs() < 1e-6, "Φ[{i}{j}] {} vs {fd}", phi[i * 2 + j]);
            }
        }
        let mut q_plain = q0;
        rk4_march(&sys, Span::new(0.0, 2.0, 0.05), &mut q_plain, &mut ws).unwrap();
        assert!((q_plain[0] - q[0]).abs() < 1e-14, "the state must not depend on Φ");
    }

    #[test]
    fn blow_up_is_a_non_finite_error_not_a_number() {
        // q' = q^2 from q = 1 blows up at u = 1.
        let sys = FnSystem::new(1, |_u, q: &[f64], dq: &mut [f64]| dq[0] = q[0] * q[0]);
        let mut q = [1.0];
        let err = rk4_march(&sys, Span::new(0.0, 2.0, 0.01), &mut q, &mut Rk4Workspace::new()).unwrap_err();
        match err {
            Error::NonFinite { u, component: 0 } => assert!(u > 0.9 && u <= 2.0, "u = {u}"),
            e => panic!("unexpected {e:?}"),
        }
    }

    #[test]
    fn bad_arguments_are_errors() {
        let sys = oscillator();
        let mut ws = Rk4Workspace::new();
        let mut q = [1.0, 0.0];
        assert!(matches!(
            rk4_march(&sys, Span::new(0.0, 1.0, 0.0), &mut q, &mut ws),
            Err(Error::InvalidOption { field: "max_step", .. })
        ));
        assert!(matches!(
            rk4_march(&sys, Span::new(0.0, 1.0, f64::NAN), &mut q, &mut ws),
            Err(Error::InvalidOption { .. })
        ));
        assert!(matches!(
            rk4_march(&sys, Span::new(0.0, f64::INFINITY, 0.1), &mut q, &mut ws),
            Err(Error::InvalidOption { .. })
        ));
        let mut short = [1.0];
        assert!(matches!(
            rk4_march(&sys, Span::new(0.0, 1.0, 0.1), &mut short, &mut ws),
            Err(Error::DimensionMismatch { expected: 2, found: 1, .. })
        ));
        let mut phi = [0.0; 3];
        assert!(matches!(
            rk4_march_variational(&sys, Span::new(0.0, 1.0, 0.1), &mut q, &mut phi, &mut ws),
            Err(Error::DimensionMismatch { expected: 4, found: 3, .. })
        ));
    }
}
