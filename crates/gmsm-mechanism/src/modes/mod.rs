//! Natural frequencies and mode shapes about an equilibrium, and its stability count.
//!
//! Linearised with harmonic inertia ([`linearised`]), the mechanism's shooting matrix `J(s)`
//! is singular exactly at the eigenvalues `s = ω²`. They are found in two stages:
//! 1. **all of them, roughly**: the same linearised problem by the trapezoidal rule on a
//!    coarser sub-grid is a linear pencil `K z = s M z`; its finite eigenvalues (dense QZ)
//!    approximate the low spectrum with none missed, which a scan of `det J(s)` cannot promise;
//! 2. **each one, accurately**: the secant method on `g(s) = 1 / (cᵀ J(s)⁻¹ b)`, zero at the
//!    eigenvalues, with the scene's own grid and RK4 step (the accuracy of its statics), from
//!    the pencil's estimate.
//!
//! With the mass positive, the number of eigenvalues `s < 0` is the number of negative
//! eigenvalues of the tangent stiffness (Sylvester's law of inertia): the equilibrium's
//! unstable directions. Eigenvalues `|s|` below [`RIGID`] of the structure's own scale are
//! rigid-body motions (a free body, a mechanism's free motion).

pub(crate) mod linearised;

use std::time::Instant;

use faer::Mat;
use gmsm_core::{LinearSolver, LinearSolverKind};

use self::linearised::Linearised;
use crate::error::SimError;
use crate::model::Model;
use crate::results::{Mode, ModeKind, ModeShape, ModesResult};
use crate::statics::{Equilibrium, find_equilibrium};

/// `|s|` below this fraction of the structure's scale `EI / (Aρ L⁴)` is a rigid-body mode.
pub const RIGID: f64 = 1e-6;

/// The slice of the spectrum kept per shift: `|θ|` at least this fraction of the largest.
const SLICE: f64 = 1e-5;

/// Most unknowns of the trapezoidal pencil (the dense QZ grows as their cube).
const PENCIL_MAX: usize = 720;

/// The structure's scale of `s = ω²`: the smallest `EI / (Aρ L⁴)` over the flexible links.
fn scale(model: &Model) -> f64 {
    let s = model
        .links
        .iter()
        .filter(|l| !l.props.rigid && l.props.rho_a > 0.0)
        .map(|l| l.props.ei / (l.props.rho_a * l.props.length.powi(4)))
        .fold(f64::INFINITY, f64::min);
    if s.is_finite() { s } else { 1.0 }
}

/// Intervals of the pencil: a multiple of the subintervals that divides the half-step grid,
/// as fine as [`PENCIL_MAX`] allows and no finer than `want`.
fn pencil_intervals(eq: &Equilibrium, n: usize, want: usize) -> usize {
    let (subs, half_steps) = (eq.grid.subintervals(), 2 * eq.grid.steps());
    let per_sub = half_steps / subs;
    let limit = (PENCIL_MAX / n).saturating_sub(1).min(want).max(subs);
    (1..=per_sub).filter(|k| per_sub % k == 0).map(|k| k * subs).filter(|&p| p <= limit).max().unwrap_or(subs)
}

