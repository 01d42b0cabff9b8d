//! A static scene's solve: its equilibrium ([`crate::equilibrium`]) with the probe values,
//! shapes, reactions, strain energy and stability count ([`crate::modes`]).

use std::time::Instant;

use crate::equilibrium::{find_equilibrium, ramped_props};
use crate::equilibrium_result::{NOT_ASKED, static_result};
use crate::error::SimError;
use crate::model::Model;
use crate::modes::unstable_directions;
use crate::results::StaticResult;

/// A static solve of a static scene: the unknowns and the equilibrium's probe values.
pub fn solve_static(model: &Model) -> Result<StaticResult, SimError> {
    if model.analysis.dynamic {
        return Err(SimError::Setup(format!("scene \"{}\" is dynamic: use Simulation", model.name)));
    }
    let start = Instant::now();
    if model.has_friction() {
        return static_along_path(model, start);
    }
    let (eq, work, joints) = match find_equilibrium(model, false) {
        Ok(found) => found,
        // A contact that closes or a link that comes to lie under a load too large to ramp in
        // from the unloaded shape: the load path follows each switch where it happens.
        Err(e) if model.has_unilaterals() => return static_along_path(model, start).map_err(|_| e),
        Err(e) => return Err(e),
    };
    let unstable = if model.analysis.stability {
        unstable_directions(model, ramped_props(model, 1.0), &eq, joints.clone())
    } else {
        Err(NOT_ASKED.into())
    };
    let mut result = static_result(model, eq, &joints, unstable);
    (result.newton_iterations, result.load_steps) = (work.iterations, work.load_steps);
    result.wall_time = start.elapsed().as_secs_f64();
    Ok(result)
}

/// Friction depends on how the load came: a static solve with it is the end of the load path
/// from unloaded to the scene's loads (those its `[path] loads` leaves out held at full value
/// from the start, as on its path), each contact sticking where it touches and sliding where
/// its force reaches `μ N` on the way.
fn static_along_path(model: &Model, start: Instant) -> Result<StaticResult, SimError> {
    let settings = crate::model::PathSettings { stability: model.analysis.stability, ..Default::default() };
    let path = crate::path::trace_path(model, &settings)?;
    let reached = path.points.last().filter(|p| p.kind == crate::results::PointKind::End);
    let Some(end) = reached else {
        return Err(SimError::Setup(format!(
            "scene \"{}\" has friction, so its equilibrium is the end of its load path from unloaded, \
             which stopped before the full loads: {}",
            model.name, path.stop
        )));
    };
    let mut result = end.equilibrium.clone();
    (result.newton_iterations, result.load_steps) = (path.newton_iterations, path.points.len());
    result.wall_time = start.elapsed().as_secs_f64();
    Ok(result)
}
