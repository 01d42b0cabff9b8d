//! How a time step is discretised in `u` and solved: the stiffness of the time-discrete u-ODE,
//! the automatic number of subintervals it asks for, and Newton's settings for a step.

use gmsm_core::{JacobianUpdate, NewtonOptions};

use crate::model::Model;

/// Largest stiffness exponent per subinterval, `λ / N`, run as given. Rounding is amplified
/// about `exp(λ / N)` across a subinterval: at 12 that is 1.6e5, harmless; the spin-up at
/// dt = 1e-4 (λ = 155) with N = 5 (31 per subinterval) converged for 63 steps and then failed,
/// and those steps were off by 0.35 % of the deflection (N = 13 and more agree to 1e-9).
pub const MAX_LAMBDA_PER_SUBINTERVAL: f64 = 12.0;

/// `λ = (Aρ L⁴ c_a / EI)^{1/4}`: the growth rate across a link of the transverse solutions of
/// the time-discrete u-ODE. Multiple shooting needs `λ / N` of order one.
pub fn stiffness_exponent(model: &Model, ca: f64) -> f64 {
    model
        .links
        .iter()
        .map(|l| (l.props.rho_a * l.props.length.powi(4) * ca / l.props.ei).powf(0.25))
        .fold(0.0, f64::max)
}

/// The automatic number of subintervals: `max(4, ⌈λ/2⌉)`, at most 400.
pub fn auto_subintervals(model: &Model, ca: f64) -> usize {
    subintervals_for(stiffness_exponent(model, ca))
}

/// [`auto_subintervals`] for a known `λ`.
pub(super) fn subintervals_for(lambda: f64) -> usize {
    ((lambda / 2.0).ceil() as usize).clamp(4, 400)
}

/// Scaled residual tolerance of a time step (see [`dynamic_newton_options`]).
const DYNAMIC_RESIDUAL_TOL: f64 = 1e-13;

/// Residual tolerance of a time step: [`DYNAMIC_RESIDUAL_TOL`], or the rounding level when
/// larger. Forces carry rounding of order `ε c_a Aρ L²|x|` (the inertia term is `c_a` times an
/// absolute position), and through `ψ'' ∝ L²/EI · force` angles and curvatures inherit it as
/// `ε λ⁴` relative (`λ⁴ = Aρ L⁴ c_a / EI`). In practice the floor sits three orders below
/// that bound (measured on the four-bar's pre-step, `λ⁴ ≈ 6e8`: stall at 8e-12).
pub(super) fn residual_tolerance(model: &Model, ca: f64) -> f64 {
    let lambda4 = stiffness_exponent(model, ca).powi(4);
    DYNAMIC_RESIDUAL_TOL.max(1e-3 * f64::EPSILON * lambda4)
}

/// Newton settings for time steps: full Newton within a step, the last factorisation reused
/// for the first iteration of the next step.
///
/// The residual tolerance is on the scaled residual (forces against the inertial force scale
/// of the step, positions against the link length). It is so small because the energy balance
/// of the slider crank was measured to need it: with `1e-11` its error stopped falling as
/// `Δt²` below `Δt = 0.0025`.
pub(super) fn dynamic_newton_options() -> NewtonOptions {
    NewtonOptions {
        residual_tol: DYNAMIC_RESIDUAL_TOL,
        step_tol: 1e-14,
        max_iterations: 30,
        // Measured on the shipped scenes: a fresh Jacobian per iteration, with the previous
        // step's factorisation kept for each step's first iteration, needs ~2 iterations per
        // step (slider crank 2.02, spin-up 1.95, four-bar 3.07) at the same wall time as modified
        // Newton, which needed 3.4-6.3 (Reuse { max_age: 6, max_contraction: 0.25 }).
        jacobian: JacobianUpdate::EveryIteration,
        reuse_across_solves: true,
        speculative_jacobian: true,
        ..Default::default()
    }
}
