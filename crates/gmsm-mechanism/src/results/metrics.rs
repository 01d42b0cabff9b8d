//! A design study's row for one case: the metrics `gmsm sweep` and Python's `gmsm.sweep` both
//! write, composed here once.

use super::estimate::ErrorEstimate;
use super::run::RunResult;
use super::statics::StaticResult;
use super::tolerance::ToleranceReport;

/// A dynamic run's metrics: its summary ([`RunResult::summary`]), with its error estimate's
/// `COLUMN.error` columns ([`ErrorEstimate::summary`]) and a tolerance search's `tolerance.*`
/// ones ([`ToleranceReport::summary`]) when it has them.
pub fn run_metrics(
    res: &RunResult,
    estimate: Option<&ErrorEstimate>,
    tolerance: Option<&ToleranceReport>,
) -> Vec<(String, f64)> {
    let mut values = res.summary();
    values.extend(estimate.iter().flat_map(|e| e.summary()));
    values.extend(tolerance.iter().flat_map(|r| r.summary()));
    values
}

/// A static solve's metrics: its outputs ([`StaticResult::outputs`]) and
/// `newton.iterations`.
pub fn static_metrics(r: &StaticResult) -> Vec<(String, f64)> {
    let mut values = r.outputs();
    values.push(("newton.iterations".into(), r.newton_iterations as f64));
    values
}
