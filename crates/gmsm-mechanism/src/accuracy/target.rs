//! Runs that pick their own `dt` and `d` (and so `N`, when automatic or too few for the step's
//! stiffness) to meet an error tolerance (`analysis.tolerance`).
//!
//! The first attempt runs the scene's `dt`, `d` and `N` and its error estimate
//! ([`super::estimate`]). The estimate's own error model then sets the next attempt's steps:
//!
//! ```text
//! time:  e_t ∝ Δt^p                 →  Δt' = Δt (θ_t tol / e_t)^{1/p}
//! space: e_s ∝ d⁴ λ⁴ ∝ d⁴ / Δt²      →  d'  = d (θ_s tol / e_s')^{1/4},  e_s' = e_s (Δt / Δt')²
//! ```
//!
//! with the shares `θ_t = 0.4`, `θ_s = 0.2` of the tolerance, so that the sum lands below it with
//! room for the estimate's scatter (with 0.5 the four-bar at 1e-3 came out 2 % over, its estimate
//! 1.5 times low). Each factor is kept within [1/8, 4] (time) and [1/4, 4]
//! (space) per attempt, and `d` below the RK4 resolution of the step's stiffness (`λ d ≤ 0.5`,
//! [`COARSE_LAMBDA_PER_RK4_STEP`]); `d` grows in one attempt at most. An attempt whose estimate
//! meets the tolerance ends the search unless it is more than ten times below it (work wasted):
//! then a coarser attempt follows, and if that one misses, the finer one is the answer. At most
//! four attempts; a failed attempt (a coarse step can be unstable) is retried with half its `Δt`.
//!
//! With `analysis.extrapolate` every attempt is extrapolated ([`super::extrapolate`]) and the
//! search steers by the extrapolated values' own estimate `e_x`, one order above the run's in
//! both steps: `Δt' = Δt (θ_x tol / e_x)^{1/(p+1)}` with `θ_x = 0.25`; an attempt meets the
//! tolerance when `e_x ≤ tol / 2` (that estimate scatters more, see `EXTRAPOLATED_ALLOWED`), and
//! is needlessly accurate below `tol / 10` as any. `d` is set so that the run's own space error
//! stays at `θ_s / θ_t` of its time error at `Δt'` (the model above) and below `tol`, within the
//! same limits.
//!
//! With `analysis.extrapolate = "space"` what is left is the run's time error (and a space
//! remainder of higher order), estimated as reliably as the run's own: an attempt meets the
//! tolerance when that estimate does, `Δt` aims it at `θ = 0.6` of the tolerance, and `d` keeps
//! the run's own space error below the tolerance and `2d` within the RK4 resolution of the
//! step's stiffness. An attempt whose values could not be extrapolated steers by its own
//! estimate.

use std::time::Instant;

use super::estimate::{run_with_error_estimate, time_order};
use crate::integrator::Scheme;
use crate::model::{Extrapolation, Model, Tolerance};
use crate::observe::probe_columns;
use crate::results::{Attempt, ColumnError, ErrorEstimate, RunFailure, RunResult, ToleranceReport};
use crate::stepping::{COARSE_LAMBDA_PER_RK4_STEP, Simulation, shifted_step_limit, stiffness_exponent};

/// Share of the tolerance the next attempt aims its time error at.
const TIME_SHARE: f64 = 0.4;
/// Share of the tolerance the next attempt aims its space error at.
const SPACE_SHARE: f64 = 0.2;
/// Share of the tolerance the next extrapolated attempt aims its values' error at.
const EXTRAPOLATED_SHARE: f64 = 0.25;
/// Share of the tolerance the next attempt extrapolated in space only aims its time error at
/// (the space error left is of higher order).
const SPACE_EXTRAPOLATED_SHARE: f64 = 0.6;
/// An extrapolated attempt meets the tolerance when its values' estimate is within this
/// fraction of it: that estimate reads 0.4-2 times the true error in the tests (against 0.5-1.5
/// for the run's own), and lower where the `4Δt` run is far from its asymptotic range.
const EXTRAPOLATED_ALLOWED: f64 = 0.5;
/// An estimate more than this factor below the tolerance is needlessly accurate.
const NEEDLESS: f64 = 10.0;
/// Most runs a search makes.
const MAX_ATTEMPTS: usize = 4;
/// Largest RK4 step in `u` an attempt is given: at least four steps along a link.
const MAX_STEP: f64 = 0.25;

