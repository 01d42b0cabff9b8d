//! A static scene's load path settings (`[path]`) with their defaults and rules, which the
//! scene parser, the command line and Python all check against; the continuation is
//! [`crate::path`].

use super::analysis::SettingError;

/// A path's settings (`[path]` in a static scene).
#[derive(Debug, Clone, PartialEq)]
pub struct PathSettings {
    /// Load factor at the start (default 0: unloaded).
    pub from: f64,
    /// Load factor at the end (default 1: the scene's loads).
    pub to: f64,
    /// First path step (default 0.05), in the arclength of scaled unknowns: each unknown in
    /// its typical magnitude, `λ` in the load that moves them by one such unit at the start.
    pub step: f64,
    /// Largest path step, likewise (default 5; the step grows after easy corrections, shrinks
    /// after hard ones and halves where the tangent turns by more than [`MAX_TURN`](crate::path::MAX_TURN)).
    pub max_step: f64,
    /// Smallest path step before the path stops, likewise (default 1e-6).
    pub min_step: f64,
    /// Most points (default 500).
    pub max_points: usize,
    /// Stop when this output leaves `[min, max]` (a displacement bound).
    pub stop: Option<PathStop>,
    /// Count every point's unstable directions (default true).
    pub stability: bool,
    /// At the first bifurcation, continue on the branch that crosses there (along the null
    /// vector: a perfect column onto its buckled shape) instead of the one arrived on
    /// (default false).
    pub switch_branch: bool,
}

impl Default for PathSettings {
    fn default() -> Self {
        Self {
            from: 0.0,
            to: 1.0,
            step: 0.05,
            max_step: 5.0,
            min_step: 1e-6,
            max_points: 500,
            stop: None,
            stability: true,
            switch_branch: false,
        }
    }
}

impl PathSettings {
    /// The settings, if every rule holds: `from` and `to` finite and different, the steps
    /// positive with `min_step <= step <= max_step`, at least two points, a stop bound with
    /// `min < max`.
    pub fn checked(self) -> Result<Self, SettingError> {
        let broken =
            |field: &str, message: String| SettingError { table: "path", field: field.into(), message };
        for (field, v) in [("from", self.from), ("to", self.to)] {
            if !v.is_finite() {
                return Err(broken(field, format!("must be finite, got {v}")));
            }
        }
        if self.from == self.to {
            return Err(broken("to", format!("must differ from `from` ({})", self.from)));
        }
        for (field, v) in [("step", self.step), ("max_step", self.max_step), ("min_step", self.min_step)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(broken(field, format!("must be > 0, got {v}")));
            }
        }
        if !(self.min_step <= self.step && self.step <= self.max_step) {
            let (lo, step, hi) = (self.min_step, self.step, self.max_step);
            return Err(broken(
                "step",
                format!("needs min_step <= step <= max_step, got {lo}, {step}, {hi}"),
            ));
        }
        if self.max_points < 2 {
            return Err(broken("max_points", format!("must be at least 2, got {}", self.max_points)));
        }
        if let Some(s) = &self.stop {
            if s.min.is_nan() || s.max.is_nan() || s.min >= s.max {
                return Err(broken("stop", "give min < max (or one of them) for the output's bound".into()));
            }
        }
        Ok(self)
    }
}

/// A bound on one output that ends the path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathStop {
    /// An output name (`probe.quantity`, `JOINT.Fx`, `energy.strain`).
    pub output: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}
