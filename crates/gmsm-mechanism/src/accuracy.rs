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
//! compared at the instants the runs share (every other row of the run). The space difference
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
//! span it covered, and the notes say so and why. When the `2Δt` companion fails, the space
//! estimate comes from a run `(2d, Δt)` against the run itself instead (`G = 1`), so it still
//! covers the whole run.

use crate::model::{Integrator, Model, STEP_RANGE, Subintervals};
use crate::observe::check_column;
use crate::results::{RunFailure, RunResult};
use crate::stepping::Simulation;

/// How much larger the space error of a run is than that of the same run with twice its time
/// step (the module docs derive it; the factor of `|c(d, 2Δt) − c(2d, 2Δt)| / 15`).
pub const SPACE_ERROR_GROWTH_AT_HALF_DT: f64 = 4.0;

/// Estimated errors of one output column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnError {
    /// The column (`probe.quantity` or `energy.*`).
    pub column: String,
    /// Space (RK4 step) error: largest over time, and at the end.
    pub space: Option<(f64, f64)>,
    /// Time-stepping error: largest over time, and at the end.
    pub time: Option<(f64, f64)>,
}

/// The estimates of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ErrorEstimate {
    /// Per column, in the run's column order (without `t`).
    pub columns: Vec<ColumnError>,
    /// Order assumed for the time integrator.
    pub time_order: u32,
    /// Why an estimate is missing or partial, if one is.
    pub notes: Vec<String>,
    /// When a companion failed part-way: the last time its estimate covers (space, time).
    /// Then "largest" means over `[0, that time]`, and "end" is the value there.
    pub covered_until: (Option<f64>, Option<f64>),
}

impl ErrorEstimate {
    /// The estimate of one column.
    pub fn column(&self, name: &str) -> Option<&ColumnError> {
        self.columns.iter().find(|c| c.column == name)
    }

    /// A design study's error columns: `COLUMN.error`, the largest space error plus the largest
    /// time error over the run, for every probe column with an estimate (a bound by the
    /// triangle inequality: the two parts need not peak together).
    pub fn summary(&self) -> Vec<(String, f64)> {
        self.columns
            .iter()
            .filter(|c| !c.column.starts_with("energy."))
            .filter(|c| c.space.is_some() || c.time.is_some())
            .map(|c| {
                let part = |p: Option<(f64, f64)>| p.map_or(0.0, |(largest, _)| largest);
                (format!("{}.error", c.column), part(c.space) + part(c.time))
            })
            .collect()
    }
}

/// Order of accuracy of an integrator.
pub fn time_order(integrator: Integrator) -> u32 {
    match integrator {
        Integrator::Newmark { a1, .. } if (a1 - 0.5).abs() > 1e-12 => 1,
        _ => 2,
    }
}

/// Runs `model` to `t_end` with `observe` after every step (as [`Simulation::run_with`]) and,
/// on other threads, the companion runs of the module docs. The run's own result is returned
/// unchanged; the estimate is `None` only when the run itself failed.
pub fn run_with_error_estimate(
    sim: &mut Simulation,
    t_end: Option<f64>,
    observe: impl FnMut(&Simulation, f64),
) -> (Result<RunResult, Box<RunFailure>>, Option<ErrorEstimate>) {
    let model = sim.model().clone();
    let t_end = t_end.unwrap_or(model.analysis.t_end);
    let side_by_side = std::thread::available_parallelism().is_ok_and(|n| n.get() >= 3);
    let (main, companions) = std::thread::scope(|scope| {
        let companions = scope.spawn(|| Companions::run(&model, t_end, side_by_side));
        let main = sim.run_with(Some(t_end), observe);
        let companions = companions.join().unwrap_or_else(|_| Companions::panicked());
        (main, companions)
    });
    let Ok(run) = &main else { return (main, None) };
    let estimate = companions.estimate(run, time_order(model.analysis.integrator));
    (main, Some(estimate))
}

/// `model` with its steps scaled: `d · space`, `Δt · time`.
fn scaled(model: &Model, space: f64, time: f64) -> Model {
    let mut m = model.clone();
    m.analysis.step = (space * model.analysis.step).min(*STEP_RANGE.end());
    m.analysis.dt *= time;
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
        self.rows.is_some() && self.failure.is_none()
    }
}

/// The companion runs: `(d, 2Δt)`, and `(2d, 2Δt)` — or `(2d, Δt)` when the former failed.
struct Companions {
    time: Companion,
    space: Companion,
    /// Whether `space` ran at `2Δt` (compared with `time`) or at `Δt` (with the run).
    space_at_double_dt: bool,
}