/// What [`run_to_tolerance`] returns.
pub struct TargetedRun {
    /// The chosen attempt's result (or the last failure, when none ran through).
    pub outcome: Result<RunResult, Box<RunFailure>>,
    /// Its error estimate.
    pub estimate: Option<ErrorEstimate>,
    /// The search.
    pub report: ToleranceReport,
}

/// What [`run_as_asked`] returns: the run, its estimate when one was made, and the search when
/// the scene has a tolerance.
pub struct AskedRun {
    /// The run's result, or its failure.
    pub outcome: Result<RunResult, Box<RunFailure>>,
    /// Its error estimate.
    pub estimate: Option<ErrorEstimate>,
    /// The tolerance search, with `analysis.tolerance`.
    pub tolerance: Option<ToleranceReport>,
}

/// Runs `sim` as its scene asks: to `analysis.tolerance` when it has one (always with the
/// estimate, which steers the search), else with the error estimate when `estimate` or when the
/// scene asks for extrapolated values (`analysis.extrapolate`, made from the estimate's runs),
/// or alone. The one rule for the command line and Python.
pub fn run_as_asked(
    sim: &mut Simulation,
    t_end: Option<f64>,
    estimate: bool,
    observe: impl FnMut(&Simulation, f64),
) -> AskedRun {
    match sim.model().analysis.tolerance.clone() {
        Some(tolerance) => {
            let run = run_to_tolerance(sim, &tolerance, t_end, observe);
            AskedRun { outcome: run.outcome, estimate: run.estimate, tolerance: Some(run.report) }
        }
        None if estimate || sim.model().analysis.extrapolate.is_on() => {
            let (outcome, estimate) = run_with_error_estimate(sim, t_end, observe);
            AskedRun { outcome, estimate, tolerance: None }
        }
        None => AskedRun { outcome: sim.run_with(t_end, observe), estimate: None, tolerance: None },
    }
}

