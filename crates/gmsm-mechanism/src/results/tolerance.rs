//! What a run to a tolerance ([`crate::accuracy::target`]) reports: every attempt, the one
//! chosen, whether it met the tolerance; and how it is written (the `tolerance` of a run's JSON,
//! a design study's columns, a line of the summary).

use super::run::RunFailure;
use crate::model::Model;

/// One run of the search.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Attempt {
    /// Time step, s.
    pub dt: f64,
    /// RK4 step `d` in `u`.
    pub step: f64,
    /// Subintervals it ran with (automatic).
    pub subintervals: usize,
    /// Estimated time error: the largest over the run and the columns (NaN when it failed).
    pub time_error: f64,
    /// Estimated space error, likewise.
    pub space_error: f64,
    /// With `analysis.extrapolate`: the extrapolated values' estimated error, likewise (NaN when
    /// the run with 4Δt gave none); the search steers by it instead of the two above.
    pub extrapolated_error: Option<f64>,
    /// Wall time of the run with its estimate, s.
    pub wall_time: f64,
    /// Why it failed, if it did.
    pub failure: Option<String>,
}

impl Attempt {
    /// An attempt of `m`'s steps that failed, after `wall_time` s.
    pub(crate) fn failed(m: &Model, failure: &RunFailure, wall_time: f64) -> Self {
        Self {
            dt: m.analysis.dt,
            step: m.analysis.step,
            subintervals: failure.partial.stats.subintervals,
            time_error: f64::NAN,
            space_error: f64::NAN,
            extrapolated_error: m.analysis.extrapolate.is_on().then_some(f64::NAN),
            wall_time,
            failure: Some(failure.error.to_string()),
        }
    }

    /// The estimated error: space plus time, or the extrapolated values' own.
    pub fn error(&self) -> f64 {
        self.extrapolated_error.unwrap_or(self.time_error + self.space_error)
    }
}

/// What a search for the tolerance did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ToleranceReport {
    /// The error allowed.
    pub tolerance: f64,
    /// The columns it applies to.
    pub columns: Vec<String>,
    /// Every run, in order.
    pub attempts: Vec<Attempt>,
    /// Which attempt the result is (an index into `attempts`).
    pub chosen: Option<usize>,
    /// Whether the chosen attempt's estimate meets the tolerance.
    pub met: bool,
    /// Wall time of all attempts, s.
    pub wall_time: f64,
}

impl ToleranceReport {
    /// The attempt whose result is returned.
    pub fn chosen_attempt(&self) -> Option<&Attempt> {
        self.chosen.and_then(|k| self.attempts.get(k))
    }

    /// The report as a run's JSON output carries it (`tolerance`).
    pub fn to_json_value(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }

    /// A design study's columns: the steps chosen (`tolerance.dt`, `tolerance.step`,
    /// `tolerance.subintervals`), `tolerance.met` (1 or 0) and `tolerance.runs`.
    pub fn summary(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        if let Some(a) = self.chosen_attempt() {
            out.push(("tolerance.dt".into(), a.dt));
            out.push(("tolerance.step".into(), a.step));
            out.push(("tolerance.subintervals".into(), a.subintervals as f64));
        }
        out.push(("tolerance.met".into(), if self.met { 1.0 } else { 0.0 }));
        out.push(("tolerance.runs".into(), self.attempts.len() as f64));
        out
    }

    /// One line for a run's summary.
    pub fn line(&self) -> String {
        let Some(a) = self.chosen_attempt() else {
            return format!(
                "tolerance {:.1e}: no run succeeded ({} attempts)",
                self.tolerance,
                self.attempts.len()
            );
        };
        let parts = match a.extrapolated_error {
            Some(_) => format!(
                "of the extrapolated values; the run's own: time {:.2e}, space {:.2e}",
                a.time_error, a.space_error
            ),
            None => format!("time {:.2e}, space {:.2e}", a.time_error, a.space_error),
        };
        format!(
            "tolerance {:.1e} on {}: {} with dt = {:.4e} s, d = {:.4e}, N = {}: estimated error {:.2e} \
             ({parts}); {} run{}, {:.3} s in all",
            self.tolerance,
            self.columns.join(", "),
            if self.met { "met" } else { "NOT met" },
            a.dt,
            a.step,
            a.subintervals,
            a.error(),
            self.attempts.len(),
            if self.attempts.len() == 1 { "" } else { "s" },
            self.wall_time
        )
    }
}
