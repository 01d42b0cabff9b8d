//! How accurate is a run? A-posteriori error estimates by Richardson extrapolation.
//!
//! Next to the requested run `(d, Δt)`, companion runs on another thread repeat it with twice
//! the time step, `(d, 2Δt)`, and with twice both steps, `(2d, 2Δt)`. With method orders
//! `p = 4` in space (RK4) and `p = 2` in time (Newmark 0.5/0.5 and generalized-α; 1 for damped
//! Newmark), the errors of the run in a column `c` at time `t` are estimated as
//!
//! ```text
//! time:  e_t(t) ≈ |c(d, Δt) − c(d, 2Δt)| / (2^p − 1)
//! space: e_s(t) ≈ G · |c(d, 2Δt) − c(2d, 2Δt)| / 15,   G = SPACE_ERROR_GROWTH_AT_HALF_DT = 4
//! ```
//!
//! compared at the instants the runs share (every other row of the run). `15` is `2⁴ − 1` when
//! `2d` doubles the RK4 step; the estimate takes `(h'/h)⁴ − 1` of the steps `h'`, `h` the two
//! runs took (and `G (h/h_run)⁴` to the run), because a subinterval holds a whole number of RK4
//! steps: with N = 20 and d = 0.02 the steps are 1/60 and, at 2d, 1/40 (growth 5.1, not 16).
//! When `2d` leaves the step (nearly) as it was, there is no space estimate and a note says so.
//! The space difference
//! is taken at `2Δt`, where both companions cost half as much as at `Δt`, and scaled to the
//! run's `Δt` by `G`: the RK4 error of a step's u-march grows as `(λ h)⁴`, and the stiffness
//! exponent's fourth power `λ⁴ ∝ c_a ∝ 1/Δt²` (see `stepping::solver`), so halving `Δt` makes
//! the space error four times larger (measured: slider crank 3.9, spin-up 4.0, four-bar 5.6).
//! Together the companions cost about what the run does, so on two cores (the run on one,
//! the companions one after the other on the other) the estimate adds little wall time; with
//! three cores or more the two companions run side by side.
//!
//! Reported per column: the largest over time and the value at the end. The estimate is
//! asymptotic: it is trustworthy when halving the step changes the answer by about the factor
//! `2^p`, which holds on the shipped scenes (tests compare it with fine reference runs). A
//! companion that fails (a doubled time step can be unstable) still gives the estimate over the
//! span it covered, and the notes say so and why. When either `2Δt` companion fails, the space
//! estimate comes from a run `(2d, Δt)` against the run itself instead (`G = 1`), so it still
//! covers the whole run.
//!
//! With `analysis.extrapolate` the same three runs also correct the run's values
//! ([`super::extrapolate`]); the estimate then stays that of the uncorrected run. Extrapolated
//! in space only (`extrapolate = "space"`) the companions are `(2d, Δt)` and `(d, 2Δt)`, one
//! after the other: the space estimate then comes from the first against the run (`G = 1`).

use super::extrapolate::{
    CompanionRows, Extrapolated, MIN_RK4_GROWTH, extrapolate, extrapolate_space, rk4_growth, space_divisor,
};
use crate::model::{Extrapolation, Integrator, Model, STEP_RANGE, SpaceMarch};
use crate::results::{ColumnError, ErrorEstimate, RunFailure, RunResult, SpaceCompanion};
use crate::stepping::Simulation;

/// How much larger the space error of a run is than that of the same run with twice its time
/// step (the module docs derive it; the factor of `|c(d, 2Δt) − c(2d, 2Δt)| / 15`).
pub const SPACE_ERROR_GROWTH_AT_HALF_DT: f64 = 4.0;

/// Order of accuracy of an integrator.
pub fn time_order(integrator: Integrator) -> u32 {
    match integrator {
        Integrator::Newmark { a1, .. } if (a1 - 0.5).abs() > 1e-12 => 1,
        _ => 2,
    }
}

