//! `[path]`: a static scene's load path (continuation settings, [`crate::path`]).

use super::check::Validator;
use super::error::SceneError;
use super::schema::PathDef;
use crate::model::Analysis;
use crate::model::{PathSettings, PathStop};

impl Validator<'_> {
    /// The path's settings, each checked; defaults from [`PathSettings::default`].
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
        let finite = |field: &str, v: Option<f64>, default: f64| match v {
            Some(v) if !v.is_finite() => Err(self.err(t, field, format!("must be finite, got {v}"))),
            Some(v) => Ok(v),
            None => Ok(default),
        };
        let positive = |field: &str, v: Option<f64>, default: f64| match v {
            Some(v) if !(v.is_finite() && v > 0.0) => {
                Err(self.err(t, field, format!("must be > 0, got {v}")))
            }
            Some(v) => Ok(v),
            None => Ok(default),
        };
        let (from, to) = (finite("from", raw.from, d.from)?, finite("to", raw.to, d.to)?);
        if from == to {
            return Err(self.err(t, "to", format!("must differ from `from` ({from})")));
        }
        let (step, max_step, min_step) = (
            positive("step", raw.step, d.step)?,
            positive("max_step", raw.max_step, d.max_step)?,
            positive("min_step", raw.min_step, d.min_step)?,
        );
        if !(min_step <= step && step <= max_step) {
            return Err(self.err(
                t,
                "step",
                format!("needs min_step <= step <= max_step, got {min_step}, {step}, {max_step}"),
            ));
        }
        let max_points = raw.max_points.unwrap_or(d.max_points);
        if max_points < 2 {
            return Err(self.err(t, "max_points", format!("must be at least 2, got {max_points}")));
        }
        let stop = match &raw.stop {
            None => None,
            Some(s) => {
                let (min, max) = (s.min.unwrap_or(f64::NEG_INFINITY), s.max.unwrap_or(f64::INFINITY));
                if s.min.is_none() && s.max.is_none() || min >= max || min.is_nan() || max.is_nan() {
                    return Err(self.err(
                        t,
                        "stop",
                        "give min < max (or one of them) for the output's bound",
                    ));
                }
                Some(PathStop { output: s.output.clone(), min, max })
            }
        };
        Ok(PathSettings {
            from,
            to,
            step,
            max_step,
            min_step,
            max_points,
            stop,
            stability: raw.stability.unwrap_or(d.stability),
            switch_branch: raw.switch_branch.unwrap_or(d.switch_branch),
        })
    }
}
