//! A static scene's load path settings (`[path]`); the continuation is [`crate::path`].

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