/// The pencil's real eigenvalues, ascending (at least `want` of them when it has them), and
/// the number of complex ones near the lowest.
///
/// By shift and invert, `(K − σ M)⁻¹ M z = θ z` with `s = σ + 1/θ`: a standard eigenproblem
/// (faer's QZ iteration on the pencil itself did not terminate on a beam with a tip mass). The
/// pencil's infinite eigenvalues (rows without inertia; some of higher index, the kinematic
/// constraints) are `θ = 0` only to about the square root of rounding, which the inverse would
/// make huge spurious `s`: so only `|θ|` within [`SLICE`] of the largest is kept, the
/// eigenvalues near `σ`, and the spectrum is sliced: `σ` starts below the stable spectrum and
/// moves up to the highest eigenvalue found until `want` are in hand.
fn pencil_spectrum(
    lin: &mut Linearised,
    intervals: usize,
    s_ref: f64,
    want: usize,
) -> Result<(Vec<f64>, usize), String> {
    use faer::linalg::solvers::Solve;
    let (k, m): (Mat<f64>, Mat<f64>) = lin.pencil(intervals);
    let mut sigma = -0.61803 * s_ref;
    let (mut real, mut complex) = (Vec::<f64>::new(), 0);
    for pass in 0..12 {
        let shifted = &k - sigma * &m;
        let c = shifted.partial_piv_lu().solve(&m);
        if !c.col_iter().all(|col| col.iter().all(|v| v.is_finite())) {
            sigma = if sigma < 0.0 { sigma * 1.37 } else { sigma * 1.0137 + 0.1 * s_ref };
            continue; // σ hit an eigenvalue
        }
        let theta = c.eigenvalues().map_err(|e| format!("the eigenvalue solver failed: {e:?}"))?;
        let big = theta.iter().fold(0.0f64, |a, t| a.max(t.norm()));
        let mut highest = f64::NEG_INFINITY;
        for t in theta.iter().filter(|t| t.norm() >= SLICE * big) {
            let n2 = t.re * t.re + t.im * t.im;
            let (re, im) = (sigma + t.re / n2, -t.im / n2);
            if im.abs() <= 1e-6 * re.hypot(im) + 1e-9 * s_ref {
                highest = highest.max(re);
                if !real.iter().any(|r| (r - re).abs() <= 1e-7 * re.abs().max(s_ref)) {
                    real.push(re);
                }
            } else if pass == 0 {
                complex += 1;
            }
        }
        let stable = real.iter().filter(|&&r| r > -RIGID * s_ref).count();
        if stable >= want || !highest.is_finite() || highest <= sigma {
            break;
        }
        sigma = highest * 1.0137;
    }
    real.sort_by(f64::total_cmp);
    Ok((real, complex))
}

/// Refines the pencil's estimate `s0` to an eigenvalue of `J(s)` and its null vector, by
/// Newton's method on `J(s) v = 0`, `cᵀ v = 1` (the bordered system, `J'(s) v` by a
/// difference), from inverse iteration's `v` at `s0`: quadratic from any start closer to
/// its eigenvalue than to the next, which the pencil's estimates are.
fn polish(lin: &mut Linearised, s0: f64, s_ref: f64) -> Result<(f64, Vec<f64>), String> {
    let floor = RIGID * s_ref;
    let fail = |e: gmsm_core::Error| format!("the linearised problem failed near ω² = {s0:e} 1/s²: {e}");
    let mut v = lin.null_vector(s0, floor).map_err(fail)?;
    let m = v.len();
    let norm2: f64 = v.iter().map(|x| x * x).sum();
    let c: Vec<f64> = v.iter().map(|x| x / norm2).collect();
    let mut s = s0;
    let mut solver: Option<LinearSolver> = None;
    for _ in 0..30 {
        let delta = 1e-7 * s.abs().max(floor);
        let jac = lin.jacobian(s).map_err(fail)?;
        let up = lin.jacobian(s + delta).map_err(fail)?;
        let r = jac.times(&v);
        let t: Vec<f64> = up.times(&v).iter().zip(&r).map(|(up, at)| (up - at) / delta).collect();
        let mut bordered = jac.pattern.clone();
        bordered.extend((0..m).map(|i| (i, m)));
        bordered.extend((0..m).map(|j| (m, j)));
        let mut values = jac.values;
        values.extend(&t);
        values.extend(&c);
        let solver = match &mut solver {
            Some(s) => s,
            None => {
                solver.insert(LinearSolver::new(LinearSolverKind::Sparse, m + 1, &bordered).map_err(fail)?)
            }
        };
        solver.factor(&values).map_err(fail)?;
        let mut rhs: Vec<f64> = r.iter().map(|x| -x).collect();
        rhs.push(1.0 - c.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>());
        solver.solve_in_place(&mut rhs).map_err(fail)?;
        let ds = rhs[m];
        v.iter_mut().zip(&rhs).for_each(|(x, d)| *x += d);
        s += ds;
        if ds.abs() <= 1e-13 * s.abs().max(floor) {
            return Ok((s, v));
        }
    }
    Err(format!("the frequency near ω² = {s0:e} 1/s² did not converge"))
}

