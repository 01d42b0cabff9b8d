//! Which files a result goes to, chosen by the output path as the command line and Python name
//! it: JSON when the path ends in `.json`; otherwise CSV there, and for a result with shapes (a
//! static solve, the modes, a path) their CSV beside it, `NAME.shape.csv` for `NAME.csv`. Every
//! file is written whole or not at all ([`OutputFile`]), and the command line opens its outputs
//! before the work ([`ShapedOutput::create`], [`RunOutput::create`]) so that a path that cannot
//! be written fails at once.

use super::csv::csv_number;
use super::estimate::ErrorEstimate;
use super::modes::ModesResult;
use super::output::{Committed, OutputError, OutputFile, write_atomically};
use super::path::PathResult;
use super::run::RunResult;
use super::statics::StaticResult;
use super::tolerance::ToleranceReport;

/// Writes `text` to the file `path`, whole or not at all ([`write_atomically`]).
pub fn write_text(path: &str, text: &str) -> Result<(), OutputError> {
    write_atomically(path, text)
}

/// A result written as JSON, or as a CSV with the shapes' CSV beside it.
pub trait Shaped {
    /// The JSON document.
    fn to_json(&self) -> String;
    /// The main CSV.
    fn to_csv(&self) -> String;
    /// The shapes' CSV.
    fn shapes_csv(&self) -> String;
}

impl Shaped for StaticResult {
    fn to_json(&self) -> String {
        StaticResult::to_json(self)
    }
    fn to_csv(&self) -> String {
        StaticResult::to_csv(self)
    }
    fn shapes_csv(&self) -> String {
        StaticResult::shapes_csv(self)
    }
}

impl Shaped for ModesResult {
    fn to_json(&self) -> String {
        ModesResult::to_json(self)
    }
    fn to_csv(&self) -> String {
        ModesResult::to_csv(self)
    }
    fn shapes_csv(&self) -> String {
        ModesResult::shapes_csv(self)
    }
}

impl Shaped for PathResult {
    fn to_json(&self) -> String {
        PathResult::to_json(self)
    }
    fn to_csv(&self) -> String {
        PathResult::to_csv(self)
    }
    fn shapes_csv(&self) -> String {
        PathResult::shapes_csv(self)
    }
}

/// The files an output path names for a result with shapes, opened before the work.
#[derive(Debug)]
pub struct ShapedOutput {
    main: OutputFile,
    shapes: Option<OutputFile>,
}

impl ShapedOutput {
    /// Opens `path` (and `NAME.shape.csv` beside it, unless `path` ends in `.json`).
    pub fn create(path: &str) -> Result<Self, OutputError> {
        let main = OutputFile::create(path)?;
        if path.ends_with(".json") {
            return Ok(Self { main, shapes: None });
        }
        let shape = format!("{}.shape.csv", path.strip_suffix(".csv").unwrap_or(path));
        match OutputFile::create(&shape) {
            Ok(shapes) => Ok(Self { main, shapes: Some(shapes) }),
            Err(e) => {
                main.discard();
                Err(e)
            }
        }
    }

    /// Writes `r` and returns the paths written.
    pub fn commit(self, r: &impl Shaped) -> Result<Vec<String>, OutputError> {
        let Self { main, shapes } = self;
        let path = main.path().to_string();
        let Some(shapes) = shapes else {
            main.commit(&r.to_json())?;
            return Ok(vec![path]);
        };
        let shape = shapes.path().to_string();
        if let Err(e) = main.commit(&r.to_csv()) {
            shapes.discard();
            return Err(e);
        }
        shapes.commit(&r.shapes_csv())?;
        Ok(vec![path, shape])
    }

    /// Removes what was opened: the work failed, nothing is written.
    pub fn discard(self) {
        self.main.discard();
        if let Some(s) = self.shapes {
            s.discard();
        }
    }
}

/// Writes a static result to `path`: JSON (outputs, reactions, shapes, Newton's work), or the
/// outputs' CSV and the deformed shapes' CSV beside it. Returns the paths written.
pub fn write_static(r: &StaticResult, path: &str) -> Result<Vec<String>, OutputError> {
    ShapedOutput::create(path)?.commit(r)
}

/// Writes modes to `path`: JSON, or the table's CSV and the shapes' CSV beside it. Returns the
/// paths written.
pub fn write_modes(r: &ModesResult, path: &str) -> Result<Vec<String>, OutputError> {
    ShapedOutput::create(path)?.commit(r)
}

/// Writes a path to `path`: JSON, or its rows' CSV and the shapes of its start, limit,
/// bifurcation and end points beside it. Returns the paths written.
pub fn write_path(r: &PathResult, path: &str) -> Result<Vec<String>, OutputError> {
    ShapedOutput::create(path)?.commit(r)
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
) -> Result<(), OutputError> {
    write_text(path, &run_text(res, path, estimate, tolerance))
}

/// Writes a dynamic run's columns to `path` as CSV, whatever its extension (Python's
/// `Result.to_csv`).
pub fn write_csv(res: &RunResult, path: &str) -> Result<(), OutputError> {
    write_text(path, &res.to_csv())
}

/// A dynamic run's output, opened before the run, its rows streamed as they are computed (a CSV
/// output; a JSON one is written at the end), and its final text, with a last line that says
/// how the run ended, renamed into place ([`OutputFile`]).
#[derive(Debug)]
pub struct RunOutput {
    file: OutputFile,
    json: bool,
    /// The time of the last row streamed; a row at an earlier time starts the stream again (a
    /// tolerance search's next attempt).
    last_t: Option<f64>,
}

impl RunOutput {
    /// Opens `path` for a run.
    pub fn create(path: &str) -> Result<Self, OutputError> {
        Ok(Self { file: OutputFile::create(path)?, json: path.ends_with(".json"), last_t: None })
    }

    /// The output path as given.
    pub fn path(&self) -> &str {
        self.file.path()
    }

    /// Streams the row `row` of `columns` (CSV outputs only): the header first.
    pub fn stream(&mut self, columns: &[String], row: &[f64]) {
        if self.json {
            return;
        }
        let t = row.first().copied().unwrap_or(0.0);
        let mut text = String::new();
        if self.last_t.is_none_or(|last| t < last) {
            if self.last_t.is_some() {
                // A new attempt from t = 0: its rows replace the last attempt's.
                let _ = self.file.rewrite("");
            }
            text.push_str(&columns.join(","));
            text.push('\n');
        }
        self.last_t = Some(t);
        let cells: Vec<String> = row.iter().map(|v| csv_number(*v)).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
        self.file.append(&text);
    }

    /// Writes the run's final text ([`run_text`]) and `ending`, how the run ended: a last line
    /// `# gmsm: ENDING` of a CSV, the key `ended` of a JSON document.
    pub fn commit(
        self,
        res: &RunResult,
        estimate: Option<&ErrorEstimate>,
        tolerance: Option<&ToleranceReport>,
        ending: &str,
    ) -> Result<Committed, OutputError> {
        let path = self.file.path().to_string();
        let mut text = run_text(res, &path, estimate, tolerance);
        if self.json {
            // The document is one object on one line; its end is `}\n`.
            if let Some(cut) = text.rfind('}') {
                let ended = serde_json::to_string(ending).unwrap_or_default();
                text.replace_range(cut.., &format!(", \"ended\": {ended}}}\n"));
            }
        } else {
            text.push_str(&format!("# gmsm: {}\n", ending.replace('\n', " ")));
        }
        self.file.commit(&text)
    }

    /// Removes what was opened: the run never started, nothing is written.
    pub fn discard(self) {
        self.file.discard();
    }
}
