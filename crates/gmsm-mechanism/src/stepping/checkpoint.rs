//! A run's checkpoint: everything a run needs to go on as if it had never stopped. That is the
//! run state, the statistics, what the diagnostics remember and the rows recorded so far. A
//! resumed run's rows are then those of the uninterrupted run, bit for bit.
//!
//! The checkpoint also names its scene: the model's fingerprint (SHA-256 of the validated model,
//! every override applied, its end time aside, so that a run can be taken further), and the
//! scene's text for the message when another scene is resumed. It is MessagePack, which keeps
//! every f64 exactly, NaN included.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::simulation::Simulation;
use super::state::RunState;
use super::watch::Watch;
use crate::error::SimError;
use crate::model::Model;
use crate::results::{RunResult, RunStats};

/// What a checkpoint file starts with: a file of another kind is named as such.
const MAGIC: &str = "gmsm run checkpoint";
/// The layout of the run state; a checkpoint of another is refused.
const FORMAT: u32 = 1;

/// A run's checkpoint (module docs).
#[derive(Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    magic: String,
    format: u32,
    /// The gmsm version that wrote it.
    version: String,
    /// The model's fingerprint ([`fingerprint`]).
    model: String,
    /// The scene's name and description, for messages.
    scene: String,
    state: RunState,
    stats: RunStats,
    watch: Watch,
    /// Every row recorded up to the state's time, the start included.
    rows: RunResult,
}

/// The fingerprint of what a run computes: SHA-256 of the model as validated (every value and
/// override), with its end time left out.
pub fn fingerprint(model: &Model) -> String {
    let mut m = model.clone();
    m.analysis.t_end = 0.0;
    let digest = Sha256::digest(format!("{m:?}").as_bytes());
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

impl Checkpoint {
    /// The checkpoint as bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        rmp_serde::to_vec_named(self).expect("a run state serialises")
    }

    /// A checkpoint read back from `bytes`; `origin` names them in the error.
    pub fn from_bytes(bytes: &[u8], origin: &str) -> Result<Self, SimError> {
        let fail = |why: String| SimError::Setup(format!("{origin}: {why}"));
        let c: Self = rmp_serde::from_slice(bytes).map_err(|e| {
            fail(format!("not a gmsm checkpoint, or one cut short or of another gmsm version ({e})"))
        })?;
        if c.magic != MAGIC {
            return Err(fail("not a gmsm checkpoint".into()));
        }
        if c.format != FORMAT {
            return Err(fail(format!(
                "written by gmsm {} in checkpoint format {}; this gmsm reads format {FORMAT}",
                c.version, c.format
            )));
        }
        Ok(c)
    }

    /// Time of the state.
    pub fn t(&self) -> f64 {
        self.state.t
    }

    /// Steps taken up to the state.
    pub fn steps(&self) -> usize {
        self.state.step
    }

    /// The rows recorded up to the state.
    pub fn rows(&self) -> &RunResult {
        &self.rows
    }
}

impl Simulation {
    /// The checkpoint of this simulation now, with `rows`, every row recorded up to now (a run's
    /// partial result; while a run goes on, [`checkpoint_now`](Self::checkpoint_now)).
    pub fn checkpoint_with(&self, rows: &RunResult) -> Checkpoint {
        let model = &self.problem.model;
        Checkpoint {
            magic: MAGIC.into(),
            format: FORMAT,
            version: env!("CARGO_PKG_VERSION").into(),
            model: fingerprint(model),
            scene: format!("\"{}\" ({})", model.name, model.description),
            state: self.state.clone(),
            stats: self.stepper.stats.clone(),
            watch: self.watch.clone(),
            rows: rows.clone(),
        }
    }

    /// While a run goes on (from its `observe`): the checkpoint with the rows recorded so far.
    /// `None` outside a run.
    pub fn checkpoint_now(&self) -> Option<Checkpoint> {
        self.recording.as_ref().map(|rec| self.checkpoint_with(&rec.so_far()))
    }

    /// `model`'s simulation at the checkpoint: its next run goes on from there, and its rows
    /// start with those recorded before. An error when the checkpoint is of another model (its
    /// end time aside).
    pub fn resume(model: Model, checkpoint: Checkpoint) -> Result<Self, SimError> {
        if fingerprint(&model) != checkpoint.model {
            return Err(SimError::Setup(format!(
                "the checkpoint is of another scene or other settings: it was written by a run of {}, \
                 and only the end time may change on resuming",
                checkpoint.scene
            )));
        }
        let mut sim = Self::sized(model, true)?;
        let Checkpoint { state, stats, watch, rows, .. } = checkpoint;
        sim.set_state(state);
        sim.stepper.stats = stats;
        let checking = sim.watch.checking;
        sim.watch = watch;
        sim.watch.checking = checking;
        sim.resumed_rows = Some(rows);
        Ok(sim)
    }
}
