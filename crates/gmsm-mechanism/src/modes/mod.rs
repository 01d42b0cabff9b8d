//! Natural frequencies and mode shapes about an equilibrium, and its stability count.
//!
//! Linearised with harmonic inertia ([`linearised`]), the mechanism's shooting matrix `J(s)`
//! is singular exactly at the eigenvalues `s = ω²`. They are found in two stages:
//! 1. **all of them, roughly**: the same linearised problem by three-point Lobatto
//!    collocation (fourth order) on a coarser sub-grid is a linear pencil `K z = s M z`; its finite eigenvalues (dense QZ)
//!    approximate the low spectrum with none missed, which a scan of `det J(s)` cannot promise;
//! 2. **each one, accurately**: a root of `det J(s)` bracketed near the pencil's estimate and
//!    narrowed by regula falsi, with the scene's own grid and RK4 step (the accuracy of its
//!    statics). An estimate near which `det J` keeps its sign is the pencil's artefact and is
//!    dropped. (Newton on the bordered system `J(s) v = 0`, `cᵀv = 1` was tried first: on a
//!    shallow arch its inverse-iteration start locked onto the nearly indeterminate axial force
//!    and wandered off to another mode.)
//!
//! With the mass positive, the number of eigenvalues `s < 0` is the number of negative
//! eigenvalues of the tangent stiffness (Sylvester's law of inertia): the equilibrium's
//! unstable directions. Eigenvalues `|s|` below [`RIGID`] of the structure's own scale are
//! rigid-body motions (a free body, a mechanism's free motion).

mod coriolis;
pub(crate) mod linearised;
mod rotation;

use std::time::Instant;

use faer::Mat;
use gmsm_core::Illinois;
use gmsm_core::linalg::{DenseLu, PatternMatrix};

use self::linearised::Linearised;
use crate::equilibrium::{Equilibrium, find_equilibrium};
use crate::error::SimError;
use crate::joints::JointSet;
use crate::model::Model;
use crate::results::{Mode, ModeKind, ModeShape, ModesResult};

/// `|s|` below this fraction of the structure's scale `EI / (Aρ L⁴)` is a rigid-body mode.
pub const RIGID: f64 = 1e-6;

/// The slice of the spectrum kept per shift: `|θ|` at least this fraction of the largest.
const SLICE: f64 = 1e-5;

/// Most unknowns of the pencil (the dense eigensolver grows as their cube).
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

/// Intervals of the pencil: a multiple of the subintervals that divides the grid's steps (so
/// that the midpoints are grid points too), as fine as [`PENCIL_MAX`] allows and no finer
/// than `want`. With more subintervals than [`PENCIL_MAX`] allows, a divisor of the steps below the
/// bound whose nodes hold every point where a state jumps (a point load's node), so that the
/// pencil's size, and its cube's cost, stay bounded whatever `N`.
fn pencil_intervals(eq: &Equilibrium, n: usize, want: usize) -> usize {
    let (subs, half_steps) = (eq.grid.subintervals(), 2 * eq.grid.steps());
    let per_sub = half_steps / subs;
    let limit = ((PENCIL_MAX / n).saturating_sub(1) / 2).min(want).max(1);
    if (2 * subs + 1) * n > PENCIL_MAX {
        let jumps: Vec<usize> = eq.profiles.iter().flat_map(|p| p.left.iter().map(|(k, _, _)| *k)).collect();
        let fits = |p: usize| half_steps % (2 * p) == 0 && jumps.iter().all(|k| k % (half_steps / p) == 0);
        if let Some(p) = (1..=limit).rev().find(|&p| fits(p)) {
            return p;
        }
    }
    (1..=per_sub)
        .filter(|k| per_sub % (2 * k) == 0)
        .map(|k| k * subs)
        .filter(|&p| p <= limit.max(subs))
        .max()
        .unwrap_or(subs)
}

/// Most unknowns of the linearised problem `J(ω²)` whose determinant is taken (dense LU: its
/// memory grows as their square, its work as their cube).
pub const DENSE_DET_MAX: usize = 4000;