/// Runs `model` to `t_end` with `observe` after every step (as [`Simulation::run_with`]) and,
/// on other threads, the companion runs of the module docs. The run's own result is returned
/// unchanged, or extrapolated when the scene asks (`analysis.extrapolate`) and both
/// companions ran through; the estimate is `None` only when the run itself failed.
pub fn run_with_error_estimate(
    sim: &mut Simulation,
    t_end: Option<f64>,
    observe: impl FnMut(&Simulation, f64),
) -> (Result<RunResult, Box<RunFailure>>, Option<ErrorEstimate>) {
    let start = std::time::Instant::now();
    let model = sim.model().clone();
    let t_end = t_end.unwrap_or(model.analysis.t_end);
    let side_by_side = std::thread::available_parallelism().is_ok_and(|n| n.get() >= 3);
    let (main, companions) = std::thread::scope(|scope| {
        let companions = scope.spawn(|| Companions::run(&model, t_end, side_by_side));
        let main = sim.run_with(Some(t_end), observe);
        let companions = companions.join().unwrap_or_else(|_| Companions::panicked());
        (main, companions)
    });
    let Ok(mut run) = main else { return (main, None) };
    let order = time_order(model.analysis.integrator);
    let mut estimate = companions.estimate(&run, order);
    estimate.notes.extend(space_dominates(&estimate, &model, &run));
    estimate.companions_wall_time = companions.wall_time();
    let asked = model.analysis.extrapolate;
    if asked.is_on() {
        match companions.extrapolate(&run, asked, order, model.analysis.dt) {
            Ok(x) => {
                run = x.result;
                estimate.extrapolated = true;
                estimate.extrapolation = asked;
                match x.errors {
                    Some(errors) => {
                        for (c, e) in estimate.columns.iter_mut().zip(errors) {
                            c.extrapolated = Some(e);
                        }
                    }
                    None => estimate.notes.push(format!(
                        "no estimate of the extrapolated values' error: the run with {}",
                        companions.error_run_failure(asked)
                    )),
                }
            }
            Err(why) => estimate.notes.push(format!("values not extrapolated: {why}")),
        }
    }
    estimate.wall_time = start.elapsed().as_secs_f64();
    (Ok(run), Some(estimate))
}

/// A note when the space error of a probe column exceeds its time error: a smaller `dt` alone
/// then makes the run less accurate (the space error grows as `d⁴/Δt²`, see
/// [`crate::model::STEP_PER_LINK_TIME`]); it names the step that brings the space error to half
/// the time error in every such column (`d (e_t / 2 e_s)^{1/4}`).
fn space_dominates(estimate: &ErrorEstimate, model: &Model, run: &RunResult) -> Option<String> {
    let probes: Vec<(&str, f64, f64)> = estimate
        .columns
        .iter()
        .filter(|c| !c.column.starts_with("energy."))
        .filter_map(|c| Some((c.column.as_str(), c.space?.0, c.time?.0)))
        .collect();
    // Errors a millionth of the run's largest, or 1e-12 of its largest value, are rounding (a
    // slider's coordinate across its guide: 3e-20 against 2e-20 on the slider crank; a tip
    // 1.2e-9 m off an 8 m arm: 3.7e-16 against 6.8e-17).
    let largest_value = probes
        .iter()
        .filter_map(|p| run.column(p.0))
        .flat_map(|v| v.into_iter().map(f64::abs))
        .fold(0.0, f64::max);
    let floor = (1e-6 * probes.iter().map(|p| p.2).fold(0.0, f64::max)).max(1e-12 * largest_value);
    let over: Vec<(&str, f64, f64)> =
        probes.into_iter().filter(|&(_, space, time)| space > time && space > floor).collect();
    let &(worst, space, time) =
        over.iter().max_by(|a, b| (a.1 / a.2.max(1e-300)).total_cmp(&(b.1 / b.2.max(1e-300))))?;
    let d = model.analysis.step;
    let finer = over.iter().map(|&(_, s, t)| d * (0.5 * t / s).powf(0.25)).fold(d, f64::min);
    let others = match over.len() - 1 {
        0 => String::new(),
        n => format!(" and {n} more column{}", if n == 1 { "" } else { "s" }),
    };
    let origin = if model.analysis.step_follows_dt.is_some() { "followed dt" } else { "was given" };
    let growth = match model.analysis.march {
        SpaceMarch::Plain => "the space error grows as d^4/dt^2",
        SpaceMarch::Shifted { .. } => {
            "the space error grows as dt falls, if slower than d^4/dt^2 where the march is shifted"
        }
    };
    Some(format!(
        "the space error exceeds the time error in {worst} ({space:.2e} against {time:.2e}){others}: a smaller dt alone would make them less accurate ({growth}); the step {d} {origin}, analysis.step = {finer:.2e} brings the space error to half the time error"
    ))
}