/// Runs `sim`'s scene to `t_end` at steps chosen to meet `tolerance` (module docs), with
/// `observe` after every step of every attempt (each attempt starts at t = 0). The first attempt
/// is `sim` itself when it has not run yet; `sim` is left as the chosen attempt, at its end.
pub fn run_to_tolerance(
    sim: &mut Simulation,
    tolerance: &Tolerance,
    t_end: Option<f64>,
    mut observe: impl FnMut(&Simulation, f64),
) -> TargetedRun {
    let model = sim.model().clone();
    let model = &model;
    let columns = if tolerance.columns.is_empty() { probe_columns(model) } else { tolerance.columns.clone() };
    let mut report = ToleranceReport {
        tolerance: tolerance.value,
        columns,
        attempts: Vec::new(),
        chosen: None,
        met: false,
        wall_time: 0.0,
    };
    // With `analysis.extrapolate` every attempt is extrapolated, and steered by its values' own
    // estimate.
    let mode = model.analysis.extrapolate;
    let allowed = allowed_error(mode, tolerance.value);
    // N as the scene gives it: automatic, or a count that a stiffer step raises (a released
    // four-bar's start needs the paper's 20 where the automatic 5 fails).
    let mut m = model.clone();
    m.analysis.tolerance = None;
    // The run that met the tolerance at least cost, and the last that did not; with the
    // attempt's own simulation (None: the caller's `sim`).
    let mut best: Option<(RunResult, ErrorEstimate, usize, Option<Simulation>)> = None;
    let mut fallback = None;
    let mut last_failure = None;
    let mut d_grown = false;
    for k in 0..MAX_ATTEMPTS {
        let start = Instant::now();
        // A fresh `sim` serves the first attempt, whose steps are the scene's.
        let fresh = k == 0 && sim.stats().steps == 0;
        let (own, run, estimate) = attempt(fresh.then_some(&mut *sim), &m, t_end, &mut observe);
        let wall_time = start.elapsed().as_secs_f64();
        report.wall_time += wall_time;
        let (dt, step) = (m.analysis.dt, m.analysis.step);
        let (run, estimate) = match (run, estimate) {
            (Ok(run), estimate) => (run, estimate.unwrap_or_default()),
            (Err(failure), _) => {
                report.attempts.push(Attempt::failed(&m, &failure, wall_time));
                last_failure = Some(failure);
                m.analysis.dt = dt / 2.0;
                continue;
            }
        };
        let attempt = measured(&m, &run, &estimate, &report.columns, wall_time);
        let error = attempt.error();
        let next = next_attempt_steps(&m, &attempt, tolerance.value);
        report.attempts.push(attempt);
        if error <= allowed {
            best = Some((run, estimate, k, own));
            if error >= tolerance.value / NEEDLESS {
                break;
            }
        } else if best.is_some() || !error.is_finite() {
            // Coarsened too far (the finer run stands), or no estimate to steer by.
            fallback = Some((run, estimate, k, own));
            break;
        } else {
            fallback = Some((run, estimate, k, own));
        }
        let (next_dt, mut next_step) = next;
        // `d` grows once at most: a coarser `d` after a miss has been seen to miss again (the
        // space model `d⁴/Δt²` is asymptotic, and a large `d` leaves its range).
        if next_step > step && d_grown {
            next_step = step;
        }
        d_grown |= next_step > step;
        if next_dt == dt && next_step == step {
            break; // the limits allow no other steps
        }
        m.analysis.dt = next_dt;
        m.analysis.step = next_step;
    }
    chosen(sim, report, best.or(fallback), last_failure, allowed)
}

/// The attempt of `m`'s steps that ran through as `run` with `estimate`: its estimated errors
/// over `columns` (and its extrapolated values', with `analysis.extrapolate`).
fn measured(
    m: &Model,
    run: &RunResult,
    estimate: &ErrorEstimate,
    columns: &[String],
    wall_time: f64,
) -> Attempt {
    let (time_error, space_error) = worst(estimate, columns);
    Attempt {
        dt: m.analysis.dt,
        step: m.analysis.step,
        subintervals: run.stats.subintervals,
        time_error,
        space_error,
        extrapolated_error: extrapolated_error(m.analysis.extrapolate, estimate, columns),
        wall_time,
        failure: None,
    }
}

/// A found attempt in the run's result: the caller's `sim` left as that attempt (its own
/// simulation, when it was not `sim`); without one, the last failure.
fn chosen(
    sim: &mut Simulation,
    mut report: ToleranceReport,
    found: Option<(RunResult, ErrorEstimate, usize, Option<Simulation>)>,
    last_failure: Option<Box<RunFailure>>,
    allowed: f64,
) -> TargetedRun {
    let Some((run, estimate, k, own)) = found else {
        let failure = last_failure.unwrap_or_else(|| {
            Box::new(RunFailure {
                error: crate::error::SimError::Setup("no attempt ran".into()),
                partial: RunResult::default(),
            })
        });
        return TargetedRun { outcome: Err(failure), estimate: None, report };
    };
    report.chosen = Some(k);
    report.met = report.attempts[k].error() <= allowed;
    if let Some(own) = own {
        *sim = own;
    }
    TargetedRun { outcome: Ok(run), estimate: Some(estimate), report }
}

/// The estimate an attempt meets the tolerance by: the run's own (time plus space), or the
/// extrapolated values', within [`EXTRAPOLATED_ALLOWED`] of it when extrapolated in both
/// steps; extrapolated in space only, what is left is the run's time error, estimated as
/// reliably as the run's own.
fn allowed_error(mode: Extrapolation, tolerance: f64) -> f64 {
    if mode == Extrapolation::TimeAndSpace { EXTRAPOLATED_ALLOWED * tolerance } else { tolerance }
}