impl Companions {
    /// Runs them, one after the other or (`side_by_side`) the two at `2Δt` on two threads.
    fn run(model: &Model, t_end: f64, side_by_side: bool) -> Self {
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
            Some(space) if time.through() => Self { time, space, space_at_double_dt: true },
            _ => Self {
                time,
                space: Companion::run(scaled(model, 2.0, 1.0), t_end),
                space_at_double_dt: false,
            },
        }
    }

    fn panicked() -> Self {
        Self { time: Companion::panicked(), space: Companion::panicked(), space_at_double_dt: false }
    }

    /// The estimate of `run`'s errors, for an integrator of order `order`.
    fn estimate(self, run: &RunResult, order: u32) -> ErrorEstimate {
        let mut estimate = ErrorEstimate { time_order: order, ..Default::default() };
        let space_setting = if self.space_at_double_dt { "step 2d and 2 dt" } else { "step 2d" };
        let time_run = usable(self.time, &mut estimate.notes, "time", "2 dt");
        let space_run = usable(self.space, &mut estimate.notes, "space", space_setting);
        estimate.covered_until = (space_run.as_ref().and_then(|r| r.1), time_run.as_ref().and_then(|r| r.1));
        let time_factor = f64::from(2u32.pow(order) - 1);
        for name in run.columns.iter().skip(1) {
            let time = time_run.as_ref().and_then(|(t, _)| compare(run, 2, t, name, time_factor));
            let space = match (&space_run, &time_run) {
                (Some((s, _)), Some((t, _))) if self.space_at_double_dt => {
                    compare(t, 1, s, name, 15.0 / SPACE_ERROR_GROWTH_AT_HALF_DT)
                }
                (Some((s, _)), _) if !self.space_at_double_dt => compare(run, 1, s, name, 15.0),
                _ => None,
            };
            estimate.columns.push(ColumnError { column: name.clone(), space, time });
        }
        estimate
    }
}

/// A companion's rows, or those it computed before failing (at least two) and up to when; a
/// note when it failed.
fn usable(
    c: Companion,
    notes: &mut Vec<String>,
    what: &str,
    setting: &str,
) -> Option<(RunResult, Option<f64>)> {
    match (c.rows, c.failure) {
        (Some(r), None) => Some((r, None)),
        (Some(r), Some(e)) if r.rows.len() >= 2 => {
            let until = r.rows.last().map_or(0.0, |row| row[0]);
            notes.push(format!(
                "{what} estimate only up to t = {until:.4} s: the run with {setting} failed: {e}"
            ));
            Some((r, Some(until)))
        }
        (_, e) => {
            let e = e.unwrap_or_else(|| "no rows".into());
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

/// Why a work-precision report could not be made.
#[derive(Debug, Clone, thiserror::Error)]
pub enum PrecisionError {
    /// The column is not one of the run's (the message lists them).
    #[error("{0}")]
    Column(String),
    /// The reference run, or the run that checks it, failed.
    #[error("the reference {which} failed: {}", failure.error)]
    Reference {
        /// `run` or `check`.
        which: &'static str,
        /// What it computed before, and why it stopped.
        failure: Box<RunFailure>,
    },
}

/// One setting of a work-precision sweep and what it bought.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PrecisionPoint {
    /// The knob swept: `"dt"`, `"step"` (RK4 `d`) or `"subintervals"` (`N`).
    pub knob: &'static str,
    /// Its value.
    pub value: f64,
    /// Wall time of the run, s.
    pub wall_time: f64,
    /// Largest error of the probe over the run, against the reference.
    pub max_error: f64,
    /// Error at the end.
    pub end_error: f64,
    /// Mean Newton iterations per step.
    pub mean_iterations: f64,
    /// Why the run failed, if it did (then the errors are NaN).
    pub failure: Option<String>,
}

/// A work-precision report for one probe column.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PrecisionReport {
    /// The probe column.
    pub column: String,
    /// The reference setting, in words.
    pub reference: String,
    /// Estimated error of the reference itself (against the same setting with `2 dt`, by
    /// Richardson): every reported error should be well above it.
    pub reference_error: f64,
    /// The sweep.
    pub points: Vec<PrecisionPoint>,
}

impl PrecisionReport {
    /// CSV: `knob,value,wall_time,max_error,end_error,mean_iterations,failure`.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("knob,value,wall_time,max_error,end_error,mean_iterations,failure\n");
        for p in &self.points {
            s.push_str(&format!(
                "{},{},{:.6e},{:.6e},{:.6e},{:.3},{}\n",
                p.knob,
                p.value,
                p.wall_time,
                p.max_error,
                p.end_error,
                p.mean_iterations,
                p.failure.as_deref().unwrap_or("").replace(',', ";")
            ));
        }
        s
    }

    /// A plain-text table.
    pub fn table(&self) -> String {
        let mut s = format!(
            "work-precision of {} (reference: {}, its own error ~{:.1e})\n{:<13} {:>10} {:>10} {:>11} {:>11} {:>8}\n",
            self.column,
            self.reference,
            self.reference_error,
            "knob",
            "value",
            "wall [s]",
            "max error",
            "end error",
            "Newton"
        );
        for p in &self.points {
            match &p.failure {
                None => s.push_str(&format!(
                    "{:<13} {:>10} {:>10.4} {:>11.3e} {:>11.3e} {:>8.2}\n",
                    p.knob, p.value, p.wall_time, p.max_error, p.end_error, p.mean_iterations
                )),
                Some(f) => s.push_str(&format!("{:<13} {:>10} failed: {f}\n", p.knob, p.value)),
            }
        }
        s
    }
}

