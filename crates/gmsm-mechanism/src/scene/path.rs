//! `[path]`: a static scene's load path (continuation settings, [`crate::path`]) and the loads
//! its `λ` scales.

use super::check::Validator;
use super::error::SceneError;
use super::schema::{PathDef, SceneFile};
use crate::link::Fixed;
use crate::model::{Analysis, GroundRotation, JointKind, Load, Model};
use crate::model::{PathSettings, PathStop};

impl Validator<'_> {
    /// The path's settings, defaults from [`PathSettings::default`], checked by
    /// [`PathSettings::checked`].
    pub(super) fn path(&self, raw: &PathDef, analysis: &Analysis) -> Result<PathSettings, SceneError> {
        let t = "path";
        if analysis.dynamic {
            return Err(self.err(
                t,
                "from",
                "a load path is of a static scene: set [analysis] kind = \"static\"",
            ));
        }
        let d = PathSettings::default();
        let stop = match &raw.stop {
            None => None,
            Some(s) if s.min.is_none() && s.max.is_none() => {
                return Err(self.err(t, "stop", "give min < max (or one of them) for the output's bound"));
            }
            Some(s) => Some(PathStop {
                output: s.output.clone(),
                min: s.min.unwrap_or(f64::NEG_INFINITY),
                max: s.max.unwrap_or(f64::INFINITY),
            }),
        };
        let settings = PathSettings {
            from: raw.from.unwrap_or(d.from),
            to: raw.to.unwrap_or(d.to),
            step: raw.step.unwrap_or(d.step),
            max_step: raw.max_step.unwrap_or(d.max_step),
            min_step: raw.min_step.unwrap_or(d.min_step),
            max_points: raw.max_points.unwrap_or(d.max_points),
            stop,
            stability: raw.stability.unwrap_or(d.stability),
            switch_branch: raw.switch_branch.unwrap_or(d.switch_branch),
        };
        settings.checked().map_err(|e| self.setting(e))
    }
}

impl Validator<'_> {
    /// `[path] loads`: the loads `λ` scales, by name: a `[[loads]]` entry (flagged already by
    /// [`Self::point_loads`]), a link (its distributed load and pressure), a joint (its forces
    /// and moments), a held end (`LINK.start` or `LINK.end`), or `"gravity"`. Everything not
    /// named acts at full value all along the path.
    pub(super) fn path_loads(
        &self,
        names: &[String],
        raw: &SceneFile,
        model: &mut Model,
    ) -> Result<(), SceneError> {
        if names.is_empty() {
            return Err(self.err("path", "loads", "names no load: leave it out to scale every load"));
        }
        for name in names {
            let point_load = raw.loads.iter().any(|l| &l.name == name);
            let link = model.links.iter().find(|l| &l.name == name);
            let link_loaded =
                link.is_some_and(|l| l.props.load != [[0.0; 2]; 2] || l.props.pressure != [0.0; 2]);
            let joint = model.joints.iter().find(|j| &j.name == name);
            let joint_loaded = joint.is_some_and(|j| carries_load(&j.kind));
            let hold = model.holds.iter().any(|h| &model.end_name(h.end) == name);
            let gravity = name == "gravity" && model.analysis.gravity != [0.0; 2];
            let moved = model.obstacles.iter().any(|o| &o.name == name && o.is_moved());
            if !(point_load || link_loaded || joint_loaded || hold || gravity || moved) {
                let why = if link.is_some() {
                    format!("link \"{name}\" has no distributed load or pressure")
                } else if joint.is_some() {
                    format!("joint \"{name}\" applies no force or moment")
                } else if name == "gravity" {
                    "the scene has no gravity".to_string()
                } else if model.obstacles.iter().any(|o| &o.name == name) {
                    format!("obstacle \"{name}\" has no move")
                } else {
                    format!("nothing is named \"{name}\"")
                };
                return Err(self.err(
                    "path",
                    "loads",
                    format!(
                        "{why}; name [[loads]] entries, loaded links (their distributed load and \
                         pressure), loaded joints (their forces and moments), held ends (LINK.start, \
                         LINK.end), moved obstacles or \"gravity\""
                    ),
                ));
            }
        }
        let named = |n: &str| names.iter().any(|m| m == n);
        let gravity_fixed = !named("gravity");
        for l in &mut model.links {
            l.props.fixed = Fixed { load: !named(&l.name), gravity: gravity_fixed };
        }
        for j in &mut model.joints {
            j.fixed_load = !named(&j.name);
        }
        let held: Vec<String> = model.holds.iter().map(|h| model.end_name(h.end)).collect();
        for (h, end) in model.holds.iter_mut().zip(held) {
            h.fixed = !named(&end);
        }
        for o in &mut model.obstacles {
            o.fixed = !named(&o.name);
        }
        Ok(())
    }
}

/// Whether joint `kind` applies a force or a moment of its own.
fn carries_load(kind: &JointKind) -> bool {
    let some = |l: &Load| !matches!(l, Load::None | Load::Constant(0.0));
    match kind {
        JointKind::Ground { rotation, .. } => matches!(rotation, GroundRotation::Torque(_)),
        JointKind::Free { force, moment, follower } => {
            force.iter().any(some) || some(moment) || *follower != [0.0; 2]
        }
        JointKind::Slider { force, .. } => some(force),
        JointKind::Plate { force, moment, .. } => force.iter().any(some) || some(moment),
    }
}