/// An extrapolated attempt's estimate of its values' error over `columns` (`None` when not
/// extrapolated). Values left as run (a note says why) have the run's own estimate, space plus
/// time: in space only, their `d` was too coarse to extrapolate, and the next attempt's is not.
fn extrapolated_error(mode: Extrapolation, estimate: &ErrorEstimate, columns: &[String]) -> Option<f64> {
    mode.is_on()
        .then(|| largest(estimate, columns, |e| e.extrapolated))
        .filter(|e| mode != Extrapolation::Space || estimate.extrapolated && e.is_finite())
}

/// The next attempt's `(Δt, d)` from this one's estimates, by how the scene extrapolates.
fn next_attempt_steps(m: &Model, a: &Attempt, tolerance: f64) -> (f64, f64) {
    let order = time_order(m.analysis.integrator);
    let (time, space) = (a.time_error, a.space_error);
    match (m.analysis.extrapolate, a.extrapolated_error) {
        (Extrapolation::TimeAndSpace, Some(error)) => {
            next_steps_extrapolated(m, (error, time, space), tolerance, order)
        }
        (Extrapolation::Space, left) => {
            next_steps_space_extrapolated(m, left.unwrap_or(time), space, tolerance, order)
        }
        _ => next_steps(m, time, space, tolerance, order),
    }
}

/// One attempt with its estimate: on `sim` when given, else on a new simulation of `m`, which is
/// returned with the outcome.
fn attempt(
    sim: Option<&mut Simulation>,
    m: &Model,
    t_end: Option<f64>,
    observe: impl FnMut(&Simulation, f64),
) -> (Option<Simulation>, Result<RunResult, Box<RunFailure>>, Option<ErrorEstimate>) {
    if let Some(sim) = sim {
        let (run, estimate) = run_with_error_estimate(sim, t_end, observe);
        return (None, run, estimate);
    }
    match Simulation::new(m.clone()) {
        Ok(mut s) => {
            let (run, estimate) = run_with_error_estimate(&mut s, t_end, observe);
            (Some(s), run, estimate)
        }
        Err(error) => (None, Err(Box::new(RunFailure { error, partial: RunResult::default() })), None),
    }
}

/// The largest estimated time and space errors over `columns` (NaN when a column has none).
fn worst(estimate: &ErrorEstimate, columns: &[String]) -> (f64, f64) {
    let (time, space) = (largest(estimate, columns, |e| e.time), largest(estimate, columns, |e| e.space));
    if time.is_nan() || space.is_nan() { (f64::NAN, f64::NAN) } else { (time, space) }
}

/// The largest over `columns` of one part of their estimates (`part`: time, space or the
/// extrapolated values'); NaN when a column has none.
fn largest(
    estimate: &ErrorEstimate,
    columns: &[String],
    part: fn(&ColumnError) -> Option<(f64, f64)>,
) -> f64 {
    let mut out = 0.0f64;
    for c in columns {
        match estimate.column(c).and_then(part) {
            Some((largest, _)) => out = out.max(largest),
            None => return f64::NAN,
        }
    }
    out
}

/// The factor `(share · tol / error)^{1/power}` a step is scaled by, within `[lo, hi]` (`hi`
/// when there is no error to steer by).
fn factor(share: f64, tolerance: f64, error: f64, power: f64, (lo, hi): (f64, f64)) -> f64 {
    if error > 0.0 { (share * tolerance / error).powf(1.0 / power).clamp(lo, hi) } else { hi }
}

/// `Δt` times `time`, rounded to a whole number of steps to the end, so that every attempt and
/// its companions share instants.
fn whole_steps(m: &Model, time: f64) -> f64 {
    let (t_end, dt) = (m.analysis.t_end, m.analysis.dt * time);
    if t_end > 0.0 { t_end / (t_end / dt).ceil() } else { dt }
}

