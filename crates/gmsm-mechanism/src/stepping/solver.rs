//! How a time step is discretised in `u` and solved: the stiffness of the time-discrete u-ODE,
//! the automatic number of subintervals it asks for, and Newton's settings for a step.

use gmsm_core::{JacobianUpdate, NewtonOptions, RelativeTolerance};

use crate::grid::Grid;
use crate::integrator::{SHIFTED_MIN_HIGH_MODE_DAMPING, Scheme};
use crate::link::LinkProps;
use crate::model::Model;

/// Largest stiffness exponent per subinterval, `λ / N`, run as given. Rounding is amplified
/// about `exp(λ / N)` across a subinterval: at 12 that is 1.6e5, harmless; the spin-up at
/// dt = 1e-4 (λ = 155) with N = 5 (31 per subinterval) converged for 63 steps and then failed,
/// and those steps were off by 0.35 % of the deflection (N = 13 and more agree to 1e-9).
pub const MAX_LAMBDA_PER_SUBINTERVAL: f64 = 12.0;

/// The largest growth rate across a link of the solutions of the time-discrete u-ODE, in `u`:
/// the bending exponent `λ_b = (Aρ L⁴ c_a / EI)^{1/4}` and, for a stretching link, the axial one
/// `λ_a = L (Aρ c_a / EA)^{1/2}` (`e'' ≈ λ_a² e`). Multiple shooting needs `λ / N` of order one,
/// and RK4 a step `h` with `λ h` below its stability limit (see [`MAX_LAMBDA_PER_RK4_STEP`]).
///
/// `λ_a` grows as `c_a^{1/2}`, `λ_b` only as `c_a^{1/4}`: for slender links at the shipped time
/// steps `λ_a` is the smaller, but in a short pre-step of a soft stretching link it dominates
/// (the Berzeri–Shabana pendulum at `τ = 1.25e-4 s`: `λ_b = 750`, `λ_a = 1210`).
pub fn stiffness_exponent(model: &Model, ca: f64) -> f64 {
    model
        .links
        .iter()
        .map(|l| l.props.bending_exponent(ca).max(axial_exponent(&l.props, ca)))
        .fold(0.0, f64::max)
}

/// The largest bending exponent `λ_b` of the links at `c_a` (0 when every link is rigid).
pub fn bending_exponent(model: &Model, ca: f64) -> f64 {
    model.links.iter().map(|l| l.props.bending_exponent(ca)).fold(0.0, f64::max)
}

/// The largest RK4 step that the shifted march takes in a time step of `dt`,
/// `max_lambda_step / λ_b` (each link decides by the same bound, `crate::link`'s `shifted.rs`);
/// `None` when the run marches plain: `analysis.march = "plain"`, an integrator that leaves its
/// highest modes undamped, or rigid links only.
pub fn shifted_step_limit(model: &Model, dt: f64) -> Option<f64> {
    let c = Scheme::of(model.analysis.integrator).at(dt);
    let (limit, lambda) = (model.analysis.march.max_lambda_step(), bending_exponent(model, c.ca));
    (limit > 0.0 && lambda > 0.0 && c.high_mode_damping >= SHIFTED_MIN_HIGH_MODE_DAMPING)
        .then(|| limit / lambda)
}

/// `λ_a = L (Aρ c_a / EA)^{1/2}` of a stretching link, 0 for an inextensible one.
fn axial_exponent(p: &LinkProps, ca: f64) -> f64 {
    if p.stretch { p.length * (p.rho_a * ca / p.ea).sqrt() } else { 0.0 }
}

/// Largest `λ h` of an RK4 step `h` run as given. On the decaying solutions `e^{-λu}` RK4 is
/// stable only for `λ h < 2.785` (its real stability limit); beyond it they grow spuriously and
/// the shooting matrix becomes singular (block LU pivots of 1e-24 on a soft stretching link at
/// `λ h = 9`). 2.5 keeps a margin.
pub const MAX_LAMBDA_PER_RK4_STEP: f64 = 2.5;