/// An error when `J(ω²)` of `eq` is too large to factorise densely, saying what to lower.
fn dense_fits(eq: &Equilibrium, what: &str) -> Result<(), String> {
    let m = eq.mu.len();
    if m <= DENSE_DET_MAX {
        return Ok(());
    }
    let subs = eq.grid.subintervals();
    let most = (DENSE_DET_MAX * subs / m).max(1);
    Err(format!(
        "{what}: the linearised problem would be a dense {m} x {m} matrix ({subs} subintervals x {} \
         unknowns each; about {:.1} GB and {:.0e} operations to factorise), and at most \
         {DENSE_DET_MAX} unknowns are taken: lower analysis.subintervals to {most} or fewer",
        m / subs,
        (m * m * 8) as f64 / 1e9,
        (m as f64).powi(3) / 1.5
    ))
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
    let (k, m): (Mat<f64>, Mat<f64>) = lin.pencil(intervals);
    let mut sigma = -0.61803 * s_ref;
    let (mut real, mut complex) = (Vec::<f64>::new(), 0);
    for pass in 0..12 {
        let shifted = &k - sigma * &m;
        let c = DenseLu::new(shifted.as_ref()).solve(m.as_ref());
        if !c.col_iter().all(|col| col.iter().all(|v| v.is_finite())) {
            sigma = if sigma < 0.0 { sigma * 1.37 } else { sigma * 1.0137 + 0.1 * s_ref };
            continue; // σ hit an eigenvalue
        }
        // nalgebra's Schur iteration with a bound on its sweeps: faer's eigensolver (QZ and QR
        // alike) did not terminate on some of these matrices (a swap in its early deflation).
        let size = c.nrows();
        let dense = nalgebra::DMatrix::from_fn(size, size, |i, j| c[(i, j)]);
        let Some(schur) = nalgebra::linalg::Schur::try_new(dense, 1e-14, 200 * size) else {
            return Err(format!("the eigenvalue iteration did not converge (shift {sigma:e} 1/s²)"));
        };
        let theta = schur.complex_eigenvalues();
        let big = theta.iter().fold(0.0f64, |a, t| a.max(t.norm()));
        let mut highest = f64::NEG_INFINITY;
        // An eigenvalue found again by a later slice is one already in hand, but a multiple one
        // (a floating structure's rigid motions at 0) counts as often as one slice finds it.
        let mut claimed = vec![false; real.len()];
        for t in theta.iter().filter(|t| t.norm() >= SLICE * big) {
            let n2 = t.re * t.re + t.im * t.im;
            let (re, im) = (sigma + t.re / n2, -t.im / n2);
            if im.abs() <= 1e-6 * re.hypot(im) + 1e-9 * s_ref {
                highest = highest.max(re);
                let same = |r: &f64| (r - re).abs() <= 1e-7 * re.abs().max(s_ref);
                match (0..claimed.len()).find(|&i| !claimed[i] && same(&real[i])) {
                    Some(i) => claimed[i] = true,
                    None => real.push(re),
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

/// Refines the pencil's estimate `s0` to an eigenvalue of `J(s)` within `(lo, hi)` (halfway to
/// the neighbouring estimates), or `None` when `det J(s)` keeps its sign there: no simple
/// eigenvalue of the scene's own discretisation is near, and the estimate was the pencil's
/// artefact. A bracket is searched outward from `s0`, then narrowed by the Illinois variant of
/// regula falsi on `det J(s) / |det J(s0)|`.
fn polish(lin: &mut Linearised, s0: f64, lo: f64, hi: f64, s_ref: f64) -> Result<Option<f64>, String> {
    let floor = RIGID * s_ref;
    let fail = |e: gmsm_core::Error| format!("the linearised problem failed near ω² = {s0:e} 1/s²: {e}");
    let (log0, phase0) = lin.log_det(s0).map_err(fail)?;
    if log0 == f64::NEG_INFINITY {
        return Ok(Some(s0));
    }
    // det J(s) / det J(s0), projected on the real axis: positive at s0, and negative past a
    // simple root (det J's argument turns by π there).
    let mut f = |s: f64| -> Result<f64, String> {
        let (log, phase) = lin.log_det(s).map_err(fail)?;
        Ok((log - log0).exp() * (phase - phase0).cos())
    };
    // Outward from s0 on both sides, doubling, until the sign changes.
    let mut found = None;
    let mut step = 1e-5 * s0.abs().max(floor);
    let f0 = 1.0;
    while found.is_none() {
        let (a, b) = ((s0 - step).max(lo), (s0 + step).min(hi));
        let (fa, fb) = (f(a)?, f(b)?);
        if fb * f0 <= 0.0 {
            found = Some(Illinois::new(s0, f0, b, fb));
        } else if fa * f0 <= 0.0 {
            found = Some(Illinois::new(a, fa, s0, f0));
        } else if a <= lo && b >= hi {
            return Ok(None);
        }
        step *= 4.0;
    }
    let mut bracket = found.expect("found");
    for _ in 0..200 {
        if bracket.fb == 0.0 {
            return Ok(Some(bracket.b));
        }
        if bracket.fa == 0.0 {
            return Ok(Some(bracket.a));
        }
        let c = bracket.trial();
        if bracket.width() <= 1e-14 * c.abs().max(floor) {
            return Ok(Some(c));
        }
        bracket.update(c, f(c)?);
    }
    Ok(Some(bracket.midpoint()))
}

/// The mode shape at `s`: every link's displacement at the RK4 grid points, scaled so that the
/// largest displacement (or rotation times the link's length) is 1 and positive; and whether
/// it is a rigid motion of its links ([`rigid_motion`]).
fn shape(
    model: &Model,
    lin: &mut Linearised,
    eq: &Equilibrium,
    s: f64,
    z: &[f64],
) -> Result<(Vec<ModeShape>, bool), String> {
    let fail = |e: gmsm_core::Error| format!("the mode shape at ω² = {s:e} 1/s² failed: {e}");
    let unit = crate::model::length_scale(&model.links);
    let profiles = lin.mode_profiles(s, z, unit).map_err(fail)?;
    let rigid = rigid_motion(model, &profiles, s);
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
    // The sign from the first entry within 1e-6 of the largest: a symmetric shape's two
    // largest entries tie, and the larger by rounding flipped its sign from build to build.
    let entries = || {
        shapes.iter().zip(&model.links).flat_map(|(sh, l)| {
            (0..sh.u.len()).flat_map(move |k| [sh.dx[k], sh.dy[k], sh.dpsi[k] * l.props.length])
        })
    };
    let big = entries().fold(0.0f64, |m, v| m.max(v.abs()));
    let sign = entries().find(|v| v.abs() >= (1.0 - 1e-6) * big).map_or(1.0, f64::signum);
    if big > 0.0 {
        let f = sign / big;
        for sh in &mut shapes {
            for v in sh.dx.iter_mut().chain(sh.dy.iter_mut()).chain(sh.dpsi.iter_mut()) {
                *v *= f;
            }
        }
    }
    Ok((shapes, rigid))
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

/// How far below the lowest estimate `s0` (the next one up `next`) its polish looks: as far as
/// above it, since the coarse pencil's error can exceed the estimate itself when it is near zero.
fn reach_below(s0: f64, next: Option<&f64>, s_ref: f64) -> f64 {
    (0.5 * s0.abs().max(s_ref)).max(next.map_or(0.0, |n| 0.5 * (n - s0)))
}

/// An eigenvalue `ω²` and its null vector.
type Polished = (f64, Vec<f64>);

/// The lowest `wanted` eigenvalues (and every unstable one) polished from the pencil's
/// `estimates`, ascending, with their null vectors; artefacts dropped. When one fails past the
/// unstable ones, those below it and why it failed.
fn polish_lowest(
    lin: &mut Linearised,
    estimates: &[f64],
    wanted: usize,
    s_ref: f64,
) -> Result<(Vec<Polished>, Option<String>), SimError> {
    let unstable_estimates = estimates.iter().filter(|&&s| s < -RIGID * s_ref).count();
    let wanted = wanted.max(unstable_estimates);
    let mut polished: Vec<Polished> = Vec::new();
    let mut stopped = None;
    for (i, &s0) in estimates.iter().enumerate() {
        if polished.len() >= wanted {
            break;
        }
        match polish_one(lin, estimates, i, &polished, s_ref) {
            Ok(Some(found)) => polished.push(found),
            Ok(None) => {}
            // The modes below stay good: they are kept, and the failure is said.
            Err(why) if polished.len() > unstable_estimates => {
                stopped = Some(format!("the mode near ω² = {s0:e} 1/s² failed: {why}"));
                break;
            }
            Err(why) => return Err(SimError::Setup(format!("the mode near ω² = {s0:e} 1/s² failed: {why}"))),
        }
    }
    polished.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok((polished, stopped))
}

/// The eigenvalue and null vector near the pencil's `estimates[i]` (`polished`: those found
/// below it), `None` when it is the pencil's artefact.
fn polish_one(
    lin: &mut Linearised,
    estimates: &[f64],
    i: usize,
    polished: &[(f64, Vec<f64>)],
    s_ref: f64,
) -> Result<Option<(f64, Vec<f64>)>, String> {
    let s0 = estimates[i];
    if kind(s0, s_ref) == ModeKind::Rigid {
        let others: Vec<&[f64]> =
            polished.iter().filter(|(s, _)| *s == 0.0).map(|(_, z)| z.as_slice()).collect();
        let z = lin.null_vector(0.0, RIGID * s_ref, &others).map_err(|e| e.to_string())?;
        return Ok(Some((0.0, z)));
    }
    let hi = estimates.get(i + 1).map_or(s0 + 0.5 * s0.abs().max(s_ref), |next| 0.5 * (s0 + next));
    let lo =
        if i > 0 { 0.5 * (estimates[i - 1] + s0) } else { s0 - reach_below(s0, estimates.get(1), s_ref) };
    let Some(s) = polish(lin, s0, lo, hi, s_ref)? else { return Ok(None) };
    Ok(Some((s, lin.null_vector(s, RIGID * s_ref, &[]).map_err(|e| e.to_string())?)))
}

/// The number of unstable directions of the equilibrium `eq` (of links with properties
/// `props`, joints `joints`): eigenvalues `ω² < 0`. The coarse pencil counts them, and
/// `det J(ω²)` on the scene's own grid checks the count: it changes sign at each simple
/// eigenvalue, so from below the whole spectrum found to the top of the unstable range,
/// `−RIGID s_ref` (below any rigid mode), it changes sign as often as the count is odd. When
/// it does not, one estimate sits on the wrong side of zero: the one nearest it (the pencil's
/// error is absolute, about the same for all of the lowest modes, so it misplaces the one
/// crossing zero, at a limit or bifurcation point). Polishing every negative estimate to a
/// root of `det J` instead (each within halfway to its neighbours) lost eigenvalues where two
/// crossed (a bistable beam's symmetric and asymmetric modes). `Err` says why it could not be
/// counted.
pub(crate) fn unstable_directions(
    model: &Model,
    props: Vec<crate::link::LinkProps>,
    eq: &Equilibrium,
    joints: JointSet,
) -> Result<usize, String> {
    if let Some(&(i, sigma)) = eq.lying_links(model).first() {
        return Err(format!(
            "link \"{}\" lies along its obstacle over {:.4} of its length, and the stability count \
             about a contact along a link is not built yet",
            model.links[i].name,
            1.0 - sigma
        ));
    }
    dense_fits(eq, "the stability count")?;
    let s_ref = scale(model);
    let mut lin = Linearised::with_props(props, eq, joints);
    if no_finite_eigenvalue(&mut lin, s_ref)? {
        return Ok(0);
    }
    // Fine enough to order the lowest few eigenvalues (at 8 trapezoidal intervals a column's
    // third eigenvalue was bracketed for its second).
    let intervals = pencil_intervals(eq, model.state_dim(), 16);
    let (estimates, _) = pencil_spectrum(&mut lin, intervals, s_ref, 1)?;
    let elastic: Vec<f64> =
        estimates.iter().copied().filter(|&s| kind(s, s_ref) != ModeKind::Rigid).collect();
    let counted = elastic.iter().filter(|&&s| s < 0.0).count();
    if counted % 2 == odd_below_zero(&mut lin, &estimates, s_ref)? {
        return Ok(counted);
    }
    match elastic.iter().min_by(|a, b| a.abs().total_cmp(&b.abs())) {
        Some(&nearest) if nearest < 0.0 => Ok(counted - 1),
        Some(_) => Ok(counted + 1),
        None => {
            Err("det J(ω²) changes sign below zero, but no eigenvalue was found there: not determined".into())
        }
    }
}

/// Whether the mechanism cannot move at all about its equilibrium (every link held, rigid
/// ones clamped): `det J(ω²)` is then the same at every `ω²`, as it is a product over the
/// finite eigenvalues of `ω² − ω²_i` (times what does not depend on `ω²`), and the pencil has
/// only infinite eigenvalues, whose rounding it returns as `±1e10` to `±1e19` (a clamped rigid
/// bar was counted unstable in 14 and 16 directions). Two trial values far apart tell.
fn no_finite_eigenvalue(lin: &mut Linearised, s_ref: f64) -> Result<bool, String> {
    let fail = |e: gmsm_core::Error| format!("the stability count's check failed: {e}");
    let (a, pa) = lin.log_det(-0.37 * s_ref).map_err(fail)?;
    let (b, pb) = lin.log_det(5.3 * s_ref).map_err(fail)?;
    Ok(a.is_finite() && (a - b).abs() <= 1e-9 * a.abs().max(1.0) && (pa - pb).cos() > 0.0)
}

/// 1 when `det J(ω²)` changes sign between below the lowest of the pencil's `estimates` (twice
/// as far below as the polish of the lowest looks) and `−RIGID s_ref`, else 0: the parity of
/// the number of unstable eigenvalues.
fn odd_below_zero(lin: &mut Linearised, estimates: &[f64], s_ref: f64) -> Result<usize, String> {
    let top = -RIGID * s_ref;
    let lowest = estimates.first().copied().unwrap_or(0.0).min(top);
    let below = lowest - 2.0 * reach_below(lowest, estimates.get(1), s_ref);
    let fail = |e: gmsm_core::Error| format!("the stability count's check failed: {e}");
    let (_, at_top) = lin.log_det(top).map_err(fail)?;
    let (_, at_below) = lin.log_det(below).map_err(fail)?;
    Ok(usize::from((at_top - at_below).cos() < 0.0))
}

/// `sign(det A) |det A|^(1/m)` of the `m × m` matrix in pattern form: continuous, of moderate
/// size, zero where `A` is singular (a bifurcation along a path).
pub(crate) fn signed_det(m: usize, matrix: &PatternMatrix) -> f64 {
    let (log, sign) = linearised::log_det(m, matrix);
    sign * (log / m as f64).exp()
}

/// The `count` lowest modes of `model` about its static equilibrium (its loads, holds and
/// gravity applied; the unstressed configuration when that already balances), with the
/// equilibrium's unstable directions.
pub fn natural_modes(model: &Model, count: usize) -> Result<ModesResult, SimError> {
    if count == 0 {
        return Err(SimError::Setup("ask for at least one mode".into()));
    }
    // Modes about an end's point contact, or a clamp's without a wrap: contact along a link is
    // static only, so an equilibrium where part of a link lies has no modes yet.
    if model.links.iter().any(|l| l.props.lying.is_some()) {
        let (lying, _, _) = find_equilibrium(model, true)?;
        if let Some(&(i, sigma)) = lying.lying_links(model).first() {
            return Err(SimError::Setup(format!(
                "link \"{}\" lies along its obstacle over {:.6e} m at the equilibrium, and modes about a \
                 contact along a link are not built yet",
                model.links[i].name,
                crate::link::lying_length(&model.links[i].props, sigma)
            )));
        }
    }
    let model = &*model.point_contacts_only();
    if model.has_friction() {
        return Err(SimError::Setup(format!(
            "scene \"{}\" has friction: modes about a frictional contact (stuck: held along the surface; \
             sliding: not a conservative system) are not supported yet; set the obstacles' friction to 0 \
             for the frictionless modes",
            model.name
        )));
    }
    let start = Instant::now();
    let spin = rotation::steady_spin(model).map_err(SimError::Setup)?;
    let (rest, _, joints) = find_equilibrium(model, true)?;
    dense_fits(&rest, "the modes").map_err(SimError::Setup)?;
    let eq = match &spin {
        Some(spin) => {
            let turning = rotation::rotating_equilibrium(model, &rest, &joints, spin)?;
            dense_fits(&turning, "the modes about the rotation (its tension needs more subintervals)")
                .map_err(SimError::Setup)?;
            turning
        }
        None => rest,
    };
    let s_ref = scale(model);
    let mut lin = Linearised::new(model, &eq, joints);
    if let Some(spin) = &spin {
        lin = lin.spinning(spin.speed, spin.hub);
    }
    lin.check_regular(s_ref).map_err(SimError::Setup)?;
    let n = model.state_dim();
    let intervals = pencil_intervals(&eq, n, 8 * (count + 4));
    let (estimates, complex) = pencil_spectrum(&mut lin, intervals, s_ref, count).map_err(SimError::Setup)?;
    let (polished, stopped) = polish_lowest(&mut lin, &estimates, count, s_ref)?;
    let unstable = polished.iter().filter(|(s, _)| kind(*s, s_ref) == ModeKind::Unstable).count();
    let mut modes = Vec::new();
    for (s, z) in polished.iter().take(count) {
        let (shapes, rigid) = shape(model, &mut lin, &eq, *s, z).map_err(SimError::Setup)?;
        let frequency = s.signum() * s.abs().sqrt() / std::f64::consts::TAU;
        let kind = match kind(*s, s_ref) {
            ModeKind::Elastic if rigid => ModeKind::Rigid,
            k => k,
        };
        modes.push(Mode { omega2: *s, frequency, kind, shapes });
    }
    Ok(ModesResult {
        scene: model.name.clone(),
        modes,
        unstable,
        complex,
        stopped,
        linearised_about: about(model, spin.as_ref()),
        notes: if spin.is_some() { spin_notes() } else { moving_notes(model) },
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// A mode whose links' strain energy is below this share of its energy `½ ω² Σ ∫ Aρ |δr|²` is
/// a rigid motion of its links, restored by gravity, loads or springs ([`ModeKind::Rigid`]).
const RIGID_MOTION: f64 = 1e-3;

/// Most bending in a rigid motion: a flexible link's `δψ` varies along it by less than this share
/// of the mode's largest displacement over the link's length.
const RIGID_BENDING: f64 = 0.05;

/// Whether a mode (its states `profiles`) moves its links as rigid bodies: their strain holds
/// less than [`RIGID_MOTION`] of its energy ([`elastic_share`]), and they hardly bend
/// ([`RIGID_BENDING`]). The second tells a string's vibration (a blade at a speed where its
/// tension, not its stiffness, restores it, or a cable) from a pendulum's swing: both store
/// little strain energy, but only the swing keeps each link straight.
fn rigid_motion(model: &Model, profiles: &[crate::grid::LinkProfile], s: f64) -> bool {
    use crate::link::{PSI, X, Y};
    if elastic_share(model, profiles, s) >= RIGID_MOTION {
        return false;
    }
    let largest =
        profiles.iter().flat_map(|p| p.q.chunks_exact(p.n).map(|q| q[X].hypot(q[Y]))).fold(0.0f64, f64::max);
    profiles.iter().zip(&model.links).filter(|(_, l)| !l.props.rigid).all(|(p, l)| {
        let (lo, hi) =
            p.column(PSI).iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        (hi - lo) * l.props.length <= RIGID_BENDING * largest
    })
}

/// The share of a mode's energy (`ω²` times its kinetic energy per unit frequency squared,
/// `½ Σ ∫ Aρ |δr|² L du`) that its elastic links' strain holds: bending `½ Σ ∫ EI δψ'² / L du`
/// (`δψ'` per unit `u` from the grid by central differences) and, with stretch, extension
/// `½ Σ ∫ EA δe'² / L du` (an axial mode holds its energy there alone). From the mode's states
/// `profiles` along each link, at the full grid points.
fn elastic_share(model: &Model, profiles: &[crate::grid::LinkProfile], s: f64) -> f64 {
    use crate::link::{DE, PSI, X, Y};
    let (mut strain, mut inertia) = (0.0, 0.0);
    for (p, l) in profiles.iter().zip(&model.links) {
        let (props, n) = (&l.props, p.points().div_ceil(2));
        if n < 3 {
            continue;
        }
        let at = |k: usize| p.at(2 * k);
        let h = 1.0 / (n - 1) as f64;
        for k in 0..n {
            let w = if k == 0 || k == n - 1 { 0.5 * h } else { h };
            let q = at(k);
            inertia += 0.5 * w * props.rho_a * props.length * (q[X].powi(2) + q[Y].powi(2));
            if !props.rigid {
                let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                let curvature = (at(b)[PSI] - at(a)[PSI]) / ((b - a) as f64 * h);
                strain += 0.5 * w * props.ei / props.length * curvature * curvature;
                if props.stretch {
                    strain += 0.5 * w * props.ea / props.length * q[DE].powi(2);
                }
            }
        }
    }
    if s <= 0.0 || inertia <= 0.0 { 1.0 } else { strain / (s * inertia) }
}

/// What the modes are about: the static equilibrium at `t = 0`, or the steady rotation.
fn about(model: &Model, spin: Option<&rotation::Spin>) -> String {
    let what = if model.holds.is_empty() { "loads and gravity" } else { "loads, gravity and holds" };
    match spin {
        Some(s) => format!(
            "the steady rotation at {:.6} rad/s (input \"{}\" at t_end = {} s) about ({}, {}), in the turning \
             frame: the centrifugal equilibrium ({what} applied), frequencies as seen turning with the hub",
            s.speed, s.input, model.analysis.t_end, s.hub[0], s.hub[1]
        ),
        None => format!("the static equilibrium at t = 0 ({what} applied; inertia of any motion not)"),
    }
}

/// How to read modes about a steady rotation: the Coriolis force moves a mode's points on
/// ellipses, and the shape reported is one instant of that motion.
fn spin_notes() -> Vec<String> {
    vec![
        "the Coriolis force is counted: a mode's points move on ellipses, and its shape is the \
          displacement at the instant it is largest"
            .into(),
    ]
}

/// A note for each input that drives a joint's angle and is moving at `t = 0` or `t_end` without
/// a steady rotation to linearise about: the modes about rest are not those of that motion.
fn moving_notes(model: &Model) -> Vec<String> {
    let t_end = model.analysis.t_end;
    rotation::drives(model)
        .into_iter()
        .filter(|d| d.start != 0.0 || d.end.abs() > 1e-9)
        .map(|d| {
            format!(
                "input \"{}\" moves the scene (rate {:.4} at t = 0, {:.4} at t_end = {t_end}): these modes \
                 are about rest, not about that motion (a drive that ends turning at a constant speed is \
                 linearised about that rotation)",
                d.name, d.start, d.end
            )
        })
        .collect()
}
