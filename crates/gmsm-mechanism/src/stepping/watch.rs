//! What the diagnostics remember between steps: the instability signal, the energy guard's
//! window and the checkpoints a check run starts from. Not part of the run state: a check run
//! starts with none of it.

use super::state::RunState;
use crate::link::{E, PSI, X, Y};
use crate::model::Model;

/// Steps between checkpoints: a check run starts 25-50 steps before the failure.
const CHECKPOINT_EVERY: usize = 25;

/// Full steps of the instability signal kept.
const SIGNAL_STEPS: usize = 16;

/// The watchers' memory (not part of the run state: a check run starts with none).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub(super) struct Watch {
    /// The kinematic unknowns of the last full steps (the instability signal).
    signal: Vec<Vec<f64>>,
    /// The guard's relative growth and energy scale over the last steps.
    energy_growth: Vec<(f64, f64)>,
    /// The two latest checkpoints (older first), for the check run after an instability.
    checkpoints: [Option<RunState>; 2],
    /// A check run itself: takes no checkpoints and makes no check runs.
    #[serde(skip)]
    pub(super) checking: bool,
}

impl Watch {
    /// After a full step: its kinematic unknowns join the instability signal.
    pub(super) fn observe_step(&mut self, model: &Model, state: &RunState) {
        self.signal.push(kinematic_unknowns(model, &state.mu));
        if self.signal.len() > SIGNAL_STEPS {
            self.signal.remove(0);
        }
    }

    /// The instability signal, oldest first.
    pub(super) fn signal(&self) -> &[Vec<f64>] {
        &self.signal
    }

    /// The energy guard's window of (growth, energy scale), to be appended to and trimmed.
    pub(super) fn energy_window(&mut self) -> &mut Vec<(f64, f64)> {
        &mut self.energy_growth
    }

    /// The older of the two checkpoints kept, where a check run starts.
    pub(super) fn older_checkpoint(&self) -> Option<&RunState> {
        self.checkpoints.iter().flatten().next()
    }

    /// Forgets everything but whether this is a check run: the run goes on from another state.
    pub(super) fn forget(&mut self) {
        *self = Self { checking: self.checking, ..Self::default() };
    }

    /// The signal is per node: a new layout of the unknowns starts it again.
    pub(super) fn forget_signal(&mut self) {
        self.signal.clear();
    }

    /// Every [`CHECKPOINT_EVERY`] steps the state is kept (a clone) for a check run.
    pub(super) fn keep_checkpoint(&mut self, state: &RunState) {
        if !self.checking && state.step % CHECKPOINT_EVERY == 0 {
            let newer = self.checkpoints[1].take();
            self.checkpoints = [newer, Some(state.clone())];
        }
    }
}

/// Positions, angles and extensions among the unknowns `mu`, each scaled by its link length
/// (forces left out: their scale differs by orders of magnitude).
fn kinematic_unknowns(model: &Model, mu: &[f64]) -> Vec<f64> {
    let offsets = model.offsets();
    let mut out = Vec::new();
    for node in mu.chunks(model.state_dim()) {
        for (i, l) in model.links.iter().enumerate() {
            let (o, length) = (offsets[i], l.props.length);
            out.extend([node[o + PSI], node[o + X] / length, node[o + Y] / length]);
            if l.props.stretch {
                out.push(node[o + E] / length);
            }
        }
    }
    out
}

/// What entry `k` of [`kinematic_unknowns`] is, for messages.
pub(super) fn kinematic_name(model: &Model, k: usize) -> String {
    let per_node: Vec<(usize, &'static str)> = model
        .links
        .iter()
        .enumerate()
        .flat_map(|(i, l)| {
            let mut v = vec![(i, "angle"), (i, "x"), (i, "y")];
            if l.props.stretch {
                v.push((i, "axial extension"));
            }
            v
        })
        .collect();
    let (link, what) = per_node[k % per_node.len()];
    let node = k / per_node.len();
    format!("the {what} of link \"{}\" (subinterval {node})", model.links[link].name)
}
