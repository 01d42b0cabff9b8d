//! A long run's checkpoint file, `OUTPUT.checkpoint` beside its output: written every
//! `--checkpoint-every` seconds of wall time (a minute by default) and when the run is
//! interrupted or fails, always whole (a temporary file renamed into place), and removed when
//! the run finishes. `gmsm run SCENE --resume OUTPUT.checkpoint` goes on from it.

use std::time::{Duration, Instant};

use gmsm_mechanism::results::{OutputFile, RunResult};
use gmsm_mechanism::stepping::{Checkpoint, Simulation};

/// How often a run writes its checkpoint unless told otherwise, s of wall time.
pub const DEFAULT_EVERY: f64 = 60.0;

/// The checkpoint file of a run (module docs).
#[derive(Debug)]
pub struct CheckpointFile {
    path: String,
    /// `None`: only at an interrupt or a failure.
    every: Option<Duration>,
    last: Instant,
    /// The first write that failed (the run goes on; it is reported once).
    failed: Option<String>,
}

impl CheckpointFile {
    /// The checkpoint of the run writing `output`, every `every` seconds (0: only at an
    /// interrupt or a failure).
    pub fn beside(output: &str, every: f64) -> Self {
        // Past what a Duration holds (1e22 s): never, as 0 is.
        let every = (every > 0.0).then(|| Duration::try_from_secs_f64(every).ok()).flatten();
        Self { path: format!("{output}.checkpoint"), every, last: Instant::now(), failed: None }
    }

    /// Its path.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// From a run's `observe`: the checkpoint, when the time has come.
    pub fn maybe_write(&mut self, sim: &Simulation) {
        if self.every.is_some_and(|every| self.last.elapsed() >= every) {
            if let Some(c) = sim.checkpoint_now() {
                self.write(&c);
            }
            self.last = Instant::now();
        }
    }

    /// After a run that stopped: the checkpoint at its last step, `rows` every row recorded.
    /// Whether it was written.
    pub fn write_at_stop(&mut self, sim: &Simulation, rows: &RunResult) -> bool {
        self.write(&sim.checkpoint_with(rows));
        self.failed.is_none()
    }

    fn write(&mut self, c: &Checkpoint) {
        let written = OutputFile::create(&self.path).and_then(|f| f.commit_bytes(&c.to_bytes()));
        if let Err(e) = written {
            self.failed.get_or_insert_with(|| e.to_string());
        }
    }

    /// The first write that failed.
    pub fn failure(&self) -> Option<&str> {
        self.failed.as_deref()
    }

    /// The run finished: its checkpoint is of no more use (nor one an earlier run of this
    /// output left).
    pub fn remove(self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// The checkpoint in the file `path`.
pub fn read(path: &str) -> Result<Checkpoint, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("--resume {path}: cannot read it: {e}"))?;
    Checkpoint::from_bytes(&bytes, &format!("--resume {path}")).map_err(|e| e.to_string())
}