/// `model` with its steps scaled: `d · space`, `Δt · time`.
fn scaled(model: &Model, space: f64, time: f64) -> Model {
    let mut m = model.clone();
    m.analysis.step = (space * model.analysis.step).min(*STEP_RANGE.end());
    m.analysis.dt *= time;
    m.analysis.march = model.analysis.march.scaled(space, time);
    m
}

/// A companion run: its rows (all of them, or those before it failed) and why it failed.
struct Companion {
    rows: Option<RunResult>,
    failure: Option<String>,
}

impl Companion {
    /// Runs `m` to `t_end`; a failed run keeps its rows, which still estimate the error up to
    /// its failure.
    fn run(m: Model, t_end: f64) -> Self {
        match Simulation::new(m) {
            Err(e) => Self { rows: None, failure: Some(e.to_string()) },
            Ok(mut s) => match s.run(Some(t_end)) {
                Ok(r) => Self { rows: Some(r), failure: None },
                Err(f) => Self { rows: Some(f.partial), failure: Some(f.error.to_string()) },
            },
        }
    }

    fn panicked() -> Self {
        Self { rows: None, failure: Some("it panicked".into()) }
    }

    fn through(&self) -> bool {
        self.whole().is_ok()
    }

    /// Its rows when it ran through, else why not.
    fn whole(&self) -> Result<&RunResult, String> {
        match (&self.rows, &self.failure) {
            (Some(r), None) => Ok(r),
            (_, failure) => {
                Err(format!("a companion run stopped ({})", failure.as_deref().unwrap_or("no rows")))
            }
        }
    }
}

/// The companion runs: `(d, 2Δt)` and `(2d, 2Δt)`, with `(2d, Δt)` for the space part when
/// either of them stopped.
struct Companions {
    time: Companion,
    space: Companion,
    /// Whether `space` ran at `2Δt` (compared with `time`) or at `Δt` (with the run).
    space_at_double_dt: bool,
    /// `(d, 4Δt)`, for extrapolated runs: the extrapolated values' own error.
    coarse: Option<Companion>,
}

impl Companions {
    /// Runs them, one after the other or (`side_by_side`) the two at `2Δt` on two threads, and
    /// then, for an extrapolated run, `(d, 4Δt)` (a quarter of the run's work). A run
    /// extrapolated in space only has `(2d, Δt)` and `(d, 2Δt)` instead.
    fn run(model: &Model, t_end: f64, side_by_side: bool) -> Self {
        match model.analysis.extrapolate {
            Extrapolation::Space => Self::for_space_extrapolation(model, t_end, side_by_side),
            Extrapolation::TimeAndSpace => {
                let mut companions = Self::for_the_estimate(model, t_end, side_by_side);
                companions.coarse = Some(Companion::run(scaled(model, 1.0, 4.0), t_end));
                companions
            }
            Extrapolation::Off => Self::for_the_estimate(model, t_end, side_by_side),
        }
    }

