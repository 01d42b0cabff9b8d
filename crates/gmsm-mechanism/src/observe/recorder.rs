//! Collects the rows of a run as it steps: `t`, the probe values, the energies.

use super::columns::output_columns;
use super::energy::{Energy, EnergyColumns};
use crate::model::Model;
use crate::results::{RunResult, RunStats};

/// Rows in the order of [`output_columns`] after `t`.
pub struct Recorder {
    result: RunResult,
    energy: EnergyColumns,
}

impl Recorder {
    /// An empty record of `model`'s columns.
    pub fn new(model: &Model) -> Self {
        let mut columns = vec!["t".to_string()];
        columns.extend(output_columns(model));
        let result = RunResult { columns, rows: Vec::new(), stats: RunStats::default() };
        Self { result, energy: EnergyColumns::of(model) }
    }

    /// One row: time, probe values (in column order) and energies.
    pub fn record(&mut self, t: f64, probes: Vec<f64>, energy: &Energy) {
        let mut row = vec![t];
        row.extend(probes);
        row.extend(energy.values(self.energy));
        self.result.rows.push(row);
    }

    /// Goes on with `earlier`, the rows of a run before it was checkpointed.
    pub fn continuing(model: &Model, earlier: RunResult) -> Self {
        Self { result: earlier, energy: EnergyColumns::of(model) }
    }

    /// The rows so far (for a checkpoint), the statistics left as they were.
    pub fn so_far(&self) -> RunResult {
        self.result.clone()
    }

    /// The rows so far with `stats`; the recorder starts empty again.
    pub fn finish(&mut self, stats: RunStats) -> RunResult {
        let mut r = std::mem::take(&mut self.result);
        r.stats = stats;
        r
    }
}
