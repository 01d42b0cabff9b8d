//! What a run or a static solve returns: time series with statistics, the partial result of a
//! run that stopped, and static equilibria.

use crate::dynamics::{RunStats, SimError};

/// The result of a static solve.
#[derive(Debug, Clone)]
pub struct StaticResult {
    /// Converged shooting unknowns.
    pub unknowns: Vec<f64>,
    /// Probe values (`probe.quantity`, value).
    pub probes: Vec<(String, f64)>,
    /// Strain energy, J.
    pub strain_energy: f64,
    /// Wall time, s.
    pub wall_time: f64,
}

impl StaticResult {
    /// A probe value by column name.
    pub fn probe(&self, name: &str) -> Option<f64> {
        self.probes.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }
}

/// Time series of a run: one row per recorded instant (the start included).
#[derive(Debug, Clone, Default)]
pub struct RunResult {
    /// Column names: `t`, probe columns, `energy.*`.
    pub columns: Vec<String>,
    /// Rows of values, same order as `columns`.
    pub rows: Vec<Vec<f64>>,
    /// Statistics.
    pub stats: RunStats,
}

impl RunResult {
    /// One column as a series.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// JSON text: `{"columns": [...], "data": {"t": [...], ...}, "stats": {...}}`.
    pub fn to_json(&self) -> String {
        let num = |v: f64| if v.is_finite() { format!("{v:.12e}") } else { "null".into() };
        let cols: Vec<String> = self
            .columns
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let vals: Vec<String> = self.rows.iter().map(|r| num(r[k])).collect();
                format!("\"{c}\": [{}]", vals.join(", "))
            })
            .collect();
        let names: Vec<String> = self.columns.iter().map(|c| format!("\"{c}\"")).collect();
        let s = &self.stats;
        format!(
            "{{\"columns\": [{}], \"data\": {{{}}}, \"stats\": {{\"steps\": {}, \"newton_iterations\": {},              \"max_iterations\": {}, \"jacobian_evaluations\": {}, \"wall_time\": {}, \"subintervals\": {}}}}}\n",
            names.join(", "),
            cols.join(", "),
            s.steps,
            s.newton_iterations,
            s.max_iterations,
            s.jacobian_evaluations,
            num(s.wall_time),
            s.subintervals
        )
    }

    /// CSV text: a header line, then one line per row.
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|v| format!("{v:.12e}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }
}

/// A run that stopped early, with everything computed before.
#[derive(Debug, Clone)]
pub struct RunFailure {
    /// Why.
    pub error: SimError,
    /// The rows up to the last converged step.
    pub partial: RunResult,
}

impl std::fmt::Display for RunFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({} steps completed)", self.error, self.partial.rows.len().saturating_sub(1))
    }
}

impl std::error::Error for RunFailure {}
