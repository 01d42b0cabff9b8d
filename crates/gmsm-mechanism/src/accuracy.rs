//! How accurate is a run? A-posteriori error estimates by Richardson extrapolation.
//!
//! Next to the requested run, two companion runs repeat it with twice the RK4 step `d` (space)
//! and with twice the time step `Δt` (time), each on its own thread, so on two cores the
//! estimate costs little wall time. With method orders `p = 4` in space (RK4) and `p = 2` in
//! time (Newmark 0.5/0.5 and generalized-α; 1 for damped Newmark), the error of the run in a
//! column `c` at time `t` is estimated as
//!
//! ```text
//! e(t) ≈ |c_h(t) − c_2h(t)| / (2^p − 1)
//! ```
//!
//! compared at the instants both runs share (every other row of the run for the time
//! companion). Reported per column: the largest over time and the value at the end. The
//! estimate is asymptotic: it is trustworthy when halving the step changes the answer by about
//! the factor `2^p`, which holds on the shipped scenes (tests compare it with fine reference
//! runs). A companion that fails (a doubled time step can be unstable) still gives the estimate
//! over the span it covered, and the notes say so and why; a companion that failed at once
//! gives none.

use crate::model::{Integrator, Model, STEP_RANGE, Subintervals};
use crate::observe::check_column;
use crate::results::{RunFailure, RunResult};
use crate::stepping::Simulation;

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
/// on two other threads, the companion runs of the module docs. The run's own result is
/// returned unchanged; the estimate is `None` only when the run itself failed.
pub fn run_with_error_estimate(
    sim: &mut Simulation,
    t_end: Option<f64>,
    observe: impl FnMut(&Simulation, f64),
) -> (Result<RunResult, Box<RunFailure>>, Option<ErrorEstimate>) {
    let model = sim.model().clone();
    let t_end = t_end.unwrap_or(model.analysis.t_end);
    let mut space_model = model.clone();
    space_model.analysis.step = (2.0 * model.analysis.step).min(*STEP_RANGE.end());
    let mut time_model = model.clone();
    time_model.analysis.dt = 2.0 * model.analysis.dt;
    // A failed companion keeps its rows: they still estimate the error up to its failure.
    let companion = move |m: Model| -> Companion {
        match Simulation::new(m) {
            Err(e) => Companion { rows: None, failure: Some(e.to_string()) },
            Ok(mut s) => match s.run(Some(t_end)) {
                Ok(r) => Companion { rows: Some(r), failure: None },
                Err(f) => Companion { rows: Some(f.partial), failure: Some(f.error.to_string()) },
            },
        }
    };
    let (main, space, time) = std::thread::scope(|scope| {
        let space = scope.spawn(move || companion(space_model));
        let time = scope.spawn(move || companion(time_model));
        let main = sim.run_with(Some(t_end), observe);
        let join = |h: std::thread::ScopedJoinHandle<'_, Companion>| {
            h.join().unwrap_or_else(|_| Companion { rows: None, failure: Some("it panicked".into()) })
        };
        (main, join(space), join(time))
    });
    let Ok(run) = &main else { return (main, None) };
    let order = time_order(model.analysis.integrator);
    let mut estimate = ErrorEstimate { time_order: order, ..Default::default() };
    // The companion's rows, or those it computed before failing (at least two), and up to when.
    let mut usable = |c: Companion, what: &str, setting: &str| -> Option<(RunResult, Option<f64>)> {
        match (c.rows, c.failure) {
            (Some(r), None) => Some((r, None)),
            (Some(r), Some(e)) if r.rows.len() >= 2 => {
                let until = r.rows.last().map_or(0.0, |row| row[0]);
                estimate.notes.push(format!(
                    "{what} estimate only up to t = {until:.4} s: the run with {setting} failed: {e}"
                ));
                Some((r, Some(until)))
            }
            (_, e) => {
                let e = e.unwrap_or_else(|| "no rows".into());
                estimate.notes.push(format!("no {what} estimate: the run with {setting} failed: {e}"));
                None
            }
        }
    };
    let space_run = usable(space, "space", "step 2d");
    let time_run = usable(time, "time", "2 dt");
    estimate.covered_until = (space_run.as_ref().and_then(|r| r.1), time_run.as_ref().and_then(|r| r.1));
    let space_cmp = space_run.as_ref().map(|(r, _)| (r, 1, 15.0));
    let time_cmp = time_run.as_ref().map(|(r, _)| (r, 2, f64::from(2u32.pow(order) - 1)));
    for (k, name) in run.columns.iter().enumerate().skip(1) {
        let compare = |c: Option<(&RunResult, usize, f64)>| {
            let (other, stride, factor) = c?;
            let j = other.columns.iter().position(|n| n == name)?;
            let diffs: Vec<f64> = other
                .rows
                .iter()
                .enumerate()
                .filter_map(|(i, row)| run.rows.get(i * stride).map(|r| (r[k] - row[j]).abs() / factor))
                .collect();
            let last = *diffs.last()?;
            Some((diffs.iter().fold(0.0f64, |m, v| m.max(*v)), last))
        };
        estimate.columns.push(ColumnError {
            column: name.clone(),
            space: compare(space_cmp),
            time: compare(time_cmp),
        });
    }
    (main, Some(estimate))
}

/// A companion run: its rows (all of them, or those before it failed) and why it failed.
struct Companion {
    rows: Option<RunResult>,
    failure: Option<String>,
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
