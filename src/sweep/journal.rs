//! A sweep's journal, `OUTPUT.journal` beside its CSV: one JSON line per finished case, written
//! and synced as the case finishes, so that no finished case is lost to a Ctrl-C, a kill or a
//! power cut. The CSV is written whole at the end (in case order); the journal goes once every
//! case is done, and stays while cases remain, for `gmsm sweep ... --resume`.
//!
//! The first line says which sweep wrote it: the scene's text, the `--set` arguments and
//! `--estimate`. A resume with anything else is refused, since its rows would mix two studies.
//! A last line cut off by a kill is ignored (its case runs again).

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::sync::Mutex;

use gmsm_mechanism::results::SweepRow;
use serde_json::{Value, json};

/// The journal's format; a journal of another is refused.
const FORMAT: u64 = 1;

/// The sweep a journal belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepId {
    /// The scene's TOML text.
    pub scene: String,
    /// The `--set` arguments, in order.
    pub set: Vec<String>,
    /// `--estimate`.
    pub estimate: bool,
}

impl SweepId {
    fn to_json(&self) -> Value {
        json!({ "gmsm_sweep_journal": FORMAT, "scene": self.scene, "set": self.set, "estimate": self.estimate })
    }
}

/// An open journal: finished cases are appended as they come, from any thread.
#[derive(Debug)]
pub struct Journal {
    path: String,
    file: Mutex<File>,
}

/// The finished cases of an earlier run of the sweep, by their `KEY=VALUE` list.
pub type Finished = BTreeMap<Vec<String>, SweepRow>;

impl Journal {
    /// The journal's path for the sweep's CSV `output`.
    pub fn path_for(output: &str) -> String {
        format!("{output}.journal")
    }

    /// Reads the finished cases of the journal at `path`, written by the sweep `id`; an error
    /// when it is another sweep's or not a journal.
    pub fn read(path: &str, id: &SweepId) -> Result<Finished, String> {
        let file = File::open(path).map_err(|e| format!("cannot read {path}: {e}"))?;
        let mut lines = BufReader::new(file).lines();
        let header: Option<Value> =
            lines.next().and_then(Result::ok).and_then(|l| serde_json::from_str(&l).ok());
        let Some(header) = header.filter(|h| h.get("gmsm_sweep_journal").is_some()) else {
            return Err(format!("{path} is not a sweep's journal"));
        };
        if header["gmsm_sweep_journal"] != json!(FORMAT) {
            return Err(format!("{path} was written by another version of gmsm: remove it to start again"));
        }
        let theirs = |k: &str| header.get(k).cloned().unwrap_or(Value::Null);
        let ours = id.to_json();
        for (key, what) in
            [("scene", "the scene's text"), ("set", "the --set values"), ("estimate", "--estimate")]
        {
            if theirs(key) != ours[key] {
                return Err(format!(
                    "{path} belongs to another sweep ({what} differ): resume it with the same scene \
                     and flags, or remove it (or choose another -o) to start this one"
                ));
            }
        }
        let mut finished = Finished::new();
        for line in lines {
            // A line cut off by a kill: its case runs again.
            let Some(row) =
                line.ok().and_then(|l| serde_json::from_str::<Value>(&l).ok()).and_then(|v| row_of(&v))
            else {
                continue;
            };
            finished.insert(row.case.clone(), row);
        }
        Ok(finished)
    }

    /// Opens the journal at `path` for the sweep `id`: a new one (its header written), or, with
    /// `append`, the existing one to go on.
    pub fn open(path: &str, id: &SweepId, append: bool) -> Result<Self, String> {
        let fail = |e: std::io::Error| format!("cannot write the sweep's journal {path}: {e}");
        let file = if append {
            let mut f = OpenOptions::new().read(true).append(true).open(path).map_err(fail)?;
            // A line cut off by a kill is ended, so that the next record is a line of its own.
            if !std::fs::read(path).map_err(fail)?.ends_with(b"\n") {
                writeln!(f).map_err(fail)?;
            }
            f
        } else {
            let mut f = OpenOptions::new().write(true).create_new(true).open(path).map_err(fail)?;
            writeln!(f, "{}", id.to_json()).and_then(|()| f.sync_data()).map_err(fail)?;
            f
        };
        Ok(Self { path: path.to_string(), file: Mutex::new(file) })
    }

    /// Appends a finished case, synced to the disk before it returns.
    pub fn record(&self, row: &SweepRow) -> Result<(), String> {
        let values: Vec<Value> = row.values.iter().map(|(k, v)| json!([k, format!("{v:?}")])).collect();
        let line = json!({
            "case": row.case, "values": values, "status": row.status,
            "message": row.message, "wall_time": row.wall_time,
        });
        let mut file = self.file.lock().unwrap_or_else(|p| p.into_inner());
        writeln!(file, "{line}")
            .and_then(|()| file.sync_data())
            .map_err(|e| format!("cannot write the sweep's journal {}: {e}", self.path))
    }

    /// Removes the journal: every case is in the CSV.
    pub fn remove(self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// A journal line's row (values as exact `{:?}` texts: NaN and infinities included).
fn row_of(v: &Value) -> Option<SweepRow> {
    let strings = |v: &Value| -> Option<Vec<String>> {
        v.as_array()?.iter().map(|s| s.as_str().map(String::from)).collect()
    };
    let case = strings(&v["case"])?;
    let values = v["values"]
        .as_array()?
        .iter()
        .map(|kv| {
            let kv = strings(kv)?;
            Some((kv.first()?.clone(), kv.get(1)?.parse::<f64>().ok()?))
        })
        .collect::<Option<Vec<_>>>()?;
    let status = if v["status"].as_str()? == "ok" { "ok" } else { "failed" };
    Some(SweepRow {
        case,
        values,
        status,
        message: v["message"].as_str()?.to_string(),
        wall_time: v["wall_time"].as_f64()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id(scene: &str) -> SweepId {
        SweepId { scene: scene.into(), set: vec!["a=1,2".into()], estimate: false }
    }

    fn row(v: &str, value: f64) -> SweepRow {
        SweepRow {
            case: vec![format!("a={v}")],
            values: vec![("x.max".into(), value), ("y".into(), f64::NAN)],
            status: "ok",
            message: "say \"why\"\nnext".into(),
            wall_time: 0.25,
        }
    }

    #[test]
    fn finished_cases_come_back_exactly_and_a_cut_line_is_ignored() {
        let dir = std::env::temp_dir().join(format!("gmsm-journal-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.csv.journal").display().to_string();
        let _ = std::fs::remove_file(&path);
        let j = Journal::open(&path, &id("scene"), false).unwrap();
        j.record(&row("1", 0.1 + 0.2)).unwrap();
        drop(j);
        assert!(Journal::open(&path, &id("scene"), false).is_err(), "never overwritten");
        std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .unwrap()
            .write_all(b"{\"case\":[\"a=2\"],\"val")
            .unwrap();
        let j = Journal::open(&path, &id("scene"), true).unwrap();
        j.record(&row("2", 2.0)).unwrap();
        let done = Journal::read(&path, &id("scene")).unwrap();
        assert_eq!(done.len(), 2, "the record after a cut line is kept");
        let r = &done[&vec!["a=1".to_string()]];
        assert_eq!(r.values[0].1, 0.1 + 0.2);
        assert!(r.values[1].1.is_nan());
        assert_eq!(r.message, "say \"why\"\nnext");
        let other = Journal::read(&path, &id("another scene")).unwrap_err();
        assert!(other.contains("another sweep (the scene's text differ)"), "{other}");
        j.remove();
        assert!(!std::path::Path::new(&path).exists());
    }
}
