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
//! runs). A companion that fails (a doubled time step can be unstable) leaves that estimate out
//! and says why.

use crate::dynamics::{RunFailure, RunResult, Simulation};
use crate::model::{Integrator, Model};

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
    /// Why an estimate is missing, if one is.
    pub notes: Vec<String>,
}

impl ErrorEstimate {
    /// The estimate of one column.
    pub fn column(&self, name: &str) -> Option<&ColumnError> {
        self.columns.iter().find(|c| c.column == name)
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
    space_model.analysis.step = (2.0 * model.analysis.step).min(1.0);
    let mut time_model = model.clone();
    time_model.analysis.dt = 2.0 * model.analysis.dt;
    let companion = move |m: Model| -> Result<RunResult, String> {
        let mut s = Simulation::new(m).map_err(|e| e.to_string())?;
        s.run(Some(t_end)).map_err(|f| f.error.to_string())
    };
    let (main, space, time) = std::thread::scope(|scope| {
        let space = scope.spawn(move || companion(space_model));
        let time = scope.spawn(move || companion(time_model));
        let main = sim.run_with(Some(t_end), observe);
        let join = |h: std::thread::ScopedJoinHandle<'_, Result<RunResult, String>>| {
            h.join().unwrap_or_else(|_| Err("the companion run panicked".into()))
        };
        (main, join(space), join(time))
    });
    let Ok(run) = &main else { return (main, None) };
    let order = time_order(model.analysis.integrator);
    let mut estimate = ErrorEstimate { time_order: order, ..Default::default() };
    let mut space_cmp = None;
    match &space {
        Ok(r) => space_cmp = Some((r, 1, 15.0)),
        Err(e) => estimate.notes.push(format!("no space estimate: the run with step 2d failed: {e}")),
    }
    let mut time_cmp = None;
    match &time {
        Ok(r) => time_cmp = Some((r, 2, f64::from(2u32.pow(order) - 1))),
        Err(e) => estimate.notes.push(format!("no time estimate: the run with 2 dt failed: {e}")),
    }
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
