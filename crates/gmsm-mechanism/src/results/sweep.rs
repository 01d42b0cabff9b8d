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
/// row lacks it), `status`, `message` (quoted) and `wall_time`.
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
    let quote = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
    let mut out = paths
        .iter()
        .chain(&metrics)
        .cloned()
        .chain(["status", "message", "wall_time"].map(String::from))
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    for r in rows {
        let mut cells: Vec<String> =
            r.case.iter().map(|kv| kv.split_once('=').map_or(String::new(), |(_, v)| quote(v))).collect();
        for m in &metrics {
            cells.push(r.values.iter().find(|(k, _)| k == m).map_or(String::new(), |(_, v)| csv_number(*v)));
        }
        cells.extend([r.status.to_string(), quote(&r.message), format!("{:.6}", r.wall_time)]);
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}