/// Whether `N` subintervals with the RK4 step `d` are too few for a step of stiffness `λ`: more
/// than [`MAX_LAMBDA_PER_SUBINTERVAL`] per subinterval, or an RK4 step (`d`, or the subinterval
/// when shorter) past [`MAX_LAMBDA_PER_RK4_STEP`].
pub(super) fn too_stiff_for(lambda: f64, n: usize, d: f64) -> bool {
    lambda > MAX_LAMBDA_PER_SUBINTERVAL * n as f64
        || lambda * Grid::new(n, d).rk4_step() > MAX_LAMBDA_PER_RK4_STEP
}

/// `λ h` above which a run's summary warns that the RK4 step resolves the step's stiffness
/// coarsely. Stable RK4 is not enough over many time steps: on the Berzeri–Shabana pendulum
/// (dt = 1e-3, λ ≈ 310) generalized-α ρ∞ = 0.9 ran 0–0.6 s with the energy balanced to 9e-5 at
/// `λ h = 0.31`, drifted by 1.3e-3 at 0.8 and failed at 0.33 s at 1.0 (an angle oscillation of
/// period 2–4 dt): the poorly resolved fast solutions of the u-ODE feed the time integrator
/// growth it does not damp.
pub const COARSE_LAMBDA_PER_RK4_STEP: f64 = 0.5;

/// Most subintervals per link that a step is given, automatically or by a recovery: beyond it
/// the shooting matrix grows past what a step's Newton solve costs at the shipped scenes' speed.
pub const MAX_AUTO_SUBINTERVALS: usize = 400;

/// The stiffness exponent per subinterval, `λ / N`, that the automatic `N` gives a run's steps,
/// whose guesses come from the history. The shooting matrix's factorisation costs `O(N)` and
/// the marches do not depend on `N`, so fewer subintervals are cheaper; a guess's error grows
/// `e^{λ/N}` across one, so too few cost Newton iterations after a release (measured against
/// 2 and 4 in docs/benchmarks.md, 2026-12-25).
pub const AUTO_LAMBDA_PER_SUBINTERVAL: f64 = 3.0;

/// [`AUTO_LAMBDA_PER_SUBINTERVAL`] for a solve whose guess is the mechanism at rest (the
/// start-up's pre-steps and jerk steps, a rotating equilibrium): with 3, the jerk's step of the
/// flexible slider crank (crank at 150 rad/s) failed from rest.
pub const FROM_REST_LAMBDA_PER_SUBINTERVAL: f64 = 2.0;

/// The automatic number of subintervals: `max(4, ⌈λ / AUTO_LAMBDA_PER_SUBINTERVAL⌉)`, at most
/// [`MAX_AUTO_SUBINTERVALS`].
pub fn auto_subintervals(model: &Model, ca: f64) -> usize {
    auto_subintervals_for(stiffness_exponent(model, ca))
}

/// [`auto_subintervals`] for a known `λ`.
pub fn auto_subintervals_for(lambda: f64) -> usize {
    subintervals_at(lambda, AUTO_LAMBDA_PER_SUBINTERVAL)
}

/// The subintervals of a solve from rest ([`FROM_REST_LAMBDA_PER_SUBINTERVAL`]) of stiffness
/// `λ`.
pub fn subintervals_from_rest(lambda: f64) -> usize {
    subintervals_at(lambda, FROM_REST_LAMBDA_PER_SUBINTERVAL)
}

/// `max(4, ⌈λ / per⌉)`, at most [`MAX_AUTO_SUBINTERVALS`].
fn subintervals_at(lambda: f64, per: f64) -> usize {
    ((lambda / per).ceil() as usize).clamp(4, MAX_AUTO_SUBINTERVALS)
}

/// Scaled residual tolerance of a time step (see [`dynamic_newton_options`]).
const DYNAMIC_RESIDUAL_TOL: f64 = 1e-13;

/// A time step whose guess is far off may stop at this fraction of the guess's residual (at
/// most 1e-8): its error is then a millionth of the guess's, far below the step's truncation
/// error. The released four-bar's guesses are off by 1e-2 (the fast modes the release excites;
/// every predictor order did alike), and from there five chord steps reached 1e-13. Measured
/// (`gmsm run four_bar --no-estimate`, generalized-α 0.9): dt 0.00125, d 0.01: 4.66 → 2.99
/// iterations per step, 0.67 → 0.51 s; dt 6.25e-4, d 0.005: 3.69 → 2.17, 1.86 → 1.40 s; the
/// coupler's path the same to 7e-8 m and the energy drift to 0.5 %. The spin-up's and the slider
/// crank's guesses are off by 1e-9 or less, where the absolute tolerance decides.
const RELATIVE_RESIDUAL_TOL: f64 = 1e-6;

