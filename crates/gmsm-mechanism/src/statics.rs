//! A static scene's solve: its equilibrium ([`crate::equilibrium`]) with the probe values,
//! shapes, reactions, strain energy and stability count ([`crate::modes`]).

use std::time::Instant;

use crate::equilibrium::{find_equilibrium, ramped_props};
use crate::error::SimError;
use crate::model::Model;
use crate::modes::unstable_directions;
use crate::observe::{energy, link_shapes, probe_columns, probe_values, reactions};
use crate::results::StaticResult;

/// A static solve of a static scene: the unknowns and the equilibrium's probe values.
pub fn solve_static(model: &Model) -> Result<StaticResult, SimError> {
    if model.analysis.dynamic {
        return Err(SimError::Setup(format!("scene \"{}\" is dynamic: use Simulation", model.name)));
    }
    let start = Instant::now();
    let (eq, work, joints) = find_equilibrium(model, false)?;
    let unstable = unstable_directions(model, ramped_props(model, 1.0), &eq, joints);
    let probes = probe_columns(model).into_iter().zip(probe_values(model, &eq, 0.0)).collect();
    Ok(StaticResult {
        probes,
        strain_energy: energy(model, &eq, 0.0, 0.0).strain,
        shapes: link_shapes(model, &eq),
        reactions: reactions(model, &eq),
        newton_iterations: work.iterations,
        load_steps: work.load_steps,
        unstable: unstable.ok(),
        wall_time: start.elapsed().as_secs_f64(),
        unknowns: eq.mu,
    })
}