/// The mode shape at `s`: every link's displacement at the RK4 grid points, scaled so that the
/// largest displacement (or rotation times the link's length) is 1 and positive.
fn shape(
    model: &Model,
    lin: &mut Linearised,
    eq: &Equilibrium,
    s: f64,
    z: &[f64],
) -> Result<Vec<ModeShape>, String> {
    let fail = |e: gmsm_core::Error| format!("the mode shape at ω² = {s:e} 1/s² failed: {e}");
    let unit = crate::model::length_scale(&model.links);
    let profiles = lin.mode_profiles(s, z, unit).map_err(fail)?;
    let steps = eq.grid.steps();
    let mut shapes: Vec<ModeShape> = model
        .links
        .iter()
        .zip(&profiles)
        .map(|(l, p)| {
            let at = |k: usize, c: usize| p.at(2 * k)[c];
            ModeShape {
                link: l.name.clone(),
                u: (0..=steps).map(|k| k as f64 / steps as f64).collect(),
                dx: (0..=steps).map(|k| at(k, crate::link::X)).collect(),
                dy: (0..=steps).map(|k| at(k, crate::link::Y)).collect(),
                dpsi: (0..=steps).map(|k| at(k, crate::link::PSI)).collect(),
            }
        })
        .collect();
    let (mut big, mut sign) = (0.0f64, 1.0);
    for (sh, l) in shapes.iter().zip(&model.links) {
        let length = l.props.length;
        for k in 0..sh.u.len() {
            for v in [sh.dx[k], sh.dy[k], sh.dpsi[k] * length] {
                if v.abs() > big {
                    (big, sign) = (v.abs(), v.signum());
                }
            }
        }
    }
    if big > 0.0 {
        let f = sign / big;
        for sh in &mut shapes {
            for v in sh.dx.iter_mut().chain(sh.dy.iter_mut()).chain(sh.dpsi.iter_mut()) {
                *v *= f;
            }
        }
    }
    Ok(shapes)
}

/// The kind of an eigenvalue `s` on the structure's scale.
fn kind(s: f64, s_ref: f64) -> ModeKind {
    if s.abs() <= RIGID * s_ref {
        ModeKind::Rigid
    } else if s < 0.0 {
        ModeKind::Unstable
    } else {
        ModeKind::Elastic
    }
}

/// The `count` lowest modes of `model` about its static equilibrium (its loads, holds and
/// gravity applied; the unstressed configuration when that already balances), with the
/// equilibrium's unstable directions.
pub fn natural_modes(model: &Model, count: usize) -> Result<ModesResult, SimError> {
    if count == 0 {
        return Err(SimError::Setup("ask for at least one mode".into()));
    }
    let start = Instant::now();
    let (eq, _, joints) = find_equilibrium(model, true)?;
    let s_ref = scale(model);
    let mut lin = Linearised::new(model, &eq, joints);
    lin.check_regular(s_ref).map_err(SimError::Setup)?;
    let n = model.state_dim();
    let intervals = pencil_intervals(&eq, n, 16 * (count + 4));
    let (estimates, complex) = pencil_spectrum(&mut lin, intervals, s_ref, count).map_err(SimError::Setup)?;
    let unstable_estimates = estimates.iter().filter(|&&s| s < -RIGID * s_ref).count();
    let mut polished = Vec::new();
    for &s0 in estimates.iter().take(count.max(unstable_estimates)) {
        polished.push(if kind(s0, s_ref) == ModeKind::Rigid {
            let fail = |e| SimError::Setup(format!("the rigid-body mode failed: {e}"));
            (0.0, lin.null_vector(0.0, RIGID * s_ref).map_err(fail)?)
        } else {
            polish(&mut lin, s0, s_ref).map_err(SimError::Setup)?
        });
    }
    polished.sort_by(|a, b| a.0.total_cmp(&b.0));
    let unstable = polished.iter().filter(|(s, _)| kind(*s, s_ref) == ModeKind::Unstable).count();
    let mut modes = Vec::new();
    for (s, z) in polished.iter().take(count) {
        let shapes = shape(model, &mut lin, &eq, *s, z).map_err(SimError::Setup)?;
        let frequency = s.signum() * s.abs().sqrt() / std::f64::consts::TAU;
        modes.push(Mode { omega2: *s, frequency, kind: kind(*s, s_ref), shapes });
    }
    Ok(ModesResult {
        scene: model.name.clone(),
        modes,
        unstable,
        complex,
        wall_time: start.elapsed().as_secs_f64(),
    })
}
