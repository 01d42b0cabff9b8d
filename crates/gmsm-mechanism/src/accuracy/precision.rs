//! Work-precision reports: what accuracy each setting of `dt`, `d` and `N` buys, and at what
//! cost, against a fine reference run.

use crate::model::{Model, STEP_RANGE, Subintervals, rules};
use crate::observe::check_column;
use crate::results::{PrecisionPoint, PrecisionReport, RunFailure, RunResult};
use crate::stepping::Simulation;

/// Why a work-precision report could not be made.
#[derive(Debug, Clone, thiserror::Error)]
pub enum PrecisionError {
    /// Bad input: the column is not one of the run's (the message lists them), or `t_end` is
    /// out of range.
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
    if let Some(t) = t_end {
        rules::t_end(t).map_err(|e| PrecisionError::Column(e.to_string()))?;
    }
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
            Err(f) => PrecisionPoint::failed(knob, value, f.error.to_string()),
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