/// `d` times `space`, within the RK4 resolution of the stiffness at `dt` and the step limits.
fn resolved_step(m: &Model, dt: f64, space: f64) -> f64 {
    (m.analysis.step * space).min(resolution_limit(m, dt)).max(*crate::model::STEP_RANGE.start())
}

/// The largest `d` that resolves the stiffness at `dt` (`λ d ≤` [`COARSE_LAMBDA_PER_RK4_STEP`]),
/// and, for a shifted run, that the shifted march still takes (a coarser one would march plain,
/// with a space error far above the one the estimate steered by), at most [`MAX_STEP`].
fn resolution_limit(m: &Model, dt: f64) -> f64 {
    let lambda = stiffness_exponent(m, Scheme::of(m.analysis.integrator).ca(dt));
    let resolved = if lambda > 0.0 { COARSE_LAMBDA_PER_RK4_STEP / lambda } else { MAX_STEP };
    resolved.min(shifted_step_limit(m, dt).unwrap_or(MAX_STEP)).min(MAX_STEP)
}

/// The next attempt's `(Δt, d)` from this one's estimated errors (module docs).
fn next_steps(m: &Model, time_error: f64, space_error: f64, tolerance: f64, order: u32) -> (f64, f64) {
    let dt = whole_steps(m, factor(TIME_SHARE, tolerance, time_error, f64::from(order), (1.0 / 8.0, 4.0)));
    let space_error = space_error * (m.analysis.dt / dt).powi(2);
    (dt, resolved_step(m, dt, factor(SPACE_SHARE, tolerance, space_error, 4.0, (0.25, 4.0))))
}

/// The next extrapolated attempt's `(Δt, d)` (module docs): `Δt` from the extrapolated values'
/// error, one order above the run's, and `d` so that the run's own space error stays at
/// [`SPACE_SHARE`] / [`TIME_SHARE`] of its time error at the new `Δt`, and below the tolerance
/// (a `d` the time error hides is wasted; a space error above the tolerance leaves a remainder
/// the estimate does not see).
fn next_steps_extrapolated(m: &Model, errors: (f64, f64, f64), tolerance: f64, order: u32) -> (f64, f64) {
    let (extrapolated, time_error, space_error) = errors;
    let power = f64::from(order + 1);
    let dt = whole_steps(m, factor(EXTRAPOLATED_SHARE, tolerance, extrapolated, power, (1.0 / 8.0, 4.0)));
    let ratio = dt / m.analysis.dt;
    let (time_error, space_error) = (time_error * ratio.powi(order as i32), space_error / (ratio * ratio));
    // The extrapolation leaves a space remainder its estimate does not see (about a tenth of the
    // run's space error measured): that error is kept below the tolerance too.
    let space_target = (SPACE_SHARE / TIME_SHARE * time_error).min(tolerance);
    (dt, resolved_step(m, dt, factor(1.0, space_target, space_error, 4.0, (0.25, 4.0))))
}

/// The next attempt's `(Δt, d)` when extrapolated in space only (module docs): `Δt` from the
/// error left, the run's time error, as [`next_steps`] does; `d` so that the run's own space
/// error, which the extrapolation takes out to a remainder of higher order, stays below the
/// tolerance at the new `Δt`, and so that `2d` still resolves the step's stiffness (else the
/// values are not extrapolated).
fn next_steps_space_extrapolated(
    m: &Model,
    time_error: f64,
    space_error: f64,
    tolerance: f64,
    order: u32,
) -> (f64, f64) {
    let power = f64::from(order);
    let dt = whole_steps(m, factor(SPACE_EXTRAPOLATED_SHARE, tolerance, time_error, power, (1.0 / 8.0, 4.0)));
    let space_error = space_error * (m.analysis.dt / dt).powi(2);
    let step = resolved_step(m, dt, factor(1.0, tolerance, space_error, 4.0, (0.25, 4.0)));
    (dt, step.min(resolution_limit(m, dt) / 2.0).max(*crate::model::STEP_RANGE.start()))
}
