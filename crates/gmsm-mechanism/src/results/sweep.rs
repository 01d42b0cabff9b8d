//! A design study's table (`gmsm sweep`): one row per case, and its CSV.

use super::csv::csv_number;

/// One case's row of a design study (`gmsm sweep`).
#[derive(Debug, Clone)]
pub struct SweepRow {
    /// The case's `KEY=VALUE` overrides.
    pub case: Vec<String>,
    /// Its metrics, in order.
    pub values: Vec<(String, f64)>,
    /// `ok` or `failed`.
    pub status: &'static str,
    /// Why it failed (empty when it did not).
    pub message: String,
    /// Wall time of the case, s.
    pub wall_time: f64,
}

/// The rows as CSV: the swept paths, every metric any row has (first-seen order; empty where a
/// row lacks it), `status`, `message` and `wall_time`. Cells are quoted only where they must be
/// (a vector value, a message with a comma); counts ([`is_count`]) are written as whole numbers.
pub fn sweep_csv(rows: &[SweepRow]) -> String {
    let paths: Vec<String> = rows
        .first()
        .map(|r| {
            r.case.iter().map(|kv| kv.split_once('=').map_or(kv.clone(), |(k, _)| k.to_string())).collect()
        })
        .unwrap_or_default();
    let mut metrics: Vec<String> = Vec::new();
    for r in rows {
        for (k, _) in &r.values {
            if !metrics.contains(k) {
                metrics.push(k.clone());
            }
        }
    }
    let value = |r: &SweepRow, m: &str| r.values.iter().find(|(k, _)| k == m).map(|(_, v)| *v);
    let whole: Vec<bool> = metrics.iter().map(|m| is_count(m)).collect();
    let mut out = csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
    let header = paths.iter().chain(&metrics).map(String::as_str).chain(["status", "message", "wall_time"]);
    // Writing to memory cannot fail.
    out.write_record(header).expect("in memory");
    for r in rows {
        let mut cells: Vec<String> = r
            .case
            .iter()
            .map(|kv| kv.split_once('=').map_or(String::new(), |(_, v)| v.to_string()))
            .collect();
        for (m, &whole) in metrics.iter().zip(&whole) {
            cells.push(match value(r, m) {
                Some(v) if whole => format!("{v:.0}"),
                Some(v) => csv_number(v),
                None => String::new(),
            });
        }
        cells.extend([r.status.to_string(), r.message.clone(), format!("{:.6}", r.wall_time)]);
        out.write_record(&cells).expect("in memory");
    }
    String::from_utf8(out.into_inner().expect("in memory")).expect("the cells are text")
}

/// Whether the metric `name` counts something (steps, iterations, runs, subintervals, a flag):
/// written as a whole number, not as a float.
fn is_count(name: &str) -> bool {
    matches!(name, "steps" | "tolerance.subintervals" | "tolerance.met" | "tolerance.runs")
        || (name.ends_with("iterations") && !name.ends_with("mean_iterations"))
}
