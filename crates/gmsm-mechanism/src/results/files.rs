//! Which files a result goes to, chosen by the output path as the command line and Python name
//! it: JSON when the path ends in `.json`; otherwise CSV there, and for a result with shapes (a
//! static solve, the modes, a path) their CSV beside it, `NAME.shape.csv` for `NAME.csv`. Every
//! file is written whole or not at all ([`OutputFile`]), and the command line opens its outputs
//! before the work ([`ShapedOutput::create`], [`RunOutput::create`]) so that a path that cannot
//! be written fails at once.

use super::csv::push_csv_row;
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
    /// What the file holds since the stream last started.
    streamed: StreamDigest,
    /// The text of one row, reused.
    line: String,
}

/// The header and rows streamed into a file, as a count and a digest of their bits: when a
/// run's final rows are the ones streamed, its CSV is already written but for the last line,
/// and no number need be formatted again.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct StreamDigest {
    rows: usize,
    hash: u64,
}

impl StreamDigest {
    const EMPTY: Self = Self { rows: 0, hash: 0xcbf2_9ce4_8422_2325 };

    fn mix(&mut self, word: u64) {
        self.hash = (self.hash ^ word).wrapping_mul(0x0000_0100_0000_01b3).rotate_left(29);
    }

    fn header(columns: &[String]) -> Self {
        let mut d = Self::EMPTY;
        for c in columns {
            d.mix(c.len() as u64);
            c.bytes().for_each(|b| d.mix(u64::from(b)));
        }
        d
    }

    fn row(&mut self, row: &[f64]) {
        self.rows += 1;
        self.mix(row.len() as u64);
        row.iter().for_each(|v| self.mix(v.to_bits()));
    }

    fn of(res: &RunResult) -> Self {
        let mut d = Self::header(&res.columns);
        res.rows.iter().for_each(|r| d.row(r));
        d
    }
}

impl RunOutput {
    /// Opens `path` for a run.
    pub fn create(path: &str) -> Result<Self, OutputError> {
        Ok(Self {
            file: OutputFile::create(path)?,
            json: path.ends_with(".json"),
            last_t: None,
            streamed: StreamDigest::EMPTY,
            line: String::new(),
        })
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
        self.line.clear();
        if self.last_t.is_none_or(|last| t < last) {
            if self.last_t.is_some() {
                // A new attempt from t = 0: its rows replace the last attempt's.
                let _ = self.file.rewrite("");
            }
            self.line.push_str(&columns.join(","));
            self.line.push('\n');
            self.streamed = StreamDigest::header(columns);
        }
        self.last_t = Some(t);
        push_csv_row(&mut self.line, row);
        self.streamed.row(row);
        self.file.append(&self.line);
    }

    /// Writes the run's final text ([`run_text`]) and `ending`, how the run ended: a last line
    /// `# gmsm: ENDING` of a CSV, the key `ended` of a JSON document. A CSV whose rows are all
    /// streamed gets the last line appended; any other is written whole.
    pub fn commit(
        self,
        res: &RunResult,
        estimate: Option<&ErrorEstimate>,
        tolerance: Option<&ToleranceReport>,
        ending: &str,
    ) -> Result<Committed, OutputError> {
        let path = self.file.path().to_string();
        let last_line = format!("# gmsm: {}\n", ending.replace('\n', " "));
        if !self.json
            && self.last_t.is_some()
            && self.file.is_intact()
            && self.streamed == StreamDigest::of(res)
        {
            return self.file.commit_appending(&last_line);
        }
        let mut text = run_text(res, &path, estimate, tolerance);
        if self.json {
            // The document is one object on one line; its end is `}\n`.
            if let Some(cut) = text.rfind('}') {
                let ended = serde_json::to_string(ending).unwrap_or_default();
                text.replace_range(cut.., &format!(", \"ended\": {ended}}}\n"));
            }
        } else {
            text.push_str(&last_line);
        }
        self.file.commit(&text)
    }

    /// Removes what was opened: the run never started, nothing is written.
    pub fn discard(self) {
        self.file.discard();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::results::RunStats;

    fn result(rows: Vec<Vec<f64>>) -> RunResult {
        RunResult { columns: vec!["t".into(), "tip.y".into()], rows, stats: RunStats::default() }
    }

    fn output(name: &str) -> String {
        let d = std::env::temp_dir().join(format!("gmsm-run-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d.join("run.csv").display().to_string()
    }

    fn streamed(path: &str, rows: &[Vec<f64>]) -> RunOutput {
        let mut out = RunOutput::create(path).unwrap();
        let columns = result(vec![]).columns;
        rows.iter().for_each(|r| out.stream(&columns, r));
        out
    }

    #[test]
    fn the_final_csv_is_the_rows_and_the_ending_whether_streamed_or_not() {
        let rows = vec![vec![0.0, 1.0], vec![0.5, -2.5e-7], vec![1.0, f64::NAN]];
        let res = result(rows.clone());
        let whole = format!("{}# gmsm: finished\n", res.to_csv());
        // Every row streamed: the ending is appended.
        let path = output("all");
        streamed(&path, &rows).commit(&res, None, None, "finished").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), whole);
        // Rows streamed that the result does not hold, or holds otherwise: written whole.
        for (case, stream) in [
            ("fewer", rows[..2].to_vec()),
            ("more", [rows.clone(), vec![vec![1.5, 0.0]]].concat()),
            ("other", vec![rows[0].clone(), vec![0.5, -2.6e-7], rows[2].clone()]),
            ("none", vec![]),
        ] {
            let path = output(case);
            streamed(&path, &stream).commit(&res, None, None, "finished").unwrap();
            assert_eq!(std::fs::read_to_string(&path).unwrap(), whole, "{case}");
        }
        // A new attempt from t = 0 starts the stream again.
        let path = output("again");
        let mut out = streamed(&path, &[vec![0.0, 9.0], vec![0.5, 9.0], vec![1.0, 9.0]]);
        rows.iter().for_each(|r| out.stream(&res.columns, r));
        out.commit(&res, None, None, "finished").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), whole);
    }
}
