//! Which files a result goes to, chosen by the output path as the command line and Python name
//! it: JSON when the path ends in `.json`; otherwise CSV there, and for a result with shapes (a
//! static solve, the modes, a path) their CSV beside it, `NAME.shape.csv` for `NAME.csv`. Every
//! output file of gmsm is written by [`write_text`].

use super::estimate::ErrorEstimate;
use super::modes::ModesResult;
use super::path::PathResult;
use super::run::RunResult;
use super::statics::StaticResult;
use super::tolerance::ToleranceReport;

/// Writes `text` to the file `path`: the one place every output file is written.
pub fn write_text(path: &str, text: &str) -> std::io::Result<()> {
    std::fs::write(path, text)
}

/// Writes JSON to `path` when it ends in `.json`; otherwise the CSV there and the shapes' CSV
/// beside it. Returns the paths written.
fn write_with_shapes(
    path: &str,
    json: impl FnOnce() -> String,
    csv: impl FnOnce() -> String,
    shapes: impl FnOnce() -> String,
) -> std::io::Result<Vec<String>> {
    if path.ends_with(".json") {
        write_text(path, &json())?;
        return Ok(vec![path.to_string()]);
    }
    let shape = format!("{}.shape.csv", path.strip_suffix(".csv").unwrap_or(path));
    write_text(path, &csv())?;
    write_text(&shape, &shapes())?;
    Ok(vec![path.to_string(), shape])
}

/// Writes a static result to `path`: JSON (outputs, reactions, shapes, Newton's work), or the
/// outputs' CSV and the deformed shapes' CSV beside it. Returns the paths written.
pub fn write_static(r: &StaticResult, path: &str) -> std::io::Result<Vec<String>> {
    write_with_shapes(path, || r.to_json(), || r.to_csv(), || r.shapes_csv())
}

/// Writes modes to `path`: JSON, or the table's CSV and the shapes' CSV beside it. Returns the
/// paths written.
pub fn write_modes(r: &ModesResult, path: &str) -> std::io::Result<Vec<String>> {
    write_with_shapes(path, || r.to_json(), || r.to_csv(), || r.shapes_csv())
}

/// Writes a path to `path`: JSON, or its rows' CSV and the shapes of its start, limit,
/// bifurcation and end points beside it. Returns the paths written.
pub fn write_path(r: &PathResult, path: &str) -> std::io::Result<Vec<String>> {
    write_with_shapes(path, || r.to_json(), || r.to_csv(), || r.shapes_csv())
}

/// A dynamic run as the text of `path`: JSON with its error estimate and tolerance report
/// (`error_estimate`, `tolerance`) when it ends in `.json`, CSV otherwise (the columns only).
pub fn run_text(
    res: &RunResult,
    path: &str,
    estimate: Option<&ErrorEstimate>,
    tolerance: Option<&ToleranceReport>,
) -> String {
    if !path.ends_with(".json") {
        return res.to_csv();
    }
    let mut extra = serde_json::Map::new();
    if let Some(e) = estimate {
        extra.insert("error_estimate".into(), e.to_json_value());
    }
    if let Some(r) = tolerance {
        extra.insert("tolerance".into(), r.to_json_value());
    }
    res.to_json_with(extra)
}

/// Writes a dynamic run to `path` ([`run_text`]).
pub fn write_run(
    res: &RunResult,
    path: &str,
    estimate: Option<&ErrorEstimate>,
    tolerance: Option<&ToleranceReport>,
) -> std::io::Result<()> {
    write_text(path, &run_text(res, path, estimate, tolerance))
}

/// Writes a dynamic run's columns to `path` as CSV, whatever its extension (Python's
/// `Result.to_csv`).
pub fn write_csv(res: &RunResult, path: &str) -> std::io::Result<()> {
    write_text(path, &res.to_csv())
}