/// A chord step (the step's Jacobian kept) must cut the residual at least this much, or the
/// Jacobian is rebuilt. A rebuild costs a variational march, about four residual marches on the
/// four-bar, so a chord step that divides the residual by 3 or more is the cheaper way on. Only
/// steps from a poor guess reach a second iteration: the released four-bar's (guesses 1e-2 off).
/// Measured with callgrind (`gmsm run four_bar --no-estimate`, instructions), 0.1 → 0.3: at dt
/// 0.005 4.01 → 4.04 iterations per step, 419 → 406 Jacobians, 2.756e9 → 2.732e9; at dt 0.01
/// (the estimate's companions) 3.93 → 5.21 iterations, 338 → 220 Jacobians, 1.793e9 → 1.688e9,
/// and 1.159e9 → 1.056e9 at d 0.01; the coupler's path the same to 2e-10 m (B.dy's maximum). The
/// spin-up and the slider crank, one iteration per step, are untouched.
const CHORD_CONTRACTION: f64 = 0.3;

/// Residual tolerance of a time step: [`DYNAMIC_RESIDUAL_TOL`], or the rounding level when
/// larger. Forces carry rounding of order `ε c_a Aρ L²|x|` (the inertia term is `c_a` times an
/// absolute position), and through `ψ'' ∝ L²/EI · force` angles and curvatures inherit it as
/// `ε λ⁴` relative (`λ⁴ = Aρ L⁴ c_a / EI`). In practice the floor sits three orders below
/// that bound (measured on the four-bar's pre-step, `λ⁴ ≈ 6e8`: stall at 8e-12).
pub(super) fn residual_tolerance(model: &Model, ca: f64) -> f64 {
    // The bending exponent: the axial one amplifies rounding only as `ε λ_a²`, far less.
    let lambda4 = bending_exponent(model, ca).powi(4);
    DYNAMIC_RESIDUAL_TOL.max(1e-3 * f64::EPSILON * lambda4)
}

/// Newton settings for time steps: a fresh Jacobian at each step's predicted guess, kept for the
/// step's further iterations while each contracts the residual by [`CHORD_CONTRACTION`] (chord
/// steps, a residual march each), rebuilt when one does not.
///
/// The residual tolerance is on the scaled residual (forces against the inertial force scale
/// of the step, positions against the link length). It is so small because the energy balance
/// of the slider crank was measured to need it: with `1e-11` its error stopped falling as
/// `Δt²` below `Δt = 0.0025`.
pub(super) fn dynamic_newton_options() -> NewtonOptions {
    NewtonOptions {
        residual_tol: DYNAMIC_RESIDUAL_TOL,
        step_tol: 1e-14,
        relative_tol: Some(RelativeTolerance { fraction: RELATIVE_RESIDUAL_TOL, at_most: 1e-8 }),
        max_iterations: 30,
        // At least one step: the start-up's pre-step (`τ = Δt/512`) after a release met the
        // rounding-level tolerance at rest, which left the initial accelerations zero.
        min_iterations: 1,
        // Measured (`gmsm run --no-estimate`; docs/benchmarks.md): from the cubic guess one
        // Newton step usually meets the tolerance, one variational and one residual march per
        // step (slider crank dt 1.25e-3: 1.00 iterations, 640 right-hand sides per step, 0.225 →
        // 0.123 s; spin-up dt 0.005: 1.00, 1600, 0.61 → 0.51 s; four-bar even, five chord steps
        // from its poorer guess). The previous rule, the last step's factorisation for the
        // first iteration and then a fresh Jacobian, took two iterations and three marches.
        // Reusing factorisations across steps (modified Newton) needed 3.4-6.3 iterations at no
        // gain.
        jacobian: JacobianUpdate::Reuse { max_age: 8, max_contraction: CHORD_CONTRACTION },
        ..Default::default()
    }
}