    /// `(2d, Δt)`, which takes the space error out, then (or beside it) `(d, 2Δt)`, which
    /// estimates the time error left; the space estimate from the first against the run.
    fn for_space_extrapolation(model: &Model, t_end: f64, side_by_side: bool) -> Self {
        let space_run = || Companion::run(scaled(model, 2.0, 1.0), t_end);
        let time_run = || Companion::run(scaled(model, 1.0, 2.0), t_end);
        let (space, time) = if side_by_side {
            std::thread::scope(|scope| {
                let time = scope.spawn(time_run);
                let space = space_run();
                (space, time.join().unwrap_or_else(|_| Companion::panicked()))
            })
        } else {
            (space_run(), time_run())
        };
        Self { time, space, space_at_double_dt: false, coarse: None }
    }

    fn for_the_estimate(model: &Model, t_end: f64, side_by_side: bool) -> Self {
        let at_double_dt = |space: f64| scaled(model, space, 2.0);
        let (time, space) = if side_by_side {
            std::thread::scope(|scope| {
                let space = scope.spawn(|| Companion::run(at_double_dt(2.0), t_end));
                let time = Companion::run(at_double_dt(1.0), t_end);
                (time, Some(space.join().unwrap_or_else(|_| Companion::panicked())))
            })
        } else {
            let time = Companion::run(at_double_dt(1.0), t_end);
            // Without the whole 2Δt run the (2d, 2Δt) one would have nothing to compare with.
            let space = time.through().then(|| Companion::run(at_double_dt(2.0), t_end));
            (time, space)
        };
        match space {
            Some(space) if time.through() && space.through() => {
                Self { time, space, space_at_double_dt: true, coarse: None }
            }
            // Either run at 2Δt stopped: the space part from (2d, Δt) against the run itself.
            _ => Self {
                time,
                space: Companion::run(scaled(model, 2.0, 1.0), t_end),
                space_at_double_dt: false,
                coarse: None,
            },
        }
    }

    /// Their stepping times added up, s (of the rows each computed).
    fn wall_time(&self) -> f64 {
        [Some(&self.time), Some(&self.space), self.coarse.as_ref()]
            .into_iter()
            .flatten()
            .filter_map(|c| c.rows.as_ref().map(|r| r.stats.wall_time))
            .sum()
    }

    /// Which run gives the extrapolated values' error (`4 dt`, or `2 dt` in space only), and why
    /// it gave none.
    fn error_run_failure(&self, asked: Extrapolation) -> String {
        let (setting, run) = match asked {
            Extrapolation::Space => ("2 dt", Some(&self.time)),
            _ => ("4 dt", self.coarse.as_ref()),
        };
        match run.and_then(|c| c.failure.as_deref()) {
            Some(why) => format!("{setting} failed: {why}"),
            None => format!("{setting} shares no instants with the run"),
        }
    }

    fn panicked() -> Self {
        Self {
            time: Companion::panicked(),
            space: Companion::panicked(),
            space_at_double_dt: false,
            coarse: None,
        }
    }

    /// `run`'s values extrapolated as `asked`: with both companions, when both ran through; in
    /// space only, with the `(2d, Δt)` one.
    fn extrapolate(
        &self,
        run: &RunResult,
        asked: Extrapolation,
        order: u32,
        dt: f64,
    ) -> Result<Extrapolated, String> {
        if asked == Extrapolation::Space {
            let time = self.time.whole().ok();
            let g = SPACE_ERROR_GROWTH_AT_HALF_DT;
            return extrapolate_space(run, self.space.whole()?, time, g, order, dt);
        }
        let companions = CompanionRows {
            time: self.time.whole()?,
            space: self.space.whole()?,
            space_at_double_dt: self.space_at_double_dt,
            space_growth: SPACE_ERROR_GROWTH_AT_HALF_DT,
            coarse: self.coarse.as_ref().and_then(|c| c.whole().ok()),
        };
        extrapolate(run, &companions, order, dt)
    }