/// Sweeps `dt` (×4, ×2, ×1, ×½ the scene's), the RK4 step `d` (×4, ×2, ×1, ×½) and `N`
/// (5, 10, 20, 40), one knob at a time, and measures each run's wall time and the error of
/// `column` against a reference run with `dt/4` and `d/2`. The reference's own error is
/// estimated against the same setting with `dt/2` (Richardson) and reported.
pub fn work_precision(
    model: &Model,
    column: &str,
    t_end: Option<f64>,
) -> Result<PrecisionReport, PrecisionError> {
    check_column(model, column).map_err(PrecisionError::Column)?;
    let t_end = t_end.unwrap_or(model.analysis.t_end);
    let (dt, d) = (model.analysis.dt, model.analysis.step);
    let run = |m: Model| -> Result<RunResult, Box<RunFailure>> {
        let mut s = Simulation::new(m)
            .map_err(|error| Box::new(RunFailure { error, partial: RunResult::default() }))?;
        s.run(Some(t_end))
    };
    let with = |dt: f64, d: f64, n: Option<usize>| {
        let mut m = model.clone();
        m.analysis.dt = dt;
        m.analysis.step = d.min(*STEP_RANGE.end());
        if let Some(n) = n {
            m.analysis.subintervals = Subintervals::Count(n);
        }
        m
    };
    let failed = |which| move |failure| PrecisionError::Reference { which, failure };
    let reference = run(with(dt / 4.0, d / 2.0, None)).map_err(failed("run"))?;
    let check = run(with(dt / 2.0, d / 2.0, None)).map_err(failed("check"))?;
    // Checked against the model's columns before any run; a run's columns are those.
    let k =
        reference.columns.iter().position(|c| c == column).ok_or_else(|| {
            PrecisionError::Column(format!("the reference run lacks the column \"{column}\""))
        })?;
    let error = |r: &RunResult, dt_run: f64| -> (f64, f64) {
        let stride = (dt_run / (dt / 4.0)).round() as usize;
        let diffs: Vec<f64> = r
            .rows
            .iter()
            .enumerate()
            .filter_map(|(i, row)| reference.rows.get(i * stride).map(|ref_row| (row[k] - ref_row[k]).abs()))
            .collect();
        (diffs.iter().fold(0.0f64, |m, v| m.max(*v)), diffs.last().copied().unwrap_or(f64::NAN))
    };
    let reference_error = error(&check, dt / 2.0).0 / 3.0;
    let mut points = Vec::new();
    let mut measure = |knob: &'static str, value: f64, m: Model, dt_run: f64| {
        let p = match run(m) {
            Ok(r) => {
                let (max_error, end_error) = error(&r, dt_run);
                PrecisionPoint {
                    knob,
                    value,
                    wall_time: r.stats.wall_time,
                    max_error,
                    end_error,
                    mean_iterations: r.stats.mean_iterations(),
                    failure: None,
                }
            }
            Err(f) => PrecisionPoint {
                knob,
                value,
                wall_time: f64::NAN,
                max_error: f64::NAN,
                end_error: f64::NAN,
                mean_iterations: f64::NAN,
                failure: Some(f.error.to_string()),
            },
        };
        points.push(p);
    };
    for f in [4.0, 2.0, 1.0, 0.5] {
        measure("dt", dt * f, with(dt * f, d, None), dt * f);
    }
    for f in [4.0, 2.0, 1.0, 0.5] {
        measure("step", d * f, with(dt, d * f, None), dt);
    }
    for n in [5usize, 10, 20, 40] {
        measure("subintervals", n as f64, with(dt, d, Some(n)), dt);
    }
    Ok(PrecisionReport {
        column: column.to_string(),
        reference: format!("dt = {}, d = {}, N as the scene", dt / 4.0, d / 2.0),
        reference_error,
        points,
    })
}
