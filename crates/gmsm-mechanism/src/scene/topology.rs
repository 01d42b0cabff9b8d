//! The mechanism as a whole: every link of a dynamic scene reaches ground, every joint brings the equations its
//! ends need, and every hold replaces an equation that exists.

use super::check::Validator;
use super::error::SceneError;
use crate::joints::{JointSet, check_equation_counts};
use crate::model::Model;

impl Validator<'_> {
    pub(super) fn topology(&self, m: &Model) -> Result<(), SceneError> {
        // A static scene may float (a free-free beam for its modes): its equilibrium is then
        // the unstressed shape, and loads that it cannot balance are refused when it is solved
        // (`find_equilibrium`).
        let floating = m.floating_links();
        if !floating.is_empty() && m.analysis.dynamic {
            let message =
                format!("links {floating:?} are not connected to ground (add a ground or slider joint)");
            return Err(self.err("joints", "kind", message));
        }
        check_equation_counts(m).map_err(|e| SceneError::count(self.file, e))?;
        if let Err(message) = JointSet::held(m) {
            return Err(self.err("initial.hold", "at", message));
        }
        Ok(())
    }
}