    /// The estimate of `run`'s errors, for an integrator of order `order`.
    fn estimate(&self, run: &RunResult, order: u32) -> ErrorEstimate {
        let space_from =
            if self.space_at_double_dt { SpaceCompanion::AtDoubleDt } else { SpaceCompanion::AtDt };
        let mut estimate = ErrorEstimate { time_order: order, space_from, ..Default::default() };
        let space_setting = if self.space_at_double_dt { "step 2d and 2 dt" } else { "step 2d" };
        let time_run = usable(&self.time, &mut estimate.notes, "time", "2 dt");
        let space_run = usable(&self.space, &mut estimate.notes, "space", space_setting);
        estimate.covered_until = (space_run.as_ref().and_then(|r| r.1), time_run.as_ref().and_then(|r| r.1));
        let time_factor = f64::from(2u32.pow(order) - 1);
        // The space pair: the (2d) run against the run of its Δt, and the factor that turns
        // their difference into the run's space error.
        let pair = match (&space_run, &time_run) {
            (Some((s, _)), Some((t, _))) if self.space_at_double_dt => Some((*t, *s, true)),
            (Some((s, _)), _) if !self.space_at_double_dt => Some((run, *s, false)),
            _ => None,
        };
        let space_factor = pair.and_then(|(fine, coarse, at_double_dt)| {
            let growth = rk4_growth(fine, coarse);
            if growth < MIN_RK4_GROWTH {
                estimate.notes.push(format!(
                    "no space estimate: the run with {space_setting} took RK4 steps of {:.4} in u against {:.4} (a subinterval of 1/N holds whole steps), too close to tell the error; a smaller analysis.step gives one",
                    coarse.stats.rk4_step, fine.stats.rk4_step
                ));
                return None;
            }
            let divisor = space_divisor(run, fine, coarse, at_double_dt, SPACE_ERROR_GROWTH_AT_HALF_DT);
            Some((fine, coarse, divisor))
        });
        for name in run.columns.iter().skip(1) {
            let time = time_run.as_ref().and_then(|(t, _)| compare(run, 2, t, name, time_factor));
            let space =
                space_factor.and_then(|(fine, coarse, factor)| compare(fine, 1, coarse, name, factor));
            estimate.columns.push(ColumnError { column: name.clone(), space, time, extrapolated: None });
        }
        estimate
    }
}

/// A companion's rows, or those it computed before failing (at least two) and up to when; a
/// note when it failed.
fn usable<'a>(
    c: &'a Companion,
    notes: &mut Vec<String>,
    what: &str,
    setting: &str,
) -> Option<(&'a RunResult, Option<f64>)> {
    match (&c.rows, &c.failure) {
        (Some(r), None) => Some((r, None)),
        (Some(r), Some(e)) if r.rows.len() >= 2 => {
            let until = r.rows.last().map_or(0.0, |row| row[0]);
            notes.push(format!(
                "{what} estimate only up to t = {until:.4} s: the run with {setting} failed: {e}"
            ));
            Some((r, Some(until)))
        }
        (_, e) => {
            let e = e.as_deref().unwrap_or("no rows");
            notes.push(format!("no {what} estimate: the run with {setting} failed: {e}"));
            None
        }
    }
}

/// Largest and last `|a − b| / factor` of column `name` over the rows of `b`, with `a` sampled
/// every `stride` rows (`b` has `stride` times `a`'s time step); `None` when a run lacks it.
fn compare(a: &RunResult, stride: usize, b: &RunResult, name: &str, factor: f64) -> Option<(f64, f64)> {
    let i = a.columns.iter().position(|n| n == name)?;
    let j = b.columns.iter().position(|n| n == name)?;
    let diffs: Vec<f64> = b
        .rows
        .iter()
        .enumerate()
        .filter_map(|(k, row)| a.rows.get(k * stride).map(|r| (r[i] - row[j]).abs() / factor))
        .collect();
    let last = *diffs.last()?;
    Some((diffs.iter().fold(0.0f64, |m, v| m.max(*v)), last))
}
